"""Contact-angle hysteresis: an active set on the contact line's control points.

A contact-line point stays while theta_R <= theta <= theta_A of its region, advances (wets) at
theta_A and recedes at theta_R. The energy of a quasi-static step is not smooth where the line
was (the incremental energy has a kink there), so instead of a smooth minimisation across the
kink the relaxation iterates an active set on the last control row of the polar grid (the
contact curve's control polygon):

1. every contact control point starts pinned where the previous state left it; the rest relax;
2. at that equilibrium a pinned point is released to advance when its angle exceeds the
   advancing angle of the region just outside it, to recede when it falls below the receding
   angle of the region just inside (on a step edge the two regions differ: Gibbs);
3. released points move freely (``wetting_kind`` advancing or receding: that side's angle on
   every region; the exact wetting integral keeps step edges sharp, so a line reaching an edge
   stops on it by itself - Gibbs); one that ends on the wrong side of its pin (advancing points
   inward, receding ones outward) is put back and pinned;
4. repeat until no point changes state. A step releases advancing points first; should some
   points want to recede at the same time, they are released in the next round.

Step edges (Gibbs): the exact wetting integral has a kink where the line crosses an edge, and
a quasi-Newton line search stalls there once the line rests on it. When the inner solver stalls,
the contact control points whose curve point lies within ``_ON_EDGE`` grid spacings of an edge
are pinned where they are, and the rest relaxes on (a line on an edge takes any angle between its
sides'); if none is that close, those within ``_ON_EDGE_STALLED`` spacings (the control points act
on a neighbourhood of the curve: on a single post the spline cuts the post's corners). While the
line still travels, points found on an edge at two checks in a row are pinned as well (a drop
lengthening along a stripe, its flanks on the edges: the line search would creep at the kink).
The same runs on a patterned substrate without hysteresis (``edges_only``); there a partly
pinned line is also resampled as a free one once its grid drifts (the solver does not resample a
masked line), and the new points on an edge where the old ones were pinned are pinned again: the
columns follow an elongating drop, and the fixed grid beside pinned points cannot crease.

Without hysteresis on a uniform substrate none of this runs: the plain free line is relaxed
(``protocol.make_relaxation``), and the numbers equal those of a free line.
"""
from __future__ import annotations

import numpy as np

from .dofs import NormalDofs
from .energy import EnergyModel
from .incline import contact_angles_deg
from .model import Droplet
from .solvers.base import Stepper
from .solvers.equilibrium import EquilibriumSolver

_ROUNDS = 8        # active-set rounds per relaxation
_ON_EDGE = 0.05    # a stalled line's point this many grid spacings from an edge rests on it
_ON_EDGE_STALLED = 0.5  # the same after a stalled line search
_EDGE_CHECK = 25   # a slow inner solve is checked for points resting on edges this often (steps)
_SETTLED = 1e-6    # relative energy gain over half a check interval below which the line has settled
_GIBBS_SLACK = 0.05  # degrees beyond a side's angle before a pinned point leaves
_RESAMPLES = 20     # resamples of a partly pinned line per relaxation
_RESAMPLE_QUALITY = 0.25  # a partly pinned line's grid is resampled this far off target (spacings;
                          # not again at convergence: that raised the energy it then settled at)
_DWELL_MARGIN = 10.0  # degrees: a dwelling point is pinned only this far inside its Gibbs interval
_MEMORY = 40  # L-BFGS pairs of the inner solves (unless given): next to a line on a step edge the
              # Hessian is far from the metric (the spline turns a corner there), and 10 pairs
              # converge linearly slowly (a partly pinned line on stripes: 116 steps with 10, 47 with 40,
              # to the same energy to 1e-14)


def _edge_distances(state: Droplet, P: np.ndarray) -> np.ndarray:
    """Distance of each contact control point's curve point (at its Greville site: where it acts
    most) to the nearest sharp edge of the substrate (n,)."""
    from ..substrate.clipping import collect_edges, edge_distance
    from .lofting_bases import lofting_bases
    patches = [p for p in state.physics.substrate.wettability.patches if p.sharp]
    bases = lofting_bases(state.lofter)
    _, sv = bases.control_sites
    Q = (bases._basis(1, sv, 0)[0] @ P[-1])[:, :2]
    lo, hi = Q.min(axis=0), Q.max(axis=0)
    pad = 0.1 * float(max(hi - lo)) + 1e-12
    return edge_distance(collect_edges(tuple(patches), (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)), Q)


def _nearest_column(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """For each new contact-line point (k, 3) the index of the old one (n, 3) nearest in azimuth
    around the old line's centre (a resample slides the points along the line)."""
    c = old[:, :2].mean(axis=0)
    a = np.arctan2(old[:, 1] - c[1], old[:, 0] - c[0])
    b = np.arctan2(new[:, 1] - c[1], new[:, 0] - c[0])
    gap = np.abs((b[:, None] - a[None, :] + np.pi) % (2 * np.pi) - np.pi)
    return gap.argmin(axis=1)


class HysteresisRelaxation(Stepper):
    """Relax a free-line droplet on a substrate with hysteresis from its current (pinned) line.

    ``step()`` advances the current inner solver by one iteration; between inner solves the
    active set is updated. ``released``: per azimuth, 0 pinned, +1 advancing, -1 receding.
    """

    method = "hysteresis"

    def __init__(self, droplet: Droplet, max_steps: int = 500, tol: float = 1e-7, **options):
        if droplet.physics.pinned or droplet.layout != "polar" or droplet.physics.substrate is None:
            raise ValueError("hysteresis: needs a polar grid with a free line on a substrate")
        super().__init__(droplet, max_steps, tol)
        self.options = {"memory": _MEMORY, **options}
        n = droplet.shape[1]
        self.edges_only = not droplet.physics.substrate.has_hysteresis
        self.released = np.ones(n, dtype=int) if self.edges_only else np.zeros(n, dtype=int)
        self.rounds = 0
        self.resamples = 0  # of a partly pinned line (_resample_partly_pinned)
        self._pins = droplet.control_points[-1].copy()  # where each point was pinned
        self._left_edge = np.zeros(n, dtype=bool)  # released from an edge in this relaxation
        self._on_edge = np.zeros(n, dtype=bool)  # on an edge at the last dwelling check
        self._held = np.zeros(n, dtype=bool)  # came back to the edge after leaving it: stays (no chattering)
        self._start_inner(droplet, "young")
        self.start = self.inner.start

    def _start_inner(self, droplet: Droplet, kind: str) -> None:
        """A solver for the current active set: a pinned line when every point is pinned, a free
        one when none is (both the tuned paths, with resampling), masked points otherwise."""
        budget = max(1, self.max_steps - self.steps)
        pinned = self.released == 0
        if np.all(pinned):
            drop, mask = droplet.with_physics(contact_line="pinned", wetting_kind="young"), None
        else:
            drop = droplet.with_physics(contact_line="free", wetting_kind=kind)
            mask = None if not np.any(pinned) else pinned
        previous = getattr(self, "inner", None)
        self.inner = EquilibriumSolver(drop, max_steps=budget, tol=self.tol, pinned_points=mask,
                                       caches_from=previous, **self.options)
        self.kind = kind

    def _advance(self) -> float:
        record = self.inner.step()
        self.state = self.inner.state.with_physics(contact_line="free", wetting_kind="young")
        residual = record.residual if record is not None else 0.0
        check = not self.inner.done and self.inner.steps % _EDGE_CHECK == 0
        if check and self._resample_partly_pinned():
            return residual
        if (self.inner.done and self.inner.stalled) or (check and self._settled()):
            if self.rounds < _ROUNDS and self._pin_on_edges():
                return residual
        elif check and self.rounds < _ROUNDS and self._pin_on_edges(dwelling=True):
            return residual
        if self.inner.done:
            if not self.inner.converged:
                self._finish(False, self.inner.message)
            elif self.edges_only:
                if not self._release_from_edges():
                    self._finish(True, self.inner.message)
            else:
                self._update_active_set()
        return residual

    def _settled(self) -> bool:
        """Whether the inner solve has stopped gaining energy (the last _EDGE_CHECK // 2 steps lowered
        it by less than _SETTLED relatively): a line still travelling must not be pinned on its way."""
        history = self.inner.history
        k = _EDGE_CHECK // 2
        if len(history) <= k:
            return False
        old, new = history[-k - 1].energy, history[-1].energy
        return old - new <= _SETTLED * abs(new)

    def _resample_partly_pinned(self, quality: float = _RESAMPLE_QUALITY) -> bool:
        """Resample a partly pinned line's grid (``resample``, as for a free line: the contact
        points slide along the line to equal arc-length steps) once its points drift ``quality``
        of a spacing off their targets, and pin again the new points that lie on an edge where the
        nearest old one was pinned. The quasi-Newton pairs are carried to the new grid (as a free
        line's are while it travels): restarting them cost the final solve on stripes about a tenth
        of its steps. Only on edges (``edges_only``): a hysteresis pin holds the point where the
        previous state left it, which a resample would move. False when not done."""
        from .resample import grid_quality, resample
        pinned = self.released == 0
        if (not self.edges_only or not np.any(pinned) or np.all(pinned) or self.resamples >= _RESAMPLES
                or grid_quality(self.inner.state, quality) <= quality):
            return False
        old, memory = self.inner.state, self.inner.lbfgs
        new, shift = resample(old, shift=True)
        nearest = _nearest_column(old.points[-1], new.points[-1])
        on_edge = _edge_distances(new, new.control_points) < _ON_EDGE_STALLED * self.inner.spacing
        self.resamples += 1
        self.released = np.where(pinned[nearest] & on_edge, 0, 1)
        self._held, self._left_edge = self._held[nearest], self._left_edge[nearest]
        self._on_edge = np.zeros_like(self._on_edge)
        self._pins = new.control_points[-1].copy()
        self._start_inner(new.with_physics(contact_line="free", wetting_kind="young"), self.kind)
        if shift is not None:  # None: the resampled grid has a new lofting
            self.inner.carry_memory(memory, shift)
        return True

    def _release_from_edges(self) -> bool:
        """Release edge-pinned points whose angle left the Gibbs interval (``_leaving``); False
        when none did."""
        if not np.any(self.released == 0) or self.rounds >= _ROUNDS:
            return False
        out, inward = self._leaving(self.inner.state, self.inner.P)
        if not np.any(out | inward):
            return False
        # the pinned points near the limit some point left by go with it (a line touching an edge
        # from its wettable side at one point would otherwise keep its neighbours pinned beside it)
        near_out, near_in = self._leaving(self.inner.state, self.inner.P, slack=-_DWELL_MARGIN)
        out |= near_out if np.any(out) else False
        inward |= near_in if np.any(inward) else False
        self.rounds += 1
        self.released[out | inward] = 1
        self._left_edge |= out | inward
        self._restart(self.inner.P, self.kind)
        return True

    def _leaving(self, state: Droplet, P: np.ndarray, slack: float | None = None,
                 among: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Which pinned contact control points must advance and which recede: a point rests while
        theta_R(inside) <= theta <= theta_A(outside) (Gibbs on an edge, hysteresis within a region;
        ``_excess``). An edge whose inside is the less wettable side holds no line: there both
        fail, and the larger excess decides. ``slack``: degrees beyond a limit (default
        _GIBBS_SLACK; negative: within that many of it); ``among``: the points to test instead of
        the pinned ones."""
        over, under = self._excess(state, P)
        margin = _GIBBS_SLACK if slack is None else slack
        over, under = over - margin, under - margin
        pinned = (self.released == 0) & ~self._held if among is None else among
        advance = pinned & (over > 0) & (over >= under)
        recede = pinned & (under > 0) & ~advance
        return advance, recede

    def _excess(self, state: Droplet, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Degrees by which each contact control point's angle exceeds the advancing angle outside
        it (theta - theta_A) and falls below the receding angle inside it (theta_R - theta)."""
        theta, outside, inside = self._site_angles(state, P)
        return theta - outside, inside - theta

    def _site_angles(self, state: Droplet, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(theta, theta_A outside, theta_R inside) per contact control point, degrees: theta at the
        point's Greville site on the line, against the substrate's tangent plane; the sides read a
        tenth of a spacing either way along the outward normal there."""
        from .lofting_bases import lofting_bases
        bases = lofting_bases(state.lofter)
        _, sv = bases.control_sites
        Bv = bases._basis(1, sv, 1)
        Q, T = (Bv[0] @ P[-1])[:, :2], (Bv[1] @ P[-1])[:, :2]
        normal = np.stack([T[:, 1], -T[:, 0]], axis=1)
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        step = 0.1 * self.inner.spacing
        sub = state.physics.substrate
        outside = sub.advancing_angle(*(Q + step * normal).T)
        inside = sub.receding_angle(*(Q - step * normal).T)
        su = (bases.at_control[0][1][-1] @ P.reshape(P.shape[0], -1)).reshape(-1, 3)  # d/du on u = 1: its v-control points
        theta = contact_angles_deg(Bv[0] @ P[-1], Bv[0] @ su, Bv[1] @ P[-1], sub.topography)  # Su, Sv at the sites
        return theta, outside, inside

    def _pin_on_edges(self, dwelling: bool = False) -> bool:
        """Pin the moving contact control points that rest on a step edge (see the module);
        False when none does. ``dwelling``: only those found on an edge at the previous check as
        well (a line still travelling elsewhere, e.g. a drop lengthening along a stripe, while
        these points have stayed on their edge for _EDGE_CHECK steps)."""
        state, P = self.inner.state, self.inner.P
        dist = _edge_distances(state, P)
        near = (dist < _ON_EDGE * self.inner.spacing) & (self.released != 0)
        if not np.any(near) and self.inner.stalled:
            # a stalled line search with no point on an edge: the stall is at an edge the curve
            # point has not quite reached (the control point acts on a neighbourhood); widen once
            near = (dist < _ON_EDGE_STALLED * self.inner.spacing) & (self.released != 0)
        if dwelling:
            near, self._on_edge = near & self._on_edge, near
            if np.any(near):  # a point near a side's limit may be about to leave its edge: not pinned on its way
                out, inward = self._leaving(state, P, slack=-_DWELL_MARGIN, among=near)
                near &= ~(out | inward)
        if not np.any(near):
            return False
        self.rounds += 1
        self.released[near] = 0
        self._held |= near & self._left_edge
        self._pins[near] = P[-1, near]
        self._restart(P, self.kind)
        return True

    def _update_active_set(self) -> None:
        self.rounds += 1
        state = self.inner.state.with_physics(contact_line="free", wetting_kind="young")
        P = self.inner.P
        out = NormalDofs(state).directions[-1]  # outward in-plane directions of the line's control points
        # re-pin points that went past their pin the wrong way (beyond a resample's reshuffling)
        moved = np.einsum("ij,ij->i", P[-1] - self._pins, out)
        slack = 1e-3 * self.inner.spacing
        wrong = ((self.released > 0) & (moved < -slack)) | ((self.released < 0) & (moved > slack))
        if np.any(wrong):
            Q = P.copy()
            Q[-1, wrong] = self._pins[wrong]
            self.released[wrong] = 0
            self._restart(Q, "advancing" if np.any(self.released > 0) else
                          "receding" if np.any(self.released < 0) else "young")
            return
        adv, rec = self._leaving(state, P)
        if self.kind == "receding" or (not np.any(adv) and np.any(rec)):
            new, sign = rec, -1
        else:
            new, sign = adv, 1
        if np.any(self.released * sign < 0):  # the other side's points are pinned again at their end
            self._pins[self.released != 0] = P[-1, self.released != 0]
            self.released[:] = 0
        if not np.any(new) or self.rounds >= _ROUNDS:
            converged = not np.any(new)
            self._finish(converged, self.inner.message if converged else
                         f"stopped: the contact line's active set still changed after {_ROUNDS} rounds")
            return
        self.released[new] = sign
        self._restart(P, "advancing" if sign > 0 else "receding")

    def _restart(self, P: np.ndarray, kind: str) -> None:
        from .lofting_bases import lofting_bases
        Bu, Bv = lofting_bases(self.inner.state.lofter).collocation
        nu, nv = P.shape[:2]
        points = np.matmul(Bv, (Bu @ P.reshape(nu, -1)).reshape(-1, nv, 3))
        self._start_inner(self.state.with_points(points), kind)

    def _energy_volume(self):
        return self.inner._energy_volume()

    def _contact_angles(self):
        return self.inner._contact_angles()
