"""Resampling: redistribute the data points along the current surface (the report's open problem).

Relaxation moves points along normals; large shape changes (a contact line spreading outward)
stretch some rows and squeeze others, and then the spline between them - its normals, curvature
and contact angle - degrades, worst at the contact line. Resampling places the points again at
their target arc-length fractions along the iso-curves of the current surface (meridians, then
rows around the azimuth; a direction already on target is skipped: a drop that spreads or
recedes evenly drifts along its meridians only), and computes new parameters and knots for them.
A pinned contact line keeps its points exactly; the shape changes only by the interpolation error
(the caller restores the volume).

Targets: the polar grid's clustered meridian fractions (``grids.polar_angles``) and equal azimuth
steps; the square grid's equal steps in both directions.

The iso-curves are curves with known control points (a v product of the net for the meridians, a
v solve of a data row for the rings), sampled with the lofting's cached basis matrices
(``lofting_bases``): no general surface evaluation, no loop over rows.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..grids import polar_angles
from ..loft.parameters import _row_parameters
from ..nurbs.basis import _ders_basis, _find_span
from .lofting_bases import lofting_bases
from .model import Droplet
from .resample_shift import PointShift, fractional_index, on_control_points


def _local_step(target: np.ndarray, closed: bool) -> np.ndarray:
    """The smaller of the target steps on either side of each fraction (a closed ring's last step
    returns to the first point), the unit of :func:`grid_quality`."""
    gap = np.diff(np.concatenate([target, [1.0]]) if closed else target)
    if closed:
        return np.minimum(gap, np.roll(gap, 1))
    return np.concatenate([[gap[0]], np.minimum(gap[:-1], gap[1:]), [gap[-1]]])


@lru_cache(maxsize=64)
def _targets(layout: str, m: int, n: int, clustering: float) -> tuple[np.ndarray, ...]:
    """Target fractions along u and v and their local steps (read-only: shared by every call)."""
    polar = layout == "polar"
    if polar:
        tu, _ = polar_angles(m, n, clustering)
        tv = np.arange(n) / n
    else:
        tu, tv = np.linspace(0.0, 1.0, m), np.linspace(0.0, 1.0, n)
    out = (tu, tv, _local_step(tu, False), _local_step(tv, polar))
    for a in out:
        a.setflags(write=False)
    return out


def target_fractions(droplet: Droplet) -> tuple[np.ndarray, np.ndarray]:
    """Intended arc-length fractions of the rows (along u) and columns (along v); read-only arrays."""
    return _targets(droplet.layout, *droplet.shape, droplet.clustering)[:2]


def _fractions(coords: np.ndarray, closed: bool) -> np.ndarray:
    """Chord-length fractions of points along the last axis, coordinates first: (3, ..., k) -> (..., k)."""
    pts = np.concatenate([coords, coords[..., :1]], axis=-1) if closed else coords
    d = pts[..., 1:] - pts[..., :-1]
    steps = np.sqrt(np.einsum("i...,i...->...", d, d))  # one pass, not three products and two sums
    cum = np.empty(pts.shape[1:])
    cum[..., 0] = 0.0
    np.cumsum(steps, axis=-1, out=cum[..., 1:])
    total = cum[..., -1:]
    cum /= np.where(total > 0, total, 1.0)
    return cum[..., :-1] if closed else cum


def _deviation(frac: np.ndarray, target: np.ndarray, local: np.ndarray) -> float:
    """Largest offset of a fraction from its target, in units of the smaller neighbouring target step."""
    return float(np.max(np.abs(frac - target) / local))


def _azimuth(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    return np.arctan2(points[..., 1] - center[1], points[..., 0] - center[0])


def base_center(droplet: Droplet) -> np.ndarray:
    """Mean (x, y) of the contact-line points: the axis the polar grid's rows turn around."""
    line = droplet.points[-1] if droplet.layout == "polar" else droplet.points[droplet.contact_mask]
    return line[:, :2].sum(axis=0) / len(line)


def ring_centers(points: np.ndarray) -> np.ndarray:
    """(x, y) centre of every ring of a polar grid (m, n, 3) -> (m, 2): the mean of its points.

    Azimuths of a ring are taken around its own centre: a ring near the apex of a drop that leans
    to one side does not go round the base centre at all.
    """
    return points[..., :2].sum(axis=-2) / points.shape[-2]


def _curve_centroids(coords: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) centroids, by arc length, of densely sampled closed curves (3, r, F) -> (r, 1) each."""
    mid = 0.5 * (coords[:2, :, 1:] + coords[:2, :, :-1])
    d = coords[..., 1:] - coords[..., :-1]
    w = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    total = np.maximum(w.sum(axis=-1, keepdims=True), 1e-300)
    return (mid[0] * w).sum(-1, keepdims=True) / total, (mid[1] * w).sum(-1, keepdims=True) / total


def _twist(droplet: Droplet) -> float:
    """How far each ring of a polar grid is turned against the contact line, in azimuth steps.

    Arc-length fractions along a ring do not see a ring turned as a whole, yet a turned ring next to
    the contact line shears the last row of patches and spoils the contact angle. Each ring's first
    point is measured around the ring's own centre (``ring_centers``).
    """
    m, n = droplet.shape
    centers = ring_centers(droplet.points[1:])
    first = droplet.points[1:, 0]
    phi = np.arctan2(first[:, 1] - centers[:, 1], first[:, 0] - centers[:, 0])
    turn = (phi - phi[-1] + np.pi) % (2 * np.pi) - np.pi
    return float(np.abs(turn).max() * n / (2 * np.pi))


def grid_quality(droplet: Droplet, above: float | None = None) -> float:
    """How far the data points sit from their target spacing (0 = on target; 1 = a whole spacing off).

    ``above``: a threshold the caller compares with; once the meridians' drift exceeds it, that
    drift is returned without measuring the rings."""
    drift = _drift_along_u(droplet)
    if above is not None and drift > above:
        return drift
    return max(drift, _drift_along_v(droplet))


def _drift_along_u(droplet: Droplet) -> float:
    """grid_quality along the u iso-curves (the meridians of a polar grid)."""
    tu, _, local_u, _ = _targets(droplet.layout, *droplet.shape, droplet.clustering)
    return _deviation(_fractions(droplet.points.transpose(2, 1, 0), False), tu, local_u)


def _drift_along_v(droplet: Droplet) -> float:
    """grid_quality along the v iso-curves (the rings of a polar grid, and their twist)."""
    _, tv, _, local_v = _targets(droplet.layout, *droplet.shape, droplet.clustering)
    coords = droplet.points.transpose(2, 0, 1)  # (3, m, n)
    if droplet.layout != "polar":
        return _deviation(_fractions(coords, False), tv, local_v)
    return max(_deviation(_fractions(coords[:, 1:], True), tv, local_v), _twist(droplet))


def _interp_rows(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """np.interp(x[c], xp[c], fp) for every row c at once: x (C, K), xp (C, F) rising from 0 to 1, fp (F,).

    The rows are shifted 2 apart so that one search in one sorted array finds every interval.
    """
    rows, count = xp.shape
    shift = 2.0 * np.arange(rows)[:, None]
    flat = np.searchsorted((xp + shift).ravel(), (x + shift).ravel(), side="right").reshape(x.shape)
    j = np.clip(flat - 1 - count * np.arange(rows)[:, None], 0, count - 2)
    x0, x1 = np.take_along_axis(xp, j, axis=1), np.take_along_axis(xp, j + 1, axis=1)
    width = x1 - x0
    slope = np.divide(fp[j + 1] - fp[j], width, out=np.zeros_like(width), where=width > 0)
    return slope * (x - x0) + fp[j]


def _on_curves(degree: int, knots: np.ndarray, fold: int | None, control: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points (K, C, 3) of C curves sharing one basis, curve c at the parameters t[:, c] (K, C).

    ``control`` (ncp, C, 3) holds curve c's control points in column c; ``fold`` is the number of
    distinct control points of a periodic basis (its wrapped ones repeat the first).
    """
    span = _find_span(degree, knots, knots.size - degree - 1, t.ravel())
    values = _ders_basis(degree, knots, span, t.ravel(), 0).reshape(t.shape + (degree + 1,))  # (K, C, p + 1)
    span = span.reshape(t.shape)
    index = span[..., None] - degree + np.arange(degree + 1)
    if fold is not None:
        index %= fold
    local = control[index, np.arange(t.shape[1])[None, :, None]]  # (K, C, p + 1, 3)
    return np.einsum("kcr,kcrx->kcx", values, local)


def _sampled(control: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """Curves whose control points are the columns of ``control`` (ncp, C, 3), sampled with
    ``basis`` (F, ncp): coordinates first, (3, C, F), so that the arc lengths run along contiguous rows."""
    ncp, C, _ = control.shape
    return (control.reshape(ncp, -1).T @ basis.T).reshape(C, 3, -1).transpose(1, 0, 2)


def _redistribute_along_u(droplet: Droplet, target: np.ndarray, keep_ends: bool) -> tuple[np.ndarray, np.ndarray]:
    """New points at target arc-length fractions along every u iso-curve through the data columns.

    The iso-curve of column j has the control points sum_b P[:, b] N_b(v_j) (one v product for all
    columns); its fine samples come from the lofting's cached basis.
    """
    bases = lofting_bases(droplet.lofter)
    fine, basis = bases.fine_u
    columns = np.matmul(bases.data[1][0], droplet.control_points)  # (nu, n, 3)
    frac = _fractions(_sampled(columns, basis), closed=False)  # (n, F)
    u_new = _interp_rows(np.broadcast_to(target, (frac.shape[0], target.size)), frac, fine)  # (n, m)
    pts = _on_curves(droplet.degree, droplet.lofter.knots_u, None, columns, u_new.T)  # (m, n, 3)
    rows = fractional_index(u_new.T, droplet.params[0], closed=False)  # (m, n)
    if keep_ends:
        pts[0], pts[-1] = droplet.points[0], droplet.points[-1]
        rows[0], rows[-1] = 0.0, droplet.shape[0] - 1.0
    return pts, rows


def _redistribute_along_v(droplet: Droplet, target: np.ndarray, rows: slice, closed: bool,
                          anchor: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """New points at target arc-length fractions along the v iso-curves of the given data rows.

    The iso-curve through data row i is the interpolant of that row alone (the surface's u basis
    at u_i interpolates its data), so its control points take one v solve and no u work.
    Fractions along a closed row are counted from the point at azimuth ``anchor`` around the
    vertical axis through the row's own centre (``ring_centers``), the azimuth of the first
    contact-line point around the base: all rings start on one meridian, the grid is not twisted.
    Also returns where the new points were in the old columns (fractional column indices, (m, n)).
    """
    lofter = droplet.lofter
    fine, basis = lofting_bases(lofter).fine_v
    pts = np.array(droplet.points)
    curves = lofter.collocation_v.solve(np.swapaxes(pts[rows], 0, 1))  # (nv, r, 3)
    coords = _sampled(curves, basis)  # (3, r, F)
    frac = _fractions(coords, closed=False)  # (r, F)
    offset = np.zeros((frac.shape[0], 1))
    if closed:
        cx, cy = _curve_centroids(coords)  # (r, 1) each
        phi = np.arctan2(coords[1] - cy, coords[0] - cx)
        turn = (phi - anchor + np.pi) % (2 * np.pi) - np.pi
        before, after = turn[:, :-1], turn[:, 1:]
        crossing = (before <= 0) & (after > 0) & (after - before < np.pi)  # first one per row
        found = crossing.any(axis=1)
        c = crossing.argmax(axis=1)[:, None]
        t0, t1 = np.take_along_axis(before, c, 1), np.take_along_axis(after, c, 1)
        w = np.divide(-t0, t1 - t0, out=np.zeros_like(t0), where=found[:, None])
        at = (1 - w) * np.take_along_axis(frac, c, 1) + w * np.take_along_axis(frac, c + 1, 1)
        offset = np.where(found[:, None], at, 0.0)
    wanted = (target + offset) % 1.0 if closed else np.broadcast_to(target, (frac.shape[0], target.size))
    v_new = _interp_rows(wanted, frac, fine)  # (r, n)
    fold = droplet.shape[1] if lofter.periodic_v else None
    pts[rows] = np.swapaxes(_on_curves(droplet.degree, lofter.knots_v, fold, curves, v_new.T), 0, 1)
    cols = PointShift.identity(*droplet.shape, closed).cols
    cols[rows] = fractional_index(v_new, droplet.params[1], closed)
    return pts, cols


ON_TARGET = 0.01  # a direction whose points are all this close to their targets (in spacings) is left as it
                  # is (at 0.03, a converged grid's tolerance, the skipped drift piles up over many resamples)
PARAMETER_TOLERANCE = 0.1  # keep the lofting while the new chord parameters move less than this
                           # fraction of the smallest parameter step


def resample(droplet: Droplet, shift: bool = False) -> Droplet | tuple[Droplet, PointShift]:
    """Data points redistributed to their target spacing on the current surface.

    Contact-line points keep their positions when the line is pinned, and stay on the substrate
    when it is free. The redistributed points sit at their target arc-length fractions, which is
    what their chord-length parameters were computed from, so the lofting (parameters, knots,
    factorisations) is kept while the new points' own chord parameters stay within
    ``PARAMETER_TOLERANCE`` of it; otherwise they get new parameters and knots. With ``shift``,
    also returns where the new control points came from on the old grid (``PointShift``).
    """
    tu, tv = target_fractions(droplet)
    pinned = droplet.physics.pinned
    polar = droplet.layout == "polar"
    moved = PointShift.identity(*droplet.shape, polar)
    rows, cols = moved.rows, moved.cols
    if _drift_along_u(droplet) <= ON_TARGET:
        step1 = droplet  # the meridians are on target already
    else:
        pts1, rows = _redistribute_along_u(droplet, tu, keep_ends=pinned or not polar)
        step1 = droplet._moved(pts1)
    m = droplet.shape[0]
    if _drift_along_v(step1) <= ON_TARGET:
        pts = np.array(step1.points)  # the rings are on target (an axisymmetric motion moves along u)
    elif polar:
        anchor = float(_azimuth(step1.points[-1, 0], base_center(step1)))
        pts, cols = _redistribute_along_v(step1, tv, slice(1, m - 1 if pinned else m), closed=True, anchor=anchor)
    else:
        pts, cols = _redistribute_along_v(step1, tv, slice(1, m - 1), closed=False)
        if pinned:
            pts[:, 0], pts[:, -1] = step1.points[:, 0], step1.points[:, -1]
            cols[:, 0], cols[:, -1] = 0.0, droplet.shape[1] - 1.0
    if pinned:
        contact = droplet.contact_mask
        pts[contact] = droplet.points[contact]
    kept = parameters_still_fit(droplet, pts)
    out = droplet._moved(pts) if kept else droplet.reparameterized(pts)
    if not shift:
        return out
    if not kept:
        return out, None
    lofter = droplet.lofter
    return out, on_control_points(PointShift(rows, cols, polar), droplet.degree, (lofter.knots_u, lofter.knots_v),
                                  droplet.params)


def parameters_still_fit(droplet: Droplet, points: np.ndarray) -> bool:
    """Whether the chord-length parameters of ``points`` are within tolerance of the droplet's."""
    polar = droplet.layout == "polar"
    tu = _row_parameters(np.swapaxes(points, 0, 1), "chord", False)  # the engine's own finite points
    tv = _row_parameters(points, "chord", polar)
    u, v = droplet.params
    step = min(np.diff(u).min(), np.diff(v).min())
    return max(np.abs(tu - u).max(), np.abs(tv - v).max()) <= PARAMETER_TOLERANCE * step
