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

import os
import sys
import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..nurbs.basis import _ders_basis, _find_span, basis_matrices

CONDITION_WARNING = 1e10
_EXACT_CONDITION_MAX = 400  # up to this size the 1-norm condition number is computed exactly


_ENGINE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _caller_level() -> int:
    """warnings.warn's stacklevel naming the first frame outside the engine (the user's call), so
    that a warning points at the loft that caused it, wherever the engine called from."""
    frame, level = sys._getframe(1), 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_ENGINE + os.sep):
        frame, level = frame.f_back, level + 1
    return level


class IllConditionedWarning(UserWarning):
    """The interpolation system is so ill-conditioned that the spline between the data points is noise."""


class Collocation:
    """Factorised collocation matrix of one direction.

    ``knots`` and ``params`` define the basis and the interpolation sites; ``periodic`` folds the
    wrapped control points so the unknowns are the n distinct ones (sites outside the periodic
    domain, e.g. the first parameter when even degrees put the knots half-way between the
    parameters, are taken modulo the period). ``condition`` is the 1-norm condition number:
    exact for open bases (one solve, see :meth:`_condition`), exact up to 400 points for periodic
    ones and Higham's estimate beyond.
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
            span = _find_span(degree, knots, n, sites)
            values = _ders_basis(degree, knots, span, sites, 0)[:, 0]
            cols = span[:, None] - degree + np.arange(degree + 1)
            indptr = np.arange(0, values.size + 1, degree + 1)
            self.matrix = sp.csr_matrix((values.ravel(), cols.ravel(), indptr), shape=(n, n)).tocsc()
            # a band needs no fill-reducing order (and SuperLU's transposed solves are 3x slower, so
            # A itself is factorised, not the A^T its CSR arrays would give for free)
            self._lu = spla.splu(self.matrix, permc_spec="NATURAL")
            self._norm = float(np.bincount(cols.ravel(), np.abs(values).ravel(), minlength=n).max())
        self._solve = self._lu.solve
        self.condition = self._condition()
        if self.condition > CONDITION_WARNING:
            warnings.warn(
                f"interpolation in {name} with degree {degree} on {n} points has condition estimate "
                f"{self.condition:.1e} > {CONDITION_WARNING:.0e}: the surface between the data points is "
                f"dominated by rounding error; use degree 3 to 5", IllConditionedWarning,
                stacklevel=_caller_level())

    def _condition(self) -> float:
        """||A||_1 ||A^-1||_1.

        Open bases: the collocation matrix of B-splines at increasing sites is totally positive
        (de Boor, "Total positivity of the spline collocation matrix", 1976), so its inverse has
        the checkerboard sign pattern (-1)^(i+j) and ||A^-1||_1 = max_j |(A^-T s)_j| with
        s_i = (-1)^i: one transposed solve instead of n. Periodic bases are not totally positive:
        the inverse is formed column by column (n <= 400) or estimated (onenormest).
        """
        n = self.matrix.shape[0]
        norm = self._norm if not self.periodic else float(abs(self.matrix).sum(axis=0).max())
        with np.errstate(all="ignore"):
            if not self.periodic:
                signs = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
                value = norm * float(np.abs(self._solve(signs, trans="T")).max())
            elif n <= _EXACT_CONDITION_MAX:
                inverse = self._solve(np.eye(n))  # exact: n solves of a band are cheap
                value = norm * float(np.abs(inverse).sum(axis=0).max())
            else:
                inverse = spla.LinearOperator(self.matrix.shape, matvec=self._solve,
                                              rmatvec=lambda x: self._solve(x, trans="T"), dtype=float)
                value = norm * float(spla.onenormest(inverse))
        return value if np.isfinite(value) else float("inf")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Control values for data values ``rhs`` of shape (n, ...)."""
        return self.solve_matrix(rhs.reshape(rhs.shape[0], -1)).reshape(rhs.shape)

    def solve_matrix(self, rhs: np.ndarray) -> np.ndarray:
        """A^-1 rhs for a matrix rhs (n, k); the result is Fortran-ordered (SuperLU's layout)."""
        return np.asarray(self._solve(rhs))
