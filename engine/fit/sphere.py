"""The first guess: a geometric sphere fit of the drop's points, and the cap it cuts from z = 0.

Algebraic fit first (|x|^2 = 2 c . x + R^2 - |c|^2 is linear in c and R^2 - |c|^2), then
Gauss-Newton on the geometric residuals |x - c| - R. In the substrate frame the cap's contact angle
is arccos(-c_z / R): 90 degrees with the centre on the plane, above 90 with it above.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Sphere:
    centre: np.ndarray
    radius: float

    @property
    def contact_angle(self) -> float:
        """Radians, of the cap above z = 0 (substrate frame)."""
        return float(np.arccos(np.clip(-self.centre[2] / self.radius, -1.0, 1.0)))

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (positive outside)."""
        return np.linalg.norm(points - self.centre, axis=1) - self.radius


def fit_sphere(points: np.ndarray, weights: np.ndarray | None = None, iterations: int = 10) -> Sphere:
    w = np.ones(points.shape[0]) if weights is None else weights
    shift = np.average(points, axis=0, weights=w)
    x = points - shift
    A = np.column_stack([2 * x, np.ones(x.shape[0])])
    sw = np.sqrt(w)
    sol = np.linalg.lstsq(A * sw[:, None], np.sum(x * x, axis=1) * sw, rcond=None)[0]
    c, R = sol[:3], float(np.sqrt(max(sol[3] + sol[:3] @ sol[:3], 1e-300)))
    for _ in range(iterations):
        diff = x - c
        dist = np.linalg.norm(diff, axis=1)
        J = np.column_stack([-diff / dist[:, None], -np.ones_like(dist)])
        step = np.linalg.lstsq(J * sw[:, None], -(dist - R) * sw, rcond=None)[0]
        c, R = c + step[:3], R + float(step[3])
        if np.abs(step).max() < 1e-12 * R:
            break
    return Sphere(c + shift, abs(R))
