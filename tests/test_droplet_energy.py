"""The solver's energy model: exact gradients, the exact volume polynomial, and closed forms.

The solver trusts ``EnergyModel`` for every number it reports and every step it takes, so its
gradients are checked against central differences of its own energy (a quadratic error in the
difference step, hence the two step sizes), and the volume polynomials against direct evaluation.
"""
import math

import numpy as np
import pytest

from engine.droplet import bump_perturbation, quartic_dome, spherical_cap
from engine.droplet.energy import EnergyModel, solve_cubic_nearest


def _stripes(x, y):
    """A patterned substrate: the Young angle varies between 50 and 70 degrees along x."""
    return 60.0 + 10.0 * np.sin(3.0 * x + 0.5 * y)


CASES = {
    "pinned cap": lambda: bump_perturbation(spherical_cap(12, volume=1.0, base_radius=1.0), 0.1, 0.4),
    "free cap, gravity": lambda: bump_perturbation(
        spherical_cap(12, volume=1.0, contact_line="free", young_angle=70.0, gravity=2.0), 0.1, 0.4),
    "free cap, patterned substrate": lambda: _with_field(bump_perturbation(
        spherical_cap(10, volume=1.0, contact_line="free", young_angle=60.0), 0.08, 0.5)),
    "square dome, degree 2": lambda: quartic_dome(9, degree=2, gravity=1.0),
}


def _with_field(drop):
    return drop.with_physics(young_angle_field=_stripes)


def _energy_volume(model, P, physics):
    ev = model.evaluate(P, physics, gradient=False)
    return ev.energy, ev.volume


def _case(name):
    """A case's droplet, its energy model and its control points."""
    drop = CASES[name]()
    return drop, EnergyModel(drop), drop.control_points


@pytest.mark.parametrize("name", CASES)
def test_gradients_match_central_differences(name):
    drop, model, P = _case(name)
    ev = model.evaluate(P, drop.physics)
    rng = np.random.default_rng(7)
    for _ in range(3):
        D = rng.standard_normal(P.shape)
        D[..., 2] *= 0.5
        if drop.layout == "polar":  # the apex row is one point: keep it so (else |Su x Sv| has a kink)
            D[0] = D[0, 0]
        exact = np.array([np.sum(ev.grad_energy * D), np.sum(ev.grad_volume * D)])
        estimates = []
        for h in (1e-3, 5e-4):
            plus = np.array(_energy_volume(model, P + h * D, drop.physics))
            minus = np.array(_energy_volume(model, P - h * D, drop.physics))
            estimates.append((plus - minus) / (2 * h))
        richardson = (4 * estimates[1] - estimates[0]) / 3  # removes the h^2 term
        np.testing.assert_allclose(richardson, exact, rtol=1e-8, atol=1e-9 * np.abs(exact).max())


@pytest.mark.parametrize("name", CASES)
def test_evaluation_without_gradient_completes_to_the_same_numbers(name):
    drop, model, P = _case(name)
    full = model.evaluate(P, drop.physics)
    lazy = model.evaluate(P, drop.physics, gradient=False)
    assert lazy.grad_energy is None
    model.add_gradient(lazy)
    assert lazy.energy == full.energy and lazy.volume == full.volume
    np.testing.assert_array_equal(lazy.grad_energy, full.grad_energy)
    np.testing.assert_array_equal(lazy.grad_volume, full.grad_volume)


def test_volume_is_the_surface_volume_and_a_cubic_along_any_line():
    drop = CASES["pinned cap"]()
    model = EnergyModel(drop)
    P = drop.control_points
    assert abs(model.evaluate(P, drop.physics, gradient=False).volume - drop.surface.volume()) < 1e-13
    D = np.random.default_rng(3).standard_normal(P.shape) * 0.1
    coeffs = model.volume_cubic(P, D)
    for t in (-0.7, 0.3, 1.9):
        direct = model.evaluate(P + t * D, drop.physics, gradient=False).volume
        assert abs(np.polyval(coeffs[::-1], t) - direct) < 1e-13 * max(1.0, abs(direct))


def test_volume_restoring_offset_reaches_the_target_exactly():
    """Along X + t D the offset t from the cubic gives the target volume to rounding."""
    drop = CASES["free cap, gravity"]()
    model = EnergyModel(drop)
    P = drop.control_points
    rng = np.random.default_rng(5)
    Dp, D = rng.standard_normal(P.shape) * 0.05, np.zeros(P.shape)
    D[..., 2] = 0.1
    cubic = model.volume_along(D)
    for alpha in (0.0, 0.25, 1.0):
        t = cubic.offset(P + alpha * Dp, 1.0)
        volume = model.evaluate(P + alpha * Dp + t * D, drop.physics, gradient=False).volume
        assert abs(volume - 1.0) < 1e-14


def test_area_rule_converges_and_the_volume_rule_does_not_change():
    """More area points change the area by the quadrature error only; the volume is exact anyway."""
    drop = CASES["free cap, gravity"]()
    P = drop.control_points
    coarse = EnergyModel(drop).evaluate(P, drop.physics, gradient=False)
    fine = EnergyModel(drop, points_per_span=8).evaluate(P, drop.physics, gradient=False)
    assert coarse.volume == pytest.approx(fine.volume, abs=1e-15)
    assert abs(coarse.area - fine.area) < 1e-6 * fine.area
    assert abs(coarse.gravity_term - fine.gravity_term) < 1e-6 * fine.gravity_term


def test_energy_of_a_hemisphere_against_the_closed_form():
    """Pinned hemisphere R = 1 at 90 degrees: E = A_lv = 2 pi; gravity adds G pi / 4 (integral z dV)."""
    drop = spherical_cap(48, base_radius=1.0, volume=2 * math.pi / 3, gravity=2.0)
    ev = EnergyModel(drop).evaluate(drop.control_points, drop.physics, gradient=False)
    assert abs(ev.area - 2 * math.pi) < 2e-5
    assert abs(ev.volume - 2 * math.pi / 3) < 2e-5
    assert abs(ev.gravity_term - 2.0 * math.pi / 4) < 2e-5
    assert abs(ev.base_area - math.pi) < 2e-5
    assert ev.wetting_term == pytest.approx(-math.cos(math.radians(90.0)) * ev.base_area, abs=1e-15)


def test_nearest_cubic_root():
    assert solve_cubic_nearest(np.array([1.0, 2.0, 0.0, 0.0]), 2.0) == pytest.approx(0.5, abs=1e-15)
    # (t - 1)(t + 3)(t - 4) = t^3 - 2 t^2 - 11 t + 12: the root nearest to 0 is 1
    assert solve_cubic_nearest(np.array([12.0, -11.0, -2.0, 1.0]), 0.0) == pytest.approx(1.0, abs=1e-14)
    assert math.isnan(solve_cubic_nearest(np.array([1.0, 0.0, 1.0, 0.0]), 0.0))  # 1 + t^2 = 0


@pytest.mark.parametrize("shape", [("cap", 64, 3), ("cap", 12, 3), ("cap", 8, 5), ("cap", 10, 2),
                                   ("dome", 9, 3), ("dome", 20, 4)])
@pytest.mark.parametrize("ng", [2, 5])
@pytest.mark.parametrize("windowed", [True, False])
def test_span_products_equal_the_basis_matrices(shape, ng, windowed, monkeypatch):
    """Forward and transposed products by spans (strided windows, periodic wrap, open ends, and
    the plain fallback of few spans or rows) against the basis matrices of A2.3, orders mixed per
    component; ``windowed`` makes every grid take the windows that it can."""
    from engine.droplet import span_products
    from engine.droplet.span_products import SpanProducts
    if windowed:
        monkeypatch.setattr(span_products, "DENSE_ROWS", 0)
    from engine.nurbs.basis import basis_matrices
    from engine.nurbs.quadrature import span_rule
    kind, grid, p = shape
    drop = spherical_cap(grid, p, base_radius=1.0, volume=1.0) if kind == "cap" else quartic_dome(grid, p)
    lofter, nv = drop.lofter, drop.shape[1]
    nodes, _ = span_rule(lofter.knots_v, p, ng)
    B = basis_matrices(p, lofter.knots_v, nodes, 1, fold=nv if lofter.periodic_v else None)
    orders = [0, 1, 1, 0, 1]
    products = SpanProducts(p, lofter.knots_v, nodes, ng, nv, lofter.periodic_v, orders)
    rng = np.random.default_rng(grid)
    T = rng.standard_normal((5, nv + products.pad, 6))
    A = rng.standard_normal((5, nodes.size, 6))
    forward = np.stack([np.asarray(B[o]) @ T[k, :nv] for k, o in enumerate(orders)])
    backward = np.stack([np.asarray(B[o]).T @ A[k] for k, o in enumerate(orders)])
    assert np.abs(products.forward(T) - forward).max() < 1e-13 * np.abs(forward).max()
    assert np.abs(products.backward(A) - backward).max() < 1e-13 * np.abs(backward).max()
    if not lofter.periodic_v:  # the u stage's form: X B^T and Y B, rows of samples
        for k, o in enumerate(orders):
            X, Y = T[k, :nv].T, A[k].T
            assert np.abs(products.right(X, k) - X @ np.asarray(B[o]).T).max() < 1e-13 * np.abs(X).max() * 4
            assert np.abs(products.right_transposed(Y, k) - Y @ np.asarray(B[o])).max() < 1e-12 * np.abs(Y).max()


def test_span_products_with_a_repeated_knot_fall_back_to_plain_products():
    from engine.droplet.span_products import SpanProducts
    from engine.nurbs.basis import basis_matrices
    from engine.nurbs.quadrature import span_rule
    knots = np.array([0, 0, 0, 0, 0.2, 0.4, 0.4, 0.6, 0.8, 1, 1, 1, 1.0])  # a double knot at 0.4
    nodes, _ = span_rule(knots, 3, 4)
    B = basis_matrices(3, knots, nodes, 1)
    products = SpanProducts(3, knots, nodes, 4, knots.size - 4, False, [0, 1])
    rng = np.random.default_rng(3)
    T, A = rng.standard_normal((2, knots.size - 4, 5)), rng.standard_normal((2, nodes.size, 5))
    assert np.allclose(products.forward(T), [np.asarray(B[0]) @ T[0], np.asarray(B[1]) @ T[1]], rtol=0, atol=1e-13)
    assert np.allclose(products.backward(A), [np.asarray(B[0]).T @ A[0], np.asarray(B[1]).T @ A[1]], rtol=0, atol=1e-12)


def test_volume_gradient_by_the_area_rule_approaches_the_exact_one():
    """The area rule's volume gradient, the integral of N_a (Su x Sv) with p points per span (exact
    to degree 2p - 1 of the integrand's 3p - 1), is not exact but converges to the exact rule's
    z-form gradient: relative to the gradient 4e-7 on 16 x 16, 3e-8 on 32 x 32 and 3e-9 on 64 x 64
    (the first ring's long spans at the collapsed apex keep the rate near h^3.5, below a smooth
    patch's h^2p)."""
    errors = []
    for grid in (16, 32):
        drop = spherical_cap(grid, volume=1.0, base_radius=1.0)
        model, P = EnergyModel(drop), drop.control_points
        exact = model.volume_gradient(P)
        errors.append(np.abs(model.area_volume_gradient(P) - exact).max() / np.abs(exact).max())
    assert errors[1] < 1e-7
    assert errors[1] < errors[0] / 8
    assert errors[1] > 0  # a different rule, not the exact one again
