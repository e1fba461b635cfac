"""Quasi-static protocols in Blender: a droplet stepped through volumes, each state relaxed from the
previous one, baked to shape keys, tabulated (CSV) and plotted (an image)."""
from __future__ import annotations

import bpy

from . import operators, panel, properties

CLASSES = (*operators.CLASSES, *panel.CLASSES)


def register() -> None:
    properties.register()
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister() -> None:
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    properties.unregister()
