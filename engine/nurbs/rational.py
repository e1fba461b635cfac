"""Quotient rule for rational derivatives (The NURBS Book A4.2 for curves, A4.4 for surfaces).

Both take derivatives of the homogeneous form, with the weight as the last coordinate, and
return the derivatives of the Cartesian curve or surface.
"""
from __future__ import annotations

from math import comb

import numpy as np


def homogeneous(points: np.ndarray, weights: np.ndarray | None) -> np.ndarray:
    """(x, y, z) and w -> (w x, w y, w z, w); ``weights=None`` gives w = 1."""
    w = np.ones(points.shape[:-1]) if weights is None else weights
    return np.concatenate([points * w[..., None], w[..., None]], axis=-1)


def curve_quotient(Aw: np.ndarray) -> np.ndarray:
    """A4.2: (..., order + 1, d + 1) homogeneous derivatives -> (..., order + 1, d) Cartesian ones."""
    A, w = Aw[..., :-1], Aw[..., -1]
    order = Aw.shape[-2] - 1
    C = np.empty_like(A)
    for k in range(order + 1):
        v = A[..., k, :].copy()
        for i in range(1, k + 1):
            v -= comb(k, i) * w[..., i, None] * C[..., k - i, :]
        C[..., k, :] = v / w[..., 0, None]
    return C


def surface_quotient(Aw: np.ndarray) -> np.ndarray:
    """A4.4: (..., K + 1, L + 1, d + 1) homogeneous derivatives -> (..., K + 1, L + 1, d) Cartesian.

    Computed for every k <= K, l <= L (not only k + l <= max), which the formula allows.
    """
    A, w = Aw[..., :-1], Aw[..., -1]
    K, L = Aw.shape[-3] - 1, Aw.shape[-2] - 1
    S = np.empty_like(A)
    w00 = w[..., 0, 0, None]
    for k in range(K + 1):
        for l in range(L + 1):
            v = A[..., k, l, :].copy()
            for j in range(1, l + 1):
                v -= comb(l, j) * w[..., 0, j, None] * S[..., k, l - j, :]
            for i in range(1, k + 1):
                v -= comb(k, i) * w[..., i, 0, None] * S[..., k - i, l, :]
                for j in range(1, l + 1):
                    v -= comb(k, i) * comb(l, j) * w[..., i, j, None] * S[..., k - i, l - j, :]
            S[..., k, l, :] = v / w00
    return S
