"""``python -m addon_build.install ZIP PROFILE``: install an extension zip the way Blender does.

Run with a Python that has bpy. PROFILE becomes BLENDER_USER_RESOURCES (a throw-away user
profile), and the zip goes through Blender's own ``extensions.package_install_files`` into the
"user_default" repository, which also installs its bundled wheels. Blender adds those wheels to
sys.path up front only in a *new* process, so use the extension from another process (see
:func:`enable`).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

MODULE = "bl_ext.user_default.droplet"


def install(zip_path: Path, profile: Path) -> None:
    if "bpy" in sys.modules and os.environ.get("BLENDER_USER_RESOURCES") != str(profile):
        raise RuntimeError("install: bpy was imported before BLENDER_USER_RESOURCES was set")
    os.environ["BLENDER_USER_RESOURCES"] = str(profile)
    import bpy
    result = bpy.ops.extensions.package_install_files(filepath=str(zip_path), repo="user_default",
                                                      enable_on_install=True)
    if result != {"FINISHED"}:
        raise RuntimeError(f"install: package_install_files returned {result}")
    import addon_utils
    if MODULE not in {mod.__name__ for mod in addon_utils.modules()}:
        raise RuntimeError(f"install: {MODULE} is not known to Blender after installing {zip_path}")


def enable(profile: Path):
    """In a fresh process: point Blender at ``profile``, import bpy, enable the extension; return its
    module."""
    os.environ["BLENDER_USER_RESOURCES"] = str(profile)
    import bpy  # noqa: F401  (must come first: it puts Blender's modules on sys.path)
    import addon_utils
    module = addon_utils.enable(MODULE, default_set=True, handle_error=_raise)
    if module is None:
        raise RuntimeError(f"enable: {MODULE} could not be enabled from {profile}")
    return module


def _raise(exc: BaseException) -> None:
    raise exc


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m addon_build.install ZIP PROFILE_DIR", file=sys.stderr)
        return 2
    zip_path, profile = Path(args[0]).resolve(), Path(args[1]).resolve()
    profile.mkdir(parents=True, exist_ok=True)
    install(zip_path, profile)
    print(f"installed {zip_path.name} into {profile} as {MODULE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
