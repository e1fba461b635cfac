"""How the solver may move a droplet: one scalar per control point along a fixed direction.

Moving control points freely in 3-D lets them slide along the surface (the energy barely changes,
so nothing stops them): points bunch or thin, Jacobians degenerate, normals and curvature get
noisy, worst at the contact line - the failure the seed report describes. Here each control point
moves along one direction frozen at the last re-base: the surface normal for interior points, the
outward in-plane normal of the contact line for contact points of a free line (so they stay on
the substrate), nothing for a pinned line. The apex row of a polar grid is one point and one
unknown. Tangential redistribution is a separate, explicit operation (``resample``).

P = P_ref + reshape(M w): M is a sparse (3 nc, ndof) matrix, so gradients map back as M^T g.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..geometry.fundamental_forms import tangent_frame, unit
from .model import Droplet


def _outward_in_plane(tangent: np.ndarray) -> np.ndarray:
    """Outward horizontal normal (y', -x', 0) of a counter-clockwise contact line with tangent C'."""
    return unit(np.stack([tangent[..., 1], -tangent[..., 0], np.zeros(tangent.shape[:-1])], axis=-1))


def motion_directions(droplet: Droplet) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions (m, n, 3) for every control point and a mask of those that may move.

    Directions are taken at the data parameters, next to each control point's Greville abscissa.
    """
    surface = droplet.surface
    u, v = droplet.params
    directions = surface.normal_grid(u, v)
    movable = ~droplet.contact_mask
    if droplet.physics.pinned:
        return directions, movable
    if droplet.layout == "polar":
        line = surface.derivatives(np.full_like(v, u[-1]), v, 1)
        directions[-1] = _outward_in_plane(line[:, 0, 1])
    else:
        d = surface.derivatives_grid(u, v, 1)
        su, sv = d[..., 1, 0, :], d[..., 0, 1, :]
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
    normal = np.linalg.svd(r, full_matrices=False)[2][-1]
    P[1] -= np.outer(r @ normal, normal)
    return P


class NormalDofs:
    """The unknowns w of the solver and their map to control-point displacements.

    Each control point has one primitive unknown along ``directions`` (``index`` gives which; -1 for
    a fixed point). On a polar grid the apex row is one primitive unknown, and the first ring moves
    along the apex normal as a plane through the apex: its n primitive unknowns are the apex offset
    plus two tilts, so the apex keeps a tangent plane (no cone). ``T`` maps the solver's unknowns to
    the primitive ones; ``M`` = (primitive motion) T maps them to control-point displacements.
    """

    def __init__(self, droplet: Droplet):
        m, n = droplet.shape
        directions, movable = motion_directions(droplet)
        index = -np.ones((m, n), dtype=int)
        order = np.flatnonzero(movable.ravel())
        reduce = None
        if droplet.layout == "polar":
            apex_dir = unit(directions[0].mean(axis=0))
            directions[0] = directions[1] = apex_dir
            rest = order[order >= 2 * n]
            index[0] = 0
            index[1] = 1 + np.arange(n)
            index.ravel()[rest] = 1 + n + np.arange(rest.size)
            reduce = self._apex_plane(droplet.control_points, apex_dir, n, rest.size)
        else:
            index.ravel()[order] = np.arange(order.size)
        self.primitive_size = int(index.max()) + 1
        self.index = index
        self.directions = directions
        rows, cols, vals = [], [], []
        flat_index = index.ravel()
        live = np.flatnonzero(flat_index >= 0)
        for c in range(3):
            rows.append(3 * live + c)
            cols.append(flat_index[live])
            vals.append(directions.reshape(-1, 3)[live, c])
        primitive = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                  shape=(3 * m * n, self.primitive_size))
        self.T = sp.identity(self.primitive_size, format="csr") if reduce is None else reduce
        self.size = self.T.shape[1]
        self.M = (primitive @ self.T).tocsr()
        self.MT = self.M.T.tocsr()

    @staticmethod
    def _apex_plane(P: np.ndarray, normal: np.ndarray, n: int, others: int) -> sp.csr_matrix:
        """T for a polar grid: unknowns (apex offset, tilt 1, tilt 2, the others); primitive unknowns
        (apex, ring 1 x n, the others). Ring point l moves by offset + (e_k . r_l) tilt_k."""
        e1, e2 = tangent_frame(normal)
        r = P[1] - P[0, 0]
        ring = np.arange(1, n + 1)
        rows = np.concatenate([[0], ring, ring, ring, 1 + n + np.arange(others)])
        cols = np.concatenate([[0], np.zeros(n, int), np.ones(n, int), np.full(n, 2), 3 + np.arange(others)])
        vals = np.concatenate([[1.0], np.ones(n), r @ e1, r @ e2, np.ones(others)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(1 + n + others, 3 + others))
    def displacement(self, w: np.ndarray, shape: tuple) -> np.ndarray:
        """Control-point displacement (m, n, 3) for unknowns w."""
        return (self.M @ w).reshape(shape)

    def pull_back(self, grad: np.ndarray) -> np.ndarray:
        """Gradient with respect to w from a gradient with respect to the control points."""
        return self.MT @ np.ascontiguousarray(grad).ravel()
