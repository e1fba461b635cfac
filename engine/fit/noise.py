"""Noise of a scan from local fits: sigma of the points about a quadric through their k neighbours.

For each of up to ``samples`` points the k nearest neighbours are put in their principal frame
(normal = smallest axis) and z = a + b x + c y + d x^2 + e x y + f y^2 fitted by least squares (a
local plane would mistake the drop's curvature for noise: at 5 000 points on a unit cap its sag
over a neighbourhood is ~0.002, the noise being measured). With Gaussian noise each residual sum
of squares is sigma^2 chi^2(k - 6); the median over the points, divided by chi^2's median, is
robust to outliers and to the few neighbourhoods that straddle an edge.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree
from scipy.stats import chi2

_K = 20


def local_noise(points: np.ndarray, k: int = _K, samples: int = 3000, seed: int = 0) -> float:
    """Robust noise sigma of ``points`` (M, 3) (M > k) along the local surface normal."""
    M = points.shape[0]
    k = min(k, M - 1)
    rng = np.random.default_rng(seed)
    centres = points[rng.choice(M, min(M, samples), replace=False)]
    _, idx = cKDTree(points).query(centres, k)
    nb = points[idx]  # (S, k, 3)
    nb = nb - nb.mean(axis=1, keepdims=True)
    _, vecs = np.linalg.eigh(np.einsum("ski,skj->sij", nb, nb))
    local = np.einsum("ski,sij->skj", nb, vecs)  # columns: normal (smallest) first
    x, y, z = local[..., 1], local[..., 2], local[..., 0]
    V = np.stack([np.ones_like(x), x, y, x * x, x * y, y * y], axis=-1)  # (S, k, 6)
    G = np.einsum("ski,skj->sij", V, V)
    scale = np.trace(G, axis1=1, axis2=2)[:, None, None]
    G = G + 1e-12 * scale * np.eye(6)
    coef = np.linalg.solve(G, np.einsum("ski,sk->si", V, z)[..., None])[..., 0]
    rss = np.sum((z - np.einsum("ski,si->sk", V, coef)) ** 2, axis=1)
    dof = k - 6
    return float(np.sqrt(np.median(rss) / chi2.median(dof)))
