"""The exact wetting integral over a patterned substrate with sharp edges (polar grids).

integral over the base of f = cos(theta(x, y)) for piecewise-constant theta, split by Green's
theorem into the contact curve's part and the region boundaries' part (``substrate.clipping``):

- the contact curve C(v) = sum_l N_l(v) P_l (the last control row; a polynomial per knot span)
  is cut where it crosses a region boundary: the roots of the boundary's level function along each
  span (n . (C - a) for a segment, |C - c|^2 - r^2 for a circle, polynomials in the span's
  parameter), each bracketed alone by Bernstein subdivision and refined by bracketed Halley steps
  to rounding. However close two crossings lie (a line grazing an edge), both are found: a missed
  pair would hand a whole piece of the curve, and of the edge, the other side's angle.
- which pieces of a boundary lie inside the base follows from the crossings' directions (the
  boundary enters the base where the curve passes to its right), not from a point test near the
  curve; only a boundary the curve does not cross is tested, at its midpoint.
- between cuts f is constant and x y' has degree 2p - 1: p Gauss-Legendre points per piece are exact.
- the gradient is the boundary integral -closed integral f(C) N_l (y', -x') dv on the same pieces
  (Reynolds transport: the moving cuts contribute nothing), so it is exact too.

f is queried once per evaluation (the curve pieces' midpoints and both sides of the edge pieces
together): a query walks every patch, and an evaluation costs about a millisecond in all.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..nurbs.basis import basis_matrices
from ..nurbs.bernstein_roots import bracket_roots
from ..nurbs.quadrature import span_breaks
from ..substrate.clipping import circle_position, collect_edges, edge_pieces, mutual_splits

SAMPLES_PER_SPAN = 16  # the curve's polygon, for a boundary it does not cross (inside or not)
_REFINE = 12      # bracketed Halley steps at most (cubic convergence: 2-4 from the control polygon's root)
_CONVERGED = 1e-10  # a Halley step this small (span fractions) leaves an error ~1e-30 at a simple root
_ROUNDING = 1e-14   # ... and after a bisection step (a grazing, double root) the bracket must shrink to this
_ZERO = 1e-13       # a level this small for the edge's and base's sizes is rounding (a line along an edge)


def _horner(coef: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """C(s) and C'(s) (q, 2) of power-form curves coef (q, p + 1, 2) at s (q,)."""
    p = coef.shape[1] - 1
    C = coef[:, p].copy()
    T = np.zeros_like(C)
    for i in range(p - 1, -1, -1):
        T = T * s[:, None] + C
        C = C * s[:, None] + coef[:, i]
    return C, T


class SharpWetting:
    """Exact integral of f over the base of a polar grid's droplet for a sharp wettability map."""

    def __init__(self, lofter):
        self.p = lofter.degree_v
        self.knots = lofter.knots_v
        self.nv = lofter.shape[1]
        self.breaks = span_breaks(self.knots, self.p)
        lo, hi = self.breaks[0], self.breaks[-1]
        self.lo, self.hi = float(lo), float(hi)
        t = np.arange(SAMPLES_PER_SPAN) / SAMPLES_PER_SPAN
        self.vs = (self.breaks[:-1, None] + np.diff(self.breaks)[:, None] * t).ravel()
        self.Bs = self._basis(self.vs, 0)[0]
        # the power form of every span: coefficients (p + 1) per span from values at p + 1 points
        p = self.p
        s = np.linspace(0.0, 1.0, p + 1)
        pts = (self.breaks[:-1, None] + np.diff(self.breaks)[:, None] * s).ravel()
        vinv = np.linalg.inv(np.vander(s, p + 1, increasing=True))
        values = self._basis(pts, 0)[0].reshape(-1, p + 1, self.nv)
        self.power = np.einsum("ik,skn->sin", vinv, values).reshape(-1, self.nv)  # (S (p + 1), nv)
        x, w = np.polynomial.legendre.leggauss(max(self.p, 2))
        self.gx, self.gw = 0.5 * (x + 1.0), 0.5 * w
        self._exponents = np.arange(p + 1)
        self._edge_cache = None

    def _basis(self, v: np.ndarray, order: int) -> np.ndarray:
        return basis_matrices(self.p, self.knots, np.clip(v, self.lo, self.hi), order, fold=self.nv)

    def integral(self, line: np.ndarray, patches: tuple, f) -> tuple[float, tuple]:
        """(integral of f over the base, gradient data (B (1, q, nv): the basis values, w f (q,), tangents (q, 2))).

        ``line``: the contact row of control points (nv, 3); ``f(x, y)``: cos(theta), vectorised.
        f is queried once: at the curve pieces' midpoints and on both sides of the edge pieces.
        """
        L, coef, size, edges, (seg_mutual, circ_mutual), found = self._curve_crossings(line, patches)
        cuts_v = [v for v, *_ in found.values()]
        seg_cuts = seg_mutual + (np.zeros(len(seg_mutual[0])),)  # mutual cuts: the sides do not change
        circ_cuts = circ_mutual + (np.zeros(len(circ_mutual[0])),)
        if "segment" in found:
            seg_cuts = tuple(np.concatenate([m, c]) for m, c in zip(seg_cuts, found["segment"][1:]))
        if "circle" in found:
            circ_cuts = tuple(np.concatenate([m, c]) for m, c in zip(circ_cuts, found["circle"][1:]))
        ends = np.unique(np.concatenate([self.breaks] + cuts_v)) if cuts_v else self.breaks
        a, b = ends[:-1], ends[1:]
        keep = b - a > 1e-15 * (self.hi - self.lo)
        a, b = a[keep], b[keep]
        g = len(self.gx)
        mid = 0.5 * (a + b)
        span = np.clip(np.searchsorted(self.breaks, mid, side="right") - 1, 0, len(self.breaks) - 2)
        h = self.breaks[span + 1] - self.breaks[span]
        nodes = a[:, None] + (b - a)[:, None] * self.gx
        s = np.concatenate([mid, nodes.ravel()])
        span, h = np.concatenate([span, np.repeat(span, g)]), np.concatenate([h, np.repeat(h, g)])
        s = (s - self.breaks[span]) / h  # every piece lies in one span: its midpoint's
        powers = s[:, None] ** self._exponents  # (q, p + 1): the curve, its tangent and the basis from them
        local = coef[span]
        C = np.einsum("qi,qik->qk", powers, local)  # the curve from its spans' power forms, not from B
        T = np.einsum("qi,qik->qk", powers[:, :-1] * self._exponents[1:], local[:, 1:])
        k = len(a)
        if edges.empty:
            pieces = np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
        else:
            pieces = edge_pieces(edges, seg_cuts, circ_cuts, lambda: self.Bs @ L, max(size, 1e-300))
        emid, left, xdy = pieces
        e = len(emid)
        values = np.asarray(f(*np.concatenate([C[:k], emid + left, emid - left]).T), float)
        fm = values[:k]
        span, h, C, T = span[k:], h[k:], C[k:], T[k:]
        B = np.einsum("qi,qin->qn", powers[k:], self.power.reshape(-1, self.p + 1, self.nv)[span])[None]
        T /= h[:, None]
        wf = ((b - a)[:, None] * (self.gw * fm[:, None])).ravel()
        total = float(np.sum(wf * C[:, 0] * T[:, 1]))
        if e:
            total += float(np.sum((values[k:k + e] - values[k + e:]) * xdy))
        return total, (B, wf, T)

    def crossing_stiffness(self, line: np.ndarray, patches: tuple, f,
                           cap: float = 100.0) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The stiff part of the wetting energy's Hessian where the contact curve crosses an edge
        at a small angle: (N (c, nv) the basis at the crossings, n (c, 2) the edges' unit normals,
        sigma (c,)), so that sum_c sigma_c (N_c n_c^T)(N_c n_c^T)^T approximates it on the line's
        control points (in the plane). None without crossings.

        Moving control point k moves a crossing along the curve by -N_k (n . dP_k) / (n . C'), and
        the integrand's jump there, f(-n) - f(+n), turns that into a second derivative of size
        (f(-n) - f(+n)) (nu . n) / |sin alpha| (nu the curve's outward normal, alpha its angle to
        the edge): large where the line runs along an edge, weaving across it. Only the positive
        part of the symmetric term is kept; 1 / |sin alpha| is capped at ``cap``.
        """
        L, _, size, edges, _, found = self._curve_crossings(line, patches)
        vs, normals = [], []
        if "segment" in found:
            v, which = found["segment"][:2]
            d = edges.segments[which, 2:] - edges.segments[which, :2]
            vs.append(v)
            normals.append(np.stack([-d[:, 1], d[:, 0]], axis=1) / np.hypot(d[:, 0], d[:, 1])[:, None])
        if "circle" in found:
            v, _, phi, _ = found["circle"]
            vs.append(v)
            normals.append(np.stack([np.cos(phi), np.sin(phi)], axis=1))
        v = np.concatenate(vs) if vs else np.zeros(0)
        if not len(v):
            return None
        n = np.concatenate(normals)
        B = self._basis(v, 1)
        C, T = B[0] @ L, B[1] @ L
        speed = np.maximum(np.hypot(T[:, 0], T[:, 1]), 1e-300)
        out = np.stack([T[:, 1], -T[:, 0]], axis=1) / speed[:, None]
        sin = np.abs(np.einsum("ck,ck->c", n, T)) / speed
        eps = 1e-9 * max(size, 1e-300)
        values = np.asarray(f(*np.concatenate([C - eps * n, C + eps * n]).T), float)
        jump = values[:len(v)] - values[len(v):]
        sigma = jump * np.einsum("ck,ck->c", out, n) / np.maximum(sin, 1.0 / cap)
        keep = sigma > 0
        if not keep.any():
            return None
        return B[0][keep], n[keep], sigma[keep]

    def _curve_crossings(self, line: np.ndarray, patches: tuple):
        """(L (nv, 2), the spans' power forms (S, p + 1, 2), the base's size, the edges near it, their
        mutual cuts, {"segment"/"circle": (v, which, t or angle, entering)}): where the contact
        curve crosses the edges (``_crossings``; a segment's crossings within it only)."""
        L = line[:, :2]
        coef = (self.power @ L).reshape(-1, self.p + 1, 2)  # every span's power form (S, p + 1, 2)
        lo, hi = L.min(axis=0), L.max(axis=0)  # the control polygon's box holds the curve (convex hull)
        size = float(max(hi - lo))
        edges, mutual = self._edges(patches, lo, hi, size)
        found = {}
        if len(edges.segments):
            v, which, t, entering = self._crossings(coef, edges, "segment", size)
            ok = (t >= 0.0) & (t <= 1.0)
            found["segment"] = (v[ok], which[ok], t[ok], entering[ok])
        if len(edges.circles):
            found["circle"] = self._crossings(coef, edges, "circle", size)
        return L, coef, size, edges, mutual, found

    def _edges(self, patches: tuple, lo: np.ndarray, hi: np.ndarray, size: float):
        """The edges near the base and their mutual cuts, kept while the base stays inside the box
        they were collected for (the base's box grown by a quarter of its size): a solver's steps
        move the line little, and edges the base does not reach add nothing to the sum."""
        cached = self._edge_cache
        if (cached is not None and cached[0] is patches and np.all(lo >= cached[1][0]) and np.all(hi <= cached[1][1])):
            return cached[2], cached[3]
        pad = 0.25 * size + 1e-12
        box = (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)
        edges = collect_edges(patches, box)
        mutual = mutual_splits(edges)
        self._edge_cache = (patches, (lo - pad, hi + pad), edges, mutual)
        return edges, mutual

    def _crossings(self, power: np.ndarray, edges, kind: str, size: float):
        """Parameters v where C crosses the edges' lines or circles, which edge, where along it (the
        parameter t in [0, 1] of a segment, which may fall outside it; the angle of a circle), and
        whether the edge enters the base there (the curve passes to the edge's right: +1, else -1).

        Every root of each edge's level polynomial on each span (``_levels``) is bracketed alone by
        Bernstein subdivision (``bracket_roots``: two crossings however close are both found), then
        polished by Halley's method (bisection when a step leaves the bracket).
        """
        level = self._levels(edges, kind, power)  # (E, S, degree + 1)
        E, S = level.shape[:2]
        level = level.reshape(E * S, -1)
        if kind == "segment":
            d = edges.segments[:, 2:] - edges.segments[:, :2]
            scale = np.hypot(d[:, 0], d[:, 1]) * (size + np.abs(edges.segments).max(axis=1))
        else:
            scale = (edges.circles[:, 2] + size) ** 2
        pair, a, b, ga, gb, s = bracket_roots(level, np.repeat(_ZERO * scale, S))
        if not len(pair):
            return np.zeros(0), np.zeros(0, int), np.zeros(0), np.zeros(0)
        which, span = pair // S, pair % S
        coef = power[span]  # (q, p + 1, 2)
        level = level[pair]
        positive = ga > 0  # the sign at a; the bracket's ends keep their signs
        degree = level.shape[1] - 1
        exponents = np.arange(degree + 1)
        polys = np.zeros((len(pair), 3, degree + 1))  # g, g' and g'' as polynomials, evaluated together
        polys[:, 0] = level
        polys[:, 1, :-1] = level[:, 1:] * exponents[1:]
        polys[:, 2, :-2] = polys[:, 1, 1:-1] * exponents[1:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            for _ in range(_REFINE):
                gv, dg, ddg = np.einsum("qki,qi->kq", polys, s[:, None] ** exponents)
                same = (gv > 0) == positive
                a, b = np.where(same, s, a), np.where(same, b, s)
                halley = s - 2.0 * gv * dg / (2.0 * dg * dg - gv * ddg)
                inside = (halley >= a) & (halley <= b)  # False for NaN and inf too: bisect
                s_new = np.where(inside, halley, 0.5 * (a + b))
                step = np.abs(s_new - s).max()
                s = s_new
                if step <= (_CONVERGED if inside.all() else _ROUNDING):  # a bisection's step is its error
                    break
        v = self.breaks[span] + s * (self.breaks[span + 1] - self.breaks[span])
        # a segment's level n . (C - a) (n its left normal) falls where the curve passes to its right;
        # a circle's |C - c|^2 - r^2 rises where the curve leaves it: to the counter-clockwise circle's right
        entering = np.where(positive if kind == "segment" else ~positive, 1.0, -1.0)
        if kind == "segment":  # t = (C(s) - a) . d / |d|^2, a polynomial in s too
            seg = edges.segments[which]
            d = seg[:, 2:] - seg[:, :2]
            along = _projection(coef, seg[:, :2], d / np.einsum("qk,qk->q", d, d)[:, None])
            return v, which, np.einsum("qi,qi->q", along, s[:, None] ** np.arange(along.shape[1])), entering
        return v, which, circle_position(edges, which, _horner(coef, s)[0]), entering

    @staticmethod
    def _levels(edges, kind, coef: np.ndarray) -> np.ndarray:
        """Every edge's level function along every span as a polynomial in s (E, S, degree + 1),
        lowest power first: n . (C(s) - a) (degree p; n the segment's left normal, its length) for a
        segment, |C(s) - c|^2 - r^2 (degree 2p) for a circle; ``coef`` (S, p + 1, 2): the spans' power
        forms."""
        if kind == "segment":
            seg = edges.segments
            d = seg[:, 2:] - seg[:, :2]
            n = np.stack([-d[:, 1], d[:, 0]], axis=1)
            out = np.einsum("sik,ek->esi", coef, n)
            out[:, :, 0] -= np.einsum("ek,ek->e", seg[:, :2], n)[:, None]
            return out
        K = edges.circles
        p = coef.shape[1] - 1
        square = np.einsum("sik,sjk->sij", coef, coef).reshape(coef.shape[0], -1) @ _antidiagonals(p)  # |C|^2
        level = np.broadcast_to(square, (len(K),) + square.shape).copy()
        level[:, :, :p + 1] -= 2.0 * np.einsum("sik,ek->esi", coef, K[:, :2])
        level[:, :, 0] += (np.einsum("ek,ek->e", K[:, :2], K[:, :2]) - K[:, 2] ** 2)[:, None]
        return level


@lru_cache(maxsize=8)
def _antidiagonals(p: int) -> np.ndarray:
    """((p + 1)^2, 2p + 1): sums a product's coefficient matrix c_i c_j along its anti-diagonals i + j."""
    i, j = np.divmod(np.arange((p + 1) ** 2), p + 1)
    out = np.zeros(((p + 1) ** 2, 2 * p + 1))
    out[np.arange((p + 1) ** 2), i + j] = 1.0
    out.setflags(write=False)
    return out


def _projection(coef: np.ndarray, origin: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """(C(s) - origin) . vector as a polynomial in s (q, p + 1), lowest power first, for power-form
    curves coef (q, p + 1, 2): a segment's level (vector its normal) or position along it."""
    out = np.einsum("qik,qk->qi", coef, vector)
    out[:, 0] -= np.einsum("qk,qk->q", origin, vector)
    return out


def tangent_plane_angles(C: np.ndarray, su: np.ndarray, sv: np.ndarray, topography) -> np.ndarray:
    """Contact angles (radians) against a topography's tangent plane at contact-line points.

    C, su, sv (q, 3): frame points on h = 0 and the frame surface's tangents there. The world
    normal is X_u x X_v with X_u = S_u + e_z (s_x x_u + s_y y_u); theta is its angle to the
    substrate's upward normal n_s (the same orientation as the flat rule's angle to +z).
    """
    from ..geometry.fundamental_forms import cross_last
    sx, sy = topography.gradient(C[:, 0], C[:, 1])
    Xu, Xv = su.copy(), sv.copy()
    Xu[:, 2] += sx * su[:, 0] + sy * su[:, 1]
    Xv[:, 2] += sx * sv[:, 0] + sy * sv[:, 1]
    n = cross_last(Xu, Xv)
    ns = topography.normal(C[:, 0], C[:, 1])
    return np.arctan2(np.linalg.norm(cross_last(n, ns), axis=1), np.sum(n * ns, axis=1))
