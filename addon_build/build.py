"""``python -m addon_build.build [extension|legacy|all]``: the zips `make extension` ships.

- extension: downloads the manifest's wheels (once, into wheels/), stages the tree in
  build/extension, runs Blender's ``blender_ext.py build --split-platforms`` (it ships inside the
  bpy wheel: no Blender binary needed) into dist/, then validates every zip it wrote.
- legacy: dist/droplet-legacy-VERSION.zip with bl_info and no wheels, for Blender 3.4 to 4.1
  (those users bring their own scipy, see the README).
"""
from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from . import stage as staging
from . import wheels as wheel_files

ROOT = staging.ROOT


def blender_tools() -> tuple[Path, Path]:
    """Paths of blender_ext.py and the valid-tags file inside the installed bpy (found in a subprocess,
    so that this process never imports bpy)."""
    out = subprocess.run([sys.executable, "-c", "import bpy; print(bpy.utils.system_resource('SCRIPTS'))"],
                         check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    scripts = Path(out)
    tool = scripts / "addons_core" / "bl_pkg" / "cli" / "blender_ext.py"
    tags = scripts / "modules" / "_bpy_internal" / "extensions" / "tags.py"
    for path in (tool, tags):
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: is bpy >= 4.2 installed in this Python?")
    return tool, tags


def run_tool(tool: Path, *args: str) -> str:
    proc = subprocess.run([sys.executable, str(tool), *args], capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"blender_ext.py {args[0]} failed:\n{proc.stdout}{proc.stderr}")
    return proc.stdout


def build_extension(dist: Path) -> list[Path]:
    version = staging.check_versions()
    wheels = wheel_files.fetch(ROOT / "blender_manifest.toml", ROOT / "wheels")
    tree = staging.stage(ROOT / "build" / "extension", wheels)
    tool, tags = blender_tools()
    run_tool(tool, "validate", "--valid-tags", str(tags), str(tree))
    dist.mkdir(parents=True, exist_ok=True)
    for old in dist.glob(f"droplet-{version}-*.zip"):
        old.unlink()
    run_tool(tool, "build", "--split-platforms", "--valid-tags", str(tags), "--source-dir", str(tree),
             "--output-dir", str(dist))
    zips = sorted(dist.glob(f"droplet-{version}-*.zip"))
    if len(zips) != 4:
        raise SystemExit(f"expected one zip per platform (4) in {dist}, found {[z.name for z in zips]}")
    for zip_path in zips:
        run_tool(tool, "validate", "--valid-tags", str(tags), str(zip_path))
        print(f"built and validated {zip_path.relative_to(ROOT)} ({zip_path.stat().st_size / 1e6:.1f} MB)")
    return zips


def build_legacy(dist: Path) -> Path:
    version = staging.check_versions()
    tree = staging.stage(ROOT / "build" / "legacy", wheels=None)
    out = staging.zip_legacy(tree, dist / f"droplet-legacy-{version}.zip")
    size_kb = out.stat().st_size / 1e3
    print(f"built {out.relative_to(ROOT)} (legacy add-on for Blender 3.4-4.1, {size_kb:.0f} kB)")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m addon_build.build", description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("extension", "legacy", "all"), nargs="?", default="all")
    parser.add_argument("--dist", type=Path, default=ROOT / "dist")
    args = parser.parse_args(argv)
    if args.what in ("extension", "all"):
        build_extension(args.dist)
    if args.what in ("legacy", "all"):
        build_legacy(args.dist)
    return 0


if __name__ == "__main__":
    sys.exit(main())
