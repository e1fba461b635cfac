"""Evaluation kernels of tensor-product (rational) B-spline surfaces (A3.5/A3.6, rational A4.4).

A control net ``net`` has shape (nu, nv, c): c = 3 Cartesian coordinates for a polynomial
surface, c = 4 homogeneous ones (w x, w y, w z, w) for a rational one. Derivatives are returned
as dictionaries ``{(k, l): array}`` holding d^(k+l) S / du^k dv^l with the coordinates on the
FIRST axis, shape (3,) + points: each coordinate is then a plain (Nu, Nv) array, which keeps the
differential geometry downstream (cross and dot products written out per coordinate) free of
strided last-axis arithmetic.

- Tensor grids: S_kl = B_u^(k) (P B_v^(l)T), one product along v for all orders l and one along
  u per order l for all orders k. The basis of each direction is kept as dense bands over the few
  control points each run of parameters touches (:class:`Basis`), so every product is a handful
  of small BLAS products. At these sizes the cost is not the arithmetic but Python overhead and
  the page faults of fresh output arrays (each new megabyte costs ~0.25 ms).
- Scattered points: gather each point's (p + 1) x (q + 1) local control points and contract.
Neither loops over points in Python.
"""
from __future__ import annotations

from math import comb

import numpy as np

from .basis import _ders_basis, _find_span


def closure(pairs) -> list:
    """Every (i, j) <= some requested (k, l), in lexicographic order (what the quotient rule needs)."""
    return sorted({(i, j) for k, l in pairs for i in range(k + 1) for j in range(l + 1)})


def v_major(net: np.ndarray) -> np.ndarray:
    """The net as an (nv, nu * c) matrix, the right-hand side of the first (v) product."""
    nu, nv, c = net.shape
    return np.ascontiguousarray(net.transpose(1, 0, 2)).reshape(nv, nu * c)


BAND = 12  # parameters per dense band of a Basis


class Basis:
    """Basis functions of orders 0..order at ``count`` parameters, as dense bands.

    Each run of ``BAND`` consecutive parameters is stored densely over the ``width`` control
    points from its first one: ``dense[i, k, j]`` = d^k N_(first + j) / dt^k at parameter i.
    Sorted parameters touch few control points (about BAND n / count + p + 1 of the n), so
    :meth:`product`, the basis matrix times a right-hand side, is one small dense product per
    run, which BLAS does several times faster than a sparse product does its p + 1 non-zeros per
    row (and without scipy's per-call cost). A dense basis (degree + 1 near n, as at the report's
    degree 99) is one band as wide as the net. :meth:`block` gives the basis at parameters
    start..stop without re-evaluating anything.
    """

    def __init__(self, degree: int, knots: np.ndarray, t: np.ndarray, order: int):
        n = knots.size - degree - 1
        t = np.clip(t, knots[degree], knots[n])
        span = _find_span(degree, knots, n, t)
        self.dense, self.runs = _bands(_ders_basis(degree, knots, span, t, order), span - degree, n)
        self.count, self.order = t.size, order

    def block(self, start: int, stop: int) -> "Basis":
        part = object.__new__(Basis)
        part.dense = self.dense[start:stop]
        part.count, part.order = part.dense.shape[0], self.order
        part.runs = [(max(a, start) - start, min(b, stop) - start, first)
                     for a, b, first in self.runs if a < stop and b > start]
        return part

    def product(self, k: int, rhs: np.ndarray, empty=np.empty) -> np.ndarray:
        """The basis rows of orders 0..k times ``rhs`` (n, m): (k + 1, count, m), a view of memory
        from ``empty`` (np.empty, or a workspace's: see engine.nurbs.workspace)."""
        dense = self.dense if k == self.order else np.ascontiguousarray(self.dense[:, :k + 1])
        N, K, width = dense.shape
        out = empty((N, K, rhs.shape[1]))
        for start, stop, first in self.runs:
            np.matmul(dense[start:stop].reshape(-1, width), rhs[first:first + width],
                      out=out[start:stop].reshape(-1, rhs.shape[1]))
        return out.transpose(1, 0, 2)


def _bands(values: np.ndarray, first_col: np.ndarray, n: int) -> tuple[np.ndarray, list]:
    """The bands of :class:`Basis` from the non-zero basis values (N, K, p + 1) of each parameter
    and the index of its first non-zero function (N,): dense (N, K, width) and the runs,
    [(start, stop, first control point)], one width for all (the last runs shifted back)."""
    N, K, nonzero = values.shape
    if N == 0:
        return np.zeros((0, K, nonzero)), []
    starts = np.arange(0, N, BAND)
    lo = np.minimum.reduceat(first_col, starts)
    width = int((np.maximum.reduceat(first_col, starts) - lo).max()) + nonzero
    lo = np.minimum(lo, n - width)
    dense = np.zeros((N, K, width))
    offset = (first_col - np.repeat(lo, BAND)[:N])[:, None] + np.arange(nonzero)
    dense[np.arange(N)[:, None, None], np.arange(K)[:, None], offset[:, None, :]] = values
    return dense, [(int(a), min(int(a) + BAND, N), int(first)) for a, first in zip(starts, lo)]


def v_stage(net_v: np.ndarray, shape: tuple, bv: Basis, L: int, empty=np.empty) -> np.ndarray:
    """The net contracted along v for orders 0..L-1: rows[l] = (B_v^(l) P) arranged (nu, c * Nv).

    ``net_v`` is :func:`v_major` of a net of shape ``shape`` = (nu, nv, c); memory from ``empty``.
    """
    nu, _, c = shape
    product = bv.product(L - 1, net_v, empty).reshape(L, bv.count, nu, c)
    rows = empty((L, nu, c, bv.count))
    rows[...] = product.transpose(0, 2, 3, 1)
    return rows.reshape(L, nu, -1)


def u_stage(rows: np.ndarray, shape: tuple, bu: Basis, pairs, empty=np.empty) -> dict:
    """{(k, l): (c, Nu, Nv)} views: B_u^(k) rows[l], one product per order l for all k at once
    (memory from ``empty``)."""
    c = shape[2]
    Nu, Nv = bu.count, rows.shape[2] // c
    out = {}
    for l in range(rows.shape[0]):
        ks = [k for k, ll in pairs if ll == l]
        if ks:
            table = bu.product(max(ks), rows[l], empty).reshape(-1, Nu, c, Nv)
            for k in ks:
                out[k, l] = table[k].transpose(1, 0, 2)  # (not np.moveaxis: 10 times its cost here)
    return out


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
