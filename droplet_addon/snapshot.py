"""Everything a relaxation changes on a droplet's objects, copied so that Esc can put it back exactly.

The stored JSON state is not touched until a modal run finishes, so a snapshot holds what the
ticks overwrite: surface vertices and attributes, control-grid vertices, the statistics, legend
and solver settings on the object, and any baked shape keys (a run removes a stale bake).
"""
from __future__ import annotations

import numpy as np

from . import bake, mesh_io, store
from .properties import solver_properties

_SETTINGS = ("steps", "energy", "volume", "target_volume", "volume_rel_error", "contact_angle", "apex_height",
             "converged", "message", "legend_low", "legend_center", "legend_high", "legend_kind",
             "color_low", "color_center", "color_high", "history", "state", "token",
             *solver_properties())  # the run's settings too: Esc puts back what the call changed


def _vertices(mesh) -> np.ndarray:
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co


def _attributes(mesh) -> dict:
    out = {}
    for name in (mesh_io.COLOR_ATTRIBUTE, mesh_io.MEAN_ATTRIBUTE, mesh_io.GAUSSIAN_ATTRIBUTE):
        attr = mesh.attributes.get(name)
        if attr is None:
            continue
        prop = "color" if attr.data_type == "FLOAT_COLOR" else "value"
        width = 4 if prop == "color" else 1
        data = np.empty(len(attr.data) * width, dtype=np.float32)
        attr.data.foreach_get(prop, data)
        out[name] = (prop, data)
    return out


def capture(obj) -> dict:
    """A copy of what a relaxation may change on ``obj`` and its control grid."""
    cage = store.cage_of(obj)
    settings = obj.droplet
    return {
        "object": obj.name_full,
        "surface": _vertices(obj.data),
        "attributes": _attributes(obj.data),
        "cage": None if cage is None else (cage.name_full, _vertices(cage.data)),
        "settings": {name: _copy(getattr(settings, name)) for name in _SETTINGS},
        "bake": bake.read(obj),
    }


def _copy(value):
    return tuple(value) if hasattr(value, "__len__") and not isinstance(value, str) else value


def restore(obj, snap: dict) -> None:
    """Put ``snap`` back: bit-for-bit the same vertices, attributes, settings and bake."""
    import bpy
    bake.restore(obj, snap["bake"])
    mesh = obj.data
    if len(mesh.vertices) * 3 == len(snap["surface"]):
        mesh_io.set_positions(mesh, snap["surface"].reshape(-1, 3))
        for name, (prop, data) in snap["attributes"].items():
            attr = mesh.attributes.get(name)
            if attr is not None and len(attr.data) * (4 if prop == "color" else 1) == len(data):
                attr.data.foreach_set(prop, data)
        mesh.update()
    if snap["cage"] is not None:
        cage = bpy.data.objects.get(snap["cage"][0])
        if cage is not None and len(cage.data.vertices) * 3 == len(snap["cage"][1]):
            mesh_io.set_positions(cage.data, snap["cage"][1].reshape(-1, 3))
            cage.data.update()
    settings = obj.droplet
    for name, value in snap["settings"].items():
        setattr(settings, name, value)
