"""Solvers behind one stepper interface (``step()``, ``done``, ``state``, ``diagnostics``)."""
from __future__ import annotations

from ...blas_threads import single_blas_thread
from ..model import Droplet
from .base import Stepper, StepRecord
from .equilibrium import EquilibriumSolver

METHODS = ("default", "seed")


def make_solver(droplet: Droplet, method: str = "default", **options) -> Stepper:
    """A stepper for ``droplet``: ``default`` (constrained quasi-Newton) or ``seed`` (the report's method).

    Built with one BLAS thread, like its steps (``engine.blas_threads``): construction factorises
    the metric and evaluates the start, small dense work that extra threads only slow down."""
    if method == "default":
        with single_blas_thread():
            return EquilibriumSolver(droplet, **options)
    if method == "seed":
        from .seed import SeedSolver
        with single_blas_thread():
            return SeedSolver(droplet, **options)
    raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")


def relax(droplet: Droplet, method: str = "default", **options) -> Stepper:
    """Run a solver to the end and return it (``.state``, ``.diagnostics``, ``.history``)."""
    return make_solver(droplet, method, **options).run()


__all__ = ["Stepper", "StepRecord", "EquilibriumSolver", "METHODS", "make_solver", "relax"]
