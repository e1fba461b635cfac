"""Root bracketing by Bernstein subdivision, against polynomials built from their roots."""
import numpy as np
import pytest

from engine.nurbs.bernstein_roots import bracket_roots


def from_roots(roots, scale=1.0):
    """Power coefficients, lowest first, of scale * prod (s - r)."""
    return scale * np.poly(roots)[::-1]


@pytest.mark.parametrize("degree", [3, 6])
def test_every_root_in_the_interval_is_bracketed_alone(degree):
    """Random polynomials with roots inside [0, 1] (some pairs 1e-4 .. 1e-6 apart, their dips far
    above rounding) and outside it: one bracket per root inside, holding it, with end values of
    opposite signs; none for the others."""
    rng = np.random.default_rng(7)
    rows, truth = [], []
    for k in range(200):
        inside = rng.uniform(0.02, 0.98, rng.integers(0, degree + 1))
        if len(inside) >= 2 and k % 2:
            inside[1] = inside[0] + 10.0 ** -rng.uniform(4, 6)  # a close pair: a line grazing an edge
        outside = rng.uniform(1.2, 3.0, degree - len(inside)) * rng.choice([-1, 1], degree - len(inside))
        rows.append(from_roots(np.concatenate([inside, outside]), rng.uniform(0.1, 10)))
        truth.append(np.sort(inside))
    row, lo, hi, g_lo, g_hi, start = bracket_roots(np.array(rows), np.full(len(rows), 1e-15))
    assert np.all((g_lo <= 0) != (g_hi <= 0))
    assert np.all((lo <= start) & (start <= hi))
    for k, roots in enumerate(truth):
        mine = row == k
        order = np.argsort(lo[mine])
        a, b = lo[mine][order], hi[mine][order]
        assert len(a) == len(roots), k
        assert np.all((a <= roots) & (roots <= b)), k
        assert np.all(b[:-1] <= a[1:]), k  # disjoint brackets


def test_roots_at_the_ends_and_tangencies():
    """A root at 0 is found once (by the side where the polynomial is positive just after it); a
    double root (a tangency) is found twice or not at all, never once; a polynomial that is
    rounding everywhere (a line along an edge) gives a bracket only if its end values differ."""
    P = np.array([from_roots([0.0, 2.0, 3.0]), from_roots([0.5, 0.5, 2.0]), [1e-17, -3e-17, 3e-17, 0.0]])
    row, lo, hi, *_ = bracket_roots(P, np.array([1e-15, 1e-15, 1e-15]))
    assert np.count_nonzero(row == 0) == 1 and lo[row == 0][0] == 0.0
    assert np.count_nonzero(row == 1) in (0, 2)
    assert np.count_nonzero(row == 2) == 0
