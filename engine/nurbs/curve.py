"""NURBS curves: evaluation, derivatives, curvature and length."""
from __future__ import annotations

import numpy as np

from .basis import _ders_basis, _find_span, _n_ctrl
from .quadrature import integrate_converged, span_rule
from .rational import curve_quotient, homogeneous
from .validation import check_degree, check_knots, check_order, check_weights, finite_array


class NurbsCurve:
    """A (rational) B-spline curve C(u) = sum N_i,p(u) w_i P_i / sum N_i,p(u) w_i.

    Parameters
    ----------
    control_points : (n, d) array, d >= 1.
    knots : (n + degree + 1,) non-decreasing knot vector; clamped or not. The domain is
        [knots[degree], knots[n]].
    degree : int >= 1.
    weights : (n,) positive weights, or None for a polynomial B-spline.
    periodic : the control polygon is wrapped (the last ``degree`` points repeat the first ones)
        and parameters are taken modulo the domain length, so the closed curve has no seam.
    """

    def __init__(self, control_points, knots, degree: int, weights=None, *, periodic: bool = False):
        self.degree = check_degree(degree)
        self.control_points = finite_array(control_points, "control_points", ndim=2)
        n, d = self.control_points.shape
        if d < 1:
            raise ValueError(f"control_points must have at least one coordinate, got shape {self.control_points.shape}")
        if n < self.degree + 1:
            raise ValueError(f"control_points: degree {self.degree} needs at least {self.degree + 1} points, got {n}")
        self.knots = check_knots(knots, self.degree, n)
        self.weights = check_weights(weights, (n,))
        self.periodic = bool(periodic)
        self._Pw = homogeneous(self.control_points, self.weights)

    @property
    def dimension(self) -> int:
        return self.control_points.shape[1]

    @property
    def rational(self) -> bool:
        return self.weights is not None

    @property
    def domain(self) -> tuple[float, float]:
        n = self.control_points.shape[0]
        return float(self.knots[self.degree]), float(self.knots[n])

    def _params(self, u) -> np.ndarray:
        lo, hi = self.domain
        u = finite_array(u, "u")
        if self.periodic:
            return lo + np.mod(u - lo, hi - lo)
        tol = 1e-12 * max(1.0, abs(lo), abs(hi))
        if u.size and (u.min() < lo - tol or u.max() > hi + tol):
            raise ValueError(f"u must lie in the domain [{lo}, {hi}], got values in [{u.min()}, {u.max()}]")
        return np.clip(u, lo, hi)

    def derivatives(self, u, order: int = 1) -> np.ndarray:
        """C and its derivatives up to ``order`` (A3.2, rational A4.2): shape (..., order + 1, d)."""
        order = check_order(order)
        u = self._params(u)
        flat = u.ravel()
        p, U = self.degree, self.knots
        span = _find_span(p, U, _n_ctrl(p, U), flat)
        ders = _ders_basis(p, U, span, flat, order)
        local = self._Pw[span[:, None] - p + np.arange(p + 1)]  # (N, p + 1, d + 1)
        Aw = np.einsum("nkj,njc->nkc", ders, local)
        if self.rational:
            out = curve_quotient(Aw)
        else:
            out = Aw[..., :-1]
        return out.reshape(u.shape + out.shape[1:])

    def evaluate(self, u) -> np.ndarray:
        """Points C(u), shape (..., d)."""
        return self.derivatives(u, 0)[..., 0, :]

    __call__ = evaluate

    def curvature(self, u) -> np.ndarray:
        """Curvature |C' x C''| / |C'|^3; signed (positive turning counter-clockwise) for planar (d = 2) curves."""
        d = self.derivatives(u, 2)
        d1, d2 = d[..., 1, :], d[..., 2, :]
        speed = np.linalg.norm(d1, axis=-1)
        if self.dimension == 2:
            cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        elif self.dimension == 3:
            cross = np.linalg.norm(np.cross(d1, d2), axis=-1)
        else:
            raise ValueError(f"curvature needs a curve in 2 or 3 dimensions, this one has {self.dimension}")
        return cross / speed ** 3

    def length(self) -> float:
        """Arc length over the whole domain, Gauss-Legendre per knot span, converged to 1e-13 relative."""
        def integral(n_points: int) -> float:
            nodes, weights = span_rule(self.knots, self.degree, n_points)
            speed = np.linalg.norm(self.derivatives(nodes, 1)[:, 1], axis=-1)
            return float(weights @ speed)
        return integrate_converged(integral, self.degree + 2, exact=False)

    def __repr__(self) -> str:
        kind = "rational " if self.rational else ""
        return (f"NurbsCurve({kind}degree {self.degree}, {self.control_points.shape[0]} control points "
                f"in {self.dimension}-D, domain {self.domain})")
