"""Normals and curvature of a parametric surface from its partial derivatives.

Inputs are derivative tables ``d`` of shape (..., K + 1, L + 1, 3) with ``d[..., k, l]`` =
d^(k+l) S / du^k dv^l (K, L >= 2 for curvature). Sign convention: the normal is Su x Sv
normalised; the mean curvature is H = -(E N - 2 F M + G L) / (2 (E G - F^2)), so a sphere whose
normal points outward has H = +1/R (the droplet convention: H > 0 for a convex liquid surface,
Laplace pressure 2H). Principal curvatures k1 >= k2, k = H +- sqrt(H^2 - K).
"""
from __future__ import annotations

import math

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SurfaceCurvature:
    """Curvatures at a set of surface points; every attribute has the shape of the query.

    gaussian: K = k1 k2 (1/length^2); mean: H = (k1 + k2) / 2 (1/length), > 0 on a sphere with
    outward normal; k1 >= k2: principal curvatures (1/length).
    """
    gaussian: np.ndarray
    mean: np.ndarray
    k1: np.ndarray
    k2: np.ndarray

    @classmethod
    def from_mean_gaussian(cls, mean: np.ndarray, gaussian: np.ndarray) -> "SurfaceCurvature":
        with np.errstate(invalid="ignore"):  # NaN stays NaN (a degenerate point), without a warning
            root = np.asarray(mean * mean - gaussian)  # then in place: fewer passes, no more memory
            np.sqrt(np.maximum(root, 0.0, out=root), out=root)
            return cls(gaussian=gaussian, mean=mean, k1=mean + root, k2=np.subtract(mean, root, out=root)[()])


@dataclass(frozen=True)
class SurfaceGeometry:
    """Points (..., 3), unit normals (..., 3) and curvatures of a set of surface points, computed
    from one evaluation of the derivatives (what a solver needs at its nodes every iteration)."""
    points: np.ndarray
    normals: np.ndarray
    curvature: SurfaceCurvature


def _array(values, name: str) -> np.ndarray:
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of real numbers: {exc}") from None


def _table(d, order: int, name: str = "d") -> np.ndarray:
    """A derivative table (..., K + 1, L + 1, 3) holding at least the entries up to ``order``."""
    d = _array(d, name)
    if d.ndim < 3 or d.shape[-1] != 3 or d.shape[-3] < order + 1 or d.shape[-2] < order + 1:
        raise ValueError(f"{name} must be a derivative table of shape (..., K + 1, L + 1, 3) with "
                         f"K, L >= {order}, got shape {d.shape}")
    return d


def _vectors(values, name: str) -> np.ndarray:
    arr = _array(values, name)
    if arr.ndim < 1 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have 3 coordinates on its last axis, got shape {arr.shape}")
    return arr


def unit(vectors: np.ndarray) -> np.ndarray:
    """Normalise along the last axis; zero vectors stay zero instead of becoming NaN."""
    vectors = _array(vectors, "vectors")
    norm = np.sqrt(np.einsum("...i,...i->...", vectors, vectors))[..., None]
    return np.divide(vectors, norm, out=np.zeros_like(vectors), where=norm > 0)


def cross_last(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b along the last axis (..., 3): np.cross's result at a fifth of its cost on the small
    arrays of a solver step (a contact line, one apex normal)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    out[..., 0] = ay * bz - az * by
    out[..., 1] = az * bx - ax * bz
    out[..., 2] = ax * by - ay * bx
    return out


def raw_normal(d: np.ndarray) -> np.ndarray:
    """Su x Sv (not normalised): its length is the area element |Su x Sv|."""
    d = _table(d, 1)
    return np.cross(d[..., 1, 0, :], d[..., 0, 1, :])


def curvature_from_derivatives(d: np.ndarray, normal: np.ndarray) -> SurfaceCurvature:
    """Gaussian, mean and principal curvatures from first and second fundamental forms."""
    d = _table(d, 2)
    normal = _vectors(normal, "normal")
    first = [np.moveaxis(d[..., k, l, :], -1, 0) for k, l in ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))]
    return curvature_from_forms(*first, np.moveaxis(normal, -1, 0))


def _dot(a: np.ndarray, b: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Dot products of coordinate-first arrays (3, ...): one einsum, as fast on strided views as on
    contiguous ones (three products and two sums take twice as long, and three temporaries)."""
    return np.einsum("i...,i...->...", a, b, out=out)


def cross(a: np.ndarray, b: np.ndarray, out: np.ndarray | None = None, empty=np.empty) -> np.ndarray:
    """a x b of coordinate-first arrays (3, ...), written into ``out`` (not overlapping a or b) if
    given. ``empty`` allocates the temporaries (np.empty, or a workspace's that reuses memory)."""
    out = empty(np.broadcast_shapes(a.shape, b.shape)) if out is None else out
    term = empty(out.shape[1:])
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        row = out[i, ...]  # an array even for a single vector (out[i] would be a scalar)
        np.multiply(a[j], b[k], out=row)
        row -= np.multiply(a[k], b[j], out=term)
    return out


def normalize(n: np.ndarray, empty=np.empty) -> np.ndarray:
    """Normalise coordinate-first vectors (3, ...) in place and return them; zero vectors stay zero."""
    norm = np.sqrt(_dot(n, n, out=empty(n.shape[1:])))
    if norm.size and norm.min() > 0:  # the usual case: no masked division (NaN goes the masked way)
        return np.divide(n, norm, out=n)
    positive = norm > 0
    np.divide(n, norm, out=n, where=positive)
    np.copyto(n, 0.0, where=~positive)
    return n


def curvature_from_forms(su, sv, suu, suv, svv, normal) -> SurfaceCurvature:
    """Curvatures from the derivatives and unit normal given coordinates FIRST, each of shape (3, ...).

    The per-coordinate layout of the tensor-grid evaluation (engine.nurbs.evaluation): every
    product is written out per coordinate, on contiguous rows.
    """
    named = {"su": su, "sv": sv, "suu": suu, "suv": suv, "svv": svv, "normal": normal}
    for name, value in named.items():
        if getattr(value, "ndim", 0) < 1 or value.shape[0] != 3:
            raise ValueError(f"{name} must be an array of shape (3, ...) (coordinates first), got "
                             f"{getattr(value, 'shape', type(value).__name__)}")
    return SurfaceCurvature.from_mean_gaussian(*mean_gaussian_from_forms(su, sv, suu, suv, svv, normal))


def mean_gaussian_from_forms(su, sv, suu, suv, svv, normal, out=None,
                             empty=np.empty) -> tuple[np.ndarray, np.ndarray]:
    """H and K only (the kernel of :func:`curvature_from_forms`, inputs not checked), written into
    ``out`` = (mean, gaussian) if given; ``empty`` allocates the temporaries. One pass per dot
    product and per arithmetic step, into existing arrays: on a tensor grid's blocks the cost is
    memory traffic, not arithmetic."""
    shape = np.broadcast_shapes(*(a.shape[1:] for a in (su, sv, suu, suv, svv, normal)))
    E, F, G, L, M, N, det, term = (empty(shape) for _ in range(8))
    for form, (a, b) in zip((E, F, G, L, M, N), ((su, su), (su, sv), (sv, sv), (suu, normal), (suv, normal),
                                                  (svv, normal))):
        _dot(a, b, out=form)
    mean, gaussian = (np.empty(shape), np.empty(shape)) if out is None else out
    with np.errstate(divide="ignore", invalid="ignore"):
        np.multiply(E, G, out=det)
        det -= np.multiply(F, F, out=term)                # E G - F^2
        np.multiply(L, N, out=gaussian)
        gaussian -= np.multiply(M, M, out=term)
        gaussian /= det                                   # (L N - M^2) / det
        np.multiply(E, N, out=mean)
        np.multiply(F, M, out=term)
        term *= 2.0
        mean -= term
        mean += np.multiply(G, L, out=term)
        mean /= det
        mean *= -0.5                                      # -(E N - 2 F M + G L) / (2 det)
    return mean, gaussian


def tangent_frame(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors spanning the plane perpendicular to each unit normal."""
    if np.ndim(normal) == 1:  # one normal (a polar apex, every solver re-base): plain floats
        x, y, z = (float(c) for c in normal)
        e1 = (0.0, z, -y) if abs(x) < 0.9 else (-z, 0.0, x)  # n x (1, 0, 0) or n x (0, 1, 0)
        norm = math.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2)
        e1 = np.array(e1) / norm if norm > 0 else np.zeros(3)
        return e1, np.array([y * e1[2] - z * e1[1], z * e1[0] - x * e1[2], x * e1[1] - y * e1[0]])
    helper = np.where(np.abs(normal[..., :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    e1 = unit(cross_last(normal, helper))
    return e1, cross_last(normal, e1)


def curvature_from_normal_sections(normal: np.ndarray, tangents: np.ndarray,
                                   second: np.ndarray) -> SurfaceCurvature:
    """Curvature at a point where the parameterisation degenerates, from curves through it.

    At a collapsed edge (the apex of a polar grid) the fundamental forms are singular, but each
    iso-curve through the point is regular: its normal curvature kappa_s = C''.n / |C'|^2 in
    direction C' samples Euler's formula kappa(phi) = a cos^2 + 2 b cos sin + c sin^2. A least-
    squares fit of (a, b, c) over the sampled directions gives the second fundamental form in an
    orthonormal tangent frame, hence H = -(a + c) / 2 and K = a c - b^2 (same sign convention).

    normal: (..., 3) unit normals; tangents, second: (..., S, 3) first and second derivatives of
    S >= 3 curves through each point, in distinct directions.
    """
    normal = _vectors(normal, "normal")
    tangents, second = _vectors(tangents, "tangents"), _vectors(second, "second")
    if tangents.ndim < 2 or tangents.shape[-2] < 3 or second.shape != tangents.shape:
        raise ValueError(f"tangents and second must have the same shape (..., S, 3) with S >= 3 curves, got "
                         f"{tangents.shape} and {second.shape}")
    n = normal[..., None, :]
    t = tangents - np.einsum("...si,...si->...s", tangents, n)[..., None] * n
    e1, e2 = tangent_frame(normal)
    phi = np.arctan2(np.einsum("...si,...i->...s", t, e2), np.einsum("...si,...i->...s", t, e1))
    kappa = np.einsum("...si,...si->...s", second, n) / np.einsum("...si,...si->...s", t, t)
    c, s = np.cos(phi), np.sin(phi)
    design = np.stack([c * c, 2.0 * c * s, s * s], axis=-1)
    normal_matrix = np.einsum("...sa,...sb->...ab", design, design)
    rhs = np.einsum("...sa,...s->...a", design, kappa)
    a, b, cc = np.moveaxis(np.linalg.solve(normal_matrix, rhs[..., None])[..., 0], -1, 0)
    return SurfaceCurvature.from_mean_gaussian(-(a + cc) / 2.0, a * cc - b * b)
