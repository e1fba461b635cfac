"""One way to register a part of the add-on: its properties, then its classes, in order; undone
in reverse. Each kind of object the add-on handles (droplets, substrates, protocols, scans) is a
package whose ``register``/``unregister`` come from :func:`registrar`."""
from __future__ import annotations

from typing import Callable, Sequence

import bpy


def registrar(properties, classes: Sequence[type], after: Callable[[], None] | None = None,
              before_undo: Callable[[], None] | None = None) -> tuple[Callable[[], None], Callable[[], None]]:
    """``(register, unregister)`` for a package: ``properties.register()``, every class, then
    ``after()``; unregistering calls ``before_undo()`` and undoes the rest in reverse."""

    def register() -> None:
        properties.register()
        for cls in classes:
            bpy.utils.register_class(cls)
        if after is not None:
            after()

    def unregister() -> None:
        if before_undo is not None:
            before_undo()
        for cls in reversed(classes):
            bpy.utils.unregister_class(cls)
        properties.unregister()

    return register, unregister
