"""B-spline basis functions: knot spans, values and derivatives, basis matrices.

Everything here is vectorised over the parameter values: the loops run over the degree
(a handful of iterations), never over points.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from .validation import check_degree, check_knot_vector, check_order, finite_array


def _n_ctrl(degree: int, knots: np.ndarray) -> int:
    return knots.size - degree - 1


def find_span(degree: int, knots, u) -> np.ndarray:
    """Knot span index of each parameter (The NURBS Book A2.1, vectorised).

    Returns ``s`` with ``knots[s] <= u < knots[s + 1]`` and ``degree <= s <= n - 1`` for n control
    points. ``u`` equal to the end of the domain maps to the last non-empty span, so that the
    curve's end point is reached. Parameters outside the domain [U[p], U[n]] raise ValueError.
    """
    p = check_degree(degree, minimum=0)
    U, n = check_knot_vector(knots, p)
    u = finite_array(u, "u")
    _check_domain(U, p, n, u)
    return _find_span(p, U, n, u)


def _check_domain(U: np.ndarray, p: int, n: int, u: np.ndarray) -> None:
    """Parameters outside the knot domain [U[p], U[n]] (beyond rounding) raise ValueError."""
    lo, hi = U[p], U[n]
    tol = 1e-12 * max(1.0, abs(lo), abs(hi))
    if u.size and (u.min() < lo - tol or u.max() > hi + tol):
        raise ValueError(f"u must lie in the knot domain [{lo}, {hi}], got values in [{u.min()}, {u.max()}]")


def _find_span(p: int, U: np.ndarray, n: int, u: np.ndarray) -> np.ndarray:
    span = np.searchsorted(U, u, side="right") - 1
    last = n - 1
    while U[last] >= U[last + 1]:  # last non-empty span (skips repeated end knots)
        last -= 1
    return np.clip(span, p, last)


def basis_functions(degree: int, knots, u, order: int = 0) -> np.ndarray:
    """Non-zero basis functions and their derivatives (A2.2, A2.3), shape ``(..., order + 1, degree + 1)``.

    Entry ``[..., k, j]`` is the k-th derivative of N_{s - p + j, p} at u, with s the span from
    :func:`find_span`. Derivatives above the degree are zero.
    """
    p = check_degree(degree, minimum=0)
    order = check_order(order)
    U, _ = check_knot_vector(knots, p)
    span = find_span(p, U, u)
    u = np.asarray(u, dtype=float)
    return _ders_basis(p, U, span.ravel(), np.clip(u.ravel(), U[p], U[-p - 1]), order).reshape(
        u.shape + (order + 1, p + 1))


def _ders_basis(p: int, U: np.ndarray, span: np.ndarray, u: np.ndarray, order: int) -> np.ndarray:
    """A2.3 DersBasisFuns for arrays ``span``, ``u`` of shape (N,): returns (N, order + 1, p + 1).

    Vectorised over the points and over the function index r as well: the triangle of A2.2 is
    built one degree j at a time from the previous one (N_r^j = right_{r+1} t_r + left_{j-r+1} t_{r-1},
    t_r = N_r^(j-1) / (right_{r+1} + left_{j-r})), keeping only the degrees p - order .. p that the
    derivatives need, and A2.3's coefficients a_kj for all r at once, with the entries whose
    lower-degree function vanishes (the book's j1 .. j2 limits) set to zero. O(p + order) array
    operations instead of O(p^2), and O(N p) memory instead of the (N, p + 1, p + 1) table:
    degree 99 at 15 000 points would otherwise take 1.2 GB.
    """
    N = u.size
    j = np.arange(1, p + 1)
    left = np.zeros((N, p + 1))
    right = np.zeros((N, p + 1))
    left[:, 1:] = u[:, None] - U[span[:, None] + 1 - j]
    right[:, 1:] = U[span[:, None] + j] - u[:, None]
    kept = {}  # degree -> (N, degree + 1) non-zero basis functions of that degree
    B = np.ones((N, 1))
    for deg in range(1, p + 1):
        if deg - 1 >= p - order:
            kept[deg - 1] = B
        temp = B / (right[:, 1:deg + 1] + left[:, deg:0:-1])
        nxt = np.empty((N, deg + 1))
        np.multiply(right[:, 1:deg + 1], temp, out=nxt[:, :deg])
        nxt[:, deg] = 0.0
        nxt[:, 1:] += left[:, deg:0:-1] * temp
        B = nxt
    ders = np.zeros((N, order + 1, p + 1))
    ders[:, 0] = B
    if order == 1 and p >= 1:  # the first derivative straight from the last step's ratios (Eq. 2.9)
        # N'_r = p (t_(r-1) - t_r), t_r = N_r^(p-1) / (U[s+r+1] - U[s+r+1-p]): the triangle's last temp
        ders[:, 1, 1:] = temp
        ders[:, 1, :-1] -= temp
        ders[:, 1] *= p
        return ders
    a = np.ones((N, p + 1, 1))  # a_0,0 = 1 for every r
    factor = 1.0
    for k in range(1, min(order, p) + 1):
        pk = p - k
        valid, mc = _coefficient_indices(p, k)
        den = right[:, mc + 1] + left[:, pk + 1 - mc]  # knot differences U[i+p+j-k+1] - U[i+j]
        step = np.zeros((N, p + 1, k + 1))  # a_(k-1),j - a_(k-1),(j-1), zero outside 0..k-1
        step[:, :, :k] = a
        step[:, :, 1:] -= a
        off = ~(valid & (den != 0))
        np.copyto(den, 1.0, where=off)
        a = np.divide(step, den, out=step)
        np.copyto(a, 0.0, where=off)  # 0/0 = 0, and the book's j1 .. j2 limits
        ders[:, k] = np.einsum("nrj,nrj->nr", a, np.where(valid, kept[pk][:, mc], 0.0))
        factor *= pk + 1
        ders[:, k] *= factor
    return ders


@lru_cache(maxsize=None)
def _coefficient_indices(p: int, k: int) -> tuple[np.ndarray, np.ndarray]:
    """For A2.3's a_kj at every r (rows) and j (columns): whether the degree p - k function it
    meets, m = r - k + j, exists (0 <= m <= p - k), and m clipped into that range."""
    m = np.arange(p + 1)[:, None] - k + np.arange(k + 1)
    return (m >= 0) & (m <= p - k), np.clip(m, 0, p - k)


def _safe_div(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """Division with the B-spline convention 0/0 = 0 (repeated knots give zero-length spans)."""
    out = np.zeros_like(num)
    np.divide(num, den, out=out, where=den != 0)
    return out


def basis_matrices(degree: int, knots, u, order: int = 0, fold: int | None = None,
                   sparse: bool = False):
    """Basis matrices B_k[i, j] = d^k N_j / du^k (u_i) for k = 0..order.

    Returns an array of shape (order + 1, len(u), n) (or a list of CSR matrices with
    ``sparse=True``). ``fold`` = number of distinct control points of a periodic basis whose
    control polygon is wrapped (the last ``degree`` control points repeat the first ones): the
    wrapped columns are added onto the columns they repeat, giving an (len(u), fold) matrix.
    Tensor-grid evaluation is then ``B_u @ P @ B_v.T``: two small dense products.
    """
    p = check_degree(degree, minimum=0)
    order = check_order(order)
    U, n = check_knot_vector(knots, p)
    if fold is not None:
        fold = check_degree(fold, "fold", minimum=1)
        if fold > n:
            raise ValueError(f"fold must be between 1 and the number of control points ({n}), got {fold}")
    u = np.atleast_1d(finite_array(u, "u")).ravel()
    _check_domain(U, p, n, u)
    span = _find_span(p, U, n, u)
    vals = _ders_basis(p, U, span, np.clip(u, U[p], U[n]), order)
    cols = span[:, None] - p + np.arange(p + 1)
    width = n
    if fold is not None:
        cols = cols % fold
        width = fold
    rows = np.broadcast_to(np.arange(u.size)[:, None], cols.shape)
    # a folded basis narrower than the degree wraps one row onto itself: those entries must add up
    repeats = fold is not None and fold < p + 1
    if sparse:
        if repeats:
            return [sp.csr_matrix((vals[:, k].ravel(), (rows.ravel(), cols.ravel())), shape=(u.size, width))
                    for k in range(order + 1)]
        # p + 1 entries per row, in ascending columns unless folded: build the CSR arrays directly
        indptr = np.arange(0, (p + 1) * (u.size + 1), p + 1)
        out = [sp.csr_matrix((vals[:, k].ravel(), cols.ravel(), indptr), shape=(u.size, width))
               for k in range(order + 1)]
        if fold is not None:
            for m in out:
                m.sort_indices()
        return out
    out = np.zeros((order + 1, u.size, width))
    if repeats:
        for k in range(order + 1):
            np.add.at(out[k], (rows, cols), vals[:, k])
    else:
        out[:, rows, cols] = vals.transpose(1, 0, 2)
    return out
