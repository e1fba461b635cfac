"""The relaxation as shape keys, for timeline playback and rendering.

Keys are absolute (``use_relative = False``): key k is the mesh after the k-th recorded state,
and the shape-key "evaluation time" is keyframed linearly so that the timeline plays the
evolution, interpolating between recorded states. ``read`` and ``write`` move the whole bake in
and out as arrays, so a cancelled relaxation can put back exactly the bake it had to remove.
"""
from __future__ import annotations

import numpy as np

KEY_PREFIX = "Droplet "
_FRAME_STEP = 10.0  # Blender spaces absolute keys 10 evaluation-time units apart


def has_bake(obj) -> bool:
    keys = obj.data.shape_keys
    return keys is not None and len(keys.key_blocks) > 0


def clear(obj) -> None:
    """Remove the shape keys and their animation (the mesh keeps its current vertices). The bake's
    action goes too once nothing else uses it: every re-bake (and Esc putting a bake back) would
    otherwise leave an orphan behind and name its own "<name>Action.001", ".002", ..."""
    import bpy
    keys = obj.data.shape_keys
    if keys is None:
        return
    if keys.animation_data is not None:
        action = keys.animation_data.action
        keys.animation_data_clear()
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)
    obj.shape_key_clear()


def write(obj, frames: list[np.ndarray], names: list[str], frame_start: int = 1,
          frames_per_key: int = 5) -> None:
    """Shape keys from vertex arrays (each (N, 3)), played from ``frame_start``, one key every
    ``frames_per_key`` frames."""
    clear(obj)
    if not frames:
        return
    mesh = obj.data
    for positions, name in zip(frames, names):
        block = obj.shape_key_add(name=name, from_mix=False)
        block.data.foreach_set("co", np.asarray(positions, dtype=np.float32).ravel())
    keys = mesh.shape_keys
    keys.use_relative = False
    last = frame_start + frames_per_key * (len(frames) - 1)
    keys.eval_time = 0.0
    keys.keyframe_insert("eval_time", frame=frame_start)
    keys.eval_time = _FRAME_STEP * (len(frames) - 1)
    keys.keyframe_insert("eval_time", frame=last)
    for fcurve in _fcurves(keys.animation_data.action):
        for point in fcurve.keyframe_points:
            point.interpolation = "LINEAR"
    mesh.update()


def _fcurves(action):
    """F-curves of an action: Blender 4.4+ layered actions keep them in channelbags."""
    if hasattr(action, "fcurves") and len(getattr(action, "fcurves", [])):
        return list(action.fcurves)
    out = []
    for layer in getattr(action, "layers", []):
        for strip in layer.strips:
            for bag in getattr(strip, "channelbags", []):
                out.extend(bag.fcurves)
    return out


def read(obj) -> dict | None:
    """The bake as plain data (None without one): names, vertex arrays and the frame range."""
    if not has_bake(obj):
        return None
    keys = obj.data.shape_keys
    frames, names = [], []
    for block in keys.key_blocks:
        co = np.empty(len(block.data) * 3, dtype=np.float32)
        block.data.foreach_get("co", co)
        frames.append(co.reshape(-1, 3))
        names.append(block.name)
    start, per_key = 1, 5
    if keys.animation_data is not None and keys.animation_data.action is not None:
        points = [p.co[0] for fc in _fcurves(keys.animation_data.action) for p in fc.keyframe_points]
        if len(points) >= 2 and len(frames) > 1:
            start = int(round(min(points)))
            per_key = max(1, int(round((max(points) - min(points)) / (len(frames) - 1))))
    return {"frames": frames, "names": names, "frame_start": start, "frames_per_key": per_key}


def restore(obj, data: dict | None) -> None:
    if data is None:
        clear(obj)
    else:
        write(obj, data["frames"], data["names"], data["frame_start"], data["frames_per_key"])
