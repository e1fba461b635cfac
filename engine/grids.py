"""Grids of data points: the report's point-cloud storage P[i][j][k] and droplet grids.

The report stores a droplet as P[i][j][k]: i over the coordinates (x, y, z, w), j along u, k
along v, filled from parametric functions on a grid (its "Cloud_storage"). ``point_cloud``
builds exactly that array; ``as_points`` turns it into the (m, n, 3) grid plus weights that the
lofting functions take.

Droplet grids used throughout the engine:
- polar: row 0 is the apex (all its points coincide: a collapsed edge), row m - 1 the contact
  line on the substrate z = 0, columns equally spaced in azimuth (a periodic direction; the
  first column is not repeated). u runs from the apex to the contact line and v counter-clockwise,
  so Su x Sv points out of the liquid.
- square: the report's quartic dome over the square [-a, a]^2, with the contact line on the
  four edges of the grid.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .nurbs.validation import check_degree, check_positive, check_real, finite_array


def point_cloud(surface: Callable, u, v) -> np.ndarray:
    """The report's P[i][j][k] = f(u[j], v[k]): shape (4, len(u), len(v)), i over x, y, z, w.

    ``surface(U, V)`` takes broadcast parameter arrays and returns (..., 3) points or (..., 4)
    homogeneous-free (x, y, z, w) values; w defaults to 1.
    """
    if not callable(surface):
        raise ValueError(f"surface must be a callable surface(U, V), got {type(surface).__name__}")
    u = finite_array(u, "u", ndim=1)
    v = finite_array(v, "v", ndim=1)
    values = finite_array(surface(u[:, None], v[None, :]), "surface(u, v)", ndim=3, last=(3, 4))
    if values.shape[-1] == 3:
        values = np.concatenate([values, np.ones(values.shape[:-1] + (1,))], axis=-1)
    return np.moveaxis(values, -1, 0)


def separable_point_cloud(f: Callable, g: Callable, u, v) -> np.ndarray:
    """P[i][j][k] = f_i(u_j) g_i(v_k): the report's product form, f and g returning (..., 4)."""
    for fn, name in ((f, "f"), (g, "g")):
        if not callable(fn):
            raise ValueError(f"{name} must be a callable returning (..., 4) values, got {type(fn).__name__}")
    fu = finite_array(f(finite_array(u, "u", ndim=1)), "f(u)", ndim=2, last=4)
    gv = finite_array(g(finite_array(v, "v", ndim=1)), "g(v)", ndim=2, last=4)
    return np.einsum("ji,ki->ijk", fu, gv)


def as_points(cloud: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """P[i][j][k] -> (points (m, n, 3), weights (m, n) or None when every w is 1)."""
    cloud = finite_array(cloud, "cloud", ndim=3)
    if cloud.shape[0] not in (3, 4):
        raise ValueError(f"cloud must have 3 or 4 coordinates on its first axis (x, y, z[, w]), got {cloud.shape}")
    points = np.moveaxis(cloud[:3], 0, -1)
    if cloud.shape[0] == 3 or np.all(cloud[3] == 1.0):
        return points, None
    if np.any(cloud[3] <= 0):
        raise ValueError(f"cloud: the weights cloud[3] must be positive (got minimum {cloud[3].min()})")
    return points, cloud[3]


def _check_grid_size(rows: int, columns: int, minimum: int = 4) -> tuple[int, int]:
    rows = check_degree(rows, "rows", minimum=minimum)
    columns = check_degree(columns, "columns", minimum=minimum)
    return rows, columns


DEFAULT_CLUSTERING = 0.5


def polar_angles(rows: int, columns: int, clustering: float = DEFAULT_CLUSTERING) -> tuple[np.ndarray, np.ndarray]:
    """Meridian fractions s in [0, 1] (apex to contact line) and azimuths phi in [0, 2 pi) of a polar grid.

    Rows are spaced as s = t - c sin(2 pi t) / (2 pi) for t equally spaced: with clustering c the
    spacing is (1 - c) times the mean at both ends of the meridian and (1 + c) times it half-way.
    Both ends of a meridian are ends of an interpolating spline (the apex and the contact line),
    where its error is largest; the default c = 0.5 makes the curvature there as accurate as in the
    middle (a 33 x 32 cubic hemisphere: |H - 1| < 1.9e-3 everywhere against 2.5e-3 unclustered).
    """
    rows, columns = _check_grid_size(rows, columns)
    clustering = check_real(clustering, "clustering")
    if not 0.0 <= clustering < 1.0:
        raise ValueError(f"clustering must lie in [0, 1), got {clustering}")
    t = np.linspace(0.0, 1.0, rows)
    s = t - clustering * np.sin(2.0 * np.pi * t) / (2.0 * np.pi)
    s[0], s[-1] = 0.0, 1.0
    return s, 2.0 * np.pi * np.arange(columns) / columns


def hemisphere_polar_grid(rows: int, columns: int, radius: float = 1.0,
                          clustering: float = DEFAULT_CLUSTERING) -> np.ndarray:
    """Points (rows, columns, 3) on a hemisphere of ``radius`` centred at the origin, polar layout.

    Row i sits at polar angle (pi / 2) s_i (see :func:`polar_angles`): row 0 is the apex (0, 0, R),
    the last row the equator on z = 0; columns are equally spaced in azimuth.
    """
    radius = check_positive(radius, "radius")
    s, phi = polar_angles(rows, columns, clustering)
    return spherical_cap_polar_grid(rows, columns, radius, np.pi / 2, s=s, phi=phi)


def spherical_cap_polar_grid(rows: int, columns: int, sphere_radius: float, contact_angle: float,
                             s=None, phi=None) -> np.ndarray:
    """Points on the spherical cap of sphere radius R and contact angle theta (radians, 0 < theta < pi).

    The cap sits on z = 0, its centre line on the z axis; base radius R sin(theta), height
    R (1 - cos(theta)). Row i is at polar angle theta * s_i from the apex around the sphere centre
    (0, 0, -R cos(theta)) (s, phi from :func:`polar_angles` unless given), so the last row lies on
    the contact line; caps above 90 degrees overhang their base.
    """
    sphere_radius = check_positive(sphere_radius, "sphere_radius")
    contact_angle = check_real(contact_angle, "contact_angle")
    if not 0 < contact_angle < np.pi:
        raise ValueError(f"contact_angle must lie in (0, pi) radians, got {contact_angle}")
    if s is None or phi is None:
        s, phi = polar_angles(rows, columns)
    rows, columns = _check_grid_size(rows, columns)
    s = finite_array(s, "s", ndim=1)
    phi = finite_array(phi, "phi", ndim=1)
    if s.size != rows or s[0] != 0.0 or s[-1] != 1.0 or np.any(np.diff(s) <= 0):
        raise ValueError(f"s must hold rows = {rows} increasing meridian fractions from 0 to 1, got {s.size} values "
                         f"in [{s.min()}, {s.max()}]")
    if phi.size != columns:
        raise ValueError(f"phi must hold columns = {columns} azimuths, got {phi.size}")
    alpha = contact_angle * np.asarray(s)[:, None]
    R = sphere_radius
    pts = np.empty((alpha.shape[0], len(phi), 3))
    pts[..., 0] = R * np.sin(alpha) * np.cos(phi)
    pts[..., 1] = R * np.sin(alpha) * np.sin(phi)
    pts[..., 2] = R * (np.cos(alpha) - np.cos(contact_angle))
    pts[0] = (0.0, 0.0, R * (1.0 - np.cos(contact_angle)))  # exactly collapsed apex row
    pts[-1, :, 2] = 0.0  # exactly on the substrate
    return pts


def quartic_dome_grid(rows: int, columns: int, half_width: float = 1.0, height: float = 1.0) -> np.ndarray:
    """The report's dome: x, y, z quartic polynomials of (u, v) over the square [-a, a]^2.

    x = a u, y = a v, z = h (1 - u^2)(1 - v^2) for u, v in [-1, 1]: a dome of height h whose base is
    the square (its four edges, the contact line, lie on z = 0). u runs along x and v along y, so
    Su x Sv points up, out of the liquid.
    """
    rows, columns = _check_grid_size(rows, columns)
    half_width, height = check_positive(half_width, "half_width"), check_positive(height, "height")
    u = np.linspace(-1.0, 1.0, rows)[:, None]
    v = np.linspace(-1.0, 1.0, columns)[None, :]
    pts = np.empty((rows, columns, 3))
    pts[..., 0] = half_width * u
    pts[..., 1] = half_width * v
    pts[..., 2] = height * (1.0 - u * u) * (1.0 - v * v)
    return pts
