"""Resampling: redistribute the data points along the current surface (the report's open problem).

Relaxation moves points along normals; large shape changes (a contact line spreading outward)
stretch some rows and squeeze others, and then the spline between them - its normals, curvature
and contact angle - degrades, worst at the contact line. Resampling places the points again at
their target arc-length fractions along the iso-curves of the current surface (meridians, then
rows around the azimuth), and computes new parameters and knots for them. A pinned contact line
keeps its points exactly; the shape changes only by the interpolation error (the caller restores
the volume).

Targets: the polar grid's clustered meridian fractions (``grids.polar_angles``) and equal azimuth
steps; the square grid's equal steps in both directions.
"""
from __future__ import annotations

import numpy as np

from ..grids import polar_angles
from ..loft.parameters import row_parameters
from .model import Droplet

_FINE = 16  # samples per data interval for arc lengths


def target_fractions(droplet: Droplet) -> tuple[np.ndarray, np.ndarray]:
    """Intended arc-length fractions of the rows (along u) and columns (along v)."""
    m, n = droplet.shape
    if droplet.layout == "polar":
        s, _ = polar_angles(m, n, droplet.clustering)
        return s, np.arange(n) / n
    return np.linspace(0.0, 1.0, m), np.linspace(0.0, 1.0, n)


def _fractions(points: np.ndarray, closed: bool) -> np.ndarray:
    """Chord-length fractions of the points along axis -2 (rows of shape (..., k, 3))."""
    pts = np.concatenate([points, points[..., :1, :]], axis=-2) if closed else points
    steps = np.linalg.norm(np.diff(pts, axis=-2), axis=-1)
    cum = np.concatenate([np.zeros(steps.shape[:-1] + (1,)), np.cumsum(steps, axis=-1)], axis=-1)
    total = np.where(cum[..., -1:] > 0, cum[..., -1:], 1.0)
    frac = cum / total
    return frac[..., :-1] if closed else frac


def _deviation(frac: np.ndarray, target: np.ndarray, closed: bool) -> float:
    """Largest offset of a fraction from its target, in units of the smaller neighbouring target step."""
    gap = np.diff(np.concatenate([target, [1.0]]) if closed else target)
    if closed:
        local = np.minimum(gap, np.roll(gap, 1))
    else:
        local = np.concatenate([[gap[0]], np.minimum(gap[:-1], gap[1:]), [gap[-1]]])
    return float(np.max(np.abs(frac - target) / local))


def _azimuth(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    return np.arctan2(points[..., 1] - center[1], points[..., 0] - center[0])


def base_center(droplet: Droplet) -> np.ndarray:
    """Mean (x, y) of the contact-line points: the axis the polar grid's rows turn around."""
    return droplet.points[droplet.contact_mask][:, :2].mean(axis=0)


def _twist(droplet: Droplet) -> float:
    """How far each ring of a polar grid is turned against the contact line, in azimuth steps.

    Arc-length fractions along a ring do not see a ring turned as a whole, yet a turned ring next to
    the contact line shears the last row of patches and spoils the contact angle.
    """
    m, n = droplet.shape
    phi = _azimuth(droplet.points[1:, 0], base_center(droplet))
    turn = (phi - phi[-1] + np.pi) % (2 * np.pi) - np.pi
    return float(np.abs(turn).max() * n / (2 * np.pi))


def grid_quality(droplet: Droplet) -> float:
    """How far the data points sit from their target spacing (0 = on target; 1 = a whole spacing off)."""
    tu, tv = target_fractions(droplet)
    pts = droplet.points
    meridians = np.swapaxes(pts, 0, 1)  # (n, m, 3): along u
    polar = droplet.layout == "polar"
    rows = pts[1:] if polar else pts
    du = _deviation(_fractions(meridians, False), tu, False)
    dv = _deviation(_fractions(rows, polar), tv, polar)
    return max(du, dv, _twist(droplet) if polar else 0.0)


def _redistribute_along_u(droplet: Droplet, target: np.ndarray, keep_ends: bool) -> np.ndarray:
    """New points at target arc-length fractions along every u iso-curve through the data columns."""
    surface = droplet.surface
    m, n = droplet.shape
    u_params, v_params = droplet.params
    fine = np.linspace(surface.domain_u[0], surface.domain_u[1], _FINE * (m - 1) + 1)
    curves = np.swapaxes(surface.evaluate_grid(fine, v_params), 0, 1)  # (n, F, 3)
    frac = _fractions(curves, closed=False)  # (n, F)
    u_new = np.stack([np.interp(target, frac[j], fine) for j in range(n)], axis=1)  # (m, n)
    pts = surface.evaluate(u_new, np.broadcast_to(v_params, (m, n)))
    if keep_ends:
        pts[0], pts[-1] = droplet.points[0], droplet.points[-1]
    return pts


def _redistribute_along_v(droplet: Droplet, target: np.ndarray, rows: slice, closed: bool,
                          anchor: tuple | None = None) -> np.ndarray:
    """New points at target arc-length fractions along the v iso-curves of the given data rows.

    Fractions along a closed row are counted from the point at azimuth ``anchor = (angle, center)``
    around the vertical axis through ``center``, so that all rings start on the meridian of the
    first contact-line point and the grid is not twisted.
    """
    surface = droplet.surface
    n = droplet.shape[1]
    lo, hi = surface.domain_v
    fine = np.linspace(lo, hi, _FINE * n + 1)
    pts = np.array(droplet.points)
    ui = droplet.params[0][rows]
    curves = surface.evaluate_grid(ui, fine)  # (r, F, 3)
    frac = _fractions(curves, closed=False)  # (r, F)
    v_new = np.empty((len(ui), target.size))
    for k in range(len(ui)):
        offset = 0.0
        if closed:
            angle, center = anchor
            turn = (_azimuth(curves[k], center) - angle + np.pi) % (2 * np.pi) - np.pi
            crossing = np.flatnonzero((turn[:-1] <= 0) & (turn[1:] > 0) & (turn[1:] - turn[:-1] < np.pi))
            if crossing.size:
                c = crossing[0]
                w = -turn[c] / (turn[c + 1] - turn[c])
                offset = (1 - w) * frac[k, c] + w * frac[k, c + 1]
        v_new[k] = np.interp((target + offset) % 1.0 if closed else target, frac[k], fine)
    pts[rows] = surface.evaluate(np.broadcast_to(ui[:, None], v_new.shape), v_new)
    return pts


PARAMETER_TOLERANCE = 0.1  # keep the lofting while the new chord parameters move less than this
                           # fraction of the smallest parameter step


def resample(droplet: Droplet) -> Droplet:
    """Data points redistributed to their target spacing on the current surface.

    Contact-line points keep their positions when the line is pinned, and stay on the substrate
    when it is free. The redistributed points sit at their target arc-length fractions, which is
    what their chord-length parameters were computed from, so the lofting (parameters, knots,
    factorisations) is kept while the new points' own chord parameters stay within
    ``PARAMETER_TOLERANCE`` of it; otherwise they get new parameters and knots.
    """
    tu, tv = target_fractions(droplet)
    pinned = droplet.physics.pinned
    polar = droplet.layout == "polar"
    pts = _redistribute_along_u(droplet, tu, keep_ends=pinned or not polar)
    step1 = droplet.with_points(pts)
    m = droplet.shape[0]
    if polar:
        rows = slice(1, m - 1 if pinned else m)
        center = base_center(step1)
        anchor = (float(_azimuth(step1.points[-1, 0], center)), center)
        pts = _redistribute_along_v(step1, tv, rows, closed=True, anchor=anchor)
    else:
        pts = _redistribute_along_v(step1, tv, slice(1, m - 1), closed=False)
        if pinned:
            pts[:, 0], pts[:, -1] = step1.points[:, 0], step1.points[:, -1]
    if pinned:
        contact = droplet.contact_mask
        pts[contact] = droplet.points[contact]
    if parameters_still_fit(droplet, pts):
        return droplet.with_points(pts)
    return droplet.reparameterized(pts)


def parameters_still_fit(droplet: Droplet, points: np.ndarray) -> bool:
    """Whether the chord-length parameters of ``points`` are within tolerance of the droplet's."""
    polar = droplet.layout == "polar"
    tu = row_parameters(np.swapaxes(points, 0, 1), "chord")
    tv = row_parameters(points, "chord", closed=polar)
    u, v = droplet.params
    step = min(np.diff(u).min(), np.diff(v).min())
    return max(np.abs(tu - u).max(), np.abs(tv - v).max()) <= PARAMETER_TOLERANCE * step
