"""Every real root of many polynomials on [0, 1], each bracketed alone (Bernstein subdivision).

A polynomial of degree d written in the Bernstein basis on an interval,
sum_j b_j C(d, j) t^j (1 - t)^(d - j), has at most as many roots inside the interval as its
coefficients b_j change sign, and as many modulo 2 (Descartes' rule of signs in Bernstein form;
Lane & Riesenfeld 1981, the variation-diminishing property of Bezier curves, The NURBS Book
section 1.3). So an interval whose coefficients keep one sign holds no root, one whose
coefficients change sign once holds exactly one (and its end values, b_0 and b_d, differ in sign),
and any other is halved by de Casteljau's algorithm (The NURBS Book A1.5: both halves'
coefficients are fixed linear maps of the whole's) until each piece is one or the other.

Unlike sign changes between samples, this cannot miss two roots that lie close together: a contact
line that grazes a step edge, crossing it twice within a sliver, is cut at both crossings.
"""
from __future__ import annotations

from functools import lru_cache
from math import comb

import numpy as np

MAX_DEPTH = 30  # halvings at most: two roots closer than 2^-30 of the interval count as none (a tangency)


@lru_cache(maxsize=16)
def _maps(d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(power -> Bernstein, Bernstein -> left half, Bernstein -> right half), each (d + 1, d + 1), for
    coefficient rows multiplied from the right (``B @ M``)."""
    to_b = np.zeros((d + 1, d + 1))
    left = np.zeros((d + 1, d + 1))
    right = np.zeros((d + 1, d + 1))
    for j in range(d + 1):
        for i in range(j + 1):
            to_b[i, j] = comb(j, i) / comb(d, i)  # b_j = sum_{i <= j} C(j, i) / C(d, i) a_i
            left[i, j] = comb(j, i) * 0.5 ** j  # b^L_j = sum_{i <= j} C(j, i) 2^-j b_i
        for i in range(j, d + 1):
            right[i, j] = comb(d - j, i - j) * 0.5 ** (d - j)  # b^R_j = sum_{i >= j} C(d-j, i-j) 2^-(d-j) b_i
    for a in (to_b, left, right):
        a.setflags(write=False)
    return to_b, left, right


def bracket_roots(power: np.ndarray, zero: np.ndarray) -> tuple[np.ndarray, ...]:
    """Brackets of the real roots in [0, 1] of the polynomials ``power`` (N, d + 1), lowest power first.

    ``zero`` (N,): a size of |g| below which a piece is rounding (a curve lying along the line it is
    tested against); such a piece is a bracket when its end values differ in sign and none otherwise,
    as is a piece still holding several roots after ``MAX_DEPTH`` halvings.

    Returns (rows, lo, hi, g_lo, g_hi, start), one entry per root (r,): the polynomial's row, the
    bracket [lo, hi], the polynomial's values at its ends (opposite signs, or one of them zero) and
    where the bracket's control polygon crosses zero (a start for refinement). A root
    at 0 or 1 exactly is found by the piece on whose side the polynomial is positive; a tangency is
    found twice or not at all.
    """
    N, k = power.shape
    to_b, left, right = _maps(k - 1)
    B = power @ to_b
    rows, lo = np.arange(N), np.zeros(N)
    found = []  # (rows, lo, hi, g_lo, g_hi, start) per depth
    for depth in range(MAX_DEPTH + 1):
        width = 0.5 ** depth
        positive = B > 0
        flip = positive[:, 1:] != positive[:, :-1]
        changes = flip.sum(axis=1)
        one, many = changes == 1, changes > 1
        if one.any():
            Bo, lo_o = B[one], lo[one]
            found.append((rows[one], lo_o, lo_o + width, Bo[:, 0], Bo[:, -1],
                          lo_o + width * _polygon_root(Bo, flip[one])))
        if not many.any():
            break
        B, rows, lo, positive = B[many], rows[many], lo[many], positive[many]
        stop = np.abs(B).max(axis=1) <= zero[rows] if depth < MAX_DEPTH else np.ones(len(B), bool)
        if stop.any():  # rounding, or still several roots this close: decided by the end values
            ends = stop & (positive[:, 0] != positive[:, -1])
            lo_e = lo[ends]
            found.append((rows[ends], lo_e, lo_e + width, B[ends, 0], B[ends, -1], lo_e + 0.5 * width))
            B, rows, lo = B[~stop], rows[~stop], lo[~stop]
            if not len(B):
                break
        B = np.concatenate([B @ left, B @ right])
        rows = np.concatenate([rows, rows])
        lo = np.concatenate([lo, lo + 0.5 * width])
    if len(found) == 1:
        return found[0]
    if not found:
        empty = np.zeros(0)
        return np.zeros(0, int), empty, empty, empty, empty, empty
    return tuple(np.concatenate(parts) for parts in zip(*found))


def _polygon_root(B: np.ndarray, flip: np.ndarray) -> np.ndarray:
    """Where the Bernstein control polygon of each row crosses zero (``flip``: where its coefficients
    change sign, once), as a fraction of the interval: the root to second order in the interval's
    width, a start for Newton-type steps."""
    d = B.shape[1] - 1
    rows = np.arange(len(B))
    j = flip.argmax(axis=1)
    b0, b1 = B[rows, j], B[rows, j + 1]
    return (j + b0 / np.where(b0 == b1, 1.0, b0 - b1)) / d
