"""Collocation matrices of global interpolation and their reusable factorisations.

The matrix A[k, i] = N_i,p(t_k) is banded (cyclic-banded for a periodic basis) and, in the open
case, totally positive, so an LU factorisation is stable. It is factorised once and reused for
every right-hand side: re-lofting a perturbed grid with frozen parameters costs two sets of
triangular solves. Open bases use LAPACK's banded LU (gbtrf/gbtrs, O(n p^2) to factorise, O(n p)
per right-hand side); periodic ones, whose corners break the band, SuperLU (sparse). Neither
forms a dense inverse, and neither goes through multi-threaded BLAS, whose start-up costs more
than the whole solve at these sizes.
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from ..nurbs.basis import basis_matrices

CONDITION_WARNING = 1e10
_EXACT_CONDITION_MAX = 400  # up to this size the 1-norm condition number is computed exactly


class IllConditionedWarning(UserWarning):
    """The interpolation system is so ill-conditioned that the spline between the data points is noise."""


class Collocation:
    """Factorised collocation matrix of one direction.

    ``knots`` and ``params`` define the basis and the interpolation sites; ``periodic`` folds the
    wrapped control points so the unknowns are the n distinct ones (sites outside the periodic
    domain, e.g. the first parameter when even degrees put the knots half-way between the
    parameters, are taken modulo the period). ``condition`` is the 1-norm condition number
    (exact up to 400 points, Higham's estimate beyond).
    """

    def __init__(self, degree: int, knots: np.ndarray, params: np.ndarray, periodic: bool = False,
                 name: str = "u"):
        n = params.size
        self.degree, self.knots, self.params, self.periodic = degree, knots, params, periodic
        sites = params
        if periodic:
            lo, hi = knots[degree], knots[degree + n]
            sites = lo + np.mod(params - lo, hi - lo)
        dense = basis_matrices(degree, knots, sites, fold=n if periodic else None)[0]
        self.matrix = sp.csc_matrix(dense)
        if periodic:
            self._lu = spla.splu(self.matrix)
            self._solve = self._lu.solve
        else:
            self._factor_banded(dense)
        self.condition = self._condition()
        if self.condition > CONDITION_WARNING:
            warnings.warn(
                f"interpolation in {name} with degree {degree} on {n} points has condition estimate "
                f"{self.condition:.1e} > {CONDITION_WARNING:.0e}: the surface between the data points is "
                f"dominated by rounding error; use degree 3 to 5", IllConditionedWarning, stacklevel=4)

    def _factor_banded(self, dense: np.ndarray) -> None:
        """LAPACK gbtrf (partial pivoting) on the band of ``dense``, stored as LAPACK expects."""
        rows, cols = np.nonzero(dense)
        kl = int(max(0, (rows - cols).max()))
        ku = int(max(0, (cols - rows).max()))
        n = dense.shape[0]
        ab = np.zeros((2 * kl + ku + 1, n), order="F")
        ab[kl + ku + rows - cols, cols] = dense[rows, cols]
        lu, piv, info = lapack.dgbtrf(ab, kl, ku, overwrite_ab=1)
        if info != 0:
            raise ValueError("params: the collocation matrix is singular (repeated or badly placed parameters)")
        self._band = (lu, piv, kl, ku)

        def solve(rhs: np.ndarray, trans: str = "N") -> np.ndarray:
            b = rhs.reshape(n, -1)
            x, _ = lapack.dgbtrs(lu, kl, ku, b, piv, trans=0 if trans == "N" else 1)
            return x.reshape(rhs.shape)
        self._solve = solve

    def _condition(self) -> float:
        n = self.matrix.shape[0]
        norm = float(abs(self.matrix).sum(axis=0).max())
        with np.errstate(all="ignore"):
            if n <= _EXACT_CONDITION_MAX:
                inverse = self._solve(np.eye(n))
                value = norm * float(np.abs(inverse).sum(axis=0).max())
            else:
                inverse = spla.LinearOperator(self.matrix.shape, matvec=self._solve,
                                              rmatvec=lambda x: self._solve(x, trans="T"), dtype=float)
                value = norm * float(spla.onenormest(inverse))
        return value if np.isfinite(value) else float("inf")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Control values for data values ``rhs`` of shape (n, ...)."""
        flat = rhs.reshape(rhs.shape[0], -1)
        return np.asarray(self._solve(np.ascontiguousarray(flat))).reshape(rhs.shape)
