"""The protocol's plot as a Blender image (packed into the .blend), to look at in an Image Editor.

The picture is drawn by the engine's numpy rasteriser (``engine.host.protocol_plot``: contact
angle and base radius against volume, axes with values and labels); this module only copies its
pixels into ``bpy.data.images["<droplet> Protocol"]`` (bottom row first, as Blender stores them).
"""
from __future__ import annotations

import bpy
import numpy as np

from .. import engine_link

WIDTH, HEIGHT = 900, 1000


def image_name(obj) -> str:
    return f"{obj.name} Protocol"


def _stat(state: dict, key: str, sub: str = "mean") -> float:
    value = state[key]
    return float(value[sub] if isinstance(value, dict) else value)


def plot_pixels(states: list[dict], jumps) -> np.ndarray:
    host = engine_link.host()
    return host.protocol_plot([s["volume"] for s in states], [_stat(s, "contact_angle_deg") for s in states],
                              [_stat(s, "base_radius") for s in states],
                              [_stat(s, "contact_angle_deg", "min") for s in states],
                              [_stat(s, "contact_angle_deg", "max") for s in states],
                              jumps=host.jump_volumes(jumps), width=WIDTH, height=HEIGHT)


def write(obj, states: list[dict], jumps) -> bpy.types.Image:
    """(Re)draw the droplet's protocol image from its states; returns the image."""
    pixels = plot_pixels(states, jumps)
    name = image_name(obj)
    image = bpy.data.images.get(name)
    if image is not None and tuple(image.size) != (WIDTH, HEIGHT):
        bpy.data.images.remove(image)
        image = None
    if image is None:
        image = bpy.data.images.new(name, WIDTH, HEIGHT, alpha=True)
    image.pixels.foreach_set(np.ascontiguousarray(pixels[::-1]).ravel())
    image.update()
    image.pack()  # a generated image is saved with the .blend only when packed
    image.use_fake_user = True  # and only when something uses it
    return image


def show(context, image) -> bool:
    """Show ``image`` in an Image Editor: an open one, else a new window turned into one. False if
    there is no window (background mode)."""
    wm = context.window_manager
    for window in wm.windows:
        for area in window.screen.areas:
            if area.type == "IMAGE_EDITOR":
                area.spaces.active.image = image
                area.tag_redraw()
                return True
    if context.window is None or bpy.app.background:
        return False
    before = set(wm.windows[:])
    try:
        bpy.ops.wm.window_new()
    except RuntimeError:  # no window to copy in this context
        return False
    new = [w for w in wm.windows if w not in before]
    if not new:
        return False
    area = max(new[0].screen.areas, key=lambda a: a.width * a.height)
    area.type = "IMAGE_EDITOR"
    area.spaces.active.image = image
    return True
