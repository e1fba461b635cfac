"""Substrates in Blender: Substrate objects (a plane showing a wettability map), made from presets,
loaded from the engine's JSON format or painted; the droplet's pick of one and its hysteresis."""
from __future__ import annotations

import bpy

from . import operators, panel, properties

CLASSES = (*operators.CLASSES, *panel.CLASSES)


def register() -> None:
    properties.register()
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    panel.register()


def unregister() -> None:
    panel.unregister()
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    properties.unregister()
