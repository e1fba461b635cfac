"""A cancellable relaxation run in time slices: the logic of Blender's modal relax operator.

A host (the add-on) calls :meth:`RelaxSession.tick` from a timer. Each tick runs as many solver
steps as fit in the time budget (about 30 ms, so the interface stays responsive), then shows the
new state once. The budget reserves the time the last display update took, and predicts the
next step from the recent ones, so a tick overruns it by at most one step (and always makes
progress: at least one step). :meth:`cancel` hands the snapshot taken at the start back to the
host, which restores exactly what the user had. Nothing here knows about Blender; the host
passes three callables: ``capture() -> snapshot``, ``restore(snapshot)`` and ``show(droplet)``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

DEFAULT_BUDGET_S = 0.030
_SMOOTHING = 0.5  # weight of the newest step in the step-time estimate


class TickBudget:
    """Decides how many steps fit in one tick of ``budget_s`` seconds (times from ``clock``)."""

    def __init__(self, budget_s: float = DEFAULT_BUDGET_S, clock: Callable[[], float] = time.perf_counter):
        if not budget_s > 0:
            raise ValueError(f"budget_s must be > 0 seconds, got {budget_s}")
        self.budget_s = float(budget_s)
        self.clock = clock
        self.step_s: float | None = None  # smoothed duration of one step
        self.reserve_s = 0.0              # time kept for the display update

    def run(self, step: Callable[[], bool]) -> tuple[int, float]:
        """Call ``step()`` (returns False once there is nothing left to do) while the next call is
        predicted to finish within the budget; returns (steps taken, seconds spent)."""
        start = self.clock()
        taken = 0
        while True:
            if taken and self.step_s is not None and \
                    (self.clock() - start) + self.step_s > self.budget_s - self.reserve_s:
                break
            t0 = self.clock()
            more = step()
            dt = self.clock() - t0
            if not more:
                break
            taken += 1
            self.step_s = dt if self.step_s is None else (1 - _SMOOTHING) * self.step_s + _SMOOTHING * dt
        return taken, self.clock() - start


@dataclass
class TickReport:
    """What one tick did: how many steps, their records, and whether the run is over."""
    steps: int
    records: list = field(default_factory=list)
    done: bool = False


class RelaxSession:
    """Runs ``stepper`` (the engine's solver interface: ``step()``, ``done``, ``state``, ``steps``,
    ``max_steps``, ``message`` and ``history``, its records so far) in ticks; cancel restores the
    snapshot."""

    def __init__(self, stepper, show: Callable[[Any], None], capture: Callable[[], Any],
                 restore: Callable[[Any], None], budget_s: float = DEFAULT_BUDGET_S,
                 clock: Callable[[], float] = time.perf_counter):
        self.stepper = stepper
        self.show = show
        self.restore = restore
        self.budget = TickBudget(budget_s, clock)
        self.clock = clock
        self.snapshot = capture()
        self.cancelled = False

    @property
    def done(self) -> bool:
        return self.stepper.done or self.cancelled

    @property
    def progress(self) -> float:
        """Fraction in [0, 1], 1 once done: the larger of the steps over the step limit and the
        residual's way down to the tolerance (``tolerance_progress``), since either ends the run."""
        if self.stepper.done:
            return 1.0
        steps = min(1.0, self.stepper.steps / max(1, self.stepper.max_steps))
        tol = getattr(self.stepper, "tol", None)
        residuals = [_field(rec, "residual") for rec in self.stepper.history]
        if tol is None or not residuals or residuals[0] is None:
            return steps
        return max(steps, tolerance_progress(residuals, tol))

    @property
    def residual(self) -> float | None:
        """The latest step's residual (None before the first step or if the records lack it)."""
        history = self.stepper.history
        return _field(history[-1], "residual") if history else None

    def _step(self) -> bool:
        if self.stepper.done:
            return False
        self.stepper.step()
        return True

    def tick(self) -> TickReport:
        """One timer tick: steps within the budget, then one display update of the new state."""
        if self.done:
            return TickReport(0, [], done=True)
        before = len(self.stepper.history)
        steps, _ = self.budget.run(self._step)
        t0 = self.clock()
        if steps:
            self.show(self.stepper.state)
        self.budget.reserve_s = self.clock() - t0
        return TickReport(steps, self.stepper.history[before:], self.stepper.done)

    def cancel(self) -> None:
        """Stop and hand the snapshot back to the host: everything as before the run."""
        self.cancelled = True
        self.restore(self.snapshot)

    def status(self) -> str:
        history = self.stepper.history
        return status_text(history[-1] if history else None, self.stepper.steps,
                           self.stepper.max_steps, self.stepper.message if self.stepper.done else None)


def _field(record, name: str):
    """A field of a step record (a StepRecord or its dict), None if it has none."""
    return record.get(name) if isinstance(record, dict) else getattr(record, name, None)


def tolerance_progress(residuals, tol: float) -> float:
    """How far the residual has come down to ``tol``, in [0, 1], on a log scale:
    log(r0 / r) / log(r0 / tol) with r0 the first residual and r the smallest so far (so it never
    goes back). A solver's residual falls roughly geometrically, so this grows about evenly with
    the steps, where steps over the step limit would sit near 0 % for a run that converges."""
    r = np.asarray([x for x in residuals if x is not None and np.isfinite(x)], dtype=float)
    if r.size == 0 or not tol > 0:
        return 0.0
    r0, best = max(float(r[0]), 1e-300), max(float(r.min()), 1e-300)
    if r0 <= tol or best <= tol:
        return 1.0
    return float(min(1.0, max(0.0, np.log(r0 / best) / np.log(r0 / tol))))


def status_text(record, steps: int, max_steps: int, message: str | None = None) -> str:
    """The status-bar line: step, energy, volume error, contact angle (and how to cancel)."""
    head = f"Droplet: step {steps}/{max_steps}"
    if record is None:
        return f"{head} | starting | Esc or right-click cancels"
    get = record.get if isinstance(record, dict) else lambda k: getattr(record, k)
    body = (f"{head} | E {get('energy'):.8g} | dV/V {get('volume_rel_error'):.1e} | "
            f"contact angle {get('contact_angle_deg'):.3f} deg")
    return f"{body} | {message}" if message else f"{body} | Esc or right-click cancels"
