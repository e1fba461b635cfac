"""Scans as Blender meshes: points in (world coordinates of a mesh's vertices, or a file's points as
a new vertex-only object) and the fit's distances out, as point attributes on the scan.

Attributes written on the scan mesh (point domain):
- ``fit_distance``: FLOAT, each point's signed orthogonal distance to the fitted surface (scan
  units, positive outside the drop; NaN for substrate points);
- ``fit_distance_color``: FLOAT_COLOR, blue (inside) - white (on the surface) - red (outside),
  symmetric about 0 at +-3 noise sigmas; grey for points that are not the drop's.
"""
from __future__ import annotations

import bpy
import numpy as np

from .. import engine_link

DISTANCE_ATTRIBUTE = "fit_distance"
COLOR_ATTRIBUTE = "fit_distance_color"
SIGMAS_SHOWN = 3.0
_GREY = (0.35, 0.35, 0.35, 1.0)


def world_points(obj) -> np.ndarray:
    """(N, 3) float64 world coordinates of a mesh object's vertices (evaluated: modifiers applied)."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
    finally:
        evaluated.to_mesh_clear()
    m = np.asarray(obj.matrix_world, dtype=float)
    return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]


def new_point_object(context, name: str, points: np.ndarray):
    """A vertex-only mesh object holding ``points`` (world coordinates), linked to the active collection."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(points))
    mesh.vertices.foreach_set("co", np.asarray(points, dtype=np.float32).ravel())
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    (context.collection or context.scene.collection).objects.link(obj)
    return obj


def distance_colors(distances: np.ndarray, sigma: float) -> np.ndarray:
    """Linear RGBA (N, 4): the diverging map centred on 0 over +-SIGMAS_SHOWN sigma; grey for NaN."""
    d = np.asarray(distances, dtype=float)
    span = SIGMAS_SHOWN * sigma if np.isfinite(sigma) and sigma > 0 else max(np.nanmax(np.abs(d)), 1e-12)
    rgba = engine_link.host().diverging_rgba(np.nan_to_num(d), -span, 0.0, span)
    rgba[~np.isfinite(d)] = _GREY
    return rgba


def write_distances(obj, distances: np.ndarray, sigma: float) -> None:
    """Store the distances and their colours on the scan's vertices (if the counts still match)."""
    mesh = obj.data
    if len(mesh.vertices) != len(distances):
        return
    for name, kind in ((DISTANCE_ATTRIBUTE, "FLOAT"), (COLOR_ATTRIBUTE, "FLOAT_COLOR")):
        old = mesh.attributes.get(name)
        if old is not None:
            mesh.attributes.remove(old)
        mesh.attributes.new(name, kind, "POINT")
    mesh.attributes[DISTANCE_ATTRIBUTE].data.foreach_set("value", np.asarray(distances, dtype=np.float32))
    mesh.attributes[COLOR_ATTRIBUTE].data.foreach_set("color", distance_colors(distances, sigma).ravel())
    colors = mesh.color_attributes
    colors.active_color_index = colors.find(COLOR_ATTRIBUTE)
    mesh.update()
