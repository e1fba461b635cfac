"""Evaluation kernels of tensor-product (rational) B-spline surfaces (A3.5/A3.6, rational A4.4).

A control net ``net`` has shape (nu, nv, c): c = 3 Cartesian coordinates for a polynomial
surface, c = 4 homogeneous ones (w x, w y, w z, w) for a rational one. Derivatives are returned
as dictionaries ``{(k, l): array}`` holding d^(k+l) S / du^k dv^l with the coordinates on the
FIRST axis, shape (3,) + points: each coordinate is then a plain (Nu, Nv) array, which keeps the
differential geometry downstream (cross and dot products written out per coordinate) free of
strided last-axis arithmetic.

- Tensor grids: S_kl = B_u^(k) (P B_v^(l)T) with CSR basis matrices (p + 1 non-zeros per row):
  two sparse-times-dense products per (k, l), the dense work being only the output itself. When
  a basis is dense anyway (degree + 1 above a quarter of the control points: the report's degree
  99) dense matrices and BLAS are used instead.
- Scattered points: gather each point's (p + 1) x (q + 1) local control points and contract.
Neither loops over points in Python.
"""
from __future__ import annotations

from math import comb

import numpy as np

from .basis import _ders_basis, _find_span, basis_matrices

def closure(pairs) -> list:
    """Every (i, j) <= some requested (k, l), in lexicographic order (what the quotient rule needs)."""
    return sorted({(i, j) for k, l in pairs for i in range(k + 1) for j in range(l + 1)})


def v_major(net: np.ndarray) -> np.ndarray:
    """The net as an (nv, nu * c) matrix, the right-hand side of the first (v) product."""
    nu, nv, c = net.shape
    return np.ascontiguousarray(net.transpose(1, 0, 2)).reshape(nv, nu * c)


def grid_bases(degree: int, knots: np.ndarray, t: np.ndarray, order: int) -> list:
    """Basis matrices B^(0..order) at ``t``: CSR, or dense when degree + 1 exceeds a quarter of the
    control points (a dense basis gains nothing from sparse storage)."""
    n_ctrl = knots.size - degree - 1
    return list(basis_matrices(degree, knots, t, order, sparse=4 * (degree + 1) < n_ctrl))


def grid_homogeneous(net_v: np.ndarray, shape: tuple, Bu: list, Bv: list, pairs) -> dict:
    """Derivatives of the net's coordinates on a tensor grid: {(k, l): (c, Nu, Nv)}.

    ``net_v`` is :func:`v_major` of a net of shape ``shape`` = (nu, nv, c); ``Bu``, ``Bv`` the basis
    matrices of the grid's u and v (:func:`grid_bases`), of orders up to those in ``pairs``.
    """
    nu, _, c = shape
    Nu, Nv = Bu[0].shape[0], Bv[0].shape[0]
    out = {}
    for l in sorted({l for _, l in pairs}):
        rows = Bv[l] @ net_v  # (Nv, nu * c): the net contracted along v
        rows = np.ascontiguousarray(rows.reshape(Nv, nu, c).transpose(1, 2, 0)).reshape(nu, c * Nv)
        for k in sorted({k for k, ll in pairs if ll == l}):
            out[k, l] = np.moveaxis((Bu[k] @ rows).reshape(Nu, c, Nv), 1, 0)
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
    return {(k, l): np.moveaxis(table[:, k, l], -1, 0).reshape((c,) + shape) for k in range(K) for l in range(L)}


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
