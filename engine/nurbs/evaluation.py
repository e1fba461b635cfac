"""Evaluation kernels of tensor-product (rational) B-spline surfaces (A3.5/A3.6, rational A4.4).

A control net ``net`` has shape (nu, nv, c): c = 3 Cartesian coordinates for a polynomial
surface, c = 4 homogeneous ones (w x, w y, w z, w) for a rational one. Derivatives are returned
as dictionaries ``{(k, l): array}`` holding d^(k+l) S / du^k dv^l with the coordinates on the
FIRST axis, shape (3,) + points: each coordinate is then a plain (Nu, Nv) array, which keeps the
differential geometry downstream (cross and dot products written out per coordinate) free of
strided last-axis arithmetic.

- Tensor grids: S_kl = B_u^(k) (P B_v^(l)T). The basis matrices of all derivative orders are
  stacked into one CSR matrix per direction (p + 1 non-zeros per row; dense when degree + 1
  exceeds a quarter of the control points, as at the report's degree 99), so a whole table takes
  one sparse-times-dense product along v and one along u per order l: few, large products. At
  these sizes the cost is not the arithmetic but Python overhead and the page faults of fresh
  output arrays (each new megabyte costs ~0.25 ms), which is what the stacking keeps down.
- Scattered points: gather each point's (p + 1) x (q + 1) local control points and contract.
Neither loops over points in Python.
"""
from __future__ import annotations

from math import comb

import numpy as np
import scipy.sparse as sp

from .basis import _ders_basis, _find_span


def closure(pairs) -> list:
    """Every (i, j) <= some requested (k, l), in lexicographic order (what the quotient rule needs)."""
    return sorted({(i, j) for k, l in pairs for i in range(k + 1) for j in range(l + 1)})


def v_major(net: np.ndarray) -> np.ndarray:
    """The net as an (nv, nu * c) matrix, the right-hand side of the first (v) product."""
    nu, nv, c = net.shape
    return np.ascontiguousarray(net.transpose(1, 0, 2)).reshape(nv, nu * c)


class Basis:
    """Basis functions of orders 0..order at ``count`` parameters, stacked: row k * count + i holds
    d^k N_j / dt^k (t_i). :meth:`orders` gives the rows of orders 0..k as a CSR matrix (dense for
    a dense basis); :meth:`block` the same basis restricted to parameters start..stop, without
    re-evaluating anything."""

    def __init__(self, degree: int, knots: np.ndarray, t: np.ndarray, order: int):
        n = knots.size - degree - 1
        t = np.clip(t, knots[degree], knots[n])
        span = _find_span(degree, knots, n, t)
        self.values = np.ascontiguousarray(_ders_basis(degree, knots, span, t, order).transpose(1, 0, 2))
        self.cols = span[:, None] - degree + np.arange(degree + 1)  # (N, p + 1)
        self.n, self.dense = n, not 4 * (degree + 1) < n
        self.count, self.order = t.size, order
        self._orders: dict = {}

    def block(self, start: int, stop: int) -> "Basis":
        part = object.__new__(Basis)
        part.values, part.cols = self.values[:, start:stop], self.cols[start:stop]
        part.n, part.dense, part.order, part._orders = self.n, self.dense, self.order, {}
        part.count = part.cols.shape[0]
        return part

    def orders(self, k: int):
        """The stacked rows of orders 0..k, (k + 1) * count x n."""
        if k not in self._orders:
            values = self.values[:k + 1]
            K, N, width = values.shape
            if self.dense:
                matrix = np.zeros((K, N, self.n))
                matrix[:, np.arange(N)[:, None], self.cols] = values
                matrix = matrix.reshape(K * N, self.n)
            else:
                matrix = sp.csr_matrix((values.ravel(), np.tile(self.cols.ravel(), K),
                                        np.arange(0, values.size + 1, width)), shape=(K * N, self.n))
            self._orders[k] = matrix
        return self._orders[k]


def v_stage(net_v: np.ndarray, shape: tuple, bv: Basis, L: int) -> np.ndarray:
    """The net contracted along v for orders 0..L-1: rows[l] = (B_v^(l) P) arranged (nu, c * Nv).

    ``net_v`` is :func:`v_major` of a net of shape ``shape`` = (nu, nv, c). One product for all orders.
    """
    nu, _, c = shape
    rows = bv.orders(L - 1) @ net_v  # (L * Nv, nu * c)
    return np.ascontiguousarray(rows.reshape(L, bv.count, nu, c).transpose(0, 2, 3, 1)).reshape(L, nu, -1)


def u_stage(rows: np.ndarray, shape: tuple, bu: Basis, pairs) -> dict:
    """{(k, l): (c, Nu, Nv)} views: B_u^(k) rows[l], one product per order l for all k at once."""
    c = shape[2]
    Nu, Nv = bu.count, rows.shape[2] // c
    out = {}
    for l in range(rows.shape[0]):
        ks = [k for k, ll in pairs if ll == l]
        if ks:
            table = (bu.orders(max(ks)) @ rows[l]).reshape(-1, Nu, c, Nv)
            for k in ks:
                out[k, l] = np.moveaxis(table[k], 1, 0)
    return out


def grid_homogeneous(net_v: np.ndarray, shape: tuple, bu: Basis, bv: Basis, pairs) -> dict:
    """Derivatives of the net's coordinates on a tensor grid: {(k, l): (c, Nu, Nv)} (views).

    ``bu``, ``bv`` are the bases at the grid's u and v, of orders up to those in ``pairs``.
    """
    return u_stage(v_stage(net_v, shape, bv, max(l for _, l in pairs) + 1), shape, bu, pairs)


def scattered_table(net: np.ndarray, degree_u: int, knots_u: np.ndarray, degree_v: int, knots_v: np.ndarray,
                    u: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
    """Derivatives at points (u[i], v[i]): table (N, order + 1, order + 1, c), entry [:, k, l]."""
    p, q = degree_u, degree_v
    nu, nv = net.shape[:2]
    su = _find_span(p, knots_u, nu, u)
    sv = _find_span(q, knots_v, nv, v)
    Nu = _ders_basis(p, knots_u, su, u, order)
    Nv = _ders_basis(q, knots_v, sv, v, order)
    iu = su[:, None] - p + np.arange(p + 1)
    iv = sv[:, None] - q + np.arange(q + 1)
    local = net[iu[:, :, None], iv[:, None, :]]  # (N, p + 1, q + 1, c)
    return np.einsum("nka,nlb,nabc->nklc", Nu, Nv, local, optimize=True)


def components(table: np.ndarray, shape: tuple) -> dict:
    """A table (N, K, L, c) as {(k, l): (c,) + shape} views."""
    K, L, c = table.shape[1:]
    return {(k, l): np.moveaxis(table[:, k, l], -1, 0).reshape((c,) + shape)
            for k in range(K) for l in range(L)}


def quotient(A: dict) -> dict:
    """A4.4 on components: homogeneous {(k, l): (4, ...)} -> Cartesian {(k, l): (3, ...)}.

    S_kl = (A_kl - sum over (i, j) != (0, 0), i <= k, j <= l of C(k, i) C(l, j) w_ij S_(k-i)(l-j)) / w.
    ``A`` must hold every (i, j) below each of its keys (see :func:`closure`).
    """
    w = {kl: a[3] for kl, a in A.items()}
    S = {}
    for k, l in sorted(A):
        value = A[k, l][:3].copy()
        for i, j in A:
            if (i, j) != (0, 0) and i <= k and j <= l:
                value -= (comb(k, i) * comb(l, j)) * w[i, j] * S[k - i, l - j]
        S[k, l] = value / w[0, 0]
    return S


def table_from(D: dict, shape: tuple, order: int) -> np.ndarray:
    """{(k, l): (3,) + shape} -> table shape + (order + 1, order + 1, 3) (the public layout)."""
    out = np.empty(shape + (order + 1, order + 1, 3))
    for (k, l), value in D.items():
        if k <= order and l <= order:
            out[..., k, l, :] = np.moveaxis(value, 0, -1)
    return out
