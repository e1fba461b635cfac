"""The object's solver settings, checked and turned into engine physics and a solver.

Each droplet object carries its own method, contact line, Young angle, gravity, tolerance and
step limit (``Object.droplet``); operators read them here, with the range checks that name the
parameter, and adopt a new droplet's physics into them at creation.
"""
from __future__ import annotations

import math

from . import engine_link, limits
from .substrate import link as substrate_link

def physics_changes(obj) -> dict:
    """The solver-facing physics from the object's settings, checked (names and ranges in errors)."""
    s = obj.droplet
    young = limits.check_angle("young_angle", s.young_angle, limits.YOUNG_ANGLE_DEG)
    gravity = limits.check_range("gravity", s.gravity, limits.GRAVITY, "(1/length^2)")
    changes = {"contact_line": s.contact_line.lower(), "young_angle": float(young), "gravity": float(gravity)}
    changes.update(substrate_link.physics_changes(obj))  # the picked substrate and hysteresis
    return changes


def solver_options(obj) -> dict:
    s = obj.droplet
    return {"method": s.method.lower(),
            "tol": float(limits.check_range("tolerance", s.tolerance, limits.TOLERANCE)),
            "max_steps": int(limits.check_range("max_steps", s.max_steps, limits.MAX_STEPS))}


def with_settings(obj, drop):
    """``drop`` with the physics the object's settings ask for."""
    return drop.with_physics(**physics_changes(obj))


def make_solver(obj, drop):
    """The engine stepper for ``drop`` with the object's solver settings."""
    options = solver_options(obj)
    return engine_link.droplet().make_solver(drop, options.pop("method"), **options)


def adopt_physics(obj, drop) -> None:
    """Copy a droplet's physics into the object's settings (at creation)."""
    s = obj.droplet
    ph = drop.physics
    s.contact_line = ph.contact_line.upper()
    s.young_angle = math.radians(ph.young_angle)
    s.gravity = ph.gravity
