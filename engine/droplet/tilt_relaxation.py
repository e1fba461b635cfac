"""One tilt load step: relax a drop on an inclined plate from its previous (pinned) state, and tell
whether it slides.

With hysteresis a pinned drop deforms as the plate tilts: its downhill angle rises towards
theta_A, the uphill one falls towards theta_R. Past the critical tilt no pinned equilibrium
exists: the front advances, which lowers the rear angle below theta_R, the rear recedes, which
raises the front angle again, and the drop creeps downhill step after step. The active set of
``HysteresisRelaxation`` releases one side per round; ``AlternatingHysteresis`` alternates the
sides (a pinned state needs both at their limits at once), so a drop that has an equilibrium
settles (the moves shrink round by round) and one that has none keeps going.

``TiltRelaxation`` wraps that relaxation (or, without hysteresis, the plain free-line solver)
and watches the base centre's travel down the slope, measured on the plate from where the
step started. Detection rule (``sliding``):

- the centre travelled more than one base radius (sqrt(plate base area / pi)) downhill: sliding,
  at once (a pinned state never moves that far: its line only deforms around its pins);
- the step ended without converging (its rounds or steps ran out) after the centre travelled
  more than ``CREEP`` base radii downhill, with both the advancing and the receding side of the
  line having moved (with hysteresis), or at all (without: a free line on a tilted plate with
  gravity has no equilibrium): sliding;
- the step converged but the weight down the slope, G V sin(tilt), is more than the line could
  hold with every angle at its limit (``incline.retention_capacity``: theta_R where its outward
  normal points uphill, theta_A where downhill; w (cos theta_R - cos theta_A) for uniform limits):
  no pinned state on that line exists (Newton's law along the slope), whatever the model's angles
  read; without this clause the discretisation held V = 0.5 (10 x 24) at 43.6 degrees where the
  bound is 38.0;
- the step converged but the contact angle sampled along the line (not only where the control
  points act) leaves [theta_R, theta_A] by more than ``MARGIN`` degrees, or the state is creased
  (Young-Laplace rms, relative, above ``CREASE``): near the critical tilt, or after a large tilt
  step, the relaxation can settle into a line creased where an advanced arc meets the pinned part
  instead of moving on: counted as sliding. Sound pinned states here stay below 0.7 in the
  residual, creased ones measured 1.2 to 100. The margin is a judgement: the released arc's angle
  overshoots theta_A by 1 to 3 degrees between control points in sound states on 10 x 24 grids.
  On grids with more rows the crease comes at lower tilts and is then not caught early but real
  in the model (measured on 24 x 24: the contact control points next to the pinned ones advanced
  0.015 to 0.023 against a last strip of rows 0.005 high, the angle at the line fell to 3.5
  degrees between them, a pinned relaxation of that state keeps it, and the angles read over 2%
  of the meridian stay within 73 to 91 degrees; but the line's angles then carry only 85-95% of
  the weight, the folded strip the rest): the critical tilt falls with the rows;
- otherwise the step's own outcome (converged: pinned equilibrium; else "did not converge").

``line_share`` (Newton's law along the slope: the line's pull from its sampled angles over
G V sin(tilt)) tells the sound pinned states (1 within 3%) from those partly held by such a crease.
"""
from __future__ import annotations

import math

import numpy as np

from .dofs import NormalDofs
from .hysteresis import HysteresisRelaxation
from .incline import contact_angles_deg, incline_summary, line_angles, line_force, retention_capacity
from .model import Droplet
from .solvers import make_solver
from .solvers.base import Stepper

ROUNDS = 30   # active-set rounds of a tilt step (each a relaxation of one side)
MAX_STEPS = 800  # solver steps of a tilt step: pinned states here take 10 to 250; a sliding drop uses them all
CREEP = 0.05  # base radii the centre must have travelled downhill for an unconverged step to count as sliding
_CHECK = 10   # steps between looks at the base centre
MARGIN = 3.0  # degrees: a relaxed line whose sampled angles leave [theta_R, theta_A] by more is no pinned state
RELEASES = 6  # releases of one control point in one relaxation, after which it stays where it is
CREASE = 1.0  # Young-Laplace rms above which a relaxed state is creased, not a pinned equilibrium
NEAR = 1.0    # degrees: a pinned neighbour of a released arc this close to its limit is released with it


class AlternatingHysteresis(HysteresisRelaxation):
    """The hysteresis active set with advancing and receding rounds in turn (see the module).

    Two rules keep the spline line smooth where only part of it moves: a side is released as
    whole arcs (a pinned point between two released ones, or next to one and within ``NEAR``
    degrees of its own limit, goes with them: a lone pinned control point between moving ones
    kinks the line), and a point that moved the wrong way when released (outward while receding,
    inward while advancing) is put back and stays pinned in that direction for the rest of the
    relaxation (else the same release repeats).

    ``advanced``/``receded``: whether any point of the line advanced/receded in this relaxation.
    """

    method = "hysteresis"

    def __init__(self, droplet: Droplet, rounds: int = ROUNDS, **options):
        self.round_budget = int(rounds)
        self.advanced = self.receded = False
        self._stuck = np.zeros(droplet.shape[1], dtype=int)  # +1 may not advance, -1 may not recede
        self._count = np.zeros(droplet.shape[1], dtype=int)  # releases of each point so far
        super().__init__(droplet, **options)

    def _update_active_set(self) -> None:
        self.rounds += 1
        state = self.inner.state.with_physics(contact_line="free", wetting_kind="young")
        P = self.inner.P
        out = NormalDofs(state).directions[-1]
        moved = np.einsum("ij,ij->i", P[-1] - self._pins, out)
        slack = 1e-3 * self.inner.spacing
        wrong = ((self.released > 0) & (moved < -slack)) | ((self.released < 0) & (moved > slack))
        if np.any(wrong):  # went past the pin the wrong way: back, and pinned that way from now on
            Q = P.copy()
            Q[-1, wrong] = self._pins[wrong]
            self._stuck[wrong] = self.released[wrong]
            self.released[wrong] = 0
            self._restart(Q, self.kind if np.any(self.released != 0) else "young")
            return
        adv, rec = self._leaving(state, P)
        adv &= self._stuck != 1
        rec &= self._stuck != -1
        if not np.any(adv | rec):
            self._finish(True, self.inner.message)
            return
        if self.rounds >= self.round_budget:
            self._finish(False, f"stopped: the contact line still moved after {self.round_budget} active-set rounds")
            return
        if self.kind == "advancing":
            sign = -1 if np.any(rec) else 1
        elif self.kind == "receding":
            sign = 1 if np.any(adv) else -1
        else:
            sign = 1 if np.any(adv) else -1
        if np.any(self.released * sign < 0):  # the other side stays where it went, pinned again
            self._pins[self.released != 0] = P[-1, self.released != 0]
            self.released[:] = 0
            self._stuck[(self._stuck == sign) & (self._count < RELEASES)] = 0  # the line changed: may try again
        new = self._arcs(adv if sign > 0 else rec, state, P, sign)
        self.released[new] = sign
        self._count[new] += 1
        self._stuck[self._count >= RELEASES] = sign  # released this often: held there (no endless cycle)
        if sign > 0:
            self.advanced = True
        else:
            self.receded = True
        self._restart(P, "advancing" if sign > 0 else "receding")

    def _site_angles(self, state: Droplet, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """As ``HysteresisRelaxation._site_angles``, with each control point's angle the one whose cosine
        is the mean of cos(theta) along the line weighted by the point's basis function and arc length
        (the Galerkin form of the force balance its free motion solves), not the value at its site:
        a released point that has settled then reads its limit, and pinned ones are judged alike."""
        from .lofting_bases import lofting_bases
        _, outside, inside = super()._site_angles(state, P)
        v, w, _, _ = lofting_bases(state.lofter).quadrature(1, 2 * state.degree)
        B = lofting_bases(state.lofter)._basis(1, v, 0)[0]  # (samples, nv): the line's basis functions
        s = state.surface
        D = s.derivatives(np.full_like(v, s.domain_u[1]), v, 1)
        theta = contact_angles_deg(D[:, 0, 0], D[:, 1, 0], D[:, 0, 1], state.physics.substrate.topography)
        weights = B * (w * np.linalg.norm(D[:, 0, 1, :2], axis=1))[:, None]
        mean = (weights.T @ np.cos(np.radians(theta))) / weights.sum(axis=0)
        return np.degrees(np.arccos(np.clip(mean, -1.0, 1.0))), outside, inside

    def _arcs(self, new: np.ndarray, state: Droplet, P: np.ndarray, sign: int) -> np.ndarray:
        """``new`` grown into whole arcs along the periodic line (see the class)."""
        over, under = self._excess(state, P)
        near = (over if sign > 0 else under) > -NEAR
        free = (self.released == 0) & (self._stuck != sign)
        moving = new | (self.released == sign)
        left, right = np.roll(moving, 1), np.roll(moving, -1)
        grown = new | (free & ((left & right) | ((left | right) & near)))
        return grown & (self.released == 0)


class TiltRelaxation(Stepper):
    """Relax ``droplet`` on the inclined ``plane`` (its substrate's topography) and detect sliding.

    ``sliding``: True when the drop has no pinned equilibrium at this tilt (the module's rule);
    ``travel``: how far (on the plate) the base centre moved downhill; ``radius``: the base radius
    the rule compares with.
    """

    method = "tilt"

    def __init__(self, droplet: Droplet, plane, max_steps: int = MAX_STEPS, tol: float = 1e-7,
                 rounds: int = ROUNDS, **options):
        super().__init__(droplet, max_steps, tol)
        ph = droplet.physics
        self.hysteretic = ph.substrate is not None and ph.substrate.has_hysteresis and not ph.pinned
        if self.hysteretic:
            self.inner = AlternatingHysteresis(droplet, rounds=rounds, max_steps=max_steps, tol=tol, **options)
        else:
            self.inner = make_solver(droplet, max_steps=max_steps, tol=tol, **options)
        self.start = self.inner.start
        self.plane = plane
        s0 = incline_summary(droplet, plane)
        self._origin = s0["slope_position"]
        self.radius = math.sqrt(s0["plate_base_area"] / math.pi)
        self.travel = 0.0
        self.sliding = False

    def _advance(self) -> float:
        record = self.inner.step()
        self.state = self.inner.state
        residual = record.residual if record is not None else 0.0
        if self.inner.steps % _CHECK == 0 or self.inner.done:
            self.travel = self._origin - incline_summary(self.state, self.plane)["slope_position"]
            if self.travel > self.radius:
                self._slide(f"the base centre travelled {self.travel:.4g} downhill, more than a base radius "
                            f"({self.radius:.4g})")
                return residual
        if self.inner.done:
            both = not self.hysteretic or (self.inner.advanced and self.inner.receded)
            beyond = self.beyond_limits() if self.hysteretic and self.inner.converged else 0.0
            if not self.inner.converged and both and self.travel > CREEP * self.radius:
                self._slide(f"no pinned equilibrium: {self.inner.message}; the base centre travelled "
                            f"{self.travel:.4g} downhill")
            elif self.hysteretic and self.inner.converged and self.weight_along_slope() > self.capacity():
                self._slide(f"no pinned equilibrium: the weight down the slope ({self.weight_along_slope():.4g}) is more "
                            f"than the line could hold with every angle at its limit ({self.capacity():.4g})")
            elif beyond > MARGIN:
                self._slide(f"no pinned equilibrium: the line's angles leave [theta_R, theta_A] by {beyond:.3g} "
                            f"degrees (more than {MARGIN:g})")
            elif self.hysteretic and self.inner.converged and self.diagnostics.young_laplace["rms"] > CREASE:
                self._slide(f"no pinned equilibrium: the relaxation ended creased (Young-Laplace rms "
                            f"{self.diagnostics.young_laplace['rms']:.3g} > {CREASE:g})")
            else:
                self._finish(self.inner.converged, self.inner.message)
        return residual

    def weight_along_slope(self) -> float:
        """G V sin(tilt): the drop's weight down the slope (units gamma L)."""
        ph = self.state.physics
        return ph.gravity * ph.volume * math.sin(math.radians(self.plane.tilt_deg))

    def capacity(self) -> float:
        """The most the line could pull up the slope with its angles within the limits
        (``incline.retention_capacity``; Furmidge's relation with k = 1)."""
        return retention_capacity(self.state, self.plane)

    def line_share(self) -> float:
        """The contact line's pull up the slope (``incline.line_force``, from the angles sampled along
        it) over the weight down it: 1 in a sound equilibrium (Newton's law along the slope). Below 1
        the rest of the weight is held by the discretisation (a line creased or kinked where an
        advanced arc meets pinned points: the near-line rows' spurious curvature), not by the angles;
        1 when the plate is level."""
        weight = self.weight_along_slope()
        return line_force(self.state, self.plane) / weight if weight > 0 else 1.0

    def beyond_limits(self) -> float:
        """Degrees by which the contact angle along the line (samples) leaves [theta_R, theta_A] at most."""
        xy, theta = line_angles(self.state)
        sub = self.state.physics.substrate
        return float(max(np.max(theta - sub.advancing_angle(xy[:, 0], xy[:, 1])),
                         np.max(sub.receding_angle(xy[:, 0], xy[:, 1]) - theta), 0.0))

    def beyond_limits_galerkin(self) -> float:
        """The same for the Galerkin angles (``AlternatingHysteresis._site_angles``) of the contact
        control points pinned at the end (a released point's angle sits near its limit up to the
        discretisation's error, which grows with the tilt: not a sign of failure)."""
        over, under = self.inner._excess(self.inner.inner.state, self.inner.inner.P)
        pinned = self.inner.released == 0
        return float(max(over[pinned].max(initial=0.0), under[pinned].max(initial=0.0), 0.0))

    def _slide(self, why: str) -> None:
        self.sliding = True
        self._finish(False, f"sliding: {why}")

    def _energy_volume(self):
        return self.inner._energy_volume()

    def _contact_angles(self):
        return self.inner._contact_angles()
