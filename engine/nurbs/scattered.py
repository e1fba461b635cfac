"""Fast evaluation of a surface and its derivatives up to order 2 at many scattered (u, v).

The hot path of point-cloud fitting: foot-point correction (Newton on |S(u, v) - p|^2) needs S,
S_u, S_v, S_uu, S_uv, S_vv at every data point, tens of thousands of unrelated parameters.

How (vectorised over the points, no Python loop over them):
1. spans by ``np.searchsorted`` on each knot vector (A2.1 for all points at once);
2. the non-zero basis functions for all points by the triangle of A2.2, and their first and
   second derivatives from the two lower degrees (A2.3 specialised to order <= 2: the
   derivative of a degree-d function is d (N_(i,d-1) / (U_(i+d) - U_i) - N_(i+1,d-1) /
   (U_(i+d+1) - U_(i+1))), Eq. 2.9, applied once or twice), every array point-last (N,);
3. the (p + 1) x (q + 1) window of control points of each point gathered with one flat index
   from a coordinate-first copy of the net, (c, N, p + 1, q + 1);
4. the v sum first for each order l (one multiply-add per window column), then the u sum for
   each requested (k, l): plain element-wise products on contiguous (N, p + 1) arrays, which
   beat batched ``matmul``/``einsum`` on such tiny matrices by several times.
Rational surfaces go through the homogeneous net and the quotient rule (A4.4).

Unlike ``NurbsSurface.derivatives`` this does not re-centre the net next to a collapsed edge, so
very close to an apex (parameter distance ~1e-8) S_v carries ~1e-16 |P| of rounding: irrelevant
for fitting, where the apex's v is ill-defined anyway.
"""
from __future__ import annotations

import numpy as np

from .evaluation import quotient

PAIRS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))  # the derivatives returned, in this order


class ScatteredEvaluator:
    """S and its derivatives of order <= 2 at scattered parameters, for one NurbsSurface.

    ``evaluate(u, v, order)`` returns {(k, l): (N, 3)} for every k + l <= order (order 0, 1 or 2).
    Parameters of a periodic direction are wrapped into the domain; the others are clipped into it
    (callers project onto the domain themselves).
    """

    def __init__(self, surface):
        self.surface = surface
        self.p, self.q = surface.degree_u, surface.degree_v
        self.knots_u, self.knots_v = surface.knots_u, surface.knots_v
        net = surface.control_points
        if surface.rational:
            w = surface.weights[..., None]
            net = np.concatenate([net * w, w], axis=-1)
        self.rational = surface.rational
        self.nu, self.nv, c = net.shape
        self.net = np.ascontiguousarray(np.moveaxis(net, -1, 0).reshape(c, -1))  # (c, nu * nv) rows

    def _wrap(self, t, knots, degree, n, periodic):
        lo, hi = knots[degree], knots[n]
        t = np.asarray(t, dtype=float).ravel()
        if periodic:
            return lo + np.mod(t - lo, hi - lo)
        return np.clip(t, lo, hi)

    def evaluate(self, u, v, order: int = 2) -> dict:
        if order not in (0, 1, 2):
            raise ValueError(f"order must be 0, 1 or 2, got {order}")
        s = self.surface
        u = self._wrap(u, self.knots_u, self.p, self.nu, s.periodic_u)
        v = self._wrap(v, self.knots_v, self.q, self.nv, s.periodic_v)
        if u.shape != v.shape:
            raise ValueError(f"u and v must have the same number of values, got {u.size} and {v.size}")
        p, q = self.p, self.q
        su = spans(p, self.knots_u, self.nu, u)
        sv = spans(q, self.knots_v, self.nv, v)
        Bu = basis_derivatives(p, self.knots_u, su, u, order)  # [k][r]: (N,)
        Bv = basis_derivatives(q, self.knots_v, sv, v, order)
        first = (su - p) * self.nv + (sv - q)  # flat index of each window's corner
        pairs = [kl for kl in PAIRS if sum(kl) <= order]
        c = self.net.shape[0]
        out = {kl: np.zeros((c, u.size)) for kl in pairs}
        tmp = np.empty(u.size)
        for a in range(p + 1):
            rows = [np.zeros((c, u.size)) for _ in range(order + 1)]  # sum_b N_v^(l)_b P[a, b]
            for b in range(q + 1):
                index = first + (a * self.nv + b)
                for i in range(c):
                    local = self.net[i].take(index)
                    for l in range(order + 1):
                        np.multiply(local, Bv[l][b], out=tmp)
                        rows[l][i] += tmp
            for k, l in pairs:
                out[k, l] += rows[l] * Bu[k][a]
        if self.rational:
            out = quotient(out)
        return {kl: np.ascontiguousarray(val.T) for kl, val in out.items()}


def spans(degree: int, knots: np.ndarray, n_ctrl: int, t: np.ndarray) -> np.ndarray:
    """Knot span of each parameter (A2.1 by ``np.searchsorted``), the end of the domain in the
    last non-empty span."""
    span = np.searchsorted(knots, t, side="right") - 1
    last = n_ctrl - 1
    while knots[last] >= knots[last + 1]:
        last -= 1
    return np.clip(span, degree, last)


def _ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """num / den with 0 / 0 = 0 (zero-length knot spans: their functions vanish)."""
    safe = np.where(den != 0.0, den, 1.0)
    return np.where(den != 0.0, num / safe, 0.0)


def _differentiate(lower: list, degree: int, knots: np.ndarray, span: np.ndarray) -> list:
    """Derivatives of the degree-``degree`` functions r = 0..degree of each span from the values
    (or derivatives) ``lower`` of the degree - 1 ones (Eq. 2.9): d (t_(r-1) - t_r) with
    t_r = lower_r / (U[s + r + 1] - U[s + r + 1 - degree])."""
    t = [_ratio(lower[r], knots[span + r + 1] - knots[span + r + 1 - degree]) for r in range(degree)]
    out = []
    for r in range(degree + 1):
        left = t[r - 1] if r >= 1 else 0.0
        right = t[r] if r < degree else 0.0
        out.append(degree * (left - right))
    return out


def basis_derivatives(degree: int, knots: np.ndarray, span: np.ndarray, t: np.ndarray, order: int) -> list:
    """Non-zero basis functions of each parameter and their derivatives up to ``order`` (<= 2).

    Returns ``B`` with ``B[k][r]`` (N,) = d^k N_(s - p + r, p) / dt^k at t: A2.2's triangle built
    for all points at once (its loops run over the degree only), keeping the degrees p - 2 and
    p - 1 that the derivatives need (A2.3 restricted to order <= 2, written out).
    """
    p = degree
    left = [None] + [t - knots[span + 1 - j] for j in range(1, p + 1)]
    right = [None] + [knots[span + j] - t for j in range(1, p + 1)]
    levels = {0: [np.ones_like(t)]}
    N = levels[0]
    for j in range(1, p + 1):
        nxt = []
        saved = 0.0
        for r in range(j):
            temp = _ratio(N[r], right[r + 1] + left[j - r])
            nxt.append(saved + right[r + 1] * temp)
            saved = left[j - r] * temp
        nxt.append(saved if isinstance(saved, np.ndarray) else np.zeros_like(t))
        N = levels[j] = nxt
    out = [N]
    if order >= 1:
        out.append(_differentiate(levels[p - 1], p, knots, span) if p >= 1 else [np.zeros_like(t)])
    if order >= 2:
        if p >= 2:
            out.append(_differentiate(_differentiate(levels[p - 2], p - 1, knots, span), p, knots, span))
        else:
            out.append([np.zeros_like(t) for _ in range(p + 1)])
    return out


def scattered_derivatives(surface, u, v, order: int = 2) -> dict:
    """{(k, l): (N, 3)} derivatives d^(k+l) S / du^k dv^l at the points (u[i], v[i]), k + l <= order."""
    return ScatteredEvaluator(surface).evaluate(u, v, order)
