"""Where a resampling's new grid points came from on the old grid, to carry fields across it.

A resampling (``resample``) slides the data points along the surface: new point (i, j) lies where
the old grid had the fractional index (row ``rows[i, j]`` along the meridian, then column
``cols[i, j]`` around the ring of the meridian-redistributed grid). A field sampled per grid
point (the solver's quasi-Newton steps and gradient changes, one value per control point) is
carried to the new grid by linear interpolation at those indices, first along the columns, then
along the rows (cyclically on a closed grid): the quasi-Newton memory then describes the same
motions of the surface, not the same point numbers, which the sliding points would rotate.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PointShift:
    """rows, cols: (m, n) fractional old indices of the new points; ``closed``: cyclic columns."""

    rows: np.ndarray
    cols: np.ndarray
    closed: bool

    @classmethod
    def identity(cls, m: int, n: int, closed: bool) -> "PointShift":
        i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
        return cls(i, j, closed)

    def carry(self, field: np.ndarray) -> np.ndarray:
        """field (k, m, n) on the old grid -> (k, m, n) at the new points."""
        k, m, n = field.shape
        cols = np.arange(n)
        r = np.clip(self.rows, 0, m - 1)
        r0 = np.minimum(np.floor(r).astype(int), m - 2)
        fr = r - r0
        mid = (1 - fr) * field[:, r0, cols] + fr * field[:, r0 + 1, cols]  # (k, m, n): the meridian pass
        c = self.cols % n if self.closed else np.clip(self.cols, 0, n - 1)
        c0 = np.floor(c).astype(int) % n if self.closed else np.minimum(np.floor(c).astype(int), n - 2)
        c1 = (c0 + 1) % n if self.closed else c0 + 1
        fc = c - c0
        rows = np.arange(m)[:, None]
        return (1 - fc) * mid[:, rows, c0] + fc * mid[:, rows, c1]


def fractional_index(t: np.ndarray, params: np.ndarray, closed: bool) -> np.ndarray:
    """Fractional index of parameters t among the grid's parameters ``params`` (rising; a closed
    grid's period is 1 and its index counts cyclically)."""
    n = params.size
    if closed:
        return np.interp(t % 1.0, np.append(params, params[0] + 1.0), np.arange(n + 1.0)) % n
    return np.interp(t, params, np.arange(float(n)))


def greville(knots: np.ndarray, degree: int, count: int) -> np.ndarray:
    """Greville abscissae of the first ``count`` control points: where control point b sits along the
    curve's parameter, the mean of knots b+1 .. b+degree (The NURBS Book, Sec. 9.2.2 uses them as
    parameters for control-point-like data)."""
    c = np.cumsum(np.concatenate([[0.0], knots]))
    b = np.arange(count)
    return (c[b + 1 + degree] - c[b + 1]) / degree


def on_control_points(shift: PointShift, degree: int, knots: tuple[np.ndarray, np.ndarray],
                      params: tuple[np.ndarray, np.ndarray]) -> PointShift:
    """The data points' shift read at the control points' own places on the old grid.

    Control point (a, b) is not data point (a, b) (a periodic cubic's control point b sits near
    data column b - 1, and the clustered meridians' control rows between data rows): its index moves
    by the data points' index motion interpolated at its Greville abscissae, so that a mirror- or
    rotation-symmetric resampling carries control-point fields symmetrically.
    """
    m, n = shift.rows.shape
    qa = fractional_index(greville(knots[0], degree, m), params[0], closed=False)  # (m,) data-row index
    qb = fractional_index(greville(knots[1], degree, n), params[1], shift.closed)  # (n,) data-column index
    dv = shift.cols - np.arange(n)
    if shift.closed:
        dv = (dv + n / 2) % n - n / 2
    du = shift.rows - np.arange(m)[:, None]
    stay = PointShift.identity(m, n, shift.closed)
    moved = PointShift(du, dv, False)  # the index motions as two fields, read at (qa, qb)
    at = PointShift(np.broadcast_to(qa[:, None], (m, n)), np.broadcast_to(qb[None, :], (m, n)), shift.closed)
    d = at.carry(np.stack([moved.rows, moved.cols]))
    return PointShift(stay.rows + d[0], stay.cols + d[1], shift.closed)
