"""Drop every cache when Blender swaps data under us: file load, undo, redo."""
from __future__ import annotations

import bpy
from bpy.app.handlers import persistent

from . import running, store


@persistent
def _forget(*_args) -> None:
    store.clear_cache()


@persistent
def _forget_runs(*_args) -> None:
    store.clear_cache()
    running.clear()


_HOOKS = (("load_post", _forget_runs), ("undo_post", _forget), ("redo_post", _forget))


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
