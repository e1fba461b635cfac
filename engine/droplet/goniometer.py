"""Apparent contact angles as a goniometer reads them: a circle fitted to the drop's side profile.

On a patterned or rough substrate the local angle along the contact line varies from point to
point (pinned on edges, Gibbs), and what an experiment reports is the apparent angle seen from the
side: a circle fitted to the profile's upper part, extended down to the substrate's mean plane
z = 0. The fit is Kasa's algebraic least squares (linear in the circle's centre (a, b) and
c = rho^2 - a^2 - b^2): exact for points on a circle, no iteration. Angles in degrees, measured
through the liquid (the circle's centre at height b: cos(theta) = -b / rho).
"""
from __future__ import annotations

import numpy as np

from .model import Droplet


def circle_fit_angle(r: np.ndarray, z: np.ndarray) -> float:
    """Angle (degrees, through the liquid) at z = 0 of the circle fitted to profile points (r, z):
    r the distance from the drop's axis (one side), z the height; at least three points."""
    r, z = np.asarray(r, dtype=float), np.asarray(z, dtype=float)
    M = np.column_stack([r, z, np.ones_like(r)])
    a2, b2, c2 = np.linalg.lstsq(M, r * r + z * z, rcond=None)[0]
    a, b = a2 / 2, b2 / 2
    rho = np.sqrt(c2 + a * a + b * b)
    return float(np.degrees(np.arccos(np.clip(-b / rho, -1.0, 1.0))))


def side_view_angles(droplet: Droplet, center, meridians: int = 8, above: float = 0.2,
                     samples: int = 801) -> np.ndarray:
    """Circle-fit angles (degrees, (meridians,)) of a drop on the flat substrate z = 0 (polar grid),
    one per meridian evenly spread in azimuth: each meridian's points above ``above`` times the
    apex height, on its side of the apex, as distances from the vertical axis through ``center``
    (x, y; e.g. the base centroid) in the plane through that axis and the meridian's foot."""
    if droplet.layout != "polar":
        raise ValueError("side_view_angles: only a polar grid (shape 'cap') has meridians")
    s = droplet.surface
    (u0, u1), (v0, v1) = s.domain_u, s.domain_v
    u = np.linspace(u0, u1, samples)
    c = np.asarray(center, dtype=float)[:2]
    out = np.empty(meridians)
    for k in range(meridians):     # a handful of fits, each vectorised over its profile
        P = s.evaluate(u, np.full_like(u, v0 + (v1 - v0) * k / meridians))
        foot = P[-1, :2] - c
        r = (P[:, :2] - c) @ (foot / np.linalg.norm(foot))
        z = P[:, 2]
        keep = (z > above * z.max()) & (u > u[np.argmax(z)])
        out[k] = circle_fit_angle(r[keep], z[keep])
    return out
