"""Substrates in Blender: Substrate objects (a plane showing a wettability map), made from presets,
loaded from the engine's JSON format or painted; the droplet's pick of one and its hysteresis."""
from __future__ import annotations

from ..registration import registrar
from . import operators, panel, properties

CLASSES = (*operators.CLASSES, *panel.CLASSES)

register, unregister = registrar(properties, CLASSES, after=panel.register, before_undo=panel.unregister)
