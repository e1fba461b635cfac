"""Install a droplet zip the way Blender does, into a profile, from any of the three hosts.

One tool for every case (each one is run by the tests)::

    python -m addon_build.install ZIP [PROFILE]             # the bpy module (pip install bpy)
    blender -b -P addon_build/install.py -- ZIP             # a Blender binary: 4.2+ or 3.4-4.1

ZIP is either kind `make extension` builds, recognised by its contents:

- an extension zip (``blender_manifest.toml`` at its root; Blender 4.2+): it goes through
  Blender's own ``extensions.package_install_files`` into the "user_default" repository, which
  also installs the bundled scipy wheels; the module is ``bl_ext.user_default.droplet``;
- the legacy zip (one folder ``droplet/`` with ``bl_info``; Blender 3.4 to 4.1, and 4.2+ still
  take it): ``preferences.addon_install`` puts it in the profile's add-ons folder; the module is
  ``droplet``, and scipy must come from Blender's Python (see the README).

Either way the add-on is enabled and the preferences are saved, so a later Blender session or a
script (``addon_utils.enable(MODULE)``, ``examples/relax_droplet.py``) finds it. PROFILE becomes
BLENDER_USER_RESOURCES (it must be set before bpy is imported; a Blender binary takes it from the
environment: ``BLENDER_USER_RESOURCES=DIR blender -b -P ...``). Without PROFILE the user's own
profile is used. Blender puts an extension's bundled wheels first on sys.path only in a process
that starts after the install; in the installing process they come after what is already there.
"""
from __future__ import annotations

import os
import sys
import zipfile
from pathlib import Path

MODULE = "bl_ext.user_default.droplet"      # the extension
LEGACY_MODULE = "droplet"                   # the legacy add-on


class InstallError(RuntimeError):
    """The zip is not one of ours, or Blender refused it: the message says which and what to do."""


def zip_kind(zip_path: Path) -> str:
    """"extension" or "legacy", from the zip's contents (InstallError for anything else)."""
    try:
        names = zipfile.ZipFile(zip_path).namelist()
    except (OSError, zipfile.BadZipFile) as exc:
        raise InstallError(f"install: {zip_path} is not a readable zip ({exc})") from None
    if "blender_manifest.toml" in names:
        return "extension"
    if f"{LEGACY_MODULE}/__init__.py" in names:
        return "legacy"
    raise InstallError(f"install: {zip_path} is neither a droplet extension zip (blender_manifest.toml) nor "
                       "the legacy zip (droplet/__init__.py); build them with `make extension`")


def module_name(zip_path: Path) -> str:
    return MODULE if zip_kind(zip_path) == "extension" else LEGACY_MODULE


def install_here(zip_path: Path) -> str:
    """Install and enable ``zip_path`` in the running Blender's profile; return the module name."""
    kind = zip_kind(zip_path)
    try:
        import bpy
        import addon_utils
    except ImportError:
        raise InstallError(f"install: this Python ({sys.executable}) has no bpy: pip install bpy==5.0.1, or run "
                           "the tool inside Blender: blender -b -P addon_build/install.py -- ZIP") from None
    if kind == "extension":
        if bpy.app.version < (4, 2, 0):
            raise InstallError(f"install: Blender {bpy.app.version_string} predates extensions (4.2); "
                               "install the legacy zip, dist/droplet-legacy-VERSION.zip")
        result = bpy.ops.extensions.package_install_files(filepath=str(zip_path), repo="user_default",
                                                          enable_on_install=True)
        module = MODULE
    else:
        result = bpy.ops.preferences.addon_install(filepath=str(zip_path), overwrite=True)
        module = LEGACY_MODULE
        addon_utils.modules_refresh()
    if result != {"FINISHED"}:
        raise InstallError(f"install: Blender's installer returned {result} for {zip_path}")
    if module not in {mod.__name__ for mod in addon_utils.modules()}:
        raise InstallError(f"install: {module} is not known to Blender after installing {zip_path}")
    if addon_utils.enable(module, default_set=True, handle_error=_raise) is None:
        raise InstallError(f"install: {module} could not be enabled")
    bpy.ops.wm.save_userpref()
    return module


def install(zip_path: Path, profile: Path) -> str:
    """Install into ``profile`` from a Python that has not imported bpy yet; return the module."""
    if "bpy" in sys.modules and os.environ.get("BLENDER_USER_RESOURCES") != str(profile):
        raise InstallError("install: bpy was imported before BLENDER_USER_RESOURCES was set")
    os.environ["BLENDER_USER_RESOURCES"] = str(profile)
    return install_here(zip_path)


def enable(profile: Path, module: str = MODULE):
    """In a fresh process: point Blender at ``profile``, import bpy, enable ``module``; return it."""
    os.environ["BLENDER_USER_RESOURCES"] = str(profile)
    import bpy  # noqa: F401  (must come first: it puts Blender's modules on sys.path)
    import addon_utils
    loaded = addon_utils.enable(module, default_set=True, handle_error=_raise)
    if loaded is None:
        raise InstallError(f"enable: {module} could not be enabled from {profile}")
    return loaded


def _raise(exc: BaseException) -> None:
    raise exc


def _arguments(argv: list[str] | None) -> list[str]:
    if argv is not None:
        return argv
    if "--" in sys.argv:  # blender -b -P addon_build/install.py -- ZIP
        return sys.argv[sys.argv.index("--") + 1:]
    return sys.argv[1:]


def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    inside_blender = "bpy" in sys.modules  # a Blender binary running this file with -P
    usage = ("usage: blender -b -P addon_build/install.py -- ZIP" if inside_blender
             else "usage: python -m addon_build.install ZIP [PROFILE_DIR]")
    if not 1 <= len(args) <= (1 if inside_blender else 2):
        print(usage, file=sys.stderr)
        return 2
    zip_path = Path(args[0]).resolve()
    try:
        if len(args) == 2:
            profile = Path(args[1]).resolve()
            profile.mkdir(parents=True, exist_ok=True)
            module = install(zip_path, profile)
        else:
            module = install_here(zip_path)
            profile = Path(os.environ.get("BLENDER_USER_RESOURCES") or "the default Blender profile")
    except (InstallError, OSError) as exc:
        print(f"addon_build.install: error: {str(exc).removeprefix('install: ')}", file=sys.stderr)
        return 2
    print(f"installed {zip_path.name} into {profile} as {module}")
    return 0


if __name__ == "__main__":
    code = main()
    if code:
        sys.exit(code)  # also ends a `blender -b -P` run with this status
