"""Starting shapes: spherical caps on a polar grid and the report's quartic dome over a square."""
from __future__ import annotations

import numpy as np

from ..grids import DEFAULT_CLUSTERING, polar_angles, quartic_dome_grid, spherical_cap_polar_grid
from ..nurbs.validation import check_degree
from .cap import Cap, cap_from_base_and_angle, cap_from_base_and_volume, cap_from_volume_and_angle
from .model import Droplet, Physics

SHAPES = ("cap", "dome")
GRID_RANGE = (6, 256)


def _grid_size(value, name: str) -> int:
    lo, hi = GRID_RANGE
    size = check_degree(value, name, minimum=lo)
    if size > hi:
        raise ValueError(f"{name} must be an integer in [{lo}, {hi}], got {size}")
    return size


def choose_cap(base_radius: float | None = None, volume: float | None = None,
               contact_angle_deg: float | None = None) -> Cap:
    """The cap fixed by any two of base radius, volume and contact angle (degrees).

    With one of them given the cap is the hemisphere (90 degrees) of that size; with none, the
    unit hemisphere. All three at once must agree (to 1e-9), else ValueError.
    """
    given = {k: v for k, v in (("base_radius", base_radius), ("volume", volume),
                               ("contact_angle", contact_angle_deg)) if v is not None}
    theta = None if contact_angle_deg is None else np.radians(contact_angle_deg)
    if len(given) <= 1 and theta is None:
        theta = np.pi / 2
    if volume is not None and base_radius is not None:
        cap = cap_from_base_and_volume(base_radius, volume)
        if theta is not None and abs(cap.contact_angle - theta) > 1e-9:
            raise ValueError("base_radius, volume and contact_angle disagree: give any two of them")
        return cap
    if volume is not None:
        return cap_from_volume_and_angle(volume, theta)
    return cap_from_base_and_angle(1.0 if base_radius is None else base_radius, theta)


def spherical_cap(grid: int = 32, degree: int = 3, base_radius: float | None = None,
                  volume: float | None = None, contact_angle: float | None = None,
                  contact_line: str = "pinned", young_angle: float | None = None, gravity: float = 0.0,
                  rows: int | None = None, columns: int | None = None,
                  clustering: float = DEFAULT_CLUSTERING) -> Droplet:
    """A spherical-cap droplet on a polar grid of ``rows`` x ``columns`` (default grid x grid).

    The cap is fixed by any two of base radius, volume, contact angle (degrees); see
    :func:`choose_cap`. The target volume is the cap's. ``young_angle`` (degrees) defaults to the
    cap's contact angle, so an unperturbed cap starts at equilibrium.
    """
    rows = _grid_size(rows if rows is not None else grid, "rows")
    columns = _grid_size(columns if columns is not None else grid, "columns")
    check_degree(degree, "degree")
    cap = choose_cap(base_radius, volume, contact_angle)
    s, phi = polar_angles(rows, columns, clustering)
    pts = spherical_cap_polar_grid(rows, columns, cap.sphere_radius, cap.contact_angle, s=s, phi=phi)
    theta_y = np.degrees(cap.contact_angle) if young_angle is None else young_angle
    physics = Physics(volume=cap.volume, contact_line=contact_line, young_angle=float(theta_y), gravity=gravity)
    return Droplet(pts, "polar", degree, physics, clustering=clustering)


def dome_volume(half_width: float, height: float) -> float:
    """Volume under z = h (1 - (x/a)^2)(1 - (y/a)^2) over [-a, a]^2: 16 a^2 h / 9."""
    return 16.0 * half_width ** 2 * height / 9.0


def quartic_dome(grid: int = 32, degree: int = 3, half_width: float = 1.0, height: float | None = None,
                 volume: float | None = None, contact_line: str = "pinned", young_angle: float = 90.0,
                 gravity: float = 0.0) -> Droplet:
    """The report's quartic dome over the square [-a, a]^2, on a grid x grid layout.

    Its height is ``height``, or set by ``volume`` (V = 16 a^2 h / 9), or a by default. The
    contact line (the square) is pinned for relaxation: a free line would keep the grid's corners
    as singular points, so the default solver refuses it.
    """
    size = _grid_size(grid, "grid")
    check_degree(degree, "degree")
    if not np.isfinite(half_width) or half_width <= 0:
        raise ValueError(f"half_width must be a finite number > 0, got {half_width}")
    if height is not None and volume is not None:
        raise ValueError("give the dome's height or its volume, not both")
    if volume is not None:
        if not np.isfinite(volume) or volume <= 0:
            raise ValueError(f"volume must be a finite number > 0, got {volume}")
        height = 9.0 * volume / (16.0 * half_width ** 2)
    height = half_width if height is None else height
    pts = quartic_dome_grid(size, size, half_width, height)
    physics = Physics(volume=dome_volume(half_width, height), contact_line=contact_line,
                      young_angle=young_angle, gravity=gravity)
    return Droplet(pts, "square", degree, physics)
