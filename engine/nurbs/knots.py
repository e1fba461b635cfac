"""Knot vectors: clamped uniform (the report's open knot vector), averaged (Eq. 9.8), periodic."""
from __future__ import annotations

import numpy as np

from .validation import check_degree, finite_array


def clamped_uniform(n_ctrl: int, degree: int) -> np.ndarray:
    """Open (clamped) uniform knot vector on [0, 1] for ``n_ctrl`` control points.

    Ends have multiplicity degree + 1 so that the curve interpolates its end control points,
    interior knots are equally spaced: the report's "open knot vector".
    """
    p = check_degree(degree)
    n = check_degree(n_ctrl, "n_ctrl", minimum=p + 1)
    interior = np.linspace(0.0, 1.0, n - p + 1)[1:-1]
    return np.concatenate([np.zeros(p + 1), interior, np.ones(p + 1)])


def averaged(params, degree: int) -> np.ndarray:
    """Knots by averaging the parameters (The NURBS Book Eq. 9.8), clamped at params[0] and params[-1].

    With n = len(params) points, U[j + p] = (t_j + ... + t_{j+p-1}) / p for j = 1..n-p-1; this keeps
    the collocation matrix of global interpolation (A9.1) non-singular (Schoenberg-Whitney).
    """
    t = finite_array(params, "params", ndim=1)
    p = check_degree(degree)
    n = t.size
    if n < p + 1:
        raise ValueError(f"params: need at least degree + 1 = {p + 1} parameters, got {n}")
    if np.any(np.diff(t) <= 0):
        raise ValueError("params must be strictly increasing")
    window = np.cumsum(np.concatenate([[0.0], t]))
    interior = (window[p + 1:n] - window[1:n - p]) / p
    return np.concatenate([np.full(p + 1, t[0]), interior, np.full(p + 1, t[-1])])


def periodic(params, degree: int, period: float = 1.0) -> np.ndarray:
    """Unclamped knot vector of a periodic spline interpolating at ``params`` (n distinct values).

    The spline has n distinct control points, wrapped to n + p (the last p repeat the first p), so
    the knot vector has n + 2p + 1 entries and its domain [U[p], U[p + n]] is one period.
    Odd degree: knots at the parameters. Even degree: knots half-way between them (knots at the
    parameters would make the collocation matrix singular for even n).
    """
    t = finite_array(params, "params", ndim=1)
    p = check_degree(degree)
    n = t.size
    if n < p + 1:
        raise ValueError(f"params: a periodic spline of degree {p} needs at least {p + 1} points, got {n}")
    if np.any(np.diff(t) <= 0) or t[-1] - t[0] >= period:
        raise ValueError(f"params must be strictly increasing within one period of length {period}")
    ext = np.concatenate([t, [t[0] + period]])
    base = ext[:-1] if p % 2 else 0.5 * (ext[:-1] + ext[1:])
    k = np.arange(-p, n + p + 1)
    return base[k % n] + period * np.floor_divide(k, n)
