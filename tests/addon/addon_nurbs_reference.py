"""An independent NURBS evaluator for the tests: the Cox-de Boor recursion, point by point.

Deliberately the textbook definition (The NURBS Book, Eq. 2.5 and 4.1), slow and simple, sharing
no code with the engine, to check that the add-on's meshes lie on the surface it exports.
"""
from __future__ import annotations

import numpy as np


def basis(i: int, p: int, knots: np.ndarray, u: float) -> float:
    """N_{i,p}(u) by the recursion; the last knot belongs to the last non-empty span."""
    if p == 0:
        lo, hi = knots[i], knots[i + 1]
        if lo <= u < hi:
            return 1.0
        last = np.flatnonzero(knots < knots[-1]).max() if np.any(knots < knots[-1]) else len(knots) - 2
        return 1.0 if (u == knots[-1] and i == last) else 0.0
    out = 0.0
    d1 = knots[i + p] - knots[i]
    if d1 > 0:
        out += (u - knots[i]) / d1 * basis(i, p - 1, knots, u)
    d2 = knots[i + p + 1] - knots[i + 1]
    if d2 > 0:
        out += (knots[i + p + 1] - u) / d2 * basis(i + 1, p - 1, knots, u)
    return out


def evaluate(doc: dict, u: float, v: float) -> np.ndarray:
    """S(u, v) of a surface dict (engine.droplet.surface_to_dict format: wrapped periodic control points)."""
    P = np.asarray(doc["control_points"], dtype=float)
    W = np.ones(P.shape[:2]) if doc.get("weights") is None else np.asarray(doc["weights"], dtype=float)
    ku, kv = np.asarray(doc["knots_u"], dtype=float), np.asarray(doc["knots_v"], dtype=float)
    p, q = doc["degree_u"], doc["degree_v"]
    nu, nv = P.shape[:2]
    Nu = np.array([basis(i, p, ku, u) for i in range(nu)])
    Nv = np.array([basis(j, q, kv, v) for j in range(nv)])
    w = Nu @ W @ Nv
    return np.einsum("i,ijc,j->c", Nu, P * W[..., None], Nv) / w


def domain(doc: dict) -> tuple[tuple[float, float], tuple[float, float]]:
    """Parameter domains [t_p, t_{n}] of both directions (n control points)."""
    ku, kv = np.asarray(doc["knots_u"]), np.asarray(doc["knots_v"])
    p, q = doc["degree_u"], doc["degree_v"]
    nu, nv = np.asarray(doc["control_points"]).shape[:2]
    return (float(ku[p]), float(ku[nu])), (float(kv[q]), float(kv[nv]))
