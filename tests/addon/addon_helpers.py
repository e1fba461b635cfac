"""Small helpers the add-on tests share (bpy is imported inside, after the fixture enabled the add-on)."""
from __future__ import annotations

import json
import math
import os
import sys
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def reference_solutions():
    """tests/reference_solutions.py (shared with the engine tests). Import it inside a test, after the
    bpy fixture: under bpy 5.2 scipy comes from the extension's bundled wheel, on sys.path only then."""
    if str(ROOT / "tests") not in sys.path:
        sys.path.insert(0, str(ROOT / "tests"))
    import reference_solutions
    return reference_solutions


def extension_zip() -> Path:
    """The linux-x64 zip `make extension` built (DROPLET_EXTENSION_ZIP overrides)."""
    if os.environ.get("DROPLET_EXTENSION_ZIP"):
        return Path(os.environ["DROPLET_EXTENSION_ZIP"]).resolve()
    version = tomllib.loads((ROOT / "blender_manifest.toml").read_text())["version"]
    return ROOT / "dist" / f"droplet-{version}-linux_x64.zip"


def vertices(obj) -> np.ndarray:
    co = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
    obj.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(float)


def point_floats(mesh, name: str) -> np.ndarray:
    attr = mesh.attributes[name]
    out = np.empty(len(attr.data), dtype=np.float32)
    attr.data.foreach_get("value", out)
    return out


def colors(mesh, name: str = "curvature") -> np.ndarray:
    attr = mesh.attributes[name]
    out = np.empty(len(attr.data) * 4, dtype=np.float32)
    attr.data.foreach_get("color", out)
    return out.reshape(-1, 4)


def state(obj) -> dict:
    return json.loads(obj.droplet.state)


def points(obj) -> np.ndarray:
    return np.asarray(state(obj)["points"], dtype=float)


def create(bpy, **kwargs):
    assert bpy.ops.droplet.create(**kwargs) == {"FINISHED"}
    return bpy.context.active_object


def cage(obj):
    return obj.droplet.partner


def activate(bpy, obj) -> None:
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def cap_height(base_radius: float, angle_deg: float) -> float:
    """Apex height of a spherical cap: h = a (1 - cos t) / sin t."""
    t = math.radians(angle_deg)
    return base_radius * (1 - math.cos(t)) / math.sin(t)


def cap_volume(base_radius: float, angle_deg: float) -> float:
    """V = pi h (3 a^2 + h^2) / 6."""
    h = cap_height(base_radius, angle_deg)
    return math.pi * h * (3 * base_radius ** 2 + h ** 2) / 6
