"""NURBS surfaces: evaluation, derivatives, normals, curvature, area and volume.

Two evaluation paths share one result layout:
- tensor grids (u of shape (Nu, 1) against v of shape (1, Nv), or ``*_grid`` methods): basis
  matrices and two dense products, B_u @ Pw @ B_v^T, the way splipy and scipy do it;
- scattered points: gather the (p+1) x (q+1) local control points of each point and contract.
Neither loops over points in Python.
"""
from __future__ import annotations

import numpy as np

from ..geometry.fundamental_forms import (SurfaceCurvature, curvature_from_derivatives,
                                          curvature_from_normal_sections, raw_normal, unit)
from .basis import _ders_basis, _find_span, basis_matrices
from .quadrature import integrate_converged, span_rule
from .rational import homogeneous, surface_quotient
from .validation import check_degree, check_knots, check_order, check_weights, finite_array

_EDGES = ("u0", "u1", "v0", "v1")


def _broadcast(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    try:
        return np.broadcast_arrays(u, v)
    except ValueError:
        raise ValueError(f"u and v must broadcast against each other, got shapes {u.shape} and {v.shape}") from None
_SECTION_SAMPLES = 16  # directions sampled for the curvature at a collapsed edge


class NurbsSurface:
    """A (rational) tensor-product B-spline surface S(u, v).

    Parameters
    ----------
    control_points : (nu, nv, 3) array.
    knots_u, knots_v : knot vectors of lengths nu + degree_u + 1 and nv + degree_v + 1.
    degree_u, degree_v : ints >= 1.
    weights : (nu, nv) positive weights, or None for a polynomial surface.
    periodic_u, periodic_v : the control net is wrapped in that direction (its last ``degree``
        rows repeat the first ones) and parameters are taken modulo the period: a closed
        direction with no seam.

    Orientation: the normal is Su x Sv normalised. For a droplet grid with u running from the
    apex to the contact line and v counter-clockwise seen from above, it points out of the liquid.
    """

    def __init__(self, control_points, knots_u, knots_v, degree_u: int, degree_v: int, weights=None,
                 *, periodic_u: bool = False, periodic_v: bool = False):
        self.degree_u = check_degree(degree_u, "degree_u")
        self.degree_v = check_degree(degree_v, "degree_v")
        self.control_points = finite_array(control_points, "control_points", ndim=3, last=3)
        nu, nv = self.control_points.shape[:2]
        if nu < self.degree_u + 1 or nv < self.degree_v + 1:
            raise ValueError(f"control_points: degrees ({self.degree_u}, {self.degree_v}) need at least "
                             f"({self.degree_u + 1}, {self.degree_v + 1}) control points, got ({nu}, {nv})")
        self.knots_u = check_knots(knots_u, self.degree_u, nu, "knots_u")
        self.knots_v = check_knots(knots_v, self.degree_v, nv, "knots_v")
        self.weights = check_weights(weights, (nu, nv))
        self.periodic_u = bool(periodic_u)
        self.periodic_v = bool(periodic_v)
        self._Pw = homogeneous(self.control_points, self.weights)
        self.collapsed_edges = self._find_collapsed_edges()

    # ------------------------------------------------------------------ properties
    @property
    def rational(self) -> bool:
        """True when the weights are not all equal (a polynomial surface otherwise)."""
        return self.weights is not None and np.ptp(self.weights) > 1e-15 * self.weights.max()

    @property
    def domain_u(self) -> tuple[float, float]:
        n = self.control_points.shape[0]
        return float(self.knots_u[self.degree_u]), float(self.knots_u[n])

    @property
    def domain_v(self) -> tuple[float, float]:
        n = self.control_points.shape[1]
        return float(self.knots_v[self.degree_v]), float(self.knots_v[n])

    def _find_collapsed_edges(self) -> frozenset:
        """Edges of the domain that the surface maps to a single point (poles, a droplet's apex)."""
        P = self.control_points
        scale = max(np.ptp(P.reshape(-1, 3), axis=0).max(), 1e-300)
        rows = {"u0": P[0], "u1": P[-1], "v0": P[:, 0], "v1": P[:, -1]}
        return frozenset(name for name, row in rows.items()
                         if np.abs(row - row[0]).max() <= 1e-12 * scale)

    # ------------------------------------------------------------------ parameters
    def _wrap(self, t: np.ndarray, domain: tuple[float, float], periodic: bool, name: str) -> np.ndarray:
        lo, hi = domain
        if periodic:
            return lo + np.mod(t - lo, hi - lo)
        tol = 1e-12 * max(1.0, abs(lo), abs(hi))
        if t.size and (t.min() < lo - tol or t.max() > hi + tol):
            raise ValueError(f"{name} must lie in the domain [{lo}, {hi}], got values in [{t.min()}, {t.max()}]")
        return np.clip(t, lo, hi)

    def _params(self, u, v) -> tuple[np.ndarray, np.ndarray]:
        u = self._wrap(finite_array(u, "u"), self.domain_u, self.periodic_u, "u")
        v = self._wrap(finite_array(v, "v"), self.domain_v, self.periodic_v, "v")
        return u, v

    # ------------------------------------------------------------------ derivatives
    def derivatives(self, u, v, order: int = 1) -> np.ndarray:
        """S and its partial derivatives, shape (..., order + 1, order + 1, 3).

        Entry [..., k, l] = d^(k+l) S / du^k dv^l (A3.6, rational A4.4). u and v broadcast; an
        outer-product pair (u of shape (Nu, 1), v of shape (1, Nv)) takes the tensor-grid path.
        Entries with k + l > order are computed too and are exact (the tensor basis gives them).
        """
        order = check_order(order)
        u, v = self._params(u, v)
        if u.ndim == 2 and v.ndim == 2 and u.shape[1] == 1 and v.shape[0] == 1:
            return self._grid(u[:, 0], v[0], order)
        u, v = _broadcast(u, v)
        return self._scattered(u.ravel(), v.ravel(), order).reshape(u.shape + (order + 1, order + 1, 3))

    def derivatives_grid(self, u, v, order: int = 1) -> np.ndarray:
        """Derivatives on the tensor grid u x v: shape (len(u), len(v), order + 1, order + 1, 3)."""
        order = check_order(order)
        u, v = self._params(np.atleast_1d(u), np.atleast_1d(v))
        if u.ndim != 1 or v.ndim != 1:
            raise ValueError("derivatives_grid: u and v must be 1-D arrays of parameters")
        return self._grid(u, v, order)

    def _grid(self, u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
        Bu = basis_matrices(self.degree_u, self.knots_u, u, order)  # (K, Nu, nu)
        Bv = basis_matrices(self.degree_v, self.knots_v, v, order)  # (L, Nv, nv)
        nu, nv = self.control_points.shape[:2]
        K, Nu, Nv = order + 1, u.size, v.size
        T = (Bu.reshape(K * Nu, nu) @ self._Pw.reshape(nu, nv * 4)).reshape(K * Nu, nv, 4)
        A = np.matmul(T.transpose(0, 2, 1).reshape(K * Nu * 4, nv), Bv.reshape(K * Nv, nv).T)
        Aw = A.reshape(K, Nu, 4, K, Nv).transpose(1, 4, 0, 3, 2)  # (Nu, Nv, K, L, 4)
        return self._cartesian(Aw)

    def _scattered(self, u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
        p, q = self.degree_u, self.degree_v
        nu, nv = self.control_points.shape[:2]
        su = _find_span(p, self.knots_u, nu, u)
        sv = _find_span(q, self.knots_v, nv, v)
        Nu = _ders_basis(p, self.knots_u, su, u, order)
        Nv = _ders_basis(q, self.knots_v, sv, v, order)
        iu = su[:, None] - p + np.arange(p + 1)
        iv = sv[:, None] - q + np.arange(q + 1)
        local = self._Pw[iu[:, :, None], iv[:, None, :]]  # (N, p + 1, q + 1, 4)
        Aw = np.einsum("nka,nlb,nabc->nklc", Nu, Nv, local, optimize=True)
        return self._cartesian(Aw)

    def _cartesian(self, Aw: np.ndarray) -> np.ndarray:
        if self.weights is None:
            return Aw[..., :3]
        return surface_quotient(Aw)

    def evaluate(self, u, v) -> np.ndarray:
        """Surface points, shape (..., 3)."""
        return self.derivatives(u, v, 0)[..., 0, 0, :]

    __call__ = evaluate

    def evaluate_grid(self, u, v) -> np.ndarray:
        """Points on the tensor grid u x v, shape (len(u), len(v), 3)."""
        return self.derivatives_grid(u, v, 0)[..., 0, 0, :]

    # ------------------------------------------------------------------ normals and curvature
    def _edge_masks(self, u: np.ndarray, v: np.ndarray) -> dict:
        (u0, u1), (v0, v1) = self.domain_u, self.domain_v
        at = {"u0": u == u0, "u1": u == u1, "v0": v == v0, "v1": v == v1}
        return {e: np.broadcast_to(at[e], np.broadcast_shapes(u.shape, v.shape))
                for e in _EDGES if e in self.collapsed_edges}

    def _normals(self, u: np.ndarray, v: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Unit normals from derivatives ``d`` (order >= 1), with limits on collapsed edges.

        On an edge u = const that collapses to a point, Sv vanishes identically there and
        Sv ~ (u - u_edge) Suv nearby, so Su x Sv / |Su x Sv| tends to +-(Su x Suv) normalised;
        likewise (Suv x Sv) on a collapsed v edge. The sign keeps the orientation of Su x Sv.
        """
        n = raw_normal(d)
        for edge, mask in self._edge_masks(u, v).items():
            if not mask.any():
                continue
            su, sv, suv = d[..., 1, 0, :], d[..., 0, 1, :], d[..., 1, 1, :]
            sign = 1.0 if edge.endswith("0") else -1.0
            limit = np.cross(su, suv) if edge[0] == "u" else np.cross(suv, sv)
            n = np.where(mask[..., None], sign * limit, n)
        return unit(n)

    def normal(self, u, v) -> np.ndarray:
        """Unit normals Su x Sv / |Su x Sv|, shape (..., 3); limit normals on collapsed edges."""
        u, v = self._params(u, v)
        if u.ndim == 2 and v.ndim == 2 and u.shape[1] == 1 and v.shape[0] == 1:
            d = self._grid(u[:, 0], v[0], 1)
        else:
            shape = _broadcast(u, v)[0].shape
            d = self._scattered(np.broadcast_to(u, shape).ravel(), np.broadcast_to(v, shape).ravel(),
                                1).reshape(shape + (2, 2, 3))
        return self._normals(u, v, d)

    def normal_grid(self, u, v) -> np.ndarray:
        u, v = np.atleast_1d(u), np.atleast_1d(v)
        return self.normal(u[:, None], v[None, :])

    def curvature(self, u, v) -> SurfaceCurvature:
        """Gaussian, mean (H = +1/R on a sphere with outward normal) and principal curvatures.

        Accepts the same inputs as :meth:`derivatives`. On a collapsed edge the curvature is the
        limit, fitted from the normal curvatures of the iso-curves through the point
        (:func:`~engine.geometry.fundamental_forms.curvature_from_normal_sections`).
        """
        u, v = self._params(u, v)
        d = self.derivatives(u, v, 2)
        shape = d.shape[:-3]
        n = self._normals(u, v, d)
        curv = curvature_from_derivatives(d, n)
        masks = self._edge_masks(u, v)
        if not any(m.any() for m in masks.values()):
            return curv
        fields = {k: getattr(curv, k).copy() for k in ("mean", "gaussian")}
        for edge, mask in masks.items():
            if not mask.any():
                continue
            limit = self._edge_curvature(edge, n[mask])
            fields["mean"][mask] = limit.mean
            fields["gaussian"][mask] = limit.gaussian
        return SurfaceCurvature.from_mean_gaussian(fields["mean"].reshape(shape),
                                                   fields["gaussian"].reshape(shape))

    def curvature_grid(self, u, v) -> SurfaceCurvature:
        u, v = np.atleast_1d(u), np.atleast_1d(v)
        return self.curvature(u[:, None], v[None, :])

    def _edge_curvature(self, edge: str, normals: np.ndarray) -> SurfaceCurvature:
        """Curvature at the point an edge collapses to, from the iso-curves leaving it."""
        along_u = edge[0] == "u"
        lo, hi = self.domain_v if along_u else self.domain_u
        s = np.linspace(lo, hi, _SECTION_SAMPLES, endpoint=False) + 0.5 * (hi - lo) / _SECTION_SAMPLES
        fixed = (self.domain_u if along_u else self.domain_v)[0 if edge.endswith("0") else 1]
        if along_u:
            d = self.derivatives(np.full_like(s, fixed), s, 2)
            tangents, second = d[:, 1, 0], d[:, 2, 0]
        else:
            d = self.derivatives(s, np.full_like(s, fixed), 2)
            tangents, second = d[:, 0, 1], d[:, 0, 2]
        count = normals.shape[0]
        return curvature_from_normal_sections(normals, np.broadcast_to(tangents, (count,) + tangents.shape),
                                              np.broadcast_to(second, (count,) + second.shape))

    # ------------------------------------------------------------------ integrals
    def _integrate(self, integrand, exact_u: int | None = None, exact_v: int | None = None) -> float:
        """Gauss-Legendre per knot span of ``integrand(d)`` (d: derivatives up to order 1).

        With ``exact_u``/``exact_v`` (polynomial degrees of the integrand) one rule that is exact is
        used; otherwise the number of points per span grows until the value converges to ~1e-13.
        """
        p, q = self.degree_u, self.degree_v

        def integral(n_u: int, n_v: int) -> float:
            xu, wu = span_rule(self.knots_u, p, n_u)
            xv, wv = span_rule(self.knots_v, q, n_v)
            return float(wu @ integrand(self._grid(xu, xv, 1)) @ wv)

        if exact_u is not None and exact_v is not None:
            return integral(max(1, -(-(exact_u + 1) // 2)), max(1, -(-(exact_v + 1) // 2)))
        ratio = (q + 1) / (p + 1)
        return integrate_converged(lambda n: integral(n, max(2, int(round(n * ratio)))), p + 2,
                                   exact=False, rtol=2e-14)

    def area(self) -> float:
        """Surface area: the integral of |Su x Sv|, Gauss-Legendre per span, converged to ~1e-13."""
        return self._integrate(lambda d: np.linalg.norm(raw_normal(d), axis=-1))

    def volume(self) -> float:
        """Signed volume between the surface and the plane z = 0 (divergence theorem).

        V = integral of z (x_u y_v - x_v y_u) du dv: for a surface whose boundary lies in z = 0 the
        volume between them, for a closed surface the enclosed volume; positive when the normal
        points away from the enclosed region. Exact to rounding for polynomial surfaces (the
        integrand has degree 3p - 1 in u and 3q - 1 in v), converged to ~1e-13 for rational ones.
        """
        def integrand(d):
            s, su, sv = d[..., 0, 0, :], d[..., 1, 0, :], d[..., 0, 1, :]
            return s[..., 2] * (su[..., 0] * sv[..., 1] - sv[..., 0] * su[..., 1])
        if self.rational:
            return self._integrate(integrand)
        return self._integrate(integrand, 3 * self.degree_u - 1, 3 * self.degree_v - 1)

    def __repr__(self) -> str:
        kind = "rational " if self.rational else ""
        nu, nv = self.control_points.shape[:2]
        return (f"NurbsSurface({kind}degrees ({self.degree_u}, {self.degree_v}), {nu} x {nv} control points, "
                f"domain {self.domain_u} x {self.domain_v})")
