"""The exact wetting integral over a patterned substrate with sharp edges (polar grids).

integral over the base of f = cos(theta(x, y)) for piecewise-constant theta, split by Green's
theorem into the contact curve's part and the region boundaries' part (``substrate.clipping``):

- the contact curve C(v) = sum_l N_l(v) P_l (the last control row; a polynomial per knot span)
  is cut where it crosses a region boundary: sign changes of the boundary's level function
  (n . (C - a) for a segment, |C - c|^2 - r^2 for a circle) between 16 samples per knot span,
  refined by bracketed Newton to rounding. Two crossings closer than a sixteenth of a span (a
  boundary grazing the line) can be missed: the error is the sliver between them.
- between cuts f is constant and x y' has degree 2p - 1: p Gauss-Legendre points per piece are exact.
- the gradient is the boundary integral -closed integral f(C) N_l (y', -x') dv on the same pieces
  (Reynolds transport: the moving cuts contribute nothing), so it is exact too.
"""
from __future__ import annotations

import numpy as np

from ..nurbs.basis import basis_matrices
from ..nurbs.quadrature import span_breaks
from ..substrate.clipping import (circle_levels, circle_position, collect_edges, edge_sum, mutual_splits,
                                  segment_levels, segment_position)

SAMPLES_PER_SPAN = 16
_NEWTON = 12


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
        self._edge_cache = None

    def _basis(self, v: np.ndarray, order: int) -> np.ndarray:
        return basis_matrices(self.p, self.knots, np.clip(v, self.lo, self.hi), order, fold=self.nv)

    def _local(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Span index, local parameter s in [0, 1] and span length of parameters v (inside the domain)."""
        span = np.clip(np.searchsorted(self.breaks, v, side="right") - 1, 0, len(self.breaks) - 2)
        h = self.breaks[span + 1] - self.breaks[span]
        return span, (v - self.breaks[span]) / h, h

    def _power_basis(self, span: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Basis values (1, q, nv) at local parameters s of spans ``span`` from the spans' power
        forms (cheaper than the general evaluation): what the gradient needs."""
        powers = s[:, None] ** np.arange(self.p + 1)
        R = self.power.reshape(-1, self.p + 1, self.nv)[span]  # (q, p + 1, nv)
        return np.einsum("qi,qin->qn", powers, R)[None]

    def integral(self, line: np.ndarray, patches: tuple, f) -> tuple[float, tuple]:
        """(integral of f over the base, gradient data (B (1, q, nv): the basis values, w f (q,), tangents (q, 2))).

        ``line``: the contact row of control points (nv, 3); ``f(x, y)``: cos(theta), vectorised.
        """
        L = line[:, :2]
        Cs = self.Bs @ L
        coef = (self.power @ L).reshape(-1, self.p + 1, 2)  # every span's power form (S, p + 1, 2)
        lo, hi = Cs.min(axis=0), Cs.max(axis=0)
        size = float(max(hi - lo))
        edges, mutual = self._edges(patches, lo, hi, size)
        cuts_v = np.zeros(0)
        seg_cuts, circ_cuts = ([list(t) for t in mutual[0]], [list(t) for t in mutual[1]])
        if not edges.empty:
            cuts_v = []
            for kind in ("segment", "circle"):
                v, which, P = self._crossings(coef, Cs, edges, kind)
                if not len(v):
                    continue
                if kind == "segment":
                    t = segment_position(edges, which, P)
                    ok = (t >= 0.0) & (t <= 1.0)
                    for i, ti in zip(which[ok], t[ok]):
                        seg_cuts[i].append(ti)
                else:
                    ok = np.ones(len(v), bool)
                    for j, phi in zip(which, circle_position(edges, which, P)):
                        circ_cuts[j].append(phi)
                cuts_v.append(v[ok])
            cuts_v = np.concatenate(cuts_v) if cuts_v else np.zeros(0)
        ends = np.unique(np.concatenate([self.breaks, cuts_v])) if len(cuts_v) else self.breaks
        a, b = ends[:-1], ends[1:]
        keep = b - a > 1e-15 * (self.hi - self.lo)
        a, b = a[keep], b[keep]
        nodes = (a[:, None] + (b - a)[:, None] * self.gx).ravel()
        weights = ((b - a)[:, None] * self.gw).ravel()
        # the pieces' midpoints (where f is read) and the Gauss nodes in one pass over the power forms
        span, s, h = self._local(np.concatenate([0.5 * (a + b), nodes]))
        C, T = _horner(coef[span], s)  # the curve from its spans' power forms, not from B
        k = len(a)
        fm = np.asarray(f(C[:k, 0], C[:k, 1]), float)
        span, s, h, C, T = span[k:], s[k:], h[k:], C[k:], T[k:]
        B = self._power_basis(span, s)
        T /= h[:, None]
        wf = weights * np.repeat(fm, len(self.gx))
        total = float(np.sum(wf * C[:, 0] * T[:, 1]))
        if not edges.empty:
            total += edge_sum(edges, seg_cuts, circ_cuts, f, Cs, max(size, 1e-300))
        return total, (B, wf, T)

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

    def _crossings(self, power: np.ndarray, Cs: np.ndarray, edges, kind: str):
        """Parameters v where C crosses the edges' lines or circles, which edge, and the points.

        Each crossing is bracketed by two samples and polished by Newton (bisection when a step
        leaves the bracket) on the span's power form, C(s) = sum_i c_i s^i, s in [0, 1].
        """
        empty = np.zeros(0), np.zeros(0, int), np.zeros((0, 2))
        if kind == "segment":
            if not len(edges.segments):
                return empty
            g = segment_levels(edges, Cs)
        else:
            if not len(edges.circles):
                return empty
            g = circle_levels(edges, Cs)
        nxt = np.roll(g, -1, axis=1)
        which, k = np.nonzero((g > 0) != (nxt > 0))
        if not len(which):
            return empty
        coef = power[k // SAMPLES_PER_SPAN]  # (q, p + 1, 2)
        level = self._level_polynomials(edges, kind, which, coef)  # g(s) of each crossing's span
        a = (k % SAMPLES_PER_SPAN) / SAMPLES_PER_SPAN
        b = a + 1.0 / SAMPLES_PER_SPAN
        ga, gb = g[which, k], nxt[which, k]
        s = np.clip(a + (b - a) * ga / np.where(ga - gb == 0, 1.0, ga - gb), a, b)  # regula falsi start
        for _ in range(_NEWTON):
            gv, dg = _horner_scalar(level, s)
            same = (gv > 0) == (ga > 0)
            a, b, ga = np.where(same, s, a), np.where(same, b, s), np.where(same, gv, ga)
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = s - gv / dg
            ok = np.isfinite(newton) & (newton >= a) & (newton <= b)
            s_new = np.where(ok, newton, 0.5 * (a + b))
            done = np.all(np.abs(s_new - s) <= 1e-14)
            s = s_new
            if done:
                break
        span = k // SAMPLES_PER_SPAN
        v = self.breaks[span] + s * (self.breaks[span + 1] - self.breaks[span])
        return v, which, _horner(coef, s)[0]

    @staticmethod
    def _level_polynomials(edges, kind, which, coef: np.ndarray) -> np.ndarray:
        """The level function along each crossing's span as a polynomial in s (q, degree + 1),
        lowest power first: n . (C(s) - a) (degree p) for a segment, |C(s) - c|^2 - r^2 (degree 2p)
        for a circle; the Newton iteration then evaluates one scalar polynomial per crossing."""
        if kind == "segment":
            S = edges.segments[which]
            d = S[:, 2:] - S[:, :2]
            n = np.stack([-d[:, 1], d[:, 0]], axis=1)
            level = np.einsum("qik,qk->qi", coef, n)
            level[:, 0] -= np.sum(n * S[:, :2], axis=1)
            return level
        K = edges.circles[which]
        r = coef.copy()
        r[:, 0] -= K[:, :2]
        p = coef.shape[1] - 1
        square = np.einsum("qik,qjk->qij", r, r)
        level = np.zeros((len(which), 2 * p + 1))
        for i in range(p + 1):  # the product's coefficients: sums along the anti-diagonals
            level[:, i:i + p + 1] += square[:, i]
        level[:, 0] -= K[:, 2] ** 2
        return level


def _horner_scalar(coef: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """g(s) and g'(s) (q,) of polynomials coef (q, degree + 1) (lowest power first) at s (q,)."""
    g = coef[:, -1].copy()
    dg = np.zeros_like(g)
    for i in range(coef.shape[1] - 2, -1, -1):
        dg = dg * s + g
        g = g * s + coef[:, i]
    return g, dg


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
