"""The substrate plane: found robustly in the scan (RANSAC, then least squares on its inliers) or
given, and the rigid frame that puts it at z = 0 with +z pointing into the drop.

The plane is n . x + d = 0 with n a unit normal. RANSAC draws many triples of points at once (a
fixed seed, so a fit is reproducible), scores every candidate plane on a subsample by its number
of points within a threshold, and refines the best by least squares (the smallest principal axis
of its inliers), tightening the threshold to 3 robust sigmas (1.4826 MAD) of the residuals.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ScanError

_CANDIDATES = 256
_SCORE_POINTS = 4000
_MIN_SUBSTRATE_FRACTION = 0.05


@dataclass(frozen=True)
class Frame:
    """Rigid map between the scan frame and the substrate frame: x_sub = rotation @ (x - origin).

    In the substrate frame the plane is z = 0 and +z points into the drop; ``origin`` (3,) is a point
    of the plane (the foot of the drop's axis), ``rotation`` (3, 3) is proper (det +1).
    """
    rotation: np.ndarray
    origin: np.ndarray

    @property
    def normal(self) -> np.ndarray:
        """The substrate's unit normal in the scan frame, pointing into the drop."""
        return self.rotation[2].copy()

    def to_substrate(self, points) -> np.ndarray:
        return (np.asarray(points, dtype=float) - self.origin) @ self.rotation.T

    def to_scan(self, points) -> np.ndarray:
        return np.asarray(points, dtype=float) @ self.rotation + self.origin

    def to_dict(self) -> dict:
        return {"rotation": self.rotation.tolist(), "origin": self.origin.tolist()}


def frame_from_plane(normal: np.ndarray, origin: np.ndarray, x_axis: np.ndarray | None = None) -> Frame:
    """A frame whose z axis is ``normal`` and origin ``origin``; x along ``x_axis`` projected on the plane
    (any perpendicular if None or parallel to the normal)."""
    n = normal / np.linalg.norm(normal)
    if x_axis is not None:
        e1 = x_axis - np.dot(x_axis, n) * n
    if x_axis is None or np.linalg.norm(e1) < 1e-9:
        e1 = np.cross(n, np.eye(3)[np.argmin(np.abs(n))])
    e1 = e1 / np.linalg.norm(e1)
    return Frame(np.array([e1, np.cross(n, e1), n]), np.asarray(origin, dtype=float))


def parse_substrate(value) -> tuple[np.ndarray, float]:
    """(normal, d) from a user's (normal, d) pair or 4 numbers NX, NY, NZ, D: the plane n . x + d = 0."""
    try:
        if isinstance(value, str):
            nums = [float(t) for t in value.split(",")]
        elif len(value) == 2 and np.size(value[0]) == 3:
            nums = list(np.ravel(value[0]).astype(float)) + [float(value[1])]
        else:
            nums = [float(t) for t in value]
    except (TypeError, ValueError):
        nums = []
    if len(nums) != 4 or not np.all(np.isfinite(nums)) or np.linalg.norm(nums[:3]) == 0:
        raise ScanError(f"substrate must be 'auto' or four finite numbers NX,NY,NZ,D (the plane "
                        f"NX x + NY y + NZ z + D = 0, normal non-zero), got {value!r}")
    n = np.array(nums[:3])
    scale = np.linalg.norm(n)
    return n / scale, nums[3] / scale


def _plane_through(a, b, c):
    n = np.cross(b - a, c - a)
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    ok = norm[:, 0] > 0
    n = n / np.where(norm > 0, norm, 1.0)
    return n, -np.einsum("ij,ij->i", n, a), ok


def _refine(points: np.ndarray, inliers: np.ndarray) -> tuple[np.ndarray, float]:
    sel = points[inliers]
    centre = sel.mean(axis=0)
    _, _, vt = np.linalg.svd(sel - centre, full_matrices=False)
    n = vt[-1]
    return n, -float(n @ centre)


def ransac_plane(points: np.ndarray, seed: int = 0) -> tuple[np.ndarray, float, float, np.ndarray]:
    """The dominant plane of the scan: (unit normal, d, robust sigma of its residuals, inlier mask).

    The normal's sign is not yet oriented (see :func:`orient`). Raises ScanError when no plane holds
    at least 5 % of the points (a cloud of the drop alone): then the plane must be given.
    """
    rng = np.random.default_rng(seed)
    N = points.shape[0]
    size = float(np.linalg.norm(np.ptp(points, axis=0)))
    score_idx = rng.choice(N, min(N, _SCORE_POINTS), replace=False)
    sample = points[score_idx]
    tri = rng.integers(0, N, size=(_CANDIDATES, 3))
    n, d, ok = _plane_through(points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]])
    threshold = 0.01 * size
    dist = np.abs(sample @ n.T + d)  # (samples, candidates)
    counts = np.where(ok, (dist < threshold).sum(axis=0), -1)
    best = int(np.argmax(counts))
    normal, offset = n[best], float(d[best])
    inliers = np.abs(points @ normal + offset) < threshold
    sigma = threshold / 3.0
    for _ in range(5):
        if inliers.sum() < 3:
            break
        normal, offset = _refine(points, inliers)
        resid = points @ normal + offset
        mad = np.median(np.abs(resid[inliers] - np.median(resid[inliers])))
        sigma = min(sigma, max(1.4826 * float(mad), 1e-12 * size))  # the band only tightens
        inliers = np.abs(resid) < 3.0 * sigma
    if inliers.sum() < max(3, _MIN_SUBSTRATE_FRACTION * N):
        raise ScanError("no substrate plane found in the scan (fewer than 5 % of the points on one plane); "
                        "pass the plane as --substrate NX,NY,NZ,D (substrate=(normal, d) in Python)")
    return normal, offset, sigma, inliers


def orient(normal: np.ndarray, offset: float, points: np.ndarray, sigma: float) -> tuple[np.ndarray, float]:
    """The plane with its normal flipped, if needed, to point to the side holding the drop (the side
    with more points beyond 3 sigma)."""
    r = points @ normal + offset
    if np.count_nonzero(r < -3 * sigma) > np.count_nonzero(r > 3 * sigma):
        return -normal, -offset
    return normal, offset
