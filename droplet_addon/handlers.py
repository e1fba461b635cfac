"""Drop every cache when Blender swaps data under us (file load, undo, redo); convert droplets of
files saved by older versions of the add-on on load (``versioning``)."""
from __future__ import annotations

import bpy
from bpy.app.handlers import persistent

from . import running, store, versioning


@persistent
def _forget(*_args) -> None:
    store.clear_cache()


@persistent
def _loaded(*_args) -> None:
    store.clear_cache()
    running.clear()
    versioning.upgrade_all(bpy.data.objects)


_HOOKS = (("load_post", _loaded), ("undo_post", _forget), ("redo_post", _forget))


def register() -> None:
    for name, func in _HOOKS:
        hooks = getattr(bpy.app.handlers, name)
        if func not in hooks:
            hooks.append(func)


def unregister() -> None:
    for name, func in _HOOKS:
        hooks = getattr(bpy.app.handlers, name)
        if func in hooks:
            hooks.remove(func)
    store.clear_cache()
