"""Gauss-Legendre quadrature per knot span.

Integrals of spline quantities are piecewise smooth with breaks at the knots, so each span gets
its own Gauss-Legendre rule. Polynomial integrands of degree <= 2n - 1 are integrated exactly by
n points per span; rational or non-polynomial ones (area, length) are refined until converged.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np


@lru_cache(maxsize=64)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def span_breaks(knots: np.ndarray, degree: int) -> np.ndarray:
    """Distinct knot values inside the domain [U[p], U[n]]: the ends of the non-empty spans."""
    n = knots.size - degree - 1
    return np.unique(knots[degree:n + 1])


def span_rule(knots: np.ndarray, degree: int, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of an n-point Gauss-Legendre rule on every non-empty knot span."""
    breaks = span_breaks(knots, degree)
    x, w = _gauss_legendre(int(n_points))
    half = 0.5 * np.diff(breaks)
    mid = 0.5 * (breaks[1:] + breaks[:-1])
    nodes = (mid[:, None] + half[:, None] * x).ravel()
    weights = (half[:, None] * w).ravel()
    return nodes, weights


def integrate_converged(integral: Callable[[int], float], start: int, exact: bool,
                        rtol: float = 1e-13, max_points: int = 96) -> float:
    """Evaluate ``integral(n_points)`` once when the rule is exact, else refine until converged.

    Refinement multiplies the point count by 1.5 until two successive values agree to ``rtol``
    (relative, with an absolute floor at the scale of the first value) or ``max_points`` is hit.
    """
    value = integral(start)
    if exact:
        return value
    n = start
    scale = abs(value)
    while n < max_points:
        n = min(max_points, int(np.ceil(1.5 * n)) + 1)
        new = integral(n)
        scale = max(scale, abs(new))
        if abs(new - value) <= rtol * max(scale, 1e-300):
            return new
        value = new
    return value
