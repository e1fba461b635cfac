"""The stepper interface every solver follows.

The Blender operator runs one step per timer tick and scripts run to the end, so a solver is an
object with ``step()``, a ``done`` flag, and ``state`` (the current Droplet), ``history`` (a
StepRecord per step) and ``diagnostics`` (the full set, computed on demand) after each step.
``start`` is the record of the state the steps start from (step 0, its volume already restored).
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

from ...nurbs.validation import check_integer
from ..diagnostics import Diagnostics, contact_angles_at_points, diagnose
from ..model import Droplet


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
    """Base class: subclasses implement ``_advance()`` (one iteration) and set ``self.state``."""

    method = "base"

    def __init__(self, droplet: Droplet, max_steps: int = 500, tol: float = 1e-7):
        max_steps = check_integer(max_steps, "max_steps", 1)
        if not np.isfinite(tol) or not 0 < tol < 1:
            raise ValueError(f"tol must lie in (0, 1), got {tol}")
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
        self._diagnostics: Diagnostics | None = None

    # -------------------------------------------------------------- interface
    def step(self) -> StepRecord | None:
        """Advance one iteration (no-op once done); returns the new record."""
        if self.done:
            return None
        t0 = time.perf_counter()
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
        if self._diagnostics is None:
            self._diagnostics = diagnose(self.state)
        return self._diagnostics

    # -------------------------------------------------------------- helpers for subclasses
    def _advance(self) -> float:
        raise NotImplementedError

    def _finish(self, converged: bool, message: str) -> None:
        self.done = True
        self.converged = converged
        self.message = message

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
