"""Parameters (u, v) of the drop's points: spherical coordinates about the fitted sphere's centre.

v = azimuth / 2 pi, u = polar angle / alpha_c(azimuth) with alpha_c the polar angle of the contact
line in that direction, so the apex is u = 0 and the contact line u = 1 as in the engine's polar
layout. A height field z(x, y) would be double-valued above 90 degrees; polar angles about the
centre are not. alpha_c(phi) is a short Fourier series fitted to where the lowest points' rays
would meet the plane at their own distance from the centre (for a sphere exactly its cap angle).
"""
from __future__ import annotations

import numpy as np

from .sphere import Sphere

FOURIER_ORDER = 4


def spherical(points: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(distance r, polar angle alpha from +z, azimuth phi in [0, 2 pi)) of points about ``centre``."""
    d = points - centre
    r = np.linalg.norm(d, axis=1)
    alpha = np.arccos(np.clip(d[:, 2] / np.where(r > 0, r, 1.0), -1.0, 1.0))
    phi = np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi)
    return r, alpha, phi


def _fourier(phi: np.ndarray, order: int) -> np.ndarray:
    cols = [np.ones_like(phi)]
    for k in range(1, order + 1):
        cols += [np.cos(k * phi), np.sin(k * phi)]
    return np.column_stack(cols)


class ContactLine:
    """alpha_c(phi): polar angle of the contact line about a centre, as a Fourier series."""

    def __init__(self, coef: np.ndarray):
        self.coef = coef

    def __call__(self, phi) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        return (_fourier(phi.ravel(), (self.coef.size - 1) // 2) @ self.coef).reshape(phi.shape)

    @classmethod
    def constant(cls, alpha: float, order: int = FOURIER_ORDER) -> "ContactLine":
        coef = np.zeros(2 * order + 1)
        coef[0] = alpha
        return cls(coef)

    @classmethod
    def from_points(cls, points: np.ndarray, sphere: Sphere, order: int = FOURIER_ORDER) -> "ContactLine":
        """Fitted to the lowest fifth of the points (substrate frame): their rays meet z = 0 at
        alpha = arccos(-c_z / r). Falls back to the sphere's cap angle where points are few."""
        r, alpha, phi = spherical(points, sphere.centre)
        low = points[:, 2] <= np.quantile(points[:, 2], 0.2)
        hit = np.arccos(np.clip(-sphere.centre[2] / r[low], -1.0, 1.0))
        if low.sum() < 4 * (2 * order + 1):
            return cls.constant(sphere.contact_angle, order)
        F = _fourier(phi[low], order)
        keep = np.ones(hit.size, dtype=bool)
        for _ in range(3):  # trim gross outliers
            coef = np.linalg.lstsq(F[keep], hit[keep], rcond=None)[0]
            res = hit - F @ coef
            mad = 1.4826 * np.median(np.abs(res[keep])) + 1e-12
            keep = np.abs(res) < 4 * mad
        return cls(coef)


def initial_parameters(points: np.ndarray, sphere: Sphere, line: ContactLine) -> tuple[np.ndarray, np.ndarray]:
    """(u in [0, 1], v in [0, 1)) of each point."""
    _, alpha, phi = spherical(points, sphere.centre)
    return np.clip(alpha / line(phi), 0.0, 1.0), phi / (2 * np.pi)


def reference_grid(sphere: Sphere, line: ContactLine, s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Points (m, n, 3) on the sphere at u = s[i], v = v[j] (polar angle s alpha_c(2 pi v))."""
    phi = 2 * np.pi * v
    alpha = s[:, None] * line(phi)[None, :]
    R, c = sphere.radius, sphere.centre
    pts = np.empty(alpha.shape + (3,))
    pts[..., 0] = c[0] + R * np.sin(alpha) * np.cos(phi)
    pts[..., 1] = c[1] + R * np.sin(alpha) * np.sin(phi)
    pts[..., 2] = c[2] + R * np.cos(alpha)
    pts[0] = c + (0.0, 0.0, R)
    return pts


RADIAL_ORDERS = (6, 6)  # (highest power of w, highest azimuthal order) of the radial reference
RADIAL_FROM = 0.3  # the radial reference leaves out the top: w = alpha / mean(alpha_c) below this


def _radial_basis(w: np.ndarray, phi: np.ndarray, orders=RADIAL_ORDERS) -> np.ndarray:
    """(N, 28 for the default orders): columns w^(l + 2j) cos(l phi), w^(l + 2j) sin(l phi)
    (l + 2j <= K, l <= L), functions of the direction that are smooth at the apex (azimuthal order
    l vanishes like w^l there)."""
    K, L = orders
    cols = []
    for l in range(L + 1):
        for k in range(l, K + 1, 2):
            wk = w ** k
            cols.append(wk * np.cos(l * phi))
            if l:
                cols.append(wk * np.sin(l * phi))
    return np.column_stack(cols)


class RadialShape:
    """r(w, phi): the distance of the drop from the sphere's centre as a low-order smooth function
    of the direction (the polar angle alpha as w = alpha / mean(alpha_c), and the azimuth phi; 28
    coefficients), fitted by least squares to the drop's points with w > RADIAL_FROM. It holds
    ellipsoidal and gravity-flattened drops, which the sphere does not, and so makes a reference
    shape for the smoothing that does not pull such drops towards uniform angles.

    The polar angle is scaled by the line's MEAN angle, not by alpha_c(phi): with alpha / alpha_c(phi)
    the line's azimuthal modes leaked into the shape's and an ellipsoid's angle rang by 3 degrees
    along its line. The top is left out: a dimple there (0.08 deep) bent the whole low-order shape
    and moved a 60 degree cap's angle by -1.8 degrees; the reference matters where the angle is
    read, and near the top the data decide."""

    def __init__(self, sphere: Sphere, line: ContactLine, coef: np.ndarray, spread: float):
        self.sphere, self.line, self.coef = sphere, line, coef
        self.spread = spread  # robust scale (1.4826 MAD) of the fitted points' radial residuals

    @classmethod
    def fit(cls, points: np.ndarray, sphere: Sphere, line: ContactLine) -> "RadialShape":
        r, alpha, phi = spherical(points, sphere.centre)
        w = alpha / line.coef[0]
        low = w > RADIAL_FROM  # not the top: a dimple there would bend the whole low-order shape
        r, w, phi = r[low], w[low], phi[low]
        F = _radial_basis(w, phi)
        if r.size < 4 * F.shape[1]:  # too few points for the shape: never preferred to the sphere
            return cls(sphere, line, np.zeros(F.shape[1]), float("inf"))
        keep = np.ones(r.size, dtype=bool)
        for _ in range(3):  # trim gross outliers
            coef = np.linalg.lstsq(F[keep], r[keep], rcond=None)[0]
            res = r - F @ coef
            mad = 1.4826 * np.median(np.abs(res[keep])) + 1e-12
            keep = np.abs(res) < 4 * mad
        return cls(sphere, line, coef, float(mad))

    def grid(self, s: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Points (m, n, 3) at u = s[i], v = v[j]."""
        phi = 2 * np.pi * v
        uu, pp = np.meshgrid(s, phi, indexing="ij")
        alpha = s[:, None] * self.line(phi)[None, :]
        R = (_radial_basis((alpha / self.line.coef[0]).ravel(), pp.ravel()) @ self.coef).reshape(uu.shape)
        c = self.sphere.centre
        pts = np.empty(alpha.shape + (3,))
        pts[..., 0] = c[0] + R * np.sin(alpha) * np.cos(phi)
        pts[..., 1] = c[1] + R * np.sin(alpha) * np.sin(phi)
        pts[..., 2] = c[2] + R * np.cos(alpha)
        pts[0] = c + (0.0, 0.0, R[0].mean())
        return pts
