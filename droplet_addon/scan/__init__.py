"""Scans in Blender: a measured point cloud (a mesh's vertices or a scan file) fitted into a droplet,
its numbers in the Fit panel and its points coloured by their distance to the fitted surface."""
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
