"""Solvers behind one stepper interface (``step()``, ``done``, ``state``, ``diagnostics``)."""
from __future__ import annotations

from ..model import Droplet
from .base import Stepper, StepRecord
from .equilibrium import EquilibriumSolver

METHODS = ("default", "seed")


def make_solver(droplet: Droplet, method: str = "default", **options) -> Stepper:
    """A stepper for ``droplet``: ``default`` (constrained quasi-Newton) or ``seed`` (the report's method)."""
    if method == "default":
        return EquilibriumSolver(droplet, **options)
    if method == "seed":
        from .seed import SeedSolver
        return SeedSolver(droplet, **options)
    raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")


def relax(droplet: Droplet, method: str = "default", **options) -> Stepper:
    """Run a solver to the end and return it (``.state``, ``.diagnostics``, ``.history``)."""
    return make_solver(droplet, method, **options).run()


__all__ = ["Stepper", "StepRecord", "EquilibriumSolver", "METHODS", "make_solver", "relax"]
