"""Spherical caps (the zero-gravity equilibria): closed forms used to build starting shapes.

A cap of base radius a, height h, sphere radius R and contact angle theta satisfies
h^3 + 3 a^2 h - 6 V / pi = 0, R = (a^2 + h^2) / (2 h), theta = 2 atan(h / a), and
V = pi R^3 (2 + cos theta)(1 - cos theta)^2 / 3. Angles are in radians here.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Cap:
    """A spherical cap on z = 0: lengths in the user's unit, angle in radians."""
    base_radius: float
    height: float
    sphere_radius: float
    contact_angle: float

    @property
    def volume(self) -> float:
        a, h = self.base_radius, self.height
        return np.pi * h * (3 * a * a + h * h) / 6.0

    def energy(self, young_angle: float) -> float:
        """A_lv - cos(theta_Y) A_sl without gravity (surface tension 1)."""
        return 2 * np.pi * self.sphere_radius * self.height - np.cos(young_angle) * np.pi * self.base_radius ** 2


def _positive(value: float, name: str) -> float:
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value}")
    return float(value)


def _angle(theta: float, name: str = "contact_angle") -> float:
    if not np.isfinite(theta) or not 0 < theta < np.pi:
        raise ValueError(f"{name} must lie strictly between 0 and 180 degrees, got {np.degrees(theta)} deg")
    return float(theta)


def cap_from_base_and_volume(base_radius: float, volume: float) -> Cap:
    """The cap of base radius a holding volume V: h is the positive root of h^3 + 3 a^2 h = 6 V / pi."""
    a = _positive(base_radius, "base_radius")
    V = _positive(volume, "volume")
    q = 3.0 * V / np.pi  # Cardano for h^3 + 3 a^2 h - 2 q = 0 (one real root)
    root = np.sqrt(q * q + a ** 6)
    h = np.cbrt(q + root) + np.cbrt(q - root)
    h -= (h ** 3 + 3 * a * a * h - 2 * q) / (3 * h * h + 3 * a * a)  # one Newton polish
    return _cap(a, h)


def cap_from_height_and_volume(height: float, volume: float) -> Cap:
    """The cap of height h holding volume V: a^2 = (6 V / (pi h) - h^2) / 3, which needs
    h < (6 V / pi)^(1/3) (the height of a cylinder-free cap of zero base: a sphere's limit)."""
    h = _positive(height, "height")
    V = _positive(volume, "volume")
    a2 = (6.0 * V / (np.pi * h) - h * h) / 3.0
    if not a2 > 0:
        raise ValueError(f"height must be below (6 V / pi)^(1/3) = {np.cbrt(6 * V / np.pi):.6g} for volume {V}, "
                         f"got {h}")
    return _cap(np.sqrt(a2), h)


def cap_from_volume_and_angle(volume: float, contact_angle: float) -> Cap:
    """The cap of volume V meeting the substrate at angle theta (radians)."""
    V = _positive(volume, "volume")
    theta = _angle(contact_angle)
    c = np.cos(theta)
    R = np.cbrt(3.0 * V / (np.pi * (2.0 + c) * (1.0 - c) ** 2))
    return Cap(R * np.sin(theta), R * (1.0 - c), R, theta)


def cap_from_base_and_angle(base_radius: float, contact_angle: float) -> Cap:
    a = _positive(base_radius, "base_radius")
    theta = _angle(contact_angle)
    return Cap(a, a * np.tan(theta / 2.0), a / np.sin(theta), theta)


def _cap(a: float, h: float) -> Cap:
    return Cap(a, h, (a * a + h * h) / (2.0 * h), 2.0 * np.arctan2(h, a))
