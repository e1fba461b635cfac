"""Assemble the extension's source tree: add-on + engine + manifest + wheels, in one directory.

Layout of the staged tree (and of every zip built from it)::

    __init__.py            addon_build/root_init.py (bl_info for legacy Blender)
    blender_manifest.toml  (extension builds only)
    droplet_addon/         the Blender side, imports ``..engine`` relatively
    engine/                the numpy/scipy engine, unchanged
    wheels/                scipy wheels (extension builds only)

The repository keeps droplet_addon/ and engine/ side by side, so the relative import works
the same way in the repository's layout and in the installed package.
"""
from __future__ import annotations

import ast
import shutil
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("droplet_addon", "engine")
_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", "*.pyo", ".pytest_cache")


def manifest_version(manifest: Path) -> str:
    return tomllib.loads(manifest.read_text())["version"]


def bl_info_version(root_init: Path) -> str:
    """The version tuple of the bl_info in ``root_init`` as "X.Y.Z" (parsed, not imported)."""
    for node in ast.parse(root_init.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "bl_info":
            info = ast.literal_eval(node.value)
            return ".".join(map(str, info["version"]))
    raise ValueError(f"{root_init}: no bl_info found")


def check_versions(root: Path = ROOT) -> str:
    """The manifest's version, after checking that bl_info says the same."""
    version = manifest_version(root / "blender_manifest.toml")
    legacy = bl_info_version(root / "addon_build" / "root_init.py")
    if version != legacy:
        raise ValueError(f"version: blender_manifest.toml says {version} but bl_info says {legacy}; "
                         "make them agree")
    return version


def stage(target: Path, wheels: list[Path] | None, root: Path = ROOT) -> Path:
    """Write the staged tree to ``target`` (replacing it). ``wheels=None``: a legacy tree (no manifest)."""
    if target.exists():
        shutil.rmtree(target)
    target.mkdir(parents=True)
    shutil.copyfile(root / "addon_build" / "root_init.py", target / "__init__.py")
    for package in PACKAGES:
        shutil.copytree(root / package, target / package, ignore=_IGNORE)
    for extra in ("LICENSE", "README.md"):
        if (root / extra).exists():
            shutil.copyfile(root / extra, target / extra)
    if wheels is not None:
        shutil.copyfile(root / "blender_manifest.toml", target / "blender_manifest.toml")
        (target / "wheels").mkdir()
        for wheel in wheels:
            (target / "wheels" / wheel.name).hardlink_to(wheel) if _same_device(wheel, target) \
                else shutil.copyfile(wheel, target / "wheels" / wheel.name)
    return target


def _same_device(a: Path, b: Path) -> bool:
    return a.stat().st_dev == b.stat().st_dev


def zip_legacy(tree: Path, output: Path, folder: str = "droplet") -> Path:
    """Zip a legacy tree as Blender's add-on installer expects: one top folder with __init__.py."""
    output.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as zf:
        for path in sorted(tree.rglob("*")):
            if path.is_file():
                zf.write(path, f"{folder}/{path.relative_to(tree).as_posix()}")
    return output
