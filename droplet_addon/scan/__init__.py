"""Scans in Blender: a measured point cloud (a mesh's vertices or a scan file) fitted into a droplet,
its numbers in the Fit panel and its points coloured by their distance to the fitted surface."""
from __future__ import annotations

from ..registration import registrar
from . import operators, panel, properties

CLASSES = (*operators.CLASSES, *panel.CLASSES)

register, unregister = registrar(properties, CLASSES)
