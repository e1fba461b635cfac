"""The solver's metric: an H^1 (Laplace-Beltrami) inner product on control-point motions.

Explicit curvature flow is limited to time steps dt ~ h^2 because the area's Hessian behaves like
the surface Laplacian. Using that Laplacian as the metric of a quasi-Newton method (a Sobolev
gradient) removes the limit: K = integral over the surface of grad(N_a) . grad(N_b) dA + mu N_a N_b,
for the motion fields of the unknowns, approximates the Hessian of E - p V up to lower-order
curvature terms, is sparse, symmetric positive definite, and is factorised once per re-base.
The quadrature is coarse on purpose: K only needs to be spectrally close to the Hessian.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..nurbs.basis import _ders_basis, _find_span
from ..nurbs.quadrature import span_rule
from .dofs import NormalDofs
from .model import Droplet


def _span_basis(degree: int, knots: np.ndarray, nodes: np.ndarray, ng: int, fold: int | None):
    """Per knot span: the control indices its basis touches (S, p + 1) and the values and first
    derivatives of those basis functions at its ng nodes (S, ng, 2, p + 1)."""
    n = knots.size - degree - 1
    span = _find_span(degree, knots, n, nodes)
    values = _ders_basis(degree, knots, span, nodes, 1)
    first = span[::ng]
    index = first[:, None] - degree + np.arange(degree + 1)
    if fold is not None:
        index = index % fold
    return index, values.reshape(first.size, ng, 2, degree + 1)


class MetricAssembler:
    """Assembles the metric K (ndof x ndof) of droplets sharing a lofting and a dof structure.

    K_ab = integral (g^ij d_i N_a d_j N_b + mu N_a N_b) dA (d_a . d_b) for the unknowns' motion
    fields N_a d_a. Per pair of knot spans the Gauss-Legendre sum separates into u- and v-factors,
    so each patch's (p+1)^2 x (p+1)^2 block is two small batched products; the scatter of the
    blocks into the sparse pattern is precomputed once (the knots and the dof map are frozen), so
    an assembly is the geometry at the nodes, the blocks, and two bincounts.
    The mass weight mu = 2 pi / A_lv + |G| (1/length^2) keeps K definite where the Dirichlet part
    vanishes (rigid motions of a free droplet) and matches the scale of the curvature terms.
    """

    def __init__(self, droplet: Droplet, dofs: NormalDofs, points_per_span: int | None = None):
        lofter = droplet.lofter
        p = droplet.degree
        self.lofter, self.shape = lofter, droplet.shape
        nu, nv = droplet.shape
        ng = max(2, p) if points_per_span is None else int(points_per_span)
        self.ng, self.k = ng, p + 1
        self.xu, self.wu = span_rule(lofter.knots_u, p, ng)
        self.xv, self.wv = span_rule(lofter.knots_v, p, ng)
        iu, self.Nu = _span_basis(p, lofter.knots_u, self.xu, ng, None)
        iv, self.Nv = _span_basis(p, lofter.knots_v, self.xv, ng, nv if lofter.periodic_v else None)
        self.Su, self.Sv = iu.shape[0], iv.shape[0]
        k = self.k
        cp = iu[:, None, :, None] * nv + iv[None, :, None, :]  # (Su, Sv, k, k)
        full = (self.Su, self.Sv, k, k, k, k)
        rows = np.broadcast_to(cp[:, :, :, :, None, None], full).ravel()
        cols = np.broadcast_to(cp[:, :, None, None, :, :], full).ravel()
        ncp = nu * nv
        # control-level pattern: slot of every block entry among the distinct (row, col) pairs
        key = rows.astype(np.int64) * ncp + cols
        pairs, self._slot_cp = np.unique(key, return_inverse=True)
        self._cp_rows, self._cp_cols = pairs // ncp, pairs % ncp
        # dof-level pattern: merge rows and columns of the same unknown (the polar apex), drop fixed ones
        dof = dofs.index.ravel()
        self._live = (dof[self._cp_rows] >= 0) & (dof[self._cp_cols] >= 0)
        n = dofs.primitive_size
        dkey = dof[self._cp_rows[self._live]].astype(np.int64) * n + dof[self._cp_cols[self._live]]
        dpairs, self._slot_dof = np.unique(dkey, return_inverse=True)
        self._n = n
        self._dof_rows, self._dof_cols = dpairs // n, dpairs % n

    def fits(self, droplet: Droplet, dofs: NormalDofs) -> bool:
        return droplet.lofter is self.lofter and dofs.primitive_size == self._n

    def assemble(self, droplet: Droplet, dofs: NormalDofs) -> sp.csc_matrix:
        ng, k, Su, Sv = self.ng, self.k, self.Su, self.Sv
        d = droplet.surface.derivatives_grid(self.xu, self.xv, 1)
        su, sv = d[..., 1, 0, :], d[..., 0, 1, :]
        E = np.einsum("...i,...i", su, su)
        F = np.einsum("...i,...i", su, sv)
        G = np.einsum("...i,...i", sv, sv)
        jac = np.sqrt(np.maximum(E * G - F * F, 1e-300))
        w = np.outer(self.wu, self.wv)
        mu = 2.0 * np.pi / float(np.sum(w * jac)) + abs(droplet.physics.gravity)
        shape = (Su, ng, Sv, ng)
        c_uu, c_uv = (w * G / jac).reshape(shape), (-w * F / jac).reshape(shape)
        c_vv, c_mm = (w * E / jac).reshape(shape), (mu * w * jac).reshape(shape)
        outer = lambda A, a, b: np.einsum("sia,sic->siac", A[:, :, a], A[:, :, b]).reshape(A.shape[0], ng, k * k)

        def v_stage(*terms):  # sum_j c[s, i, S, j] V[S, j, (b, d)] -> (Su, ng, Sv, k * k)
            return sum(np.einsum("siSj,Sjx->siSx", c, V) for c, V in terms)

        def u_stage(U, Y):  # sum_i U[s, i, (a, c)] Y[s, i, S, (b, d)] -> (Su, Sv, a, b, c, d)
            Z = np.matmul(np.swapaxes(U, 1, 2), Y.reshape(Su, ng, -1)).reshape(Su, k, k, Sv, k, k)
            return Z.transpose(0, 3, 1, 4, 2, 5)

        Nu, Nv = self.Nu, self.Nv
        V00, V11, V01 = outer(Nv, 0, 0), outer(Nv, 1, 1), outer(Nv, 0, 1)
        cross = u_stage(outer(Nu, 1, 0), v_stage((c_uv, V01)))  # d_u N_(a,b) d_v N_(c,d)
        block = (u_stage(outer(Nu, 1, 1), v_stage((c_uu, V00)))
                 + u_stage(outer(Nu, 0, 0), v_stage((c_vv, V11), (c_mm, V00)))
                 + cross + cross.transpose(0, 1, 4, 5, 2, 3))
        Kcp = np.bincount(self._slot_cp, weights=block.ravel(), minlength=self._cp_rows.size)
        dirs = dofs.directions.reshape(-1, 3)
        r, c = self._cp_rows[self._live], self._cp_cols[self._live]
        weighted = Kcp[self._live] * np.einsum("ij,ij->i", dirs[r], dirs[c])
        Kdof = np.bincount(self._slot_dof, weights=weighted, minlength=self._dof_rows.size)
        K = sp.csr_matrix((Kdof, (self._dof_rows, self._dof_cols)), shape=(self._n, self._n))
        return (dofs.T.T @ K @ dofs.T).tocsc()  # primitive unknowns -> the solver's


def sobolev_metric(droplet: Droplet, dofs: NormalDofs, points_per_span: int | None = None) -> sp.csc_matrix:
    """The metric K of one droplet (see :class:`MetricAssembler`; keep an assembler to repeat it)."""
    return MetricAssembler(droplet, dofs, points_per_span).assemble(droplet, dofs)


class Metric:
    """Factorised metric: ``solve(g)`` applies K^-1 (one sparse LU, reused until the next re-base)."""

    def __init__(self, K: sp.csc_matrix):
        self.K = K
        self._lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A")  # symmetric ordering: least fill

    def solve(self, g: np.ndarray) -> np.ndarray:
        return self._lu.solve(g)
