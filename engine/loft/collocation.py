"""Collocation matrices of global interpolation and their reusable factorisations.

The matrix A[k, i] = N_i,p(t_k) is banded (cyclic-banded for a periodic basis) and, in the open
case, totally positive, so an LU factorisation is stable. It is factorised once with SuperLU
(sparse: O(n p^2) to factorise, O(n p) per right-hand side, no dense inverse) and reused for
every right-hand side: re-lofting a perturbed grid with frozen parameters costs two sets of
triangular solves. (Measured on 100 points and 300 right-hand sides: SuperLU 0.21 ms, LAPACK's
banded gbtrs 0.30 ms; dense BLAS routines are slower still at this size once their threads
start up.)
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..nurbs.basis import _ders_basis, basis_matrices, find_span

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
        if periodic:
            lo, hi = knots[degree], knots[degree + n]
            sites = lo + np.mod(params - lo, hi - lo)
            self.matrix = sp.csc_matrix(basis_matrices(degree, knots, sites, fold=n)[0])
            self._lu = spla.splu(self.matrix)
        else:
            # A2.2's p + 1 non-zero functions of each row, straight into the sparse matrix
            sites = np.clip(params, knots[degree], knots[n])
            span = find_span(degree, knots, sites)
            values = _ders_basis(degree, knots, span, sites, 0)[:, 0]
            cols = span[:, None] - degree + np.arange(degree + 1)
            self.matrix = sp.csr_matrix((values.ravel(), cols.ravel(), np.arange(0, values.size + 1, degree + 1)),
                                        shape=(n, n)).tocsc()
            self._lu = spla.splu(self.matrix, permc_spec="NATURAL")  # a band needs no fill-reducing order
        self._solve = self._lu.solve
        self.condition = self._condition()
        if self.condition > CONDITION_WARNING:
            warnings.warn(
                f"interpolation in {name} with degree {degree} on {n} points has condition estimate "
                f"{self.condition:.1e} > {CONDITION_WARNING:.0e}: the surface between the data points is "
                f"dominated by rounding error; use degree 3 to 5", IllConditionedWarning, stacklevel=4)

    def _condition(self) -> float:
        n = self.matrix.shape[0]
        norm = float(abs(self.matrix).sum(axis=0).max())
        with np.errstate(all="ignore"):
            if n <= _EXACT_CONDITION_MAX:
                inverse = self._solve(np.eye(n))  # exact: n solves of a band are cheap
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
