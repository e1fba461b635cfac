"""Synthetic scans of drops with known geometry (for tests, benchmarks and documentation).

Points are sampled uniformly by area (a sphere's area is uniform in height, Archimedes), then
moved by isotropic Gaussian noise; substrate points fill an annulus around the base at the same
density. Lengths are in units of the base radius a.
"""
from __future__ import annotations

import numpy as np


def spherical_cap_scan(theta_deg: float, n_drop: int = 4000, sigma: float = 0.002, base_radius: float = 1.0,
                       substrate_out: float = 1.6, outliers: float = 0.0, seed: int = 0) -> np.ndarray:
    """(N, 3) points of a cap of contact angle ``theta_deg`` on z = 0 plus substrate points out to
    ``substrate_out`` base radii (outside the base, or the overhang's shadow above 90 degrees);
    ``outliers`` a fraction of points moved off the surface by 5 to 30 % of a."""
    rng = np.random.default_rng(seed)
    th = np.radians(theta_deg)
    R = base_radius / np.sin(th)
    h = rng.uniform(R * np.cos(th), R, n_drop)
    phi = rng.uniform(0, 2 * np.pi, n_drop)
    rho = np.sqrt(np.maximum(R * R - h * h, 0.0))
    drop = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), h - R * np.cos(th)])
    inner = base_radius if theta_deg <= 90 else R
    sub = annulus(rng, inner, substrate_out * max(base_radius, inner), n_drop / (2 * np.pi * R * R * (1 - np.cos(th))))
    pts = np.vstack([drop, sub])
    return perturb(rng, pts, sigma * base_radius, outliers, base_radius)


def annulus(rng, r0: float, r1: float, density: float) -> np.ndarray:
    """Points uniform by area in r0 <= r <= r1 on z = 0, ``density`` per unit area."""
    count = int(density * np.pi * (r1 * r1 - r0 * r0))
    r = np.sqrt(rng.uniform(r0 * r0, r1 * r1, count))
    phi = rng.uniform(0, 2 * np.pi, count)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), np.zeros(count)])


def perturb(rng, pts: np.ndarray, sigma: float, outliers: float, scale: float) -> np.ndarray:
    """Isotropic Gaussian noise, then a fraction ``outliers`` of the points thrown 5 to 30 % of
    ``scale`` in random directions."""
    pts = pts + rng.normal(0.0, sigma, pts.shape)
    k = int(round(outliers * pts.shape[0]))
    if k:
        i = rng.choice(pts.shape[0], k, replace=False)
        d = rng.normal(size=(k, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        pts[i] += d * rng.uniform(0.05, 0.3, (k, 1)) * scale
    return pts
