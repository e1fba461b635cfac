"""Collocation matrices of global interpolation and their reusable factorisations.

The matrix A[k, i] = N_i,p(t_k) is banded (cyclic-banded for a periodic basis) and, in the open
case, totally positive, so an LU factorisation is stable. It is factorised once with SuperLU
(sparse, no dense inverse) and reused for every right-hand side: re-lofting a perturbed grid with
frozen parameters costs two sets of triangular solves.
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..nurbs.basis import basis_matrices

CONDITION_WARNING = 1e10


class IllConditionedWarning(UserWarning):
    """The interpolation system is so ill-conditioned that the spline between the data points is noise."""


class Collocation:
    """Factorised collocation matrix of one direction.

    ``knots`` and ``params`` define the basis and the interpolation sites; ``periodic`` folds the
    wrapped control points so the unknowns are the n distinct ones. ``condition`` is the 1-norm
    condition number (exact up to 400 points, a LAPACK-style estimate beyond).
    """

    def __init__(self, degree: int, knots: np.ndarray, params: np.ndarray, periodic: bool = False,
                 name: str = "u"):
        n = params.size
        self.degree, self.knots, self.params, self.periodic = degree, knots, params, periodic
        dense = basis_matrices(degree, knots, params, fold=n if periodic else None)[0]
        self.matrix = sp.csc_matrix(dense)
        self._lu = spla.splu(self.matrix)
        self.condition = self._condition(dense)
        if self.condition > CONDITION_WARNING:
            warnings.warn(
                f"interpolation in {name} with degree {degree} on {n} points has condition estimate "
                f"{self.condition:.1e} > {CONDITION_WARNING:.0e}: the surface between the data points is "
                f"dominated by rounding error; use degree 3 to 5", IllConditionedWarning, stacklevel=4)

    def _condition(self, dense: np.ndarray) -> float:
        if dense.shape[0] <= 400:
            with np.errstate(all="ignore"):
                try:
                    return float(np.linalg.cond(dense, 1))
                except np.linalg.LinAlgError:
                    return float("inf")
        inverse = spla.LinearOperator(self.matrix.shape, matvec=self._lu.solve,
                                      rmatvec=lambda x: self._lu.solve(x, trans="T"), dtype=float)
        return float(spla.norm(self.matrix, 1) * spla.onenormest(inverse))

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Control values for data values ``rhs`` of shape (n, ...)."""
        flat = rhs.reshape(rhs.shape[0], -1)
        return self._lu.solve(np.ascontiguousarray(flat)).reshape(rhs.shape)
