"""Which points are the drop: the largest connected cluster above the plane, then every point
nearer the drop's surface than the substrate.

Never clip at a height: the points closest to the contact line carry the angle. The cluster
(points higher than a few noise sigmas, connected within a few point spacings) only seeds the
first surface; afterwards a point belongs to the drop when its distance to the current surface is
below both its height |z| and ``band`` sigmas (the two-surface rule), so points down to the line
are kept wherever they lie, at any angle, and substrate points under an overhang are not.
"""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .errors import ScanError


def spacing(points: np.ndarray, samples: int = 2000, seed: int = 0) -> float:
    """Median nearest-neighbour distance (of a subsample)."""
    rng = np.random.default_rng(seed)
    tree = cKDTree(points)
    sel = points[rng.choice(points.shape[0], min(points.shape[0], samples), replace=False)]
    d, _ = tree.query(sel, 2)
    return float(np.median(d[:, 1]))


def largest_cluster(points: np.ndarray, z: np.ndarray, sigma: float, min_points: int = 50) -> np.ndarray:
    """Mask of the largest cluster of points with z > 4 sigma (substrate frame), linked within 3 spacings."""
    above = np.flatnonzero(z > 4.0 * sigma)
    if above.size < min_points:
        raise ScanError(f"no drop above the substrate: {above.size} points lie more than 4 noise sigmas "
                        f"above the plane; pass a scan of a drop (or the right --substrate)")
    pts = points[above]
    radius = 3.0 * spacing(pts)
    pairs = cKDTree(pts).query_pairs(radius, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(pts.shape[0],) * 2)
    _, labels = connected_components(graph, directed=False)
    counts = np.bincount(labels)
    mask = np.zeros(points.shape[0], dtype=bool)
    mask[above[labels == np.argmax(counts)]] = True
    if mask.sum() < min_points:
        raise ScanError(f"no drop above the substrate: its largest cluster has {int(mask.sum())} points; "
                        f"pass a denser scan of the drop")
    return mask


def two_surface(distance: np.ndarray, z: np.ndarray, sigma: float, band: float = 4.0) -> np.ndarray:
    """Drop points by the two-surface rule: |distance to the drop| < min(|z|, band sigma)."""
    d = np.abs(distance)
    return (d < band * sigma) & (d <= np.abs(z))
