"""How the solver may move a droplet: one scalar per control point along a fixed direction.

Moving control points freely in 3-D lets them slide along the surface (the energy barely changes,
so nothing stops them): points bunch or thin, Jacobians degenerate, normals and curvature get
noisy, worst at the contact line - the failure the seed report describes. Here each control point
moves along one direction frozen at the last re-base: the surface normal for interior points, the
outward in-plane normal of the contact line for contact points of a free line (so they stay on
the substrate), nothing for a pinned line. The apex row of a polar grid is one point and one
unknown. Tangential redistribution is a separate, explicit operation (``resample``).

P = P_ref + reshape(M w), and gradients map back as M^T g; M is applied as a gather of w and its
transpose as a bincount, over a pattern cached per grid structure. Directions come from basis
matrices cached per lofting (``lofting_bases``): a re-base costs a few small dense products.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..geometry.fundamental_forms import cross, normalize, tangent_frame, unit
from ..nurbs.validation import check_choice
from .lofting_bases import lofting_bases, tensor
from .model import Droplet


def _outward_in_plane(tangent: np.ndarray) -> np.ndarray:
    """Outward horizontal normal (y', -x', 0) of a counter-clockwise contact line with tangent C'."""
    out = np.zeros(tangent.shape)
    out[..., 0], out[..., 1] = tangent[..., 1], -tangent[..., 0]
    return unit(out)


def _apex_normal(droplet: Droplet, net: np.ndarray) -> np.ndarray:
    """Unit normal at the collapsed apex of a polar grid from its net relative to the apex (nu, nv, 3).

    There Sv vanishes, and the normal along the direction of azimuth v is the limit Su x Suv; the
    apex gets the mean of those limits over APEX_AZIMUTHS directions, the normal NurbsSurface gives
    a collapsed edge's point (exact where the apex has a tangent plane).
    """
    bases = lofting_bases(droplet.lofter)
    Bu, _ = bases.at_control
    row = (Bu[1, 0] @ net.reshape(net.shape[0], -1)).reshape(-1, 3)  # (nv, 3): d/du of the net at u = 0
    su, suv = (bases.apex_v @ row).transpose(0, 2, 1)  # (3, APEX_AZIMUTHS) each
    mean = normalize(cross(su, suv)).sum(axis=1)
    return mean / np.sqrt(mean @ mean)


def motion_directions(droplet: Droplet, at: str = "data") -> tuple[np.ndarray, np.ndarray]:
    """Unit directions (m, n, 3) for every point and a mask of those that may move.

    ``at="data"``: for the data points, at their parameters (what the perturbations move).
    ``at="control"``: for the control points, at their Greville abscissae
    (``LoftingBases.control_sites``), where the surface moves most when the point moves (the
    solver's unknowns). The two differ along a periodic direction: its control column j sits
    (p - 1) // 2 azimuth steps before data column j, so data directions given to control points
    are turned - at degree 5 on 8 azimuths by a quarter turn, and a free contact line then only
    slides along itself and cannot spread or recede.

    The tangents are products of the cached basis matrices with the control net relative to its
    first point (derivatives do not see the shift, and next to a collapsed apex they are then
    exact multiples of the distance from it, as in NurbsSurface).
    """
    check_choice(at, "at", ("data", "control"))
    bases = lofting_bases(droplet.lofter)
    Bu, Bv = bases.at_control if at == "control" else bases.data
    P = droplet.control_points
    net = P - P[0, 0]
    su, sv = tensor(Bu[1], net, Bv[0]), tensor(Bu[0], net, Bv[1])  # (3, m, n)
    directions = np.moveaxis(normalize(cross(su, sv)), 0, -1).copy()
    su, sv = np.moveaxis(su, 0, -1), np.moveaxis(sv, 0, -1)
    polar = droplet.layout == "polar"
    if polar:
        directions[0] = _apex_normal(droplet, net)
    movable = ~droplet.contact_mask
    if droplet.physics.pinned:
        return directions, movable
    if polar:
        directions[-1] = _outward_in_plane(sv[-1])
    else:
        edge = np.zeros_like(directions)
        edge[:, 0] += _outward_in_plane(su[:, 0])      # v = 0, traversed along +u
        edge[-1, :] += _outward_in_plane(sv[-1, :])    # u = 1, along +v
        edge[:, -1] += _outward_in_plane(-su[:, -1])   # v = 1, along -u
        edge[0, :] += _outward_in_plane(-sv[0, :])     # u = 0, along -v
        mask = droplet.contact_mask
        directions[mask] = unit(edge[mask])
    return directions, np.ones(droplet.shape, dtype=bool)


def flatten_apex_ring(P: np.ndarray) -> np.ndarray:
    """Control points with the first ring of a polar grid moved into one plane through the apex.

    The surface's tangents at a collapsed apex are combinations of (P[1, l] - P[0]): only if those
    lie in one plane has the apex a tangent plane; otherwise it is the tip of a cone, where the
    mean curvature grows like 1 / distance. The plane is the least-squares one through the apex.
    """
    P = np.array(P)
    r = P[1] - P[0, 0]
    normal = np.linalg.eigh(r.T @ r)[1][:, 0]  # least variance: the smallest eigenvalue's vector
    P[1] -= np.outer(r @ normal, normal)
    return P


def folded_order(n: int) -> np.ndarray:
    """Azimuths 0, n - 1, 1, n - 2, ...: neighbours on a closed ring of n stay within 2 k + 1 places
    of each other for offsets up to k, so numbering a periodic row this way keeps matrices banded."""
    return np.stack([np.arange(n), np.arange(n)[::-1]], axis=1).ravel()[:n]


@dataclass(frozen=True)
class _Pattern:
    """The structure of the unknowns of one kind of grid (shape, layout, pinned or free), shared.

    ``unknowns`` (m, n, 3): the solver unknowns each control point moves with (-1: none); slot 0
    has weight 1, slots 1 and 2 (the apex ring's tilts) get their weights per re-base. ``own``
    (m n,): slot 0's unknown of each control point, ``size`` where it has none (the index of a
    zero appended to w, and of a discarded bin of the pull-back).
    """
    unknowns: np.ndarray
    size: int
    own: np.ndarray


@lru_cache(maxsize=32)
def _pattern(m: int, n: int, polar: bool, pinned: bool) -> _Pattern:
    """Unknowns, numbered so that the metric is banded: on a polar grid the apex offset and the two
    tilts of the first ring, then the other rows one by one, each ring in ``folded_order``; on a
    square grid the movable points row by row."""
    unknowns = -np.ones((m, n, 3), dtype=int)
    movable = np.ones((m, n), dtype=bool)
    if pinned:
        movable[-1] = False
        if not polar:
            movable[0] = movable[:, 0] = movable[:, -1] = False
    if polar:
        unknowns[:2, :, 0] = 0
        unknowns[1, :, 1], unknowns[1, :, 2] = 1, 2
        rest = movable[2:, folded_order(n)]
        number = np.full(rest.shape, -1)
        number[rest] = 3 + np.arange(rest.sum())
        unknowns[2:, folded_order(n), 0] = number
    else:
        unknowns[movable, 0] = np.arange(movable.sum())
    size = int(unknowns.max()) + 1
    own = unknowns[..., 0].ravel()
    own = np.where(own >= 0, own, size)
    pattern = _Pattern(unknowns, size, own)
    for a in (unknowns, own):
        a.setflags(write=False)  # shared by every NormalDofs of this structure
    return pattern


def unknown_numbers(m: int, n: int, polar: bool, pinned: bool) -> np.ndarray:
    """The unknowns (m, n, 3) each control point of such a grid moves with (-1: none); read-only."""
    return _pattern(m, n, polar, pinned).unknowns


class NormalDofs:
    """The unknowns w of the solver and their map to control-point displacements.

    Control point (i, j) moves along ``directions[i, j]`` by sum_k weights[i, j, k] w[unknowns[i, j, k]]
    (``unknowns`` -1 for none). On a polar grid the apex row is one unknown, and the first ring
    moves along the apex normal as a plane through the apex: its points move by the apex offset
    plus two tilts weighted by their position in the plane, so the apex keeps a tangent plane (no
    cone). Every other movable point has one unknown of its own. The map is a gather (and its
    transpose a bincount) over the shared pattern: no matrix is built per re-base.
    """

    def __init__(self, droplet: Droplet):
        m, n = droplet.shape
        polar = droplet.layout == "polar"
        self._pattern = pattern = _pattern(m, n, polar, droplet.physics.pinned)
        directions, _ = motion_directions(droplet, at="control")
        weights = np.zeros((m, n, 3))
        weights[..., 0] = 1.0
        self._tilts = None
        if polar:
            apex_dir = unit(directions[0].sum(axis=0))
            directions[0] = directions[1] = apex_dir
            P = droplet.control_points
            r = P[1] - P[0, 0]
            e1, e2 = tangent_frame(apex_dir)
            weights[1, :, 1], weights[1, :, 2] = r @ e1, r @ e2
            self._tilts = np.ascontiguousarray(weights[1, :, 1:].T)  # (2, n): the first ring's tilt weights
        self.directions, self.weights, self.unknowns = directions, weights, pattern.unknowns
        self.size = pattern.size

    def displacement(self, w: np.ndarray, shape: tuple) -> np.ndarray:
        """Control-point displacement (m, n, 3) for unknowns w."""
        amount = np.append(w, 0.0)[self._pattern.own].reshape(shape[:2])
        if self._tilts is not None:
            amount[1] += w[1:3] @ self._tilts
        return (self.directions * amount[..., None]).reshape(shape)

    def pull_back(self, grad: np.ndarray) -> np.ndarray:
        """Gradient with respect to w from a gradient with respect to the control points."""
        along = np.einsum("ijk,ijk->ij", grad.reshape(self.directions.shape), self.directions)
        out = np.bincount(self._pattern.own, along.ravel(), self.size + 1)[:-1]
        if self._tilts is not None:
            out[1:3] += self._tilts @ along[1]
        return out
