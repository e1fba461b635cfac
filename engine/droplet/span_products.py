"""Products with a B-spline basis sampled span by span: the quadrature grids' u and v stages.

A Gauss-Legendre rule puts ng nodes on every knot span, and the p + 1 basis functions that live
on a span are the same for all its nodes. So the basis matrix B (S ng, n) of one direction is a
stack of dense (ng, p + 1) blocks, block s touching the control rows start_s .. start_s + p. When
the starts are consecutive (start_s = s: distinct interior knots, as loftings have), the inputs
a block needs are a sliding window over the control rows, and

- forward, B T: node rows of span s = block_s @ T[s : s + p + 1];
- backward, B^T A: control row l = (its column of the blocks touching it) @ A[(l - p) ng : (l + 1) ng],
  a window of (p + 1) ng consecutive node rows, for every row away from the ends;

each is one batched matrix product over strided views, without copies (2-2.5x faster than a CSR
product on a 64 x 64 droplet's volume rule). ``right`` and ``right_transposed`` are the same
products from the right, X B^T and Y B, for the u stage, whose samples are rows. A periodic
direction (folded onto its n distinct control rows) wraps: the forward input gets p rows appended
(``pad``), the backward's first p rows add the end of A. Rows near the ends take two small dense
products. A repeated knot, fewer than 2p spans or at most ``DENSE_ROWS`` control rows fall back
to plain dense products. Arrays are component-major: (k, rows, M), one basis order (value or
derivative) per component k.
"""
from __future__ import annotations

import numpy as np

from ..nurbs.basis import _ders_basis, _find_span


DENSE_ROWS = 16  # up to this many control rows a plain dense product is faster (10 x 10: 2x)


def span_basis(degree: int, knots: np.ndarray, nodes: np.ndarray, ng: int, fold: int | None):
    """Per knot span: the control indices its basis touches (S, p + 1) and the values and first
    derivatives of those basis functions at its ng nodes (S, ng, 2, p + 1) (The NURBS Book A2.1
    for the spans, A2.3 for the derivatives); read-only arrays (``LoftingBases.quadrature`` shares them)."""
    n = knots.size - degree - 1
    span = _find_span(degree, knots, n, nodes)
    values = _ders_basis(degree, knots, span, nodes, 1)
    first = span[::ng]
    index = first[:, None] - degree + np.arange(degree + 1)
    if fold is not None:
        index = index % fold
    out = (index, values.reshape(first.size, ng, 2, degree + 1))
    for a in out:
        a.setflags(write=False)
    return out


def dense_basis(index: np.ndarray, values: np.ndarray, width: int) -> np.ndarray:
    """The basis matrices (2, S ng, width) of values and first derivatives at all nodes, from the
    per-span bases of :func:`span_basis` (functions folded onto one column add up)."""
    spans, ng, orders, k = values.shape
    node = np.arange(spans * ng).reshape(spans, ng)
    flat = (np.arange(orders)[:, None] * (spans * ng) + node[:, :, None, None]) * width + index[:, None, None, :]
    return np.bincount(flat.ravel(), values.ravel(), orders * spans * ng * width).reshape(orders, spans * ng, width)


def _windows(a: np.ndarray, shape: tuple, strides: tuple) -> np.ndarray:
    """A strided view of the C-contiguous array ``a``; numpy checks that it stays inside ``a``, and
    it costs a tenth of numpy's as-strided helper, which matters at a few hundred calls a step."""
    return np.ndarray(shape, a.dtype, a, 0, strides)


class SpanProducts:
    """B T and B^T A for one direction's basis at ng nodes per span, one order per component.

    ``orders`` (k,): 0 for the values, 1 for the first derivatives, per component. ``count``: the
    number of distinct control rows n (a periodic basis is folded onto them when ``periodic``).
    ``basis``: :func:`span_basis` of these nodes when known.
    """

    def __init__(self, degree: int, knots: np.ndarray, nodes: np.ndarray, ng: int, count: int,
                 periodic: bool, orders: "list[int] | np.ndarray", basis: tuple | None = None):
        p, self.ng, self.count, self.periodic = degree, ng, count, periodic
        index, values = basis if basis is not None else span_basis(degree, knots, nodes, ng, count if periodic else None)
        S = index.shape[0]
        self.spans, self.width = S, p + 1
        self.pad = p if periodic else 0
        orders = np.asarray(orders, dtype=int)
        blocks = np.ascontiguousarray(values[:, :, orders, :].transpose(2, 0, 1, 3))  # (k, S, ng, p + 1)
        self._forward = blocks
        self._forward_t = np.ascontiguousarray(blocks.transpose(0, 1, 3, 2))  # (k, S, p + 1, ng): right()
        k, Q = orders.size, S * ng
        BT = np.zeros((k, count, Q))  # the transposed basis, dense: only its pieces are kept
        node = np.arange(Q).reshape(S, ng)
        for r in range(p + 1):
            BT[:, index[:, r, None], node] += blocks[..., r]
        consecutive = np.array_equal(index[:, 0], np.arange(S)) and S == (count if periodic else count - p)
        # plain dense products when spans repeat a start (a repeated knot), are too few to have
        # interior rows apart from the head and end rows, or so few that one dense product costs
        # less than the windowed product's four calls
        self._dense = BT if not consecutive or S < 2 * p or count <= DENSE_ROWS else None
        if self._dense is None:
            rows = np.arange(p, S)  # interior rows l: their nodes are the window (l - p) ng .. (l + 1) ng
            window = (rows[:, None] - p) * ng + np.arange((p + 1) * ng)
            self._interior = np.ascontiguousarray(BT[:, rows[:, None], window][:, :, None, :])
            self._interior_t = np.ascontiguousarray(self._interior.transpose(0, 1, 3, 2))  # right_transposed()
            self._head = np.ascontiguousarray(BT[:, :p, :p * ng])  # rows 0 .. p - 1 from the first nodes,
            self._end = np.ascontiguousarray(BT[:, :p, Q - p * ng:] if periodic  # wrapped from the last ones
                                             else BT[:, S:, Q - p * ng:])  # (open) rows S .. n - 1

    def forward(self, T: np.ndarray) -> np.ndarray:
        """B T: T (k, count + pad, M) -> (k, S ng, M). A periodic T's last ``pad`` rows are
        overwritten with its first ones (the wrapped control rows)."""
        k, rows, M = T.shape
        if self._dense is not None:
            return np.matmul(self._dense.transpose(0, 2, 1), T[:, :self.count])
        if self.pad:
            T[:, self.count:] = T[:, :self.pad]
        T = np.ascontiguousarray(T)
        sk, sr, sm = T.strides
        view = _windows(T, (k, self.spans, self.width, M), (sk, sr, sr, sm))
        out = np.matmul(self._forward, view)  # (k, S, ng, M)
        return out.reshape(k, self.spans * self.ng, M)

    def backward(self, A: np.ndarray) -> np.ndarray:
        """B^T A: A (k, S ng, M) -> (k, count, M)."""
        A = np.ascontiguousarray(A)
        k, Q, M = A.shape
        if self._dense is not None:
            return np.matmul(self._dense, A)
        p, ng, S = self.width - 1, self.ng, self.spans
        out = np.empty((k, self.count, M))
        sk, sr, sm = A.strides
        view = _windows(A, (k, S - p, self.width * ng, M), (sk, ng * sr, sr, sm))
        np.matmul(self._interior, view, out=out[:, p:S, None, :])
        np.matmul(self._head, A[:, :p * ng], out=out[:, :p])
        if self.periodic:
            out[:, :p] += np.matmul(self._end, A[:, Q - p * ng:])
        else:
            np.matmul(self._end, A[:, Q - p * ng:], out=out[:, S:])
        return out

    def right(self, X: np.ndarray, k: int, out: np.ndarray | None = None) -> np.ndarray:
        """X B_k^T for an open direction: X (R, count) -> (R, S ng), the basis of component k
        (into ``out``, C-contiguous (R, S ng), when given)."""
        if self._dense is not None:
            return np.matmul(X, self._dense[k], out=out)
        if self.periodic:
            raise ValueError("right products are for open directions")
        R = X.shape[0]
        X = np.ascontiguousarray(X)
        sr, sc = X.strides
        view = _windows(X, (self.spans, R, self.width), (sc, sr, sc))
        out = np.empty((R, self.spans * self.ng)) if out is None else out
        np.matmul(view, self._forward_t[k], out=out.reshape(R, self.spans, self.ng).transpose(1, 0, 2))
        return out

    def right_all(self, X: np.ndarray) -> np.ndarray:
        """X B_k^T for every component k at once: X (R, count) -> (k, R, S ng)."""
        if self._dense is not None:
            return np.matmul(X, self._dense)
        out = np.empty((len(self._forward), X.shape[0], self.spans * self.ng))
        for k in range(len(out)):
            self.right(X, k, out[k])
        return out

    def right_transposed_sum(self, Y: np.ndarray) -> np.ndarray:
        """sum_k Y[k] B_k: Y (k, R, S ng) -> (R, count)."""
        if self._dense is not None:
            return np.matmul(Y, self._dense.transpose(0, 2, 1)).sum(axis=0)
        out = self.right_transposed(Y[0], 0)
        for k in range(1, len(Y)):
            out += self.right_transposed(Y[k], k)
        return out

    def right_transposed(self, Y: np.ndarray, k: int) -> np.ndarray:
        """Y B_k for an open direction: Y (R, S ng) -> (R, count)."""
        if self._dense is not None:
            return Y @ self._dense[k].T
        if self.periodic:
            raise ValueError("right products are for open directions")
        p, ng, S = self.width - 1, self.ng, self.spans
        Y = np.ascontiguousarray(Y)
        R, Q = Y.shape
        out = np.empty((R, self.count))
        sr, sc = Y.strides
        view = _windows(Y, (S - p, R, self.width * ng), (ng * sc, sr, sc))
        np.matmul(view, self._interior_t[k], out=out[:, p:S].T[:, :, None])
        np.matmul(Y[:, :p * ng], self._head[k].T, out=out[:, :p])
        np.matmul(Y[:, Q - p * ng:], self._end[k].T, out=out[:, S:])
        return out
