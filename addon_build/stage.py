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
import fnmatch
import shutil
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("droplet_addon", "engine")
_IGNORED = ("__pycache__", "*.pyc", "*.pyo", ".pytest_cache")
_IGNORE = shutil.ignore_patterns(*_IGNORED)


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


def package_files(root: Path = ROOT) -> dict[str, Path]:
    """The files ``stage`` copies from PACKAGES, by their path in the zips ("engine/droplet/mesh.py")."""
    out = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*")):
            parts = path.relative_to(root).parts
            ignored = any(fnmatch.fnmatch(part, pattern) for part in parts for pattern in _IGNORED)
            if path.is_file() and not ignored:
                out["/".join(parts)] = path
    return out


def stale_message(zip_path: Path, folder: str = "", root: Path = ROOT) -> str | None:
    """None if the zip's PACKAGES files (under ``folder``/ in a legacy zip) are exactly the working
    tree's, else a message naming those that differ (or that only one side has)."""
    tree = package_files(root)
    prefix = f"{folder}/" if folder else ""
    with zipfile.ZipFile(zip_path) as zf:
        packed = {name[len(prefix):]: zf.read(name) for name in zf.namelist()
                  if name.startswith(prefix) and name[len(prefix):].split("/", 1)[0] in PACKAGES
                  and not name.endswith("/")}
    stale = sorted(name for name in tree.keys() | packed.keys()
                   if name not in tree or name not in packed or tree[name].read_bytes() != packed[name])
    if not stale:
        return None
    shown = ", ".join(stale[:8]) + (f" and {len(stale) - 8} more" if len(stale) > 8 else "")
    return (f"{zip_path.name} was not built from the working tree (stale: {shown}); "
            "run `make extension` (`make test` does) before the tests")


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
