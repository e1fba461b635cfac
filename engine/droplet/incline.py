"""A drop on an inclined plate in numbers: angles along the line, downhill and uphill, size on the plate.

Contact angles here are against the plate's tangent plane, from the world normal of the liquid
(``wetting.tangent_plane_angles``): 90 degrees for a hemisphere on any plate.

Lengths on an inclined plane: a plan step d along the uphill direction e is d / cos(alpha) on the
plate, one across it (along the axis a) is itself; ``width`` is the extent of the contact line
across the slope, ``length`` along it, both on the plate. ``downhill_angle_deg`` is the contact
angle at the line's lowest point (most downhill), ``uphill_angle_deg`` at its highest.
"""
from __future__ import annotations

import math

import numpy as np

from .model import Droplet
from .plate_rotation import uphill
from .wetting import tangent_plane_angles

LINE_SAMPLES = 256


def contact_angles_deg(C: np.ndarray, su: np.ndarray, sv: np.ndarray, topography) -> np.ndarray:
    """Contact angles (degrees) at contact-line points C (q, 3) with frame tangents su, sv (q, 3):
    against +z on the flat plane (topography None), else against the substrate's tangent plane
    (``wetting.tangent_plane_angles``)."""
    if topography is None:
        n = np.cross(su, sv)
        return np.degrees(np.arctan2(np.hypot(n[:, 0], n[:, 1]), n[:, 2]))
    return np.degrees(tangent_plane_angles(C, su, sv, topography))


def line_angles(droplet: Droplet, count: int = LINE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Plan points (count, 2) along the contact line of a polar grid and the contact angle there
    (degrees, against the substrate's tangent plane)."""
    s = droplet.surface
    v = np.linspace(*s.domain_v, count + 1)[:-1]
    u = np.full_like(v, s.domain_u[1])
    D = s.derivatives(u, v, 1)
    sub = droplet.physics.substrate
    theta = contact_angles_deg(D[:, 0, 0], D[:, 1, 0], D[:, 0, 1], None if sub is None else sub.topography)
    return D[:, 0, 0, :2], theta


def plate_coordinates(xy: np.ndarray, plane) -> np.ndarray:
    """Plan points (..., 2) as coordinates on the plate (..., 2): up the slope from the turning axis
    (plan distance along the uphill direction / cos(tilt)), and across it (along the axis)."""
    e = uphill(plane)[:2]
    a = np.array([-e[1], e[0]])
    return np.stack([xy @ e / math.cos(math.radians(plane.tilt_deg)), xy @ a], axis=-1)


def _uphill_segments(droplet: Droplet, plane, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The line in ``count`` segments: plan points (count, 2) and angles (count,) at their starts
    (``line_angles``), and each segment's (nu . e_up) ds on the plate (count,): its step across
    the slope, signed so that it is positive where the outward normal nu points uphill."""
    xy, theta = line_angles(droplet, count)
    t = plate_coordinates(xy, plane)  # (up the slope, across)
    turn = np.sign(np.sum(t[:, 0] * np.roll(t[:, 1], -1) - np.roll(t[:, 0], -1) * t[:, 1]))  # +1: counter-clockwise
    return xy, theta, turn * (np.roll(t[:, 1], -1) - t[:, 1])


def line_force(droplet: Droplet, plane, count: int = 4 * LINE_SAMPLES) -> float:
    """The contact line's pull up the slope, closed integral of cos(theta) (nu . e_up) ds on the plate
    (nu the line's outward normal in the plate, e_up the uphill direction; units gamma L): what holds
    a pinned drop against its weight down the slope, G V sin(tilt) (Newton's law along the slope).
    Trapezoidal on ``count`` samples of the line (``line_angles``)."""
    _, theta, up = _uphill_segments(droplet, plane, count)
    c = np.cos(np.radians(theta))
    return float(np.sum(0.5 * (c + np.roll(c, -1)) * up))


def retention_capacity(droplet: Droplet, plane, count: int = 4 * LINE_SAMPLES) -> float:
    """The largest pull up the slope the contact line could give with its angles within the
    hysteresis limits: ``line_force`` with theta = theta_R wherever the line's outward normal
    points uphill and theta_A where it points downhill (the limits read at the segments' middles).
    For uniform limits it is w (cos theta_R - cos theta_A), w the width across the slope: a drop
    with G V sin(tilt) above it has no pinned equilibrium on this line (Furmidge's relation with
    k = 1 is an upper bound)."""
    xy, _, up = _uphill_segments(droplet, plane, count)
    sub = droplet.physics.substrate
    mid = 0.5 * (xy + np.roll(xy, -1, axis=0))
    limit = np.where(up > 0, sub.receding_angle(mid[:, 0], mid[:, 1]), sub.advancing_angle(mid[:, 0], mid[:, 1]))
    return float(np.sum(np.cos(np.radians(limit)) * up))


def incline_summary(droplet: Droplet, plane) -> dict:
    """Numbers of a drop on the inclined ``plane`` (see the module): downhill/uphill angles, the extremes
    along the line, width across and length along the slope, and the base centre's position along
    the slope on the plate (``slope_position``, positive uphill, from the axis through the origin)."""
    xy, theta = line_angles(droplet)
    e = uphill(plane)[:2]
    cos_t = math.cos(math.radians(plane.tilt_deg))
    along, across = plate_coordinates(xy, plane).T
    low, high = int(np.argmin(along)), int(np.argmax(along))
    closed = np.vstack([xy, xy[:1]])
    d = np.diff(closed, axis=0)
    mid = 0.5 * (closed[1:] + closed[:-1])
    area = 0.5 * float(np.sum(mid[:, 0] * d[:, 1] - mid[:, 1] * d[:, 0]))  # plan area (midpoint rule)
    centre = np.array([np.sum(mid[:, 0] ** 2 * d[:, 1]) / 2, -np.sum(mid[:, 1] ** 2 * d[:, 0]) / 2]) / area
    return {"tilt_deg": float(plane.tilt_deg), "downhill_angle_deg": float(theta[low]),
            "uphill_angle_deg": float(theta[high]), "line_angle_min_deg": float(theta.min()),
            "line_angle_max_deg": float(theta.max()), "width": float(np.ptp(across)),
            "length": float(np.ptp(along)), "slope_position": float(centre @ e / cos_t),
            "plate_base_area": area / cos_t}
