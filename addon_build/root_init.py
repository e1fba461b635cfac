"""Droplet: NURBS liquid droplets relaxed to their capillary equilibrium, inside Blender.

This file becomes the ``__init__.py`` at the root of the extension (Blender 4.2+, which reads
blender_manifest.toml and ignores bl_info) and of the legacy add-on zip (Blender 3.4 to 4.1,
which reads bl_info). Beside it ship ``droplet_addon/`` (the Blender side) and ``engine/`` (the
numpy/scipy engine), which the add-on imports relatively.
"""

bl_info = {
    "name": "Droplet",
    "author": "droplet developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Droplet",
    "description": "Relax NURBS liquid droplets to their capillary equilibrium",
    "category": "Physics",
}

from .droplet_addon import register, unregister  # noqa: E402

__all__ = ["register", "unregister"]
