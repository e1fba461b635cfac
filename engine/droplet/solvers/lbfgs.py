"""Limited-memory BFGS with a factorised metric as the initial inverse Hessian, in compact form.

H = gamma K^-1 + [S, gamma K^-1 Y] M [S, gamma K^-1 Y]^T (Byrd, Nocedal & Schnabel 1994; Nocedal &
Wright Eq. 7.24 with H0 = gamma K^-1), gamma = s.y / y.K^-1 y of the newest pair (N&W Eq. 7.20 in
the K metric). Applying H to a few columns costs one factorised solve and products with the m
stored pairs, no Python loop over them. K^-1 y of a new pair needs no solve of its own: y is a
difference of gradients, and K^-1 of both gradients was computed when they were used. The small
Gram matrices S Y^T and Y K^-1 Y^T gain one row and column per pair instead of being formed anew
(with 40 pairs on 32 x 32 the two products were most of an application). Across a resampling of
the grid the pairs can be carried to the new unknowns (``carried``).
"""
from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dtrtrs

_CARRIED_CURVATURE = 0.5  # a carried pair keeps at least this share of its s.y, or it is dropped


class MetricLBFGS:
    """Inverse-Hessian approximation of the Lagrangian E - lam V on the solver's unknowns.

    Columns are (energy gradient, volume gradient); a pair's y is the change of the Lagrangian's
    gradient at the multiplier of its step: y = dg - lam da.
    """

    def __init__(self, memory: int):
        self.memory = int(memory)
        self._S = self._Y = self._KY = None  # (memory, ndof) ring buffers, oldest row first
        self._STY = self._YKY = None  # (memory, memory): S_i . Y_j and Y_i . K^-1 Y_j of the stored pairs
        self._count = 0
        self._pending = None  # (s, y, lam, K^-1 [g, a] at the step's start) awaiting K^-1 y
        self._last = None
        self._unit_scale = False  # H0 = K^-1 itself while the pairs are carried ones (``carried``)

    def __len__(self) -> int:
        return self._count

    def clear(self) -> None:
        self._count = 0
        self._pending = None

    def copy(self) -> "MetricLBFGS":
        other = MetricLBFGS(self.memory)
        if self._S is not None:
            other._S, other._Y, other._KY = self._S.copy(), self._Y.copy(), self._KY.copy()
            other._STY, other._YKY = self._STY.copy(), self._YKY.copy()
        other._count, other._pending, other._last = self._count, self._pending, self._last
        other._unit_scale = self._unit_scale
        return other

    def fits(self, size: int) -> bool:
        """Whether pairs are stored for ``size`` unknowns."""
        return self._count > 0 and self._S.shape[1] == size

    def carried(self, carry, metric) -> None:
        """Keep the pairs for new unknowns of the same number (a resampled grid): ``carry`` maps the
        stacked s and y (2k, size) to the new unknowns, and their K^-1 y are recomputed with the new
        metric in one multi-column solve. A pair whose s.y the carrying shrinks below
        ``_CARRIED_CURVATURE`` of its own is dropped (nearly dependent pairs would make the small
        triangular solves ill-conditioned), as is a pair awaiting K^-1 y. Until a pair of the new
        grid arrives H0 is K^-1 unscaled: the carried newest pair's gamma scaled a jumping line's
        steps up (a line crossing a ring onto its inner edge folded)."""
        self._pending = None
        m = self._count
        if not m:
            return
        self._unit_scale = True
        SY = carry(np.concatenate([self._S[:m], self._Y[:m]]))
        S, Y = SY[:m], SY[m:]
        keep = np.einsum("ij,ij->i", S, Y) > _CARRIED_CURVATURE * np.einsum("ij,ij->i", self._S[:m], self._Y[:m])
        k = int(keep.sum())
        self._S[:k], self._Y[:k] = S[keep], Y[keep]
        if k:
            self._KY[:k] = metric.solve(np.ascontiguousarray(self._Y[:k].T)).T
            self._STY[:k, :k] = self._S[:k] @ self._Y[:k].T
            self._YKY[:k, :k] = self._Y[:k] @ self._KY[:k].T
        self._count = k

    def _append(self, s: np.ndarray, y: np.ndarray, Ky: np.ndarray) -> None:
        if self._S is None or self._S.shape[1] != s.size:
            self._S, self._Y, self._KY = (np.empty((self.memory, s.size)) for _ in range(3))
            self._STY, self._YKY = np.empty((self.memory, self.memory)), np.empty((self.memory, self.memory))
            self._count = 0
        if self._count == self.memory:  # drop the oldest pair
            for B in (self._S, self._Y, self._KY):
                B[:-1] = B[1:]
            for G in (self._STY, self._YKY):
                G[:-1, :-1] = G[1:, 1:]
            self._count -= 1
        k = self._count
        self._unit_scale = False
        self._S[k], self._Y[k], self._KY[k] = s, y, Ky
        S, Y, KY = self._S[:k + 1], self._Y[:k + 1], self._KY[:k + 1]
        self._STY[k, :k + 1], self._STY[:k, k] = Y @ s, S[:k] @ y
        self._YKY[k, :k + 1], self._YKY[:k, k] = KY @ y, Y[:k] @ Ky
        self._count += 1

    def apply(self, metric, G: np.ndarray) -> np.ndarray:
        """H G for the columns G = [g, a] (ndof, 2) at the current point."""
        KG = metric.solve(G)
        if self._pending is not None:
            s, y, lam, KG_old = self._pending
            self._append(s, y, (KG[:, 0] - KG_old[:, 0]) - lam * (KG[:, 1] - KG_old[:, 1]))
            self._pending = None
        self._last = KG
        m = self._count
        if m == 0:
            return KG
        S, Y, KY = self._S[:m], self._Y[:m], self._KY[:m]  # rows are the pairs
        STY = self._STY[:m, :m]  # its upper triangle is R; LAPACK's triangular solves read only that
        gamma = 1.0 if self._unit_scale else float(STY[-1, -1]) / float(self._YKY[m - 1, m - 1])
        middle = gamma * self._YKY[:m, :m]
        middle.flat[::m + 1] += STY.flat[::m + 1]
        RinvSG = _upper_solve(STY, S @ G)
        top = _upper_solve(STY, middle @ RinvSG - gamma * (KY @ G), transposed=True)
        return gamma * KG + S.T @ top - gamma * (KY.T @ RinvSG)

    def remember(self, s: np.ndarray, y: np.ndarray, lam: float) -> None:
        """Store the step s and gradient change y of an accepted step (skipped unless s.y > 0)."""
        sy = float(s @ y)
        if sy > 1e-12 * np.linalg.norm(s) * np.linalg.norm(y) and self._last is not None:
            self._pending = (s, y, lam, self._last)


def _upper_solve(A: np.ndarray, B: np.ndarray, transposed: bool = False) -> np.ndarray:
    """R^-1 B (or R^-T B) for the upper triangle R of the small square A: LAPACK's dtrtrs directly,
    a few microseconds instead of scipy.linalg.solve_triangular's checks."""
    x, info = dtrtrs(A, B, lower=0, trans=1 if transposed else 0)
    if info > 0:
        raise np.linalg.LinAlgError(f"L-BFGS: s.y of pair {info} is zero")
    return x
