"""Global interpolation of curves (A9.1) and surfaces (A9.4): the report's lofting.

A9.4 lofts iso-parametric curves through the grid in one direction, then interpolates their
control points in the other, exactly the report's "reconstruct the surface as two sets of
iso-parametric curves". Non-periodic results equal A9.1/A9.4 with knot averaging (Eq. 9.8), the
same knots and control points as geomdl's fitting module; periodic directions use a periodic
basis, so a closed azimuth has no seam.
"""
from __future__ import annotations

import numpy as np

from ..nurbs import knots as knot_vectors
from ..nurbs.curve import NurbsCurve
from ..nurbs.surface import NurbsSurface
from ..nurbs.validation import check_choice, check_degree, check_weights, finite_array
from .collocation import Collocation
from .parameters import PARAMETERIZATIONS, _row_parameters, row_parameters


def _knots(params: np.ndarray, degree: int, periodic: bool) -> np.ndarray:
    return knot_vectors.periodic(params, degree) if periodic else knot_vectors.averaged(params, degree)


def _check_degree_for(degree, n_points: int, name: str) -> int:
    p = check_degree(degree, name)
    if p > n_points - 1:
        raise ValueError(f"{name} must be between 1 and the number of points minus one ({n_points - 1}), got {p}")
    return p


def _drop_closing(points: np.ndarray, axis: int) -> np.ndarray:
    """A closed direction given with its first point repeated at the end: drop the repeat."""
    first, last = np.take(points, 0, axis=axis), np.take(points, -1, axis=axis)
    scale = max(np.abs(points - points.reshape(-1, points.shape[-1])[0]).max(), 1e-300)
    if points.shape[axis] > 2 and np.abs(first - last).max() <= 1e-12 * scale:
        return np.delete(points, -1, axis=axis)
    return points


def _wrap(control: np.ndarray, degree: int, axis: int) -> np.ndarray:
    """Append the first ``degree`` control points at the end (the wrapped form of a periodic basis)."""
    return np.concatenate([control, np.take(control, np.arange(degree), axis=axis)], axis=axis)


def _homogeneous(points: np.ndarray, weights) -> tuple[np.ndarray, bool]:
    if weights is None:
        return points, False
    w = check_weights(weights, points.shape[:-1], "weights")
    return np.concatenate([points * w[..., None], w[..., None]], axis=-1), True


def _split_weights(control: np.ndarray, rational: bool):
    if not rational:
        return control, None
    w = control[..., -1]
    if np.any(w <= 0):
        raise ValueError("weights: interpolating these weighted points gives non-positive control weights; "
                         "use weights that vary more slowly")
    return control[..., :-1] / w[..., None], w


def interpolate_curve(points, degree: int, parameterization: str = "chord", periodic: bool = False,
                      weights=None) -> NurbsCurve:
    """Curve through ``points`` (n, d) at chord-length (or centripetal, uniform) parameters (A9.1).

    ``periodic=True`` closes the curve smoothly (a repeated closing point is dropped). ``weights``
    (n,) interpolate the homogeneous points (w x, w), giving a rational curve through the points.
    Degree from 1 to n - 1; above a condition estimate of 1e10 an IllConditionedWarning is issued.
    """
    pts = finite_array(points, "points", ndim=2)
    check_choice(parameterization, "parameterization", PARAMETERIZATIONS)
    if periodic:
        pts = _drop_closing(pts, 0)
    p = _check_degree_for(degree, pts.shape[0], "degree")
    t = row_parameters(pts, parameterization, closed=periodic)
    U = _knots(t, p, periodic)
    data, rational = _homogeneous(pts, weights)
    control = Collocation(p, U, t, periodic).solve(data)
    if periodic:
        control = _wrap(control, p, 0)
    control, w = _split_weights(control, rational)
    return NurbsCurve(control, U, p, w, periodic=periodic)


class Lofter:
    """Frozen lofting of grids of one shape: parameters, knots and factorisations fixed.

    Built from a reference grid (``Lofter.from_points``) or from given parameters; ``loft(points)``
    re-lofts any grid of the same shape with two sets of triangular solves, the cheap path a solver
    takes after perturbing its data points. Control points are linear in the data points:
    P = A_u^-1 X A_v^-T.
    """

    def __init__(self, params_u, params_v, degree_u: int, degree_v: int,
                 periodic_u: bool = False, periodic_v: bool = False):
        self.periodic_u, self.periodic_v = bool(periodic_u), bool(periodic_v)
        self.params_u = _check_params(params_u, "params_u", self.periodic_u)
        self.params_v = _check_params(params_v, "params_v", self.periodic_v)
        self.degree_u = _check_degree_for(degree_u, self.params_u.size, "degree_u")
        self.degree_v = _check_degree_for(degree_v, self.params_v.size, "degree_v")
        self.knots_u = _knots(self.params_u, self.degree_u, self.periodic_u)
        self.knots_v = _knots(self.params_v, self.degree_v, self.periodic_v)
        self.collocation_u = Collocation(self.degree_u, self.knots_u, self.params_u, self.periodic_u, "u")
        self.collocation_v = Collocation(self.degree_v, self.knots_v, self.params_v, self.periodic_v, "v")

    @classmethod
    def from_points(cls, points, degree_u: int, degree_v: int, parameterization: str = "chord",
                    periodic_u: bool = False, periodic_v: bool = False) -> "Lofter":
        pts = _checked_grid(points)
        check_choice(parameterization, "parameterization", PARAMETERIZATIONS)
        _check_degree_for(degree_u, pts.shape[0], "degree_u")
        _check_degree_for(degree_v, pts.shape[1], "degree_v")
        tu = _row_parameters(np.swapaxes(pts, 0, 1), parameterization, closed=periodic_u)
        tv = _row_parameters(pts, parameterization, closed=periodic_v)
        return cls(tu, tv, degree_u, degree_v, periodic_u, periodic_v)

    @property
    def shape(self) -> tuple[int, int]:
        """Shape (m, n) of the data grids this lofter takes."""
        return self.params_u.size, self.params_v.size

    @property
    def sites(self) -> tuple[np.ndarray, np.ndarray]:
        """The parameters as points of the knot domains (a periodic direction's taken modulo its
        period: with even degrees its domain starts half-way between the first two parameters)."""
        def wrap(t, knots, degree, periodic):
            if not periodic:
                return t
            lo, hi = knots[degree], knots[knots.size - degree - 1]
            return lo + np.mod(t - lo, hi - lo)
        return (wrap(self.params_u, self.knots_u, self.degree_u, self.periodic_u),
                wrap(self.params_v, self.knots_v, self.degree_v, self.periodic_v))

    @property
    def condition(self) -> float:
        """Condition estimate of the whole tensor system: the product of both directions'."""
        return self.collocation_u.condition * self.collocation_v.condition

    def control_points(self, points: np.ndarray) -> np.ndarray:
        """Distinct control points (m, n, c) of the grid ``points`` (m, n, c): A_u^-1 X A_v^-T."""
        points = finite_array(points, "points", ndim=3)
        if points.shape[:2] != self.shape:
            raise ValueError(f"points must be a grid of shape {self.shape} + (coordinates,), got {points.shape}")
        m, n, c = points.shape
        # u pass on X (m, n c); its Fortran-ordered result, transposed, is the (n, c m) right-hand side of
        # the v pass without a copy, and the v result transposed again is P laid out (c, m, n)
        rows = self.collocation_u.solve_matrix(points.reshape(m, n * c))
        cols = self.collocation_v.solve_matrix(rows.T.reshape(n, c * m))
        control = np.moveaxis(cols.T.reshape(c, m, n), 0, -1)
        return _pin_collapsed_ends(points, control, self.periodic_u, self.periodic_v)

    def loft(self, points, weights=None) -> NurbsSurface:
        """The interpolating NurbsSurface of a grid ``points`` (m, n, 3), rational if ``weights`` (m, n)."""
        pts = _checked_grid(points)
        data, rational = _homogeneous(pts, weights)
        return self.surface(self.control_points(data), rational)

    def surface(self, control: np.ndarray, rational: bool = False) -> NurbsSurface:
        """The NurbsSurface of known distinct control points (m, n, 3) (or homogeneous (m, n, 4) if
        ``rational``): wraps the periodic directions, solves nothing."""
        if self.periodic_u:
            control = _wrap(control, self.degree_u, 0)
        if self.periodic_v:
            control = _wrap(control, self.degree_v, 1)
        control, w = _split_weights(control, rational)
        return NurbsSurface(control, self.knots_u, self.knots_v, self.degree_u, self.degree_v, w,
                            periodic_u=self.periodic_u, periodic_v=self.periodic_v)


def _pin_collapsed_ends(data: np.ndarray, control: np.ndarray, periodic_u: bool,
                        periodic_v: bool) -> np.ndarray:
    """Control rows of collapsed end rows (an apex: one point repeated) set to that point exactly.

    In exact arithmetic they are that point already: the first (last) row of a clamped collocation
    matrix is e_0 (e_n), and interpolating a constant row gives the constant (partition of unity).
    The solves leave ~cond * 1e-16 of noise instead, enough above degree ~15 to make the edge look
    uncollapsed and its normals and curvature rounding noise (found at degree 21, cond 3e7).
    """
    for axis, periodic in ((0, periodic_u), (1, periodic_v)):
        if periodic:
            continue
        for end in (0, -1):
            row = np.take(data, end, axis=axis)
            if np.all(row == row[0]):
                index = [slice(None), slice(None)]
                index[axis] = end
                control[tuple(index)] = row[0]
    return control


def _check_params(params, name: str, periodic: bool) -> np.ndarray:
    """Interpolation parameters: strictly increasing; within one period [0, 1) when periodic."""
    t = finite_array(params, name, ndim=1)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError(f"{name} must be at least 2 strictly increasing values, got {t.size}")
    if periodic and (t[0] < 0.0 or t[-1] >= 1.0):
        raise ValueError(f"{name} of a periodic direction must lie in [0, 1) (one period), got "
                         f"[{t[0]}, {t[-1]}]")
    return t


def _checked_grid(points) -> np.ndarray:
    return finite_array(points, "points", ndim=3, last=3)


def interpolate_surface(points, degree_u: int, degree_v: int, parameterization: str = "chord",
                        periodic_u: bool = False, periodic_v: bool = False, weights=None) -> NurbsSurface:
    """Surface through the grid ``points`` (m, n, 3), points[i, j] at (u_i, v_j) (A9.4).

    Parameters of each direction are averaged over the rows of that direction (A9.3), skipping
    rows of zero length (a collapsed apex); knots by averaging (Eq. 9.8) or periodic. A closed
    direction given with its first row repeated at the end has the repeat dropped.
    """
    pts = _checked_grid(points)
    if periodic_u:
        pts = _drop_closing(pts, 0)
    if periodic_v:
        pts = _drop_closing(pts, 1)
    if weights is not None:
        weights = np.asarray(weights, dtype=float)[:pts.shape[0], :pts.shape[1]]
    lofter = Lofter.from_points(pts, degree_u, degree_v, parameterization, periodic_u, periodic_v)
    return lofter.loft(pts, weights)
