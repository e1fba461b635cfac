"""NurbsCurve against exact references: the rational quarter circle, closed-form Bezier end
derivatives, scipy's BSpline for polynomial curves, and the circle primitive."""
from math import comb

import numpy as np
import pytest
from scipy.interpolate import BSpline

from engine.nurbs import NurbsCurve
from engine.nurbs.primitives import circle

S = np.sqrt(0.5)
QUARTER = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
BEZIER2 = [0, 0, 0, 1, 1, 1]


def quarter_circle(weights=(1.0, S, 1.0)) -> NurbsCurve:
    return NurbsCurve(QUARTER, BEZIER2, 2, list(weights))


def test_quarter_circle_radius_and_curvature_are_one():
    """Weights (1, sqrt(2)/2, 1) give the exact unit circle: radius and curvature 1 to 1e-14."""
    c = quarter_circle()
    u = np.linspace(0.0, 1.0, 2001)
    np.testing.assert_allclose(np.linalg.norm(c.evaluate(u), axis=-1), 1.0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.curvature(u), 1.0, rtol=0, atol=1e-14)
    # the tangent is perpendicular to the radius everywhere (a circle centred at the origin)
    d = c.derivatives(u, 1)
    dot = np.einsum("ni,ni->n", d[:, 0], d[:, 1]) / np.linalg.norm(d[:, 1], axis=-1)
    np.testing.assert_allclose(dot, 0.0, rtol=0, atol=1e-14)


def test_quarter_circle_length():
    assert quarter_circle().length() == pytest.approx(np.pi / 2, rel=1e-13)


def test_weights_112_point_and_derivative():
    """Weights (1, 1, 2): C(1/2) = (0.6, 0.8) and C'(0) = (0, 2)."""
    c = quarter_circle((1.0, 1.0, 2.0))
    np.testing.assert_allclose(c.evaluate(0.5), [0.6, 0.8], rtol=0, atol=1e-15)
    d = c.derivatives(0.0, 1)
    np.testing.assert_allclose(d[0], [1.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(d[1], [0.0, 2.0], rtol=0, atol=1e-15)
    # C'(1) = p (w1 / w2) (P2 - P1) for a rational Bezier curve
    np.testing.assert_allclose(c.derivatives(1.0, 1)[1], [-1.0, 0.0], rtol=0, atol=1e-15)


def _rational_reference(weights, u, order):
    """Derivatives of the rational quadratic Bezier by numpy polynomial algebra (quotient rule)."""
    P = np.array(QUARTER)
    bern = [np.polynomial.Polynomial([1, -2, 1]), np.polynomial.Polynomial([0, 2, -2]),
            np.polynomial.Polynomial([0, 0, 1])]
    W = sum(w * b for w, b in zip(weights, bern))
    out = np.zeros((order + 1, u.size, 2))
    for axis in range(2):
        num = sum(w * P[i, axis] * b for i, (w, b) in enumerate(zip(weights, bern)))
        # f = num / W, derivatives by repeated differentiation of the quotient (Leibniz on num = f W)
        f_ders = []
        for k in range(order + 1):
            value = num.deriv(k)(u) if k else num(u)
            for i in range(1, k + 1):
                value = value - comb(k, i) * W.deriv(i)(u) * f_ders[k - i]
            f_ders.append(value / W(u))
        out[:, :, axis] = f_ders
    return np.moveaxis(out, 0, 1)


@pytest.mark.parametrize("weights", [(1.0, S, 1.0), (1.0, 1.0, 2.0), (0.5, 3.0, 1.5)])
def test_rational_derivatives_against_polynomial_quotient(weights):
    c = quarter_circle(weights)
    u = np.linspace(0.0, 1.0, 37)
    ours = c.derivatives(u, 4)
    expected = _rational_reference(weights, u, 4)
    for k in range(5):
        scale = max(1.0, np.abs(expected[:, k]).max())
        np.testing.assert_allclose(ours[:, k], expected[:, k], rtol=0, atol=1e-12 * scale, err_msg=f"order {k}")


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_polynomial_curve_matches_scipy(degree):
    rng = np.random.default_rng(degree)
    n = degree + 6
    U = np.concatenate([np.zeros(degree + 1), np.sort(rng.random(n - degree - 1)), np.ones(degree + 1)])
    P = rng.normal(size=(n, 3))
    c = NurbsCurve(P, U, degree)
    u = np.concatenate([[0.0, 1.0], rng.random(100)])
    ours = c.derivatives(u, degree + 1)
    reference = BSpline(U, P, degree)
    for k in range(degree + 2):
        expected = reference(u, nu=k)
        np.testing.assert_allclose(ours[:, k], expected, rtol=0, atol=1e-11 * max(1.0, np.abs(expected).max()))
    # unit weights give the same curve as no weights
    np.testing.assert_allclose(NurbsCurve(P, U, degree, np.ones(n)).evaluate(u), reference(u), atol=1e-13)


def test_shapes_broadcast_over_parameters():
    c = quarter_circle()
    assert c.evaluate(0.3).shape == (2,)
    assert c.evaluate(np.zeros((4, 5))).shape == (4, 5, 2)
    assert c.derivatives(np.zeros((4, 5)), 3).shape == (4, 5, 4, 2)
    assert c.curvature(np.zeros(7)).shape == (7,)


def test_circle_primitive():
    r, centre = 2.5, (1.0, -2.0)
    c = circle(r, centre)
    u = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(np.linalg.norm(c.evaluate(u) - centre, axis=-1), r, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.curvature(u), 1.0 / r, rtol=0, atol=1e-14)  # counter-clockwise: positive
    assert c.length() == pytest.approx(2 * np.pi * r, rel=1e-13)


def test_space_curve_curvature_helix_like_circle():
    """A circle of radius 2 in the plane z = 1, tilted coordinates: curvature 1/2 in 3-D."""
    c2 = circle(2.0)
    P = np.column_stack([c2.control_points, np.ones(len(c2.control_points))])
    rot = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]
    c3 = NurbsCurve(P @ rot.T, c2.knots, 2, c2.weights)
    np.testing.assert_allclose(c3.curvature(np.linspace(0, 1, 101)), 0.5, rtol=0, atol=1e-14)
