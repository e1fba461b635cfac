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

from ..geometry.fundamental_forms import unit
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


class NormalDofs:
    """The unknowns w of the solver and their map to control-point displacements."""

    def __init__(self, droplet: Droplet):
        m, n = droplet.shape
        directions, movable = motion_directions(droplet)
        index = -np.ones((m, n), dtype=int)
        order = np.flatnonzero(movable.ravel())
        if droplet.layout == "polar":
            apex_dir = unit(directions[0].mean(axis=0))
            directions[0] = apex_dir
            rest = order[order >= n]
            index[0] = 0
            index.ravel()[rest] = 1 + np.arange(rest.size)
        else:
            index.ravel()[order] = np.arange(order.size)
        self.size = int(index.max()) + 1
        self.index = index
        self.directions = directions
        rows, cols, vals = [], [], []
        flat_index = index.ravel()
        live = np.flatnonzero(flat_index >= 0)
        for c in range(3):
            rows.append(3 * live + c)
            cols.append(flat_index[live])
            vals.append(directions.reshape(-1, 3)[live, c])
        self.M = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                               shape=(3 * m * n, self.size))
        self.MT = self.M.T.tocsr()

    def displacement(self, w: np.ndarray, shape: tuple) -> np.ndarray:
        """Control-point displacement (m, n, 3) for unknowns w."""
        return (self.M @ w).reshape(shape)

    def pull_back(self, grad: np.ndarray) -> np.ndarray:
        """Gradient with respect to w from a gradient with respect to the control points."""
        return self.MT @ np.ascontiguousarray(grad).ravel()
