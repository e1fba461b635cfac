"""The solver's metric: an H^1 (Laplace-Beltrami) inner product on control-point motions.

Explicit curvature flow is limited to time steps dt ~ h^2 because the area's Hessian behaves like
the surface Laplacian. Using that Laplacian as the metric of a quasi-Newton method (a Sobolev
gradient) removes the limit: K = integral over the surface of grad(N_a) . grad(N_b) dA + mu N_a N_b,
for the motion fields of the unknowns, approximates the Hessian of E - p V up to lower-order
curvature terms, is sparse, symmetric positive definite, and is factorised once per re-base.
The quadrature is coarse on purpose: K only needs to be spectrally close to the Hessian.

The unknowns are numbered so that K is banded (``dofs``: row by row, each ring of a polar grid in
folded order; half-bandwidth about 3 n at degree 3), so K is assembled straight into LAPACK's band
storage and factorised by a banded Cholesky: 48 -> 7.7 ms on a 64 x 64 grid, 293 -> 98 ms on
128 x 128 against SuperLU's sparse LU (minimum-degree order), with solves as fast or faster.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg.lapack import dpbtrs

from .dofs import NormalDofs, unknown_numbers
from .lofting_bases import lofting_bases, tensor
from .model import Droplet
from .span_products import dense_basis

_BAND_ENTRIES = 2 ** 24  # larger bands (grids above ~150 x 150) are factorised as sparse matrices


@dataclass(frozen=True)
class _ScatterPlan:
    """Where the neighbour-table entries of one grid structure go in K (read-only, shared)."""
    unknowns: np.ndarray
    partner: np.ndarray
    first: np.ndarray
    more: tuple
    target: "np.ndarray | tuple"
    banded: bool
    band: tuple
    n: int


@lru_cache(maxsize=16)
def _scatter_plan(nu: int, nv: int, degree: int, periodic_v: bool, polar: bool, pinned: bool,
                  band_entries: int) -> _ScatterPlan:
    """Which neighbour-table entries reach which entries of K, with which weights.

    An entry (control point, partner) of a moving pair adds to K[alpha, beta] for every unknown
    alpha of the point and beta of the partner (three for a point of a polar apex ring), times
    both weights; the weights of the first unknowns are 1, so only the apex ring's entries
    need them. Kept: the upper triangle as band offsets when the band is small enough, else
    every entry as (row, column) of a sparse matrix (a band of more than ``band_entries``). It
    depends on the grid's structure only, so solvers and re-loftings of one kind of grid share it.
    """
    width = 2 * degree + 1
    unknowns = unknown_numbers(nu, nv, polar, pinned)
    d = np.arange(width) - degree
    i, j = np.divmod(np.arange(nu * nv), nv)
    pi, pj = np.broadcast_arrays(i[:, None, None] + d[None, :, None], j[:, None, None] + d[None, None, :])
    inside = (pi >= 0) & (pi < nu)
    if periodic_v:
        pj = pj % nv
    else:
        inside &= (pj >= 0) & (pj < nv)
    partner = np.where(inside, pi * nv + pj, 0).reshape(nu * nv, -1)
    U = unknowns.reshape(-1, 3)
    entry = np.flatnonzero(inside.reshape(nu * nv, -1) & (U[:, :1] >= 0) & (U[partner, 0] >= 0))
    rows, cols = entry // width ** 2, partner.ravel()[entry]
    a0, b0 = U[rows, 0], U[cols, 0]  # the first unknowns: weight 1
    several = (U[:, 1:] >= 0).any(axis=1)  # points moving with more than one unknown
    t = np.flatnonzero(several[rows] | several[cols])
    pairs = (U[rows[t], :, None] >= 0) & (U[cols[t], None, :] >= 0)
    pairs[:, 0, 0] = False
    which, kr, kc = np.nonzero(pairs)  # every other pair of unknowns of those entries
    t = t[which]
    a1, b1 = U[rows[t], kr], U[cols[t], kc]
    n = int(U.max()) + 1
    bw = int(max(np.abs(a0 - b0).max(), np.abs(a1 - b1).max(initial=0)))
    banded = (bw + 1) * n <= band_entries
    keep0, keep1 = (a0 <= b0, a1 <= b1) if banded else (slice(None), slice(None))
    first = entry[keep0]
    more = (entry[t][keep1], (3 * rows[t] + kr)[keep1], (3 * cols[t] + kc)[keep1])
    alpha, beta = np.concatenate([a0[keep0], a1[keep1]]), np.concatenate([b0[keep0], b1[keep1]])
    target = (bw + alpha - beta) * n + beta if banded else (alpha, beta)
    for x in (partner, first, *more, *(target if isinstance(target, tuple) else (target,))):
        x.setflags(write=False)
    return _ScatterPlan(unknowns, partner, first, more, target, banded, (bw + 1, n), n)


class SymmetricBand:
    """A symmetric matrix in LAPACK's upper band storage: ``ab[bw + i - j, j] = K[i, j]`` for
    ``j - bw <= i <= j``, shape (bw + 1, N)."""

    def __init__(self, ab: np.ndarray):
        self.ab = ab

    @property
    def shape(self) -> tuple[int, int]:
        return self.ab.shape[1], self.ab.shape[1]

    def to_sparse(self) -> sp.csc_matrix:
        """The full matrix as a sparse one (both triangles)."""
        bw, n = self.ab.shape[0] - 1, self.ab.shape[1]
        upper = sp.dia_matrix((self.ab, np.arange(bw, -1, -1)), shape=(n, n))
        return (upper + sp.triu(upper, 1).T).tocsc()


class MetricAssembler:
    """Assembles the metric K (ndof x ndof) of droplets sharing a lofting and a dof structure.

    K_ab = integral (g^ij d_i N_a d_j N_b + mu N_a N_b) dA (d_a . d_b) for the unknowns' motion
    fields N_a d_a. Per pair of knot spans the Gauss-Legendre sum separates into u- and v-factors,
    so all patches' (p+1)^2 x (p+1)^2 blocks are two batched products (a v stage, then a u stage
    whose factors are fixed). Where each block entry goes is precomputed once (the knots and the
    dof structure are frozen), by arithmetic, not sorting: a control point's partners are its
    (2p + 1)^2 neighbours, so the blocks are summed into an (nc, (2p + 1)^2) neighbour table, which
    is weighted by the directions and scattered into the band of the unknowns.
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
        bases = lofting_bases(lofter)
        self.xu, self.wu, iu, Nu = bases.quadrature(0, ng)
        self.xv, self.wv, iv, Nv = bases.quadrature(1, ng)
        self.Bu, self.Bv = dense_basis(iu, Nu, nu), dense_basis(iv, Nv, nv)  # the geometry at the nodes
        self.Su, self.Sv = iu.shape[0], iv.shape[0]
        self._stage_factors(Nu, Nv)
        k, width = self.k, 2 * p + 1
        # neighbour slot of every block entry, in the u stage's layout ((s, a, c), (S, b, d)): row
        # control point (iu[s, a], iv[S, b]), partner offset (c - a, d - b); a sum of a u and a v part
        local = np.arange(k)
        step = local[None, :] - local[:, None] + p  # [a, c] = c - a + p: the partner's offset, shifted
        part_u = (iu[:, :, None] * nv) * width ** 2 + step[None] * width  # (s, a, c)
        part_v = iv[:, :, None] * width ** 2 + step[None]  # (S, b, d)
        self._slot = np.add.outer(part_u.ravel(), part_v.ravel()).ravel()
        self._unknowns = dofs.unknowns
        plan = _scatter_plan(nu, nv, p, bool(lofter.periodic_v), droplet.layout == "polar", droplet.physics.pinned,
                             _BAND_ENTRIES)
        if not np.array_equal(plan.unknowns, dofs.unknowns):
            raise ValueError("dofs: the unknowns are not the grid's standard numbering (dofs.unknown_numbers)")
        self.banded, self._partner, self._first, self._more = plan.banded, plan.partner, plan.first, plan.more
        self._target, self._band, self._n = plan.target, plan.band, plan.n

    def _stage_factors(self, Nu: np.ndarray, Nv: np.ndarray) -> None:
        """The basis products of both stages (fixed per lofting).

        Four terms make a block: [d_u N d_u N] (c_uu [N N]), [N N] (c_vv [d_v N d_v N] + c_mm [N N]),
        [d_u N N] (c_uv [N d_v N]) and [N d_u N] (c_uv [d_v N N]), u factors outside the brackets'
        v sums. The v stage maps the four coefficient fields (c_uu, c_vv, c_mm, c_uv) of a v span
        to the four terms' v sums in one product with ``_V`` (Sv, 4 ng, 4 k^2); the u stage
        contracts those with the u factors ``_U`` (Su, k^2, 4 ng) of each u span.
        """
        ng, k = self.ng, self.k
        outer = lambda A, a, b: np.einsum("sia,sic->siac", A[:, :, a], A[:, :, b]).reshape(A.shape[0], ng, k * k)
        U = np.stack([outer(Nu, 1, 1), outer(Nu, 0, 0), outer(Nu, 1, 0), outer(Nu, 0, 1)], axis=1)
        self._U = np.ascontiguousarray(U.reshape(self.Su, 4 * ng, k * k).transpose(0, 2, 1))
        V = np.zeros((self.Sv, 4, ng, 4, k * k))  # (S, coefficient, node, term, (b, d))
        for coefficient, term, a, b in ((0, 0, 0, 0), (1, 1, 1, 1), (2, 1, 0, 0), (3, 2, 0, 1), (3, 3, 1, 0)):
            V[:, coefficient, :, term] = outer(Nv, a, b)
        self._V = V.reshape(self.Sv, 4 * ng, 4 * k * k)

    def fits(self, droplet: Droplet, dofs: NormalDofs) -> bool:
        return droplet.lofter is self.lofter and np.array_equal(dofs.unknowns, self._unknowns)

    def assemble(self, droplet: Droplet, dofs: NormalDofs) -> "SymmetricBand | sp.csc_matrix":
        """K at the droplet's shape for the directions and weights of ``dofs``: a SymmetricBand, or
        a sparse matrix when the band would be too large."""
        ng, k, Su, Sv = self.ng, self.k, self.Su, self.Sv
        P = droplet.control_points
        net = P - P[0, 0]  # derivatives do not see the shift; next to a collapsed apex they stay exact
        su, sv = tensor(self.Bu[1], net, self.Bv[0]), tensor(self.Bu[0], net, self.Bv[1])  # (3, Qu, Qv)
        E, F, G = (np.einsum("i...,i...->...", a, b) for a, b in ((su, su), (su, sv), (sv, sv)))
        jac = np.sqrt(np.maximum(E * G - F * F, 1e-300))
        w = np.outer(self.wu, self.wv)
        mu = 2.0 * np.pi / float(np.sum(w * jac)) + abs(droplet.physics.gravity)
        fields = np.stack([w * G / jac, w * E / jac, mu * w * jac, -w * F / jac])  # c_uu, c_vv, c_mm, c_uv
        C = fields.reshape(4, Su * ng, Sv, ng).transpose(2, 1, 0, 3).reshape(Sv, Su * ng, 4 * ng)
        Y = np.matmul(C, self._V).reshape(Sv, Su, ng, 4, k * k).transpose(1, 3, 2, 0, 4)  # (s, term, i, S, bd)
        block = np.matmul(self._U, Y.reshape(Su, 4 * ng, Sv * k * k))  # (s, ac, S bd)
        table = np.bincount(self._slot, weights=block.ravel(), minlength=self._partner.size)
        dirs = np.ascontiguousarray(dofs.directions.reshape(-1, 3).T)  # (3, nc)
        partner = np.take(dirs, self._partner, axis=1)  # (3, nc, (2p + 1)^2); 4x faster than dirs[:, index]
        pairs = table * (dirs[0, :, None] * partner[0] + dirs[1, :, None] * partner[1]
                         + dirs[2, :, None] * partner[2]).ravel()
        source, wr, wc = self._more
        weights = dofs.weights.ravel()
        values = np.concatenate([pairs[self._first], pairs[source] * weights[wr] * weights[wc]])
        if self.banded:
            bands, n = self._band
            return SymmetricBand(np.bincount(self._target, values, bands * n).reshape(bands, n))
        return sp.csc_matrix((values, self._target), shape=(self._n, self._n))


def sobolev_metric(droplet: Droplet, dofs: NormalDofs, points_per_span: int | None = None) -> sp.csc_matrix:
    """The metric K of one droplet as a sparse matrix (see :class:`MetricAssembler`; keep an
    assembler to repeat it)."""
    K = MetricAssembler(droplet, dofs, points_per_span).assemble(droplet, dofs)
    return K.to_sparse() if isinstance(K, SymmetricBand) else K


class Metric:
    """Factorised metric: ``solve(g)`` applies K^-1 (one factorisation, reused until the next re-base).

    A SymmetricBand gets LAPACK's banded Cholesky (dpbtrf; should rounding make it indefinite,
    SuperLU takes over); a sparse K SuperLU's LU with a symmetric fill-reducing order.
    """

    def __init__(self, K: "SymmetricBand | sp.spmatrix"):
        self.K = K
        self._band = self._lu = None
        if isinstance(K, SymmetricBand):
            try:
                self._band = la.cholesky_banded(K.ab, lower=False, check_finite=False)
            except la.LinAlgError:
                K = K.to_sparse()
        if self._band is None:
            self._lu = spla.splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A")  # symmetric ordering: least fill

    def solve(self, g: np.ndarray) -> np.ndarray:
        if self._band is not None:  # LAPACK's dpbtrs itself: scipy's wrapper costs more than a small solve
            x, info = dpbtrs(self._band, g, lower=0)
            if info != 0:
                raise np.linalg.LinAlgError(f"metric solve: dpbtrs info {info}")
            return x
        return self._lu.solve(g)
