"""Perturbation operators: move data points along the surface normal, then re-loft (the report's step).

Interior points move along the unit normal of the current surface at their parameters. Points on
the contact line stay on the substrate: with a pinned line they do not move at all, with a free
line they move along the outward in-plane normal of the line. Every operator returns a new
Droplet on the same frozen parameters (the cheap re-loft), so continuity is kept as in the report.
"""
from __future__ import annotations

import numpy as np

from ..nurbs.validation import check_integer, finite_array
from .dofs import motion_directions
from .model import Droplet


def move_points(droplet: Droplet, amplitudes) -> Droplet:
    """Move every data point by amplitudes[i, j] (length units) along its motion direction.

    ``amplitudes`` has the grid's shape (m, n); entries of points that may not move (a pinned
    contact line) are ignored. The apex row of a polar grid moves as one point by its mean.
    """
    amp = finite_array(amplitudes, "amplitudes")
    if amp.shape != droplet.shape:
        raise ValueError(f"amplitudes must have the grid's shape {droplet.shape}, got {amp.shape}")
    directions, movable = motion_directions(droplet)
    amp = np.where(movable, amp, 0.0)
    if droplet.layout == "polar":
        apex_dir = directions[0].mean(axis=0)
        directions[0] = apex_dir / np.linalg.norm(apex_dir)
        amp[0] = amp[0].mean()
    return droplet.with_points(droplet.points + amp[..., None] * directions)


def move_selected(droplet: Droplet, indices, amplitudes) -> Droplet:
    """Move the points at ``indices`` (a sequence of (i, j) pairs) by ``amplitudes`` along their normals."""
    idx = np.asarray(indices, dtype=int).reshape(-1, 2)
    m, n = droplet.shape
    if idx.size and (idx[:, 0].min() < 0 or idx[:, 0].max() >= m or idx[:, 1].min() < 0 or idx[:, 1].max() >= n):
        raise ValueError(f"indices must be (i, j) pairs with 0 <= i < {m} and 0 <= j < {n}")
    amp = finite_array(amplitudes, "amplitudes")
    if amp.ndim > 1 or amp.size not in (1, len(idx)):
        raise ValueError(f"amplitudes must be one number or one per index ({len(idx)}), got shape {amp.shape}")
    amp = np.broadcast_to(amp.reshape(-1), (len(idx),))
    field = np.zeros(droplet.shape)
    np.add.at(field, (idx[:, 0], idx[:, 1]), amp)
    return move_points(droplet, field)


def _check_amplitude(amplitude: float, droplet: Droplet) -> float:
    size = float(np.ptp(droplet.points.reshape(-1, 3), axis=0).max())
    if not np.isfinite(amplitude) or abs(amplitude) > 0.5 * size:
        raise ValueError(f"amplitude must be a finite length with |amplitude| <= half the droplet size "
                         f"({0.5 * size:.3g}), got {amplitude}")
    return float(amplitude)


def random_perturbation(droplet: Droplet, amplitude: float, count: int | None = None, seed: int = 0) -> Droplet:
    """Move ``count`` random movable points (all of them by default) by uniform(-amp, amp) along the normal."""
    amplitude = _check_amplitude(amplitude, droplet)
    rng = np.random.default_rng(check_integer(seed, "seed", 0))
    _, movable = motion_directions(droplet)
    candidates = np.flatnonzero(movable.ravel())
    if count is None:
        chosen = candidates
    else:
        count = check_integer(count, "count", 1)
        chosen = rng.choice(candidates, size=min(count, candidates.size), replace=False)
    field = np.zeros(droplet.shape)
    field.ravel()[chosen] = rng.uniform(-amplitude, amplitude, size=chosen.size)
    return move_points(droplet, field)


def bump_perturbation(droplet: Droplet, amplitude: float, width: float, center=None) -> Droplet:
    """A smooth Gaussian bump amplitude * exp(-d^2 / (2 width^2)) along the normal.

    d is the distance of each data point from ``center`` (a 3-D point; default: the point of the
    surface half-way between apex and contact line at azimuth 0, or the centre of a square grid).
    """
    amplitude = _check_amplitude(amplitude, droplet)
    if not np.isfinite(width) or width <= 0:
        raise ValueError(f"width must be a finite length > 0, got {width}")
    if center is None:
        m, n = droplet.shape
        center = droplet.points[m // 2, 0] if droplet.layout == "polar" else droplet.points[m // 2, n // 2]
    c = finite_array(center, "center", ndim=1, last=3)
    d2 = np.sum((droplet.points - c) ** 2, axis=-1)
    return move_points(droplet, amplitude * np.exp(-0.5 * d2 / width ** 2))
