"""The volume as an exact cubic along a direction of control points, for exact volume restoration.

V = integral z (x_u y_v - x_v y_u) du dv is a cubic form of the control points, and the volume
rule of ``EnergyModel`` integrates it exactly, so along X + t D (D fixed: the restoring direction)

    V(t) = c0 + c1 t + c2 t^2 + c3 t^3,  J(t) = j0 + j1 t + j2 t^2,  z(t) = z0 + t dz.

The parts of D alone (dz, j2, c3) are computed once per direction; each X then costs its five
nodal components (one product per direction) and a few passes over them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .nodal import QuadratureGrid

VOLUME_COMPONENTS = ("z", "xu", "yu", "xv", "yv")


class VolumeCubic:
    """Coefficients of V(X + t D) in t for a fixed direction D (nu, nv, 3) and any X.

    ``grid`` must be a volume rule with ``VOLUME_COMPONENTS`` (exact for the cubic).
    """

    def __init__(self, grid: QuadratureGrid, D: np.ndarray):
        if grid.components != VOLUME_COMPONENTS:
            raise ValueError(f"grid: needs the components {VOLUME_COMPONENTS}, has {grid.components}")
        self.grid = grid
        self.direction_values = grid.values(D)
        bz, bxu, byu, bxv, byv = self.direction_values
        self._b = (bxu, byu, bxv, byv)
        self.Wbz = grid.W * bz
        j2 = bxu * byv - bxv * byu
        self.Wj2 = grid.W * j2
        self.c3 = float(np.vdot(self.Wbz, j2))

    def coefficients(self, X: np.ndarray, values: np.ndarray | None = None) -> np.ndarray:
        """c0..c3 for control points X (nu, nv, 3) (or their nodal ``values``), summed by blocks."""
        values = self.grid.values(X) if values is None else values
        c = np.zeros(4)
        W = self.grid.W
        for blk in self.grid.blocks:
            z0, xu, yu, xv, yv = values[:, blk]
            bxu, byu, bxv, byv = (b[blk] for b in self._b)
            j0 = xu * yv
            j0 -= xv * yu
            j1 = xu * byv
            j1 += bxu * yv
            j1 -= xv * byu
            j1 -= bxv * yu
            Wz0 = W[blk] * z0
            Wbz = self.Wbz[blk]
            c[0] += np.vdot(Wz0, j0)
            c[1] += np.vdot(Wz0, j1) + np.vdot(Wbz, j0)
            c[2] += np.vdot(z0, self.Wj2[blk]) + np.vdot(Wbz, j1)
        c[3] = self.c3
        return c

    def offset(self, X: np.ndarray, target: float) -> float:
        """t with V(X + t D) = target, the root nearest to 0 (NaN if the cubic has no real root)."""
        return solve_cubic_nearest(self.coefficients(X), target)

    def restore(self, X: np.ndarray, target: float, values: np.ndarray | None = None) -> "Restored":
        """The point X + t D of volume ``target``, t the root nearest to 0 (NaN if none).

        ``values``: X's nodal values on the grid if the caller has them (not modified).
        """
        values = self.grid.values(X) if values is None else values
        c = self.coefficients(X, values)
        t = solve_cubic_nearest(c, target)
        volume = ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
        return Restored(t, float(volume), values, self.direction_values)


@dataclass
class Restored:
    """A point X + t D on the volume's level set, with its volume-rule values kept unformed.

    ``volume`` is the cubic's value at t (the volume of X + t D to rounding); the nodal values of
    X + t D are ``base + t * direction``, formed block by block only where they are needed.
    """
    t: float
    volume: float
    base: np.ndarray
    direction: np.ndarray

    def block(self, blk: slice, scratch: np.ndarray) -> np.ndarray:
        """The values of X + t D on one row block, formed in ``scratch`` (k, >= rows, Qu)."""
        out = scratch[:, :blk.stop - blk.start]
        np.multiply(self.direction[:, blk], self.t, out=out)
        out += self.base[:, blk]
        return out


def solve_cubic_nearest(coeffs: np.ndarray, target: float) -> float:
    """The real root t of c0 + c1 t + c2 t^2 + c3 t^3 = target closest to 0 (NaN if none).

    The wanted root is a small offset, so Newton's method from t = 0 finds a root at once; the
    quadratic left after dividing it out (stable formula) tells whether another real root lies
    nearer to 0. Only when Newton fails do the eigenvalues of the companion matrix decide: a
    line-search trial costs microseconds.
    """
    c = [float(x) for x in coeffs]
    c[0] -= target
    scale = max(abs(x) for x in c)
    if scale == 0:
        return 0.0
    c = [x / scale for x in c]
    while len(c) > 1 and abs(c[-1]) < 1e-14:
        c.pop()
    if len(c) == 1:
        return float("nan")
    t, converged = _newton(c, 0.0, 60)
    if not converged:
        return _nearest_by_eigenvalues(c)
    quotient = _divide_out(c, t)  # c(x) = (x - t) quotient(x), up to rounding
    candidates = [t] + [_newton(c, r, 8)[0] for r in _small_real_roots(quotient)]
    return float(min((x for x in candidates if math.isfinite(x)), key=abs))


def _newton(c: list[float], t: float, steps: int) -> tuple[float, bool]:
    """Newton's method on c0 + c1 t + ... from t; (root, converged)."""
    for _ in range(steps):
        f = df = 0.0
        for ck in reversed(c):  # Horner for the value and the derivative
            df = df * t + f
            f = f * t + ck
        if df == 0 or not math.isfinite(f):
            return t, f == 0
        step = f / df
        t -= step
        if abs(step) <= 4e-16 * max(1.0, abs(t)):
            return t, True
    return t, False


def _divide_out(c: list[float], root: float) -> list[float]:
    """Coefficients (ascending) of c(x) / (x - root), synthetic division from the top."""
    out = [0.0] * (len(c) - 1)
    carry = 0.0
    for k in range(len(c) - 1, 0, -1):
        carry = carry * root + c[k]
        out[k - 1] = carry
    return out


def _small_real_roots(c: list[float]) -> list[float]:
    """Real roots of a polynomial of degree <= 2 (ascending coefficients)."""
    while len(c) > 1 and c[-1] == 0:
        c = c[:-1]
    if len(c) <= 1:
        return []
    if len(c) == 2:
        return [-c[0] / c[1]]
    a, b, d = c[2], c[1], c[0]
    disc = b * b - 4 * a * d
    if disc < 0:
        return []
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))  # no cancellation
    return [q / a] + ([d / q] if q != 0 else [])


def _nearest_by_eigenvalues(c: list[float]) -> float:
    roots = np.roots(c[::-1])
    real = roots[np.abs(roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(roots.real))].real
    if real.size == 0:
        return float("nan")
    return float(_newton(c, float(real[np.argmin(np.abs(real))]), 8)[0])
