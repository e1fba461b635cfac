"""The Blender side of droplet: properties, operators, the sidebar panel, mesh and colour I/O.

No geometry or physics lives here: the add-on marshals arrays between Blender and the engine
(``..engine``, shipped beside this package and imported relatively, lazily, via ``engine_link``).
"""
from __future__ import annotations

import bpy

from . import handlers, operators, panel, properties, protocol, scan, substrate

_CLASSES = (*operators.CLASSES, *panel.CLASSES)


def register() -> None:
    properties.register()
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    substrate.register()  # their panels sit between the droplet panels by bl_order
    protocol.register()
    scan.register()
    handlers.register()


def unregister() -> None:
    handlers.unregister()
    scan.unregister()
    protocol.unregister()
    substrate.unregister()
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
    properties.unregister()
