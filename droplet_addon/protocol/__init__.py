"""Quasi-static protocols in Blender: a droplet stepped through volumes, each state relaxed from the
previous one, baked to shape keys, tabulated (CSV) and plotted (an image)."""
from __future__ import annotations

from ..registration import registrar
from . import operators, panel, properties

CLASSES = (*operators.CLASSES, *panel.CLASSES)

register, unregister = registrar(properties, CLASSES)
