"""Parameters of data points for interpolation: chord length (Eq. 9.5), centripetal (Eq. 9.6), uniform.

For a grid of points the parameters of one direction are the average over the rows of that
direction (A9.3), skipping rows of zero length: the collapsed apex row of a hemisphere grid would
otherwise divide by zero (NURBS-Python issue #166 is this exact case).
"""
from __future__ import annotations

import numpy as np

from ..nurbs.validation import check_choice, finite_array

PARAMETERIZATIONS = ("chord", "centripetal", "uniform")


def _steps(points: np.ndarray, kind: str, closed: bool) -> np.ndarray:
    """Step lengths between consecutive points along axis -2; shape (..., n - 1), or (..., n) if closed."""
    pts = np.concatenate([points, points[..., :1, :]], axis=-2) if closed else points
    diff = np.diff(pts, axis=-2)
    dist = np.sqrt(np.einsum("...i,...i", diff, diff))
    if kind == "centripetal":
        return np.sqrt(dist)
    if kind == "uniform":
        return np.ones_like(dist)
    return dist


def row_parameters(points: np.ndarray, kind: str, closed: bool = False) -> np.ndarray:
    """Parameters in [0, 1] of the rows points[..., :, :] along axis -2, averaged over the other axes.

    Open rows give n values from 0 to 1; closed rows give n values in [0, 1) (the closing chord from
    the last point back to the first is the last step). Rows of zero total length are skipped.
    """
    points = finite_array(points, "points")
    if points.ndim < 2 or points.shape[-2] < 2:
        raise ValueError(f"points must have shape (..., n, d) with n >= 2 points per row, got {points.shape}")
    check_choice(kind, "kind", PARAMETERIZATIONS)
    return _row_parameters(points, kind, closed)


def _row_parameters(points: np.ndarray, kind: str, closed: bool) -> np.ndarray:
    """:func:`row_parameters` of inputs already checked (finite float array, known kind)."""
    steps = _steps(points, kind, closed)
    steps = steps.reshape(-1, steps.shape[-1])
    total = steps.sum(axis=1)
    scale = max(total.max(), 1e-300)
    keep = total > 1e-13 * scale
    if not keep.all():
        if not keep.any():
            raise ValueError("points: every row has zero length, so no parameters can be computed")
        steps, total = steps[keep], total[keep]
    # the mean of the rows' cumulative fractions is the cumulative sum of their mean fractions
    # (both are linear): one cumulative sum of n values instead of one per row
    t = np.concatenate([[0.0], np.cumsum((steps / total[:, None]).mean(axis=0))])
    if closed:
        t = t[:-1]
    else:
        t[-1] = 1.0
    if np.any(np.diff(t) <= 0):
        raise ValueError("points: consecutive data points coincide in every row, so their parameters repeat")
    return t
