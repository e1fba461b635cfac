"""Foot-point parameter correction: (u, v) of each data point moved to its nearest surface point.

Newton on f(u, v) = |S(u, v) - p|^2 / 2 for all points at once: gradient (r . S_u, r . S_v) with
r = S - p, Hessian [[S_u.S_u + r.S_uu, S_u.S_v + r.S_uv], [., S_v.S_v + r.S_vv]]; where that is
not positive definite, its Gauss-Newton part (S_u.S_u, S_u.S_v, S_v.S_v), damped so that the
collapsed apex (S_v = 0) stays solvable. u is kept in [0, 1] (the apex to the contact line), v
wraps. A step is kept only where it brings the point closer. Points, first and second
derivatives come from engine.nurbs.scattered (the hot path).
"""
from __future__ import annotations

import numpy as np

from ..nurbs.scattered import ScatteredEvaluator


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def project(surface, points: np.ndarray, u: np.ndarray, v: np.ndarray, iterations: int = 3):
    """Improved (u, v), the signed orthogonal distances (positive outside, along Su x Sv) and the
    unit normals (N, 3) at the foot points."""
    ev = ScatteredEvaluator(surface)
    lo_u, hi_u = surface.domain_u
    lo_v, hi_v = surface.domain_v
    D = ev.evaluate(u, v, 2)
    r = D[0, 0] - points
    dist2 = _dot(r, r)
    for _ in range(iterations):
        Su, Sv = D[1, 0], D[0, 1]
        g1, g2 = _dot(r, Su), _dot(r, Sv)
        a, b, c = _dot(Su, Su), _dot(Su, Sv), _dot(Sv, Sv)
        h11, h12, h22 = a + _dot(r, D[2, 0]), b + _dot(r, D[1, 1]), c + _dot(r, D[0, 2])
        det = h11 * h22 - h12 * h12
        newton = (h11 > 0) & (det > 1e-12 * (a * c + 1e-300))
        h11, h12, h22 = np.where(newton, h11, a), np.where(newton, h12, b), np.where(newton, h22, c)
        damp = 1e-9 * (a + c) + 1e-300
        h11, h22 = h11 + damp, h22 + damp
        det = h11 * h22 - h12 * h12
        du = -(h22 * g1 - h12 * g2) / det
        dv = -(h11 * g2 - h12 * g1) / det
        # no more than a quarter of the domain per step
        du = np.clip(du, -0.25 * (hi_u - lo_u), 0.25 * (hi_u - lo_u))
        dv = np.clip(dv, -0.25 * (hi_v - lo_v), 0.25 * (hi_v - lo_v))
        un = np.clip(u + du, lo_u, hi_u)
        vn = lo_v + np.mod(v + dv - lo_v, hi_v - lo_v)
        Dn = ev.evaluate(un, vn, 2)
        rn = Dn[0, 0] - points
        d2n = _dot(rn, rn)
        better = d2n < dist2
        u, v = np.where(better, un, u), np.where(better, vn, v)
        dist2 = np.where(better, d2n, dist2)
        for key in D:
            D[key] = np.where(better[:, None], Dn[key], D[key])
        r = D[0, 0] - points
    normal = np.cross(D[1, 0], D[0, 1])
    norm = np.linalg.norm(normal, axis=1)
    sign = np.sign(_dot(-r, normal))
    sign[norm == 0] = 1.0
    unit = normal / np.where(norm > 0, norm, 1.0)[:, None]
    return u, v, np.sqrt(dist2) * np.where(sign == 0, 1.0, sign), unit
