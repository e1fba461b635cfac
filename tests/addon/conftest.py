"""Add-on tests under the bpy module: the built extension zip installed into a throw-away profile.

The zip is installed by Blender's own operator in a *separate* process (bpy only puts bundled
wheels first on sys.path in a process that starts after the install); this process then points
BLENDER_USER_RESOURCES at that profile, imports bpy and enables the extension. Test modules get
bpy through the ``bpy`` fixture, so a run of the engine tests alone never imports Blender.
Every test starts from an empty file (like Molecular Nodes' autouse reset fixture).
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from addon_helpers import ROOT, extension_zip

if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session")
def profile(tmp_path_factory) -> Path:
    zip_path = extension_zip()
    if not zip_path.exists():
        raise RuntimeError(f"{zip_path} is missing: build it with `make extension` (`make test` does)")
    from addon_build.stage import stale_message
    stale = stale_message(zip_path)
    if stale:
        raise RuntimeError(stale)
    target = tmp_path_factory.mktemp("blender_profile")
    proc = subprocess.run([sys.executable, "-m", "addon_build.install", str(zip_path), str(target)], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise RuntimeError(f"installing {zip_path.name} failed:\n{proc.stdout}\n{proc.stderr}")
    return target


@pytest.fixture(scope="session")
def addon(profile):
    """The enabled extension's root module (bl_ext.user_default.droplet)."""
    from addon_build.install import enable
    return enable(profile)


@pytest.fixture(scope="session")
def bpy(addon):
    import bpy as bpy_module
    return bpy_module


@pytest.fixture(autouse=True)
def empty_file(request):
    """Each add-on test starts from an empty file; engine tests never get here (no bpy fixture)."""
    if "bpy" not in request.fixturenames:
        yield
        return
    bpy_module = request.getfixturevalue("bpy")
    bpy_module.ops.wm.read_homefile(use_empty=True)
    yield
