"""Download the scipy wheels the manifest lists into wheels/ (git-ignored), once.

The manifest is the single source of truth: each ``./wheels/NAME.whl`` entry is parsed into the
pip arguments (version, Python tag, platform tag) that fetch exactly that file, so the names in
the manifest and on disk can never drift apart.
"""
from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path


def manifest_wheels(manifest: Path) -> list[str]:
    """File names of the wheels listed in ``manifest`` (blender_manifest.toml)."""
    data = tomllib.loads(manifest.read_text())
    names = []
    for entry in data.get("wheels", []):
        if not entry.startswith("./wheels/") or not entry.endswith(".whl"):
            raise ValueError(f"wheels: entries must look like ./wheels/NAME.whl, got {entry!r}")
        names.append(entry.removeprefix("./wheels/"))
    return names


def pip_arguments(name: str) -> list[str]:
    """pip download arguments that fetch exactly the wheel file ``name``."""
    parts = name.removesuffix(".whl").split("-")
    if len(parts) != 5:
        raise ValueError(f"wheels: {name!r} is not a wheel file name (dist-version-py-abi-platform)")
    dist, version, py_tag, abi, platform = parts
    if (py_tag, abi, platform) == ("py3", "none", "any"):  # pure Python: one wheel for every platform
        return ["download", f"{dist}=={version}", "--no-deps", "--only-binary=:all:"]
    if not py_tag.startswith("cp"):
        raise ValueError(f"wheels: only CPython and pure-Python (py3-none-any) wheels are supported, got {name!r}")
    python_version = f"{py_tag[2]}.{py_tag[3:]}"
    args = ["download", f"{dist}=={version}", "--no-deps", "--only-binary=:all:",
            "--python-version", python_version, "--implementation", "cp", "--abi", abi]
    for tag in platform.split("."):  # manylinux wheels carry several compatible tags
        args += ["--platform", tag]
    return args


def fetch(manifest: Path, directory: Path) -> list[Path]:
    """Make sure every wheel of the manifest is in ``directory``; download the missing ones."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in manifest_wheels(manifest):
        target = directory / name
        if not target.exists():
            print(f"downloading {name}", flush=True)
            subprocess.run([sys.executable, "-m", "pip", "--disable-pip-version-check", "--quiet",
                            *pip_arguments(name), "-d", str(directory)], check=True)
            if not target.exists():
                raise RuntimeError(f"wheels: pip did not produce {name}; check the manifest's wheel names")
        paths.append(target)
    return paths
