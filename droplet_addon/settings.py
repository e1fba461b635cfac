"""The object's solver settings, checked and turned into engine physics and a solver.

Each droplet object carries its own method, contact line, Young angle, gravity, tolerance and
step limit (``Object.droplet``); operators read them here, with the range checks that name the
parameter, and adopt a new droplet's physics into them at creation. The checks take any object
with those attributes (the droplet's settings, or an operator's values before they are written),
so an operator can refuse bad values before it changes anything.
"""
from __future__ import annotations

import math

from . import engine_link, limits
from .substrate import link as substrate_link


def physics_from(values) -> dict:
    """The solver-facing physics of ``values`` (settings or an operator), checked (names and ranges
    in errors). Angles arrive in radians (Blender) and leave in degrees (the engine)."""
    young = limits.check_angle("young_angle", values.young_angle, limits.YOUNG_ANGLE_DEG)
    gravity = limits.check_range("gravity", values.gravity, limits.GRAVITY, "(1/length^2)")
    return {"contact_line": values.contact_line.lower(), "young_angle": float(young), "gravity": float(gravity)}


def options_from(values) -> dict:
    """The solver options of ``values`` (settings or an operator), checked."""
    return {"method": values.method.lower(),
            "tol": float(limits.check_range("tolerance", values.tolerance, limits.TOLERANCE)),
            "max_steps": int(limits.check_range("max_steps", values.max_steps, limits.MAX_STEPS))}


def check(values) -> None:
    """InputError naming the first out-of-range solver value of ``values``, else nothing."""
    physics_from(values)
    options_from(values)


def physics_changes(obj) -> dict:
    """The solver-facing physics from the object's settings, checked, with the droplet's substrate
    (the picked Substrate object's map, or the hysteresis angles on a uniform one)."""
    changes = physics_from(obj.droplet)
    changes.update(substrate_link.physics_changes(obj))
    return changes


def solver_options(obj) -> dict:
    return options_from(obj.droplet)


def with_settings(obj, drop):
    """``drop`` with the physics the object's settings ask for (InputError if it does not fit on
    the substrate picked for it)."""
    out = drop.with_physics(**physics_changes(obj))
    substrate_link.check_fits(obj, out)
    return out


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
