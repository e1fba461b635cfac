"""Knot spans and B-spline basis functions (A2.1-A2.3) against independent references.

References: the worked Example 2.3 of The NURBS Book, and scipy.interpolate.BSpline (de Boor's
recursion, an independent implementation) for random knot vectors with repeated knots.
"""
import numpy as np
import pytest
from scipy.interpolate import BSpline

from engine.nurbs import averaged, basis_functions, basis_matrices, clamped_uniform, find_span, periodic

EX23_KNOTS = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]


def test_ex23_span_and_basis():
    """The NURBS Book Ex2.3: u = 5/2 lies in span 4 with N = (1/8, 3/4, 1/8), N' and N'' as printed."""
    assert find_span(2, EX23_KNOTS, 2.5) == 4
    ders = basis_functions(2, EX23_KNOTS, 2.5, order=2)
    assert ders.shape == (3, 3)
    np.testing.assert_allclose(ders[0], [1 / 8, 3 / 4, 1 / 8], rtol=0, atol=1e-15)
    np.testing.assert_allclose(ders[1], [-1 / 2, 0, 1 / 2], rtol=0, atol=1e-15)
    np.testing.assert_allclose(ders[2], [1, -2, 1], rtol=0, atol=1e-15)


def test_ex23_first_derivatives_alone():
    """Order 1 (its own shortcut in A2.3) gives Ex2.3's printed N' too."""
    ders = basis_functions(2, EX23_KNOTS, 2.5, order=1)
    np.testing.assert_allclose(ders, [[1 / 8, 3 / 4, 1 / 8], [-1 / 2, 0, 1 / 2]], rtol=0, atol=1e-15)


def test_ex23_derivatives_above_degree_vanish():
    ders = basis_functions(2, EX23_KNOTS, 2.5, order=4)
    assert ders.shape == (5, 3)
    assert np.all(ders[3:] == 0)


def test_find_span_vectorised_and_domain_end():
    """knots[s] <= u < knots[s + 1]; u at the last knot belongs to the last non-empty span (not 8)."""
    u = np.array([0.0, 0.5, 1.0, 2.5, 3.999, 4.0, 4.5, 5.0])
    spans = find_span(2, EX23_KNOTS, u)
    np.testing.assert_array_equal(spans, [2, 2, 3, 4, 5, 7, 7, 7])
    assert find_span(2, EX23_KNOTS, u.reshape(2, 4)).shape == (2, 4)


def test_find_span_unclamped_end():
    """An unclamped knot vector: domain [U[p], U[n]] = [2, 5]; its end maps to span n - 1 = 4."""
    U = np.arange(8.0)
    np.testing.assert_array_equal(find_span(2, U, [2.0, 3.5, 5.0]), [2, 3, 4])


def _random_knots(rng, degree, n_ctrl, repeat=True):
    interior = np.sort(rng.random(n_ctrl - degree - 1))
    if repeat and interior.size >= 3:  # a knot of multiplicity `degree` (the lowest continuity allowed)
        interior[1:1 + min(degree, interior.size - 1)] = interior[1]
        interior.sort()
    return np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])


@pytest.mark.parametrize("degree", [1, 2, 3, 5])
@pytest.mark.parametrize("first_only", [False, True])
def test_basis_functions_match_scipy(degree, first_only):
    """Non-zero basis functions and derivatives equal scipy's BSpline basis (an independent recursion);
    ``first_only``: order 1, which takes the first derivative straight from the basis triangle
    instead of A2.3's general recursion."""
    rng = np.random.default_rng(degree)
    n = degree + 7
    U = _random_knots(rng, degree, n)
    u = np.concatenate([rng.random(200), U[degree:n + 1]])  # random points and every knot, both ends
    order = 1 if first_only else degree + 1
    ours = basis_functions(degree, U, u, order=order)
    assert ours.shape == (u.size, order + 1, degree + 1)
    spans = find_span(degree, U, u)
    reference = BSpline(U, np.eye(n), degree)
    for k in range(order + 1):
        full = reference(u, nu=k)  # (len(u), n): every basis function
        local = np.take_along_axis(full, spans[:, None] - degree + np.arange(degree + 1), axis=1)
        scale = max(1.0, np.abs(full).max())
        np.testing.assert_allclose(ours[:, k], local, rtol=0, atol=1e-11 * scale, err_msg=f"order {k}")
        # the non-zero functions are all of them: nothing is lost outside the local window
        np.testing.assert_allclose(local.sum(axis=1), full.sum(axis=1), rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_basis_matrices_match_scipy(degree):
    rng = np.random.default_rng(10 + degree)
    n = degree + 9
    U = _random_knots(rng, degree, n)
    u = np.sort(np.concatenate([[0.0, 1.0], rng.random(50)]))
    B = basis_matrices(degree, U, u, order=2)
    assert B.shape == (3, u.size, n)
    reference = BSpline(U, np.eye(n), degree)
    for k in range(3):
        expected = reference(u, nu=k)
        np.testing.assert_allclose(B[k], expected, rtol=0, atol=1e-10 * max(1.0, np.abs(expected).max()))
    sparse = basis_matrices(degree, U, u, order=2, sparse=True)
    for k in range(3):
        np.testing.assert_allclose(sparse[k].toarray(), reference(u, nu=k), rtol=0,
                                   atol=1e-10 * max(1.0, np.abs(B[k]).max()))


def test_basis_matrices_fold_adds_wrapped_columns():
    """A periodic basis with n distinct control points: wrapped column n + j is added onto column j."""
    n, p = 7, 3
    U = periodic(np.arange(n) / n, p)
    u = np.linspace(0, 1, 40, endpoint=False)
    full = BSpline(U, np.eye(n + p), p)(u)
    expected = full[:, :n].copy()
    expected[:, :p] += full[:, n:]
    folded = basis_matrices(p, U, u, fold=n)[0]
    np.testing.assert_allclose(folded, expected, rtol=0, atol=1e-14)
    np.testing.assert_allclose(folded.sum(axis=1), 1.0, rtol=0, atol=1e-14)


def test_clamped_uniform_is_the_open_knot_vector():
    np.testing.assert_array_equal(clamped_uniform(6, 3), [0, 0, 0, 0, 1 / 3, 2 / 3, 1, 1, 1, 1])
    np.testing.assert_array_equal(clamped_uniform(3, 2), [0, 0, 0, 1, 1, 1])


def test_averaged_knots_eq_9_8():
    """U[j + p] = (t_j + ... + t_{j+p-1}) / p, written out term by term."""
    rng = np.random.default_rng(3)
    t = np.concatenate([[0.0], np.sort(rng.random(8)), [1.0]])
    for p in (1, 2, 3, 4):
        n = t.size
        expected = [0.0] * (p + 1) + [sum(t[j:j + p]) / p for j in range(1, n - p)] + [1.0] * (p + 1)
        np.testing.assert_allclose(averaged(t, p), expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
def test_periodic_knots_are_periodic(p):
    """Knot differences repeat with period n and the domain [U[p], U[p + n]] is one period."""
    rng = np.random.default_rng(p)
    n = 9
    t = np.sort(rng.random(n)) * 0.9
    U = periodic(t, p)
    assert U.size == n + 2 * p + 1
    np.testing.assert_allclose(U[n:] - U[:-n], 1.0, rtol=0, atol=1e-15)
    assert U[p + n] - U[p] == pytest.approx(1.0, abs=1e-15)
    assert np.all(np.diff(U) > 0)
