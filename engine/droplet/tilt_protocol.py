"""The tilt protocol: a drop on an inclined plate, the plate tilted step by step at fixed volume.

Each tilt step turns the last state with the plate (``plate_rotation.rotate_with_plate``: the
pinned line stays on the same plate points) and relaxes it (``tilt_relaxation.TiltRelaxation``:
the hysteresis active set, sliding detected). The sweep records one state per tilt while the
drop stays pinned; at the first tilt where it slides, the critical tilt is bracketed by
bisection between the last pinned tilt and the first sliding one, each trial relaxed from the
last pinned state, until the bracket is narrower than ``tolerance`` degrees; its top is then tried
once more from its bottom's state if its verdict came from further away (a large step can crease
a line that a small one keeps pinned: then the sweep goes on from there). Result:
``sliding = {critical_tilt_deg (the bracket's middle), bracket [lo, hi], state_before (the last
pinned state's record), trials [{tilt_deg, sliding, converged, steps}]}``, or None when the drop
held to the last tilt. States carry relax's keys plus ``tilt_deg``, the downhill and uphill
angles and the line's extremes, width and length on the plate (``incline.incline_summary``) and
``phase`` ("sweep" or "bisection": pinned states found while bracketing).
"""
from __future__ import annotations

import time

import numpy as np

from .incline import incline_summary, plate_coordinates, retention_capacity
from .model import Droplet
from .plate_rotation import check_tilt, is_plane, rotate_with_plate, with_tilt
from .protocol import Protocol, contact_line
from .tilt_relaxation import TiltRelaxation

DEFAULT_TOLERANCE = 0.25  # degrees: width of the bracket on the critical tilt


class TiltProtocol(Protocol):
    """Tilt ``droplet`` (on a substrate whose topography is a plane) through ``tilts`` degrees.

    Attributes as ``Protocol`` (``states``, ``jumps``, ``lines``, ``progress``, ``done``,
    ``converged``: every pinned state converged, ``message``) plus ``sliding`` (see the module),
    ``trials`` (every tilt step run, pinned or not) and ``droplets`` (the Droplet of each state).
    """

    load_key = "tilt_deg"

    def __init__(self, droplet: Droplet, volumes=None, tilts=None, tolerance: float = DEFAULT_TOLERANCE,
                 **solver_options):
        if volumes is not None:
            raise ValueError("protocol: give volumes or tilts, not both (a tilt protocol keeps the volume)")
        sub = droplet.physics.substrate
        if sub is None or not is_plane(sub.topography):
            raise ValueError('tilts: need a substrate whose topography is a plane ({"kind": "plane"})')
        values = [check_tilt(t, "tilts") for t in np.atleast_1d(np.asarray(tilts, dtype=float))]
        if not values:
            raise ValueError("tilts must be a non-empty list of angles in degrees")
        if not np.isfinite(tolerance) or tolerance <= 0:
            raise ValueError(f"tolerance must be a number of degrees > 0, got {tolerance}")
        self._setup(droplet, solver_options)
        self.tilts = np.array(values)
        self.tolerance = float(tolerance)
        self.sliding: dict | None = None
        self.trials: list[dict] = []
        self.droplets: list[Droplet] = []  # the pinned states themselves, beside ``states``
        self._pinned: tuple[float, Droplet, dict] | None = None  # (tilt, state, record) last pinned
        self._bracket: list | None = None  # [lo, hi] while bisecting
        self._start, self._levelled, self._verifying = droplet, False, False
        self._hi_from: float | None = None  # the tilt the bracket's top was relaxed from
        self._begin(droplet, float(self.tilts[0]))

    def _begin(self, droplet: Droplet, tilt: float) -> None:
        self._t0 = time.perf_counter()
        plane = droplet.physics.substrate.topography
        self._from = float(plane.tilt_deg)  # the tilt of the state this step starts from
        new = with_tilt(plane, tilt, "tilts")
        self._tilt = tilt
        self.solver = TiltRelaxation(rotate_with_plate(droplet, plane, new), new, **self.options)

    @property
    def progress(self) -> float:
        if self.done:
            return 1.0
        inner = min(1.0, self.solver.steps / max(1, self.solver.max_steps))
        if self._bracket is None:
            return 0.8 * (self.index + 0.5 * inner) / len(self.tilts)
        lo, hi = self._bracket
        width = (hi - (0.0 if lo is None else lo)) or 1.0
        left = max(1.0, np.log2(width / self.tolerance))
        return min(0.99, 0.8 + 0.2 * (1.0 - 1.0 / (1.0 + left)))

    @property
    def last_pinned(self) -> Droplet | None:
        """The last pinned state: the drop's shape just before it slides (None before any)."""
        return None if self._pinned is None else self._pinned[1]

    def _line_of(self, state: Droplet) -> np.ndarray:
        """The contact line on the plate: (up the slope, across it) from the turning axis, so that
        lines at different tilts compare (in plan view a circle on the plate shrinks by cos(tilt))."""
        return plate_coordinates(contact_line(state), state.physics.substrate.topography)

    def _tilt_record(self, phase: str, jumps: bool) -> dict:
        previous = float(self.tilts[self.index - 1]) if phase == "sweep" and self.index > 0 else None
        record = self._record(self._tilt, previous, jumps=jumps)
        self.droplets.append(self.state)
        record.update(incline_summary(self.state, self.solver.plane))
        record["phase"] = phase
        if self.solver.hysteretic:
            record["line_share"] = self.solver.line_share()
        return record

    def _trial(self) -> dict:
        s = self.solver
        trial = {"tilt_deg": self._tilt, "sliding": s.sliding, "converged": bool(s.converged), "steps": s.steps,
                 "travel": s.travel, "message": s.message}
        if s.hysteretic:
            trial["beyond"], trial["beyond_galerkin"] = s.beyond_limits(), s.beyond_limits_galerkin()
            trial["yl"] = s.diagnostics.young_laplace["rms"]
            trial["line_share"] = s.line_share()
        self.trials.append(trial)
        return trial

    def _load_step_done(self) -> None:
        s = self.solver
        self._trial()
        if self._bracket is None:  # the sweep
            if s.sliding:
                lo = None if self._pinned is None else self._pinned[0]
                self._bracket, self._hi_from = [lo, self._tilt], self._from
                self._bisect()
                return
            record = self._tilt_record("sweep", jumps=True)
            if not s.converged:
                self.done = True
                self.message = f"stopped at tilt {self._tilt:g}: {s.message}"
                return
            self._pinned = (self._tilt, self.state, record)
            self._next_sweep_tilt()
            return
        pinned = s.converged and not s.sliding
        if self._verifying:  # the bracket's top tried again, from its bottom's state
            self._verifying = False
            if pinned:  # it held: its first verdict came from a tilt step too large; sweep on from here
                self._pinned = (self._tilt, self.state, self._tilt_record("bisection", jumps=False))
                self._bracket = None
                self._next_sweep_tilt()
                return
            self._hi_from = self._from
            self._bisect()
            return
        if pinned:  # a pinned state inside the bracket
            record = self._tilt_record("bisection", jumps=False)
            self._pinned = (self._tilt, self.state, record)
            self._bracket[0] = self._tilt
        else:  # sliding (or no equilibrium found: counted as not pinned)
            self._bracket[1], self._hi_from = self._tilt, self._from
        self._bisect()

    def _furmidge_bound(self) -> float | None:
        """The tilt above which the last pinned state's line could not hold the drop even with every
        angle at its limit (``incline.retention_capacity``: sin(tilt) = capacity / (G V)), degrees;
        None without a pinned state, hysteresis or gravity."""
        if self._pinned is None or not self.solver.hysteretic:
            return None
        state = self._pinned[1]
        ph = state.physics
        if ph.gravity <= 0:
            return None
        capacity = retention_capacity(state, ph.substrate.topography)
        return float(np.degrees(np.arcsin(np.clip(capacity / (ph.gravity * ph.volume), 0.0, 1.0))))

    def _next_sweep_tilt(self) -> None:
        """Relax at the next sweep tilt above the last pinned one, or end: the drop held throughout."""
        tilt = self._pinned[0]
        while self.index < len(self.tilts) and self.tilts[self.index] <= tilt:
            self.index += 1
        if self.index == len(self.tilts):
            self.done = True
            self.message = f"done: {len(self.states)} states, pinned up to tilt {tilt:g}, {len(self.jumps)} jumps"
            return
        self._begin(self._pinned[1], float(self.tilts[self.index]))

    def _bisect(self) -> None:
        """Start the next trial inside the bracket, or end with the critical tilt. Before ending, a top
        whose verdict came from a state other than the bracket's bottom is tried again from there
        (a large tilt step can crease a line that a small one would keep pinned)."""
        lo, hi = self._bracket
        if lo is None and not self._levelled and hi > 0:  # nothing pinned yet: the level plate first
            self._levelled = True
            self._begin(self._start, 0.0)
            return
        if lo is not None and hi - lo <= self.tolerance and self._hi_from != lo:
            self._verifying = True
            self._begin(self._pinned[1], hi)
            return
        if lo is None or hi - lo <= self.tolerance:
            lo = 0.0 if lo is None else lo
            self.sliding = {"critical_tilt_deg": 0.5 * (lo + hi), "bracket": [lo, hi],
                            "state_before": None if self._pinned is None else self._pinned[2],
                            "furmidge_bound_deg": self._furmidge_bound(), "trials": self.trials}
            self.done = True
            self.message = f"slides at tilt {0.5 * (lo + hi):.4g} (between {lo:g} and {hi:g} degrees)"
            return
        self._begin(self._pinned[1], 0.5 * (lo + hi))
