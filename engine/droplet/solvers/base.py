"""The stepper interface every solver follows.

The Blender operator runs one step per timer tick and scripts run to the end, so a solver is an
object with ``step()``, a ``done`` flag, and ``state`` (the current Droplet), ``history`` (a
StepRecord per step) and ``diagnostics`` (the full set, computed on demand) after each step.
``start`` is the record of the state the steps start from (step 0, its volume already restored).

Every solver needs curvature, so degree 1 (a bilinear surface: flat facets, no curvature) is
refused, and so are degrees whose exact volume rule would need more than the quadrature's
``MAX_POINTS_PER_SPAN`` Gauss points per span (degree 14 and up). ``warnings`` lists what the
caller should know about a result that the convergence test cannot see (the pinned square's
singular corners); they are appended to ``message`` when the run ends. Each step runs with one
BLAS thread (``engine.blas_threads``): the kernels are small and extra threads only slow them.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

from ...blas_threads import single_blas_thread
from ...nurbs.validation import check_integer
from ..diagnostics import Diagnostics, contact_angles_at_points, diagnose
from ..model import Droplet


MAX_POINTS_PER_SPAN = 20  # Gauss-Legendre points per span the energy's rules accept (energy.EnergyModel)
SOLVER_MIN_DEGREE = 2
SOLVER_MAX_DEGREE = max(p for p in range(1, 2 * MAX_POINTS_PER_SPAN) if -(-3 * p // 2) <= MAX_POINTS_PER_SPAN)
SQUARE_CORNERS_WARNING = ("the square grid's four corners are singular points of a pinned contact line: "
                          "the contact angle and the curvature are not uniform near them (the "
                          "Young-Laplace rms stays large); use shape 'cap' for a smooth line")


def solver_degree_range(shape: tuple[int, int]) -> tuple[int, int]:
    """Degrees a solver accepts on an (m, n) grid: from 2 to min(SOLVER_MAX_DEGREE, min(m, n) - 1)."""
    return SOLVER_MIN_DEGREE, min(SOLVER_MAX_DEGREE, min(shape) - 1)


def check_solver_degree(degree: int, shape: tuple[int, int]) -> int:
    """``degree`` if a solver can relax a droplet of that degree on an (m, n) grid, else ValueError
    naming ``degree`` and the range for that grid."""
    lo, hi = solver_degree_range(shape)
    if not lo <= degree <= hi:
        why = (": a degree-1 (bilinear) surface has no curvature to relax" if degree < lo else
               f" (at most {SOLVER_MAX_DEGREE}, and below the {min(shape)} points of the grid's shorter side)")
        raise ValueError(f"degree must be an integer from {lo} to {hi} for a {shape[0]} x {shape[1]} grid, "
                         f"got {degree}{why}")
    return degree


@dataclass
class StepRecord:
    """What one step did: the numbers a live view shows and the history CSV stores."""
    step: int
    energy: float
    volume: float
    volume_rel_error: float
    contact_angle_deg: float
    residual: float
    wall_s: float

    def as_dict(self) -> dict:
        return asdict(self)


class Stepper:
    """Base class: subclasses implement ``_advance()`` (one iteration) and set ``self.state``.

    Attributes a host reads after each step:

    - ``state``: the current :class:`Droplet` (immutable; a new object after each step that moved);
    - ``initial``: the droplet the solver was made for;
    - ``history``: one :class:`StepRecord` per step taken, oldest first;
    - ``steps``: the number of steps taken (``len(history)``), at most ``max_steps``;
    - ``done``: True once the run has ended (converged, stopped or stalled); ``step()`` is then a no-op;
    - ``converged``: True only if it ended at an equilibrium within ``tol``;
    - ``message``: "running" until done, then one line saying why it ended, followed by the
      ``warnings`` (if any) after "; warning: ";
    - ``warnings``: caveats on the result the convergence test cannot see (list of str);
    - ``wall_s``: seconds spent in ``step()`` so far.
    """

    method = "base"

    def __init__(self, droplet: Droplet, max_steps: int = 500, tol: float = 1e-7):
        max_steps = check_integer(max_steps, "max_steps", 1)
        if not np.isfinite(tol) or not 0 < tol < 1:
            raise ValueError(f"tol must lie in (0, 1), got {tol}")
        check_solver_degree(droplet.degree, droplet.shape)
        self.initial = droplet
        self.state = droplet
        self.max_steps = int(max_steps)
        self.tol = float(tol)
        self.steps = 0
        self.done = False
        self.converged = False
        self.message = "running"
        self.history: list[StepRecord] = []
        self.wall_s = 0.0
        self.warnings: list[str] = []
        if droplet.layout == "square" and droplet.physics.pinned:
            self.warnings.append(SQUARE_CORNERS_WARNING)
        self._diagnostics: Diagnostics | None = None

    # -------------------------------------------------------------- interface
    def step(self) -> StepRecord | None:
        """Advance one iteration (no-op once done); returns the new record."""
        if self.done:
            return None
        t0 = time.perf_counter()
        with single_blas_thread():
            residual = self._advance()
            self.steps += 1
            self._diagnostics = None
            if self.steps >= self.max_steps and not self.done:
                hint = ("; with G < 0 (gravity pulling away from the substrate) a drop this large may have no "
                        "equilibrium: it stretches and would detach") if self.state.physics.gravity < 0 else ""
                self._finish(False, f"stopped after max_steps = {self.max_steps} steps without converging{hint}")
            self.wall_s += time.perf_counter() - t0
            record = self._record(residual)
        self.history.append(record)
        return record

    def run(self, callback: Callable[["Stepper"], None] | None = None) -> "Stepper":
        """Step until done, calling ``callback(self)`` after each step."""
        while not self.done:
            self.step()
            if callback is not None:
                callback(self)
        return self

    @property
    def diagnostics(self) -> Diagnostics:
        """The full diagnostics of ``state`` (exact quadratures; computed on first access after a step)."""
        if self._diagnostics is None:
            with single_blas_thread():
                self._diagnostics = diagnose(self.state)
        return self._diagnostics

    # -------------------------------------------------------------- helpers for subclasses
    def _advance(self) -> float:
        raise NotImplementedError

    def _finish(self, converged: bool, message: str) -> None:
        """End the run: ``message`` says why; the warnings are appended to it."""
        self.done = True
        self.converged = converged
        self.message = "; warning: ".join([message, *self.warnings])

    def _energy_volume(self) -> tuple[float, float]:
        raise NotImplementedError

    def _contact_angles(self) -> np.ndarray:
        """Contact angles (radians) at the contact-line data points; subclasses may know faster ways."""
        return contact_angles_at_points(self.state)

    def _record(self, residual: float) -> StepRecord:
        energy, volume = self._energy_volume()
        target = self.state.physics.volume
        angles = self._contact_angles()
        angle = math.degrees(float(angles.sum()) / angles.size)
        return StepRecord(self.steps, energy, volume, (volume - target) / target, angle, float(residual),
                          self.wall_s)
