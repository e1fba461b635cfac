"""The seed method: the report's and SIMO's greedy operator pair, extended to 3-D.

Each step computes the equivalent curvature chi at every candidate data point (mean curvature
plus G z / 2, uniform at a Young-Laplace equilibrium; or the Gaussian curvature, the report's
driver), moves the flattest point (smallest chi) outward along its normal by delta, then the most
curved point (largest chi) inward by the amount that restores the volume exactly (V is a cubic of
the displacement), and re-lofts with the frozen parameters, as the report does.

A PID loop on the flattest point's curvature deficit e = mean(chi) - min(chi) sizes delta: moving
one data point of an interpolating cubic by delta changes its curvature by about
3 delta (1/h_u^2 + 1/h_v^2), so delta = (Kp e + Ki sum(e) + Kd de) / (3 (1/h_u^2 + 1/h_v^2)) with
the local spacings h. The run stops when the spread cv = std(chi) / |mean(chi)| falls below
``tol`` (converged) or has not fallen for ``patience`` steps (stalled).

It exists to reproduce the report and compare: it is greedy (two points per step) and
first-order, so it needs thousands of steps where the default method needs tens, and it stalls
where single-point moves cannot lower the spread. Like the report and SIMO it keeps the contact
line pinned. On a polar grid the apex and its first ring are not candidates: one point moved
there bends the whole cap around the apex and the pair oscillates.
"""
from __future__ import annotations

import numpy as np

from ...geometry.fundamental_forms import curvature_from_derivatives, unit
from ...nurbs.basis import basis_matrices
from ...nurbs.validation import check_integer
from ..dofs import motion_directions
from ..energy import EnergyModel, solve_cubic_nearest
from ..model import Droplet
from .base import Stepper

DRIVERS = ("mean", "gaussian")
_PID = (0.5, 0.002, 0.1)  # proportional, integral, derivative gains on the curvature deficit
_DELTA_MAX = 0.1  # a move never exceeds this fraction of the local spacing


class SeedSolver(Stepper):
    """The report's curvature-equalising operator pair (pinned contact line only)."""

    method = "seed"

    def __init__(self, droplet: Droplet, max_steps: int = 20000, tol: float = 1e-4,
                 driver: str = "mean", patience: int = 500):
        if not droplet.physics.pinned:
            raise ValueError("method 'seed' keeps the contact line pinned, as the report and SIMO do; "
                             "use contact_line='pinned' or method 'default'")
        if driver not in DRIVERS:
            raise ValueError(f"driver must be one of {', '.join(map(repr, DRIVERS))}, got {driver!r}")
        patience = check_integer(patience, "patience", 1)  # steps without a falling curvature spread
        super().__init__(droplet, max_steps, tol)
        self.driver = driver
        self.patience = patience
        self.model = EnergyModel(droplet)
        lofter = droplet.lofter
        u, v = lofter.sites
        self._Bu = basis_matrices(droplet.degree, lofter.knots_u, u, 2)
        self._Bv = basis_matrices(droplet.degree, lofter.knots_v, v, 2,
                                  fold=droplet.shape[1] if lofter.periodic_v else None)
        _, candidates = motion_directions(droplet)
        if droplet.layout == "polar":
            candidates[:2] = False
        self.candidates = candidates
        self._stiffness, self._spacing = _local_stiffness(droplet.points, closed_v=droplet.layout == "polar")
        self._integral = 0.0
        self._previous: float | None = None
        self._best = np.inf
        self._since_best = 0
        self.P = droplet.control_points
        self._restore_uniformly()
        self.start = self._record(float("nan"))

    # -------------------------------------------------------------- geometry at the data points
    def chi(self) -> tuple[np.ndarray, np.ndarray]:
        """Equivalent curvature (m, n) and unit normals (m, n, 3) at the data points."""
        nu, nv = self.P.shape[:2]
        T = [(self._Bu[k] @ self.P.reshape(nu, -1)).reshape(-1, nv, 3) for k in range(3)]
        d = np.zeros(self.P.shape[:2] + (3, 3, 3))
        for k, l in ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)):
            d[:, :, k, l] = np.einsum("inc,jn->ijc", T[k], self._Bv[l])
        n = unit(np.cross(d[..., 1, 0, :], d[..., 0, 1, :]))
        with np.errstate(divide="ignore", invalid="ignore"):
            c = curvature_from_derivatives(d, n)
        if self.driver == "gaussian":
            return c.gaussian, n
        return c.mean + 0.5 * self.state.physics.gravity * d[..., 0, 0, 2], n

    def _impulse(self, index: tuple, direction: np.ndarray) -> np.ndarray:
        """Control-point change when data point ``index`` moves by ``direction``: A_u^-1 e_i (A_v^-1 e_j)^T d."""
        m, n = self.P.shape[:2]
        eu, ev = np.zeros(m), np.zeros(n)
        eu[index[0]], ev[index[1]] = 1.0, 1.0
        lofter = self.state.lofter
        cu = lofter.collocation_u.solve(eu)
        cv = lofter.collocation_v.solve(ev)
        return cu[:, None, None] * cv[None, :, None] * direction

    def _restore_uniformly(self) -> None:
        """Start at the target volume: all candidates move by one common normal offset."""
        _, normals = self.chi()
        field = np.where(self.candidates[..., None], normals, 0.0)
        D = self.state.lofter.control_points(field)
        s = solve_cubic_nearest(self.model.volume_cubic(self.P, D), self.state.physics.volume)
        if not np.isfinite(s):
            raise ValueError("volume: the target volume cannot be reached by a common normal offset")
        self._move(s * field, self.P + s * D)

    def _move(self, data_change: np.ndarray, P: np.ndarray) -> None:
        self.P = P
        self.state = self.state._moved(self.state.points + data_change, control_points=P)
        self._energy = self.model.evaluate(P, self.state.physics, gradient=False)

    # -------------------------------------------------------------- the operator pair
    def _advance(self) -> float:
        chi, normals = self.chi()
        values = chi[self.candidates]
        mean = float(np.mean(values))
        cv = float(np.std(values) / max(abs(mean), 1e-300))
        if cv < self.tol:
            self._finish(True, f"converged: curvature spread {cv:.1e} < tol {self.tol:.0e}")
            return cv
        if cv < self._best * (1 - 1e-3):
            self._best, self._since_best = cv, 0
        else:
            self._since_best += 1
            if self._since_best >= self.patience:
                self._finish(False, f"stalled: curvature spread {cv:.2e} has not fallen for {self.patience} steps")
                return cv
        masked = np.where(self.candidates, chi, np.nan)
        flattest = np.unravel_index(np.nanargmin(masked), chi.shape)
        curved = np.unravel_index(np.nanargmax(masked), chi.shape)
        deficit = mean - float(chi[flattest])
        kp, ki, kd = _PID
        self._integral += deficit
        derivative = 0.0 if self._previous is None else deficit - self._previous
        self._previous = deficit
        control = max(kp * deficit + ki * self._integral + kd * derivative, 0.0)
        delta = min(control / self._stiffness[flattest], _DELTA_MAX * self._spacing[flattest])
        out = self._impulse(flattest, delta * normals[flattest])
        inward = self._impulse(curved, normals[curved])
        s = solve_cubic_nearest(self.model.volume_cubic(self.P + out, inward), self.state.physics.volume)
        if not np.isfinite(s):
            self._finish(False, "stopped: the volume could not be restored by the most curved point")
            return cv
        change = np.zeros(self.P.shape)
        change[flattest] += delta * normals[flattest]
        change[curved] += s * normals[curved]
        self._move(change, self.P + out + s * inward)
        return cv

    def _energy_volume(self) -> tuple[float, float]:
        return self._energy.energy, self._energy.volume


def _neighbour_spacing(points: np.ndarray, closed: bool) -> np.ndarray:
    """Mean distance of each point to its neighbours along axis 0 (wrapping around if closed)."""
    ring = np.concatenate([points, points[:1]]) if closed else points
    steps = np.linalg.norm(np.diff(ring, axis=0), axis=-1)
    if closed:
        return 0.5 * (steps + np.roll(steps, 1, axis=0))
    h = np.empty(points.shape[:-1])
    h[1:-1] = 0.5 * (steps[1:] + steps[:-1])
    h[0], h[-1] = steps[0], steps[-1]
    return h


def _local_stiffness(points: np.ndarray, closed_v: bool) -> tuple[np.ndarray, np.ndarray]:
    """Curvature change per unit normal move of one data point, 3 (1/h_u^2 + 1/h_v^2), and the local
    spacing min(h_u, h_v), both (m, n), from the distances to the neighbouring points."""
    hu = _neighbour_spacing(points, closed=False)
    hv = _neighbour_spacing(np.swapaxes(points, 0, 1), closed=closed_v).T
    hu, hv = np.where(hu > 0, hu, np.inf), np.where(hv > 0, hv, np.inf)
    return 3.0 * (1.0 / hu ** 2 + 1.0 / hv ** 2), np.minimum(hu, hv)
