"""Limited-memory BFGS with a factorised metric as the initial inverse Hessian, in compact form.

H = gamma K^-1 + [S, gamma K^-1 Y] M [S, gamma K^-1 Y]^T (Byrd, Nocedal & Schnabel 1994; Nocedal &
Wright Eq. 7.24 with H0 = gamma K^-1), gamma = s.y / y.K^-1 y of the newest pair (N&W Eq. 7.20 in
the K metric). Applying H to a few columns costs one factorised solve and products with the m
stored pairs, no Python loop over them. K^-1 y of a new pair needs no solve of its own: y is a
difference of gradients, and K^-1 of both gradients was computed when they were used.
"""
from __future__ import annotations

from collections import deque

import numpy as np
from scipy.linalg import solve_triangular


class MetricLBFGS:
    """Inverse-Hessian approximation of the Lagrangian E - lam V on the solver's unknowns.

    Columns are (energy gradient, volume gradient); a pair's y is the change of the Lagrangian's
    gradient at the multiplier of its step: y = dg - lam da.
    """

    def __init__(self, memory: int):
        self.memory = int(memory)
        self.pairs: deque = deque(maxlen=self.memory)  # (s, y, K^-1 y)
        self._pending = None  # (s, y, lam, K^-1 [g, a] at the step's start) awaiting K^-1 y
        self._last = None

    def __len__(self) -> int:
        return len(self.pairs)

    def clear(self) -> None:
        self.pairs.clear()
        self._pending = None

    def copy(self) -> "MetricLBFGS":
        other = MetricLBFGS(self.memory)
        other.pairs = deque(self.pairs, maxlen=self.memory)
        other._pending, other._last = self._pending, self._last
        return other

    def apply(self, metric, G: np.ndarray) -> np.ndarray:
        """H G for the columns G = [g, a] (ndof, 2) at the current point."""
        KG = metric.solve(G)
        if self._pending is not None:
            s, y, lam, KG_old = self._pending
            Ky = (KG[:, 0] - KG_old[:, 0]) - lam * (KG[:, 1] - KG_old[:, 1])
            self.pairs.append((s, y, Ky))
            self._pending = None
        self._last = KG
        if not self.pairs:
            return KG
        S, Y, KY = (np.column_stack(c) for c in zip(*self.pairs))
        s_new, y_new, Ky_new = self.pairs[-1]
        gamma = float(s_new @ y_new) / float(y_new @ Ky_new)
        STY = S.T @ Y
        R = np.triu(STY)
        middle = np.diag(np.diag(STY)) + gamma * (Y.T @ KY)
        RinvSG = solve_triangular(R, S.T @ G)
        top = solve_triangular(R, middle @ RinvSG - gamma * (KY.T @ G), trans="T")
        return gamma * KG + S @ top - gamma * (KY @ RinvSG)

    def remember(self, s: np.ndarray, y: np.ndarray, lam: float) -> None:
        """Store the step s and gradient change y of an accepted step (skipped unless s.y > 0)."""
        sy = float(s @ y)
        if sy > 1e-12 * np.linalg.norm(s) * np.linalg.norm(y) and self._last is not None:
            self._pending = (s, y, lam, self._last)
