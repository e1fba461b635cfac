"""Old .blend files keep working: the droplet settings carry a version, and loading converts.

``Object.droplet.version`` is 0 in files saved before it existed (a property missing from a file
reads as its default) and ``SETTINGS_VERSION`` on droplets made now. What each version changed:

- 1: the statistic ``contact_angle`` is stored in radians (subtype ANGLE, the UI shows degrees),
  as every angle on the Blender side; version 0 stored it in degrees.

``upgrade_all`` runs after every file load (``handlers``); ``upgrade`` also runs when an operator
reads a droplet (``store.load``), which catches droplets appended or linked from an old file.
"""
from __future__ import annotations

import math

SETTINGS_VERSION = 1


def upgrade(obj) -> bool:
    """Bring a droplet surface's settings to SETTINGS_VERSION; True if anything changed."""
    s = obj.droplet
    if s.role != "SURFACE" or s.version >= SETTINGS_VERSION or getattr(obj, "library", None) is not None:
        return False
    if s.version < 1:
        s.contact_angle = math.radians(s.contact_angle)
    s.version = SETTINGS_VERSION
    return True


def upgrade_all(objects) -> int:
    """Upgrade every droplet among ``objects`` (bpy.data.objects); returns how many changed."""
    return sum(upgrade(obj) for obj in objects if obj.type == "MESH")
