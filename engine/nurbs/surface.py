"""NURBS surfaces: evaluation, derivatives, normals, curvature, area and volume.

Two evaluation paths (engine.nurbs.evaluation) share one result layout:
- tensor grids (u of shape (Nu, 1) against v of shape (1, Nv), or ``*_grid`` methods):
  B_u^(k) (P B_v^(l)T) with the bases as dense bands (small BLAS products, evaluation.Basis);
  normals and curvature go through the grid in blocks of rows whose temporaries come from a
  per-thread pool kept between calls (engine.nurbs.workspace), and :meth:`NurbsSurface.geometry`
  gives points, normals and curvature from one evaluation;
- scattered points: gather the (p+1) x (q+1) local control points of each point and contract.
Neither loops over points in Python.

Near a collapsed edge (a pole, a droplet's apex) every derivative in the collapsing direction is
a small difference of large control points: evaluated as is, Sv at parameter distance t from the
edge carries an absolute rounding error ~ 1e-16 |P|, so the normal is wrong by ~1e-16 / t and the
mean curvature by ~1e-16 / t^2 (13 % on an exact sphere at t = 1e-8). There the net is evaluated
relative to the collapsed point, which makes those terms exact multiples of t: full relative
accuracy up to the edge itself.
"""
from __future__ import annotations

import numpy as np

from ..geometry.fundamental_forms import (SurfaceCurvature, SurfaceGeometry, cross, curvature_from_normal_sections,
                                          mean_gaussian_from_forms, normalize)
from . import evaluation as ev
from .quadrature import integrate_converged, span_rule
from .rational import homogeneous, surface_quotient
from .validation import check_degree, check_knots, check_order, check_weights, finite_array
from .workspace import Workspace, workspace

_EDGES = ("u0", "u1", "v0", "v1")
_SECTION_SAMPLES = 16  # directions sampled for the curvature at a collapsed edge
_BLOCK_POINTS = 2 ** 18  # quadrature nodes evaluated at once
_GRID_BLOCK = 16384  # points per row block of a tensor-grid geometry evaluation
_CENTRE_WINDOW = 0.01  # fraction of the domain next to a collapsed edge evaluated relative to its point
_FIRST = frozenset({(0, 0), (1, 0), (0, 1)})
_SECOND = frozenset({(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)})


def _broadcast_shape(u: np.ndarray, v: np.ndarray) -> tuple:
    try:
        return np.broadcast_shapes(u.shape, v.shape)
    except ValueError:
        raise ValueError(f"u and v must broadcast against each other, got shapes {u.shape} and "
                         f"{v.shape}") from None


def _broadcast(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    shape = _broadcast_shape(u, v)
    return np.broadcast_to(u, shape), np.broadcast_to(v, shape)


def _store(out: np.ndarray, components: np.ndarray) -> None:
    """Coordinate-first (3, ...) values into ``out`` (..., 3): one copy per coordinate, which is
    2.5 times faster than one copy through the moved axis (an inner loop of length 3)."""
    for c in range(3):
        out[..., c] = components[c]


def _curvature(out: dict) -> SurfaceCurvature:
    return SurfaceCurvature.from_mean_gaussian(out["mean"], out["gaussian"])


def _geometry(out: dict) -> SurfaceGeometry:
    return SurfaceGeometry(points=out["points"], normals=out["normals"], curvature=_curvature(out))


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
        """Check and store the surface (see the class docstring for the arguments).

        Every argument is validated up front (ValueError naming it and the allowed range): the
        control net needs at least degree + 1 points per direction, the knot vectors the rules of
        The NURBS Book Sec. 2.2 (``check_knots``), the weights must be positive. The arrays are
        converted to float64; the surface is treated as immutable afterwards (evaluation nets and
        edge normals are cached). Edges the net collapses to a point (a droplet's apex) are found
        here, so normals and curvature there are their limits.
        """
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
        self._nets: dict = {}  # evaluation nets, built on first use (see _net)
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
        """Edges of the domain that the surface maps to a single point (poles, a droplet's apex).

        A row of control points is collapsed when its spread is below 1e-12 of its own size and of
        the spread of the next row in (a tolerance of the whole net's size would call the contact
        line of a degree-99 loft, whose interior control points reach 1e12, collapsed).
        """
        P = self.control_points

        def spread(row: np.ndarray) -> float:
            return float(np.abs(row - row[0]).max())
        rows = {"u0": (P[0], P[1]), "u1": (P[-1], P[-2]),
                "v0": (P[:, 0], P[:, 1]), "v1": (P[:, -1], P[:, -2])}
        return frozenset(name for name, (row, inner) in rows.items()
                         if spread(row) <= 1e-12 * max(float(np.abs(row).max()), spread(inner), 1e-300))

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

    # ------------------------------------------------------------------ evaluation kernels
    def _net(self, edge: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The control net used for evaluation (Cartesian if polynomial, homogeneous if rational),
        optionally relative to the point a collapsed ``edge`` maps to, with its v-major form."""
        if edge not in self._nets:
            P = self.control_points if edge is None else self.control_points - self._edge_point(edge)
            net = homogeneous(P, self.weights) if self.rational else P
            self._nets[edge] = (net, ev.v_major(net))
        return self._nets[edge]

    def _edge_point(self, edge: str) -> np.ndarray:
        P = self.control_points
        return {"u0": P[0, 0], "u1": P[-1, 0], "v0": P[0, 0], "v1": P[0, -1]}[edge]

    def _near(self, edge: str, t: np.ndarray) -> np.ndarray:
        lo, hi = self.domain_u if edge[0] == "u" else self.domain_v
        at = lo if edge.endswith("0") else hi
        return np.abs(t - at) <= _CENTRE_WINDOW * (hi - lo)

    def _finish(self, edge, A: dict) -> dict:
        """Homogeneous -> Cartesian components, back from the frame of a collapsed ``edge``."""
        D = ev.quotient(A) if self.rational else A
        if edge is not None:
            D[0, 0] = D[0, 0] + self._edge_point(edge)[:, None, None]
        return D

    def _v_side(self, v: np.ndarray, pairs, empty=np.empty) -> dict:
        """The v half of a tensor-grid evaluation, shared by all row blocks: for the net and for each
        collapsed edge's centred net, (columns it covers or None for all, contracted rows). Memory
        from ``empty`` (np.empty or a workspace's, engine.nurbs.workspace)."""
        L = max(l for _, l in pairs) + 1
        bv = ev.Basis(self.degree_v, self.knots_v, v, L - 1)
        side = {}
        for edge in [None] + sorted(self.collapsed_edges):
            net, net_v = self._net(edge)
            if edge is None or edge[0] == "u":
                side[edge] = (None, ev.v_stage(net_v, net.shape, bv, L, empty))
            else:
                near = self._near(edge, v)
                if near.any():
                    near_v = ev.Basis(self.degree_v, self.knots_v, v[near], L - 1)
                    side[edge] = (near, ev.v_stage(net_v, net.shape, near_v, L, empty))
        return side

    def _grid_components(self, u: np.ndarray, v: np.ndarray, pairs, side: dict | None = None,
                         bu: ev.Basis | None = None, empty=np.empty) -> dict:
        """{(k, l): (3, Nu, Nv)} on the tensor grid u x v, rows/columns next to a collapsed edge
        evaluated relative to its point. ``side`` is :meth:`_v_side` of (v, pairs) and ``bu`` the
        basis at u, if already known; memory from ``empty``."""
        pairs = ev.closure(pairs)
        side = self._v_side(v, pairs, empty) if side is None else side
        ku = max(k for k, _ in pairs)
        shape = self._net(None)[0].shape
        bu = ev.Basis(self.degree_u, self.knots_u, u, ku) if bu is None else bu
        D = self._finish(None, ev.u_stage(side[None][1], shape, bu, pairs, empty))
        for edge in sorted(self.collapsed_edges):
            if edge[0] == "u":
                near = self._near(edge, u)
                if near.any():
                    near_u = ev.Basis(self.degree_u, self.knots_u, u[near], ku)
                    part = self._finish(edge, ev.u_stage(side[edge][1], shape, near_u, pairs, empty))
                    for kl, value in part.items():
                        D[kl][:, near] = value
            elif edge in side:
                near, rows = side[edge]
                part = self._finish(edge, ev.u_stage(rows, shape, bu, pairs, empty))
                for kl, value in part.items():
                    D[kl][:, :, near] = value
        return D

    def _scattered_raw(self, edge, u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
        net, _ = self._net(edge)
        table = ev.scattered_table(net, self.degree_u, self.knots_u, self.degree_v, self.knots_v, u, v, order)
        if self.rational:
            table = surface_quotient(table)
        if edge is not None:
            table[:, 0, 0] += self._edge_point(edge)
        return table

    def _scattered(self, u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
        """Table (N, order + 1, order + 1, 3) at the points (u[i], v[i])."""
        table = self._scattered_raw(None, u, v, order)
        for edge in sorted(self.collapsed_edges):
            near = self._near(edge, u if edge[0] == "u" else v)
            if near.any():
                table[near] = self._scattered_raw(edge, u[near], v[near], order)
        return table

    def _grid(self, u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
        """Table (Nu, Nv, order + 1, order + 1, 3) on the tensor grid u x v (every k, l <= order)."""
        pairs = [(k, l) for k in range(order + 1) for l in range(order + 1)]
        with workspace().scope() as ws:
            return ev.table_from(self._grid_components(u, v, pairs, empty=ws.empty), (u.size, v.size), order)

    def _blocks(self, u: np.ndarray, v: np.ndarray, pairs, ws: Workspace):
        """Derivatives {(k, l): (3,) + block shape} of parameters from :meth:`_params`, block by block.

        Yields (index into the query shape, components, u and v of the block). A tensor grid is cut
        into blocks of rows of about _GRID_BLOCK points sharing the v half of the work, which bounds
        the temporaries; a block's, taken from the workspace ``ws``, are handed back when the
        consumer asks for the next block.
        """
        if u.ndim == 2 and v.ndim == 2 and u.shape[1] == 1 and v.shape[0] == 1:
            pairs = ev.closure(pairs)
            side = self._v_side(v[0], pairs, ws.empty)
            bu = ev.Basis(self.degree_u, self.knots_u, u[:, 0], max(k for k, _ in pairs))
            step = max(1, _GRID_BLOCK // v.shape[1])
            step -= step % ev.BAND if step > ev.BAND else 0  # whole runs of the basis bands per block
            for i in range(0, u.shape[0], step):
                rows = slice(i, i + step)
                with ws.scope():
                    yield rows, self._grid_components(u[rows, 0], v[0], pairs, side, bu.block(i, i + step),
                                                      ws.empty), u[rows], v
        else:
            ub, vb = _broadcast(u, v)
            table = self._scattered(ub.ravel(), vb.ravel(), max(k + l for k, l in pairs))
            yield Ellipsis, ev.components(table, ub.shape), u, v

    def _compute(self, u, v, points: bool = False, normals: bool = False, curvature: bool = False,
                 grid: bool = False) -> dict:
        """Points (..., 3), unit normals (..., 3) and/or mean, gaussian (...) at any (u, v) input, or
        with ``grid`` on the tensor grid of parameters from :meth:`_grid_params`."""
        u, v = (u[:, None], v[None, :]) if grid else self._params(u, v)
        shape = _broadcast_shape(u, v)
        pairs = ({(0, 0)} if points else set()) | (self._pairs(_FIRST) if normals or curvature else set()) \
            | (set(_SECOND) if curvature else set())
        out = {}
        if points:
            out["points"] = np.empty(shape + (3,))
        if normals:
            out["normals"] = np.empty(shape + (3,))
        if curvature:
            out["mean"], out["gaussian"] = np.empty(shape), np.empty(shape)
        with workspace().scope() as ws:
            for index, D, ub, vb in self._blocks(u, v, pairs, ws):
                if points:
                    _store(out["points"][index], D[0, 0])
                if normals or curvature:
                    n = self._normals(ub, vb, D, ws.empty)
                    if normals:
                        _store(out["normals"][index], n)
                    if curvature:
                        self._mean_gaussian(ub, vb, D, n, out["mean"][index], out["gaussian"][index], ws.empty)
        return out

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
        u, v = self._grid_params(u, v)
        return self._grid(u, v, order)

    def _grid_params(self, u, v) -> tuple[np.ndarray, np.ndarray]:
        u, v = self._params(np.atleast_1d(u), np.atleast_1d(v))
        if u.ndim != 1 or v.ndim != 1:
            raise ValueError(f"u and v of a tensor grid must be 1-D arrays of parameters, got shapes "
                             f"{u.shape} and {v.shape}")
        return u, v

    def evaluate(self, u, v) -> np.ndarray:
        """Surface points, shape (..., 3)."""
        return self._compute(u, v, points=True)["points"]

    __call__ = evaluate

    def evaluate_grid(self, u, v) -> np.ndarray:
        """Points on the tensor grid u x v, shape (len(u), len(v), 3)."""
        return self._compute(*self._grid_params(u, v), points=True, grid=True)["points"]

    # ------------------------------------------------------------------ normals and curvature
    def _edge_masks(self, u: np.ndarray, v: np.ndarray) -> dict:
        """{collapsed edge: where the points (u, v) lie on it}, masks of their broadcast shape."""
        if not self.collapsed_edges:
            return {}
        (u0, u1), (v0, v1) = self.domain_u, self.domain_v
        ends = {"u0": (u, u0), "u1": (u, u1), "v0": (v, v0), "v1": (v, v1)}
        shape = np.broadcast_shapes(u.shape, v.shape)
        return {e: np.broadcast_to(ends[e][0] == ends[e][1], shape) for e in _EDGES if e in self.collapsed_edges}

    def _normals(self, u: np.ndarray, v: np.ndarray, D: dict, empty=np.empty) -> np.ndarray:
        """Unit normals (3, ...) from derivatives ``D`` (order >= 1), with limits on collapsed edges
        (memory from ``empty``).

        On an edge u = const that collapses to a point, Sv vanishes identically there and
        Sv ~ (u - u_edge) Suv nearby, so Su x Sv / |Su x Sv| tends to +-(Su x Suv) normalised;
        likewise (Suv x Sv) on a collapsed v edge. The sign keeps the orientation of Su x Sv. The
        point itself gets one normal, the mean of those limits over the directions leaving it
        (:meth:`_edge_normal`): exact where the surface has a tangent plane there, and for an
        interpolant whose apex is a very flat cone still a single answer, not one per direction.
        """
        n = cross(D[1, 0], D[0, 1], empty=empty)
        for edge, mask in self._edge_masks(u, v).items():
            if mask.any():
                np.copyto(n, self._edge_normal(edge).reshape((3,) + (1,) * mask.ndim), where=mask)
        return normalize(n, empty)

    def _edge_normal(self, edge: str) -> np.ndarray:
        """The unit normal at the point a collapsed edge maps to (cached: surfaces are immutable)."""
        cache = self.__dict__.setdefault("_edge_normals", {})
        if edge not in cache:
            along_u = edge[0] == "u"
            lo, hi = self.domain_v if along_u else self.domain_u
            s = np.linspace(lo, hi, _SECTION_SAMPLES, endpoint=False) + 0.5 * (hi - lo) / _SECTION_SAMPLES
            fixed = np.full_like(s, (self.domain_u if along_u else self.domain_v)[0 if edge.endswith("0") else 1])
            d = self.derivatives(fixed, s, 1) if along_u else self.derivatives(s, fixed, 1)
            su, sv, suv = d[:, 1, 0], d[:, 0, 1], d[:, 1, 1]
            limit = np.cross(su, suv) if along_u else np.cross(suv, sv)
            limit /= np.linalg.norm(limit, axis=1, keepdims=True)
            mean = limit.mean(axis=0) * (1.0 if edge.endswith("0") else -1.0)
            cache[edge] = mean / np.linalg.norm(mean)
        return cache[edge]

    def _pairs(self, pairs) -> frozenset:
        """Add Suv when a collapsed edge needs it for its limit normal."""
        return frozenset(pairs) | ({(1, 1)} if self.collapsed_edges else set())

    def normal(self, u, v) -> np.ndarray:
        """Unit normals Su x Sv / |Su x Sv|, shape (..., 3); limit normals on collapsed edges."""
        return self._compute(u, v, normals=True)["normals"]

    def normal_grid(self, u, v) -> np.ndarray:
        return self._compute(*self._grid_params(u, v), normals=True, grid=True)["normals"]

    def curvature(self, u, v) -> SurfaceCurvature:
        """Gaussian, mean (H = +1/R on a sphere with outward normal) and principal curvatures.

        Accepts the same inputs as :meth:`derivatives`. On a collapsed edge the curvature is the
        limit, fitted from the normal curvatures of the iso-curves through the point
        (:func:`~engine.geometry.fundamental_forms.curvature_from_normal_sections`).
        """
        return _curvature(self._compute(u, v, curvature=True))

    def _mean_gaussian(self, u: np.ndarray, v: np.ndarray, D: dict, n: np.ndarray, mean: np.ndarray,
                       gaussian: np.ndarray, empty=np.empty) -> None:
        """H and K of one block into ``mean``, ``gaussian`` from its derivatives and normals, edge
        limits on collapsed edges (temporaries from ``empty``)."""
        mean_gaussian_from_forms(D[1, 0], D[0, 1], D[2, 0], D[1, 1], D[0, 2], n, out=(mean, gaussian), empty=empty)
        for edge, mask in self._edge_masks(u, v).items():
            if mask.any():
                limit = self._edge_curvature(edge, np.moveaxis(n, 0, -1)[mask])
                mean[mask] = limit.mean
                gaussian[mask] = limit.gaussian

    def curvature_grid(self, u, v) -> SurfaceCurvature:
        return _curvature(self._compute(*self._grid_params(u, v), curvature=True, grid=True))

    def geometry(self, u, v) -> SurfaceGeometry:
        """Points, unit normals and curvatures from ONE evaluation of the derivatives.

        The same values as :meth:`evaluate`, :meth:`normal` and :meth:`curvature` (limits on
        collapsed edges included) at the cost of the last one alone; same inputs.
        """
        return _geometry(self._compute(u, v, points=True, normals=True, curvature=True))

    def geometry_grid(self, u, v) -> SurfaceGeometry:
        """:meth:`geometry` on the tensor grid u x v: arrays of shape (len(u), len(v)[, 3])."""
        return _geometry(self._compute(*self._grid_params(u, v), points=True, normals=True, curvature=True,
                                       grid=True))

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
        """Gauss-Legendre per knot span of ``integrand(D)`` (D: S, Su, Sv as (3, Nu, Nv) components).

        With ``exact_u``/``exact_v`` (polynomial degrees of the integrand) one rule that is exact is
        used; otherwise the number of points per span grows until the value converges to ~1e-13.
        The nodes are evaluated in blocks of v columns (about 2^18 points each) to bound memory:
        an exact rule at degree 99 has 149 nodes per span.
        """
        p, q = self.degree_u, self.degree_v

        def integral(n_u: int, n_v: int) -> float:
            xu, wu = span_rule(self.knots_u, p, n_u)
            xv, wv = span_rule(self.knots_v, q, n_v)
            step = max(1, _BLOCK_POINTS // xu.size)
            blocks = range(0, xv.size, step)
            return float(sum(wu @ integrand(self._grid_components(xu, xv[j:j + step], _FIRST)) @ wv[j:j + step]
                             for j in blocks))

        if exact_u is not None and exact_v is not None:
            return integral(max(1, -(-(exact_u + 1) // 2)), max(1, -(-(exact_v + 1) // 2)))
        ratio = (q + 1) / (p + 1)
        return integrate_converged(lambda n: integral(n, max(2, int(round(n * ratio)))), p + 2,
                                   exact=False, rtol=2e-14)

    def area(self) -> float:
        """Surface area: the integral of |Su x Sv|, Gauss-Legendre per span, converged to ~1e-13."""
        def integrand(D):
            n = cross(D[1, 0], D[0, 1])
            return np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        return self._integrate(integrand)

    def volume(self) -> float:
        """Signed volume between the surface and the plane z = 0 (divergence theorem).

        V = integral of z (x_u y_v - x_v y_u) du dv: for a surface whose boundary lies in z = 0 the
        volume between them, for a closed surface the enclosed volume; positive when the normal
        points away from the enclosed region. Exact to rounding for polynomial surfaces (the
        integrand has degree 3p - 1 in u and 3q - 1 in v), converged to ~1e-13 for rational ones.
        """
        def integrand(D):
            s, su, sv = D[0, 0], D[1, 0], D[0, 1]
            return s[2] * (su[0] * sv[1] - sv[0] * su[1])
        if self.rational:
            return self._integrate(integrand)
        return self._integrate(integrand, 3 * self.degree_u - 1, 3 * self.degree_v - 1)

    def __repr__(self) -> str:
        kind = "rational " if self.rational else ""
        nu, nv = self.control_points.shape[:2]
        return (f"NurbsSurface({kind}degrees ({self.degree_u}, {self.degree_v}), {nu} x {nv} control points, "
                f"domain {self.domain_u} x {self.domain_v})")
