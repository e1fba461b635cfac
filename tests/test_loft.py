"""Lofting (A9.1, A9.4) against independent references.

- parameters and knots recomputed here from Eq. 9.5/9.6/9.8 and A9.3 (collapsed rows skipped);
- polynomial reproduction: data placed so that the parameters the method picks are known exactly,
  whatever their spacing, for all three parameterizations;
- scipy's make_interp_spline (its own collocation solver) as the reference of the re-loft path and
  of periodic interpolation;
- the hemisphere of radius 1 on the 33 x 32 polar grid against 2 pi / 3, H = 1 and n = (0, 0, 1).
"""
import re
import warnings

import numpy as np
import pytest
from scipy.interpolate import BSpline, make_interp_spline

from engine import grids
from engine.loft import IllConditionedWarning, Lofter, interpolate_curve, interpolate_surface
from engine.loft import collocation as collocation_module

KINDS = ("chord", "centripetal", "uniform")


# ---------------------------------------------------------------- independent parameters and knots
def own_params(rows, kind, closed=False):
    """Average over ``rows`` (each (n, d)) of the per-row parameters, skipping rows of zero length."""
    per_row = []
    for row in rows:
        pts = np.vstack([row, row[:1]]) if closed else row
        steps = np.array([np.linalg.norm(pts[k + 1] - pts[k]) for k in range(len(pts) - 1)])
        if kind == "centripetal":
            steps = np.sqrt(steps)
        elif kind == "uniform":
            steps = np.ones_like(steps)
        if steps.sum() == 0.0:
            continue  # A9.3: a collapsed row (the apex) has no parameters to offer
        per_row.append(np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum())
    t = np.mean(per_row, axis=0)
    return t[:-1] if closed else t


def own_knots(t, p):
    """Eq. 9.8, written out."""
    n = len(t)
    return np.array([t[0]] * (p + 1) + [sum(t[j:j + p]) / p for j in range(1, n - p)] + [t[-1]] * (p + 1))


def grid_params(points, kind, periodic_u=False, periodic_v=False):
    tu = own_params([points[:, j] for j in range(points.shape[1])], kind, periodic_u)
    tv = own_params([points[i] for i in range(points.shape[0])], kind, periodic_v)
    return tu, tv


def wavy_grid(m=9, n=8, seed=0):
    """A non-degenerate, unevenly spaced grid (a bumpy sheet)."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.2, 1.0, m))
    y = np.cumsum(rng.uniform(0.2, 1.0, n))
    X, Y = np.meshgrid(x, y, indexing="ij")
    Z = np.sin(X) * np.cos(0.7 * Y) + 0.1 * rng.normal(size=X.shape)
    return np.stack([X + 0.1 * Y, Y, Z], axis=-1)


# ---------------------------------------------------------------- parameters, knots, interpolation
@pytest.mark.parametrize("kind", KINDS)
def test_parameters_and_knots_open_grid(kind):
    pts = wavy_grid()
    tu, tv = grid_params(pts, kind)
    lofter = Lofter.from_points(pts, 3, 2, kind)
    np.testing.assert_allclose(lofter.params_u, tu, rtol=0, atol=1e-15)
    np.testing.assert_allclose(lofter.params_v, tv, rtol=0, atol=1e-15)
    s = interpolate_surface(pts, 3, 2, kind)
    np.testing.assert_allclose(s.knots_u, own_knots(tu, 3), rtol=0, atol=1e-15)
    np.testing.assert_allclose(s.knots_v, own_knots(tv, 2), rtol=0, atol=1e-15)
    # the surface passes through every data point at its parameters
    np.testing.assert_allclose(s.evaluate_grid(tu, tv), pts, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
def test_parameters_skip_the_collapsed_apex_row(kind):
    """The polar hemisphere: row 0 is one point repeated, so it is left out of the v average (A9.3)."""
    pts = grids.hemisphere_polar_grid(13, 12)
    tu, tv = grid_params(pts, kind, periodic_v=True)
    lofter = Lofter.from_points(pts, 3, 3, kind, periodic_v=True)
    np.testing.assert_allclose(lofter.params_u, tu, rtol=0, atol=1e-15)
    np.testing.assert_allclose(lofter.params_v, tv, rtol=0, atol=1e-15)
    s = lofter.loft(pts)
    np.testing.assert_allclose(s.evaluate_grid(tu, tv), pts, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("periodic", [False, True])
def test_curve_interpolates_its_points(kind, periodic):
    rng = np.random.default_rng(4)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 11))
    pts = np.column_stack([np.cos(angles) * (2 + np.sin(3 * angles)), np.sin(angles), angles if not periodic
                           else np.cos(2 * angles)])
    c = interpolate_curve(pts, 3, kind, periodic=periodic)
    t = own_params([pts], kind, closed=periodic)
    np.testing.assert_allclose(c.evaluate(t), pts, rtol=0, atol=1e-12)
    if not periodic:
        np.testing.assert_allclose(c.knots, own_knots(t, 3), rtol=0, atol=1e-15)


# ---------------------------------------------------------------- polynomial reproduction
def carrier_steps(t, increments, kind, rng):
    """Steps of one extra coordinate that make the parameters of the points exactly ``t``.

    ``increments`` (n - 1,) are the squared lengths of the steps of the other coordinates. For chord
    length the step lengths must be c * dt, for centripetal c * dt^2 (their square roots c' * dt).
    """
    dt = np.diff(t)
    target = dt if kind != "centripetal" else dt ** 2
    c = 2.0 * np.sqrt(np.max(increments / target ** 2)) + 1.0
    signs = np.where(rng.random(dt.size) < 0.5, -1.0, 1.0)
    return signs * np.sqrt((c * target) ** 2 - increments)


def uneven_params(n, rng):
    t = np.concatenate([[0.0], np.cumsum(rng.exponential(size=n - 1) + 0.05)])
    return t / t[-1]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
def test_curve_reproduces_polynomials(kind, degree):
    """Points g(t_k) of a polynomial of degree <= p plus a carrier coordinate fixing the parameters t_k:
    the interpolant is g itself, to rounding, whatever the spacing of the t_k."""
    rng = np.random.default_rng(100 * degree + len(kind))
    n = degree + 8
    t = np.linspace(0, 1, n) if kind == "uniform" else uneven_params(n, rng)
    coeffs = rng.normal(size=(degree + 1, 3))
    g = lambda s: np.polynomial.polynomial.polyval(s, coeffs).T  # noqa: E731  (len(s), 3)
    values = g(t)
    carrier = np.concatenate([[0.0], np.cumsum(carrier_steps(t, np.sum(np.diff(values, axis=0) ** 2, axis=1),
                                                             kind, rng))])
    curve = interpolate_curve(np.column_stack([values, carrier]), degree, kind)
    np.testing.assert_allclose(own_params([np.column_stack([values, carrier])], kind), t, atol=1e-14)
    s = np.linspace(0, 1, 301)
    scale = np.abs(g(s)).max()
    np.testing.assert_allclose(curve.evaluate(s)[:, :3], g(s), rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("p, q", [(1, 1), (2, 3), (3, 3), (4, 2), (5, 5)])
def test_surface_reproduces_polynomials(kind, p, q):
    """Grid x = a_i + h1(v_j), y = b_j + h2(u_i), z = g1(u_i) + g2(v_j): the steps along u do not depend
    on the column and those along v not on the row, and the carriers a, b fix the parameters. The
    interpolant must then have z = g1(u) + g2(v), x(u, v) - x(u, 0) = h1(v) - h1(0) and
    y(u, v) - y(0, v) = h2(u) - h2(0) exactly (interpolation is linear in the data)."""
    rng = np.random.default_rng(10 * p + q + len(kind))
    m, n = p + 6, q + 7
    if kind == "uniform":
        tu, tv = np.linspace(0, 1, m), np.linspace(0, 1, n)
    else:
        tu, tv = uneven_params(m, rng), uneven_params(n, rng)
    pol = np.polynomial.polynomial.polyval
    cg1, ch2 = rng.normal(size=p + 1), rng.normal(size=p + 1)
    cg2, ch1 = rng.normal(size=q + 1), rng.normal(size=q + 1)
    g1, h2, g2, h1 = pol(tu, cg1), pol(tu, ch2), pol(tv, cg2), pol(tv, ch1)
    a = np.concatenate([[0.0], np.cumsum(carrier_steps(tu, np.diff(h2) ** 2 + np.diff(g1) ** 2, kind, rng))])
    b = np.concatenate([[0.0], np.cumsum(carrier_steps(tv, np.diff(h1) ** 2 + np.diff(g2) ** 2, kind, rng))])
    pts = np.stack([a[:, None] + h1[None, :], b[None, :] + h2[:, None], g1[:, None] + g2[None, :]], axis=-1)
    su, sv = grid_params(pts, kind)
    np.testing.assert_allclose(su, tu, atol=1e-14)
    np.testing.assert_allclose(sv, tv, atol=1e-14)

    s = interpolate_surface(pts, p, q, kind)
    u, v = np.linspace(0, 1, 41), np.linspace(0, 1, 37)
    x = s.evaluate_grid(u, v)
    exact_z = pol(u, cg1)[:, None] + pol(v, cg2)[None, :]
    scale = np.abs(pts).max()  # rounding is relative to the data, carriers included
    np.testing.assert_allclose(x[..., 2], exact_z, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(x[..., 0] - x[:, :1, 0], np.broadcast_to(pol(v, ch1) - ch1[0], x.shape[:2]), rtol=0,
                               atol=1e-10 * scale)
    np.testing.assert_allclose(x[..., 1] - x[:1, :, 1], np.broadcast_to((pol(u, ch2) - ch2[0])[:, None], x.shape[:2]),
                               rtol=0,
                               atol=1e-10 * scale)


@pytest.mark.parametrize("p, q", [(1, 2), (3, 3), (4, 5)])
def test_lofter_reproduces_tensor_polynomials_at_any_parameters(p, q):
    """Any increasing parameters (here random): full tensor-product polynomials of bidegree (p, q)."""
    rng = np.random.default_rng(p * q)
    tu, tv = uneven_params(p + 5, rng), uneven_params(q + 6, rng)
    C = rng.normal(size=(p + 1, q + 1, 3))
    f = lambda u, v: np.stack([np.polynomial.polynomial.polygrid2d(u, v, C[..., k]) for k in range(3)], -1)  # noqa
    s = Lofter(tu, tv, p, q).loft(f(tu, tv))
    u, v = np.linspace(0, 1, 31), np.linspace(0, 1, 29)
    expected = f(u, v)
    np.testing.assert_allclose(s.evaluate_grid(u, v), expected, rtol=0, atol=1e-11 * np.abs(expected).max())


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_report_dome_reproduced_exactly(degree):
    """The report's quartic dome z = h (1 - u^2)(1 - v^2) is biquadratic: uniform parameters are affine
    in (u, v), so the loft is the dome itself, with volume 16/9 a^2 h and the exact Monge curvature."""
    a, h = 1.2, 0.7
    pts = grids.quartic_dome_grid(11, 9, half_width=a, height=h)
    s = interpolate_surface(pts, degree, degree, "uniform")
    assert s.volume() == pytest.approx(16 / 9 * a * a * h, rel=1e-12)
    u, v = np.linspace(0, 1, 23), np.linspace(0, 1, 19)
    U, V = np.meshgrid(2 * u - 1, 2 * v - 1, indexing="ij")
    x = s.evaluate_grid(u, v)
    np.testing.assert_allclose(x[..., 0], a * U, atol=1e-13)
    np.testing.assert_allclose(x[..., 1], a * V, atol=1e-13)
    np.testing.assert_allclose(x[..., 2], h * (1 - U ** 2) * (1 - V ** 2), atol=1e-13)
    # at the centre of the dome the curvature is that of z = h (1 - x^2/a^2)(1 - y^2/a^2): k = 2h/a^2
    c = s.curvature(0.5, 0.5)
    assert float(c.mean) == pytest.approx(2 * h / a ** 2, rel=1e-10)
    assert float(c.gaussian) == pytest.approx((2 * h / a ** 2) ** 2, rel=1e-10)


# ---------------------------------------------------------------- the report's hemisphere
@pytest.fixture(scope="module")
def hemisphere():
    return interpolate_surface(grids.hemisphere_polar_grid(33, 32), 3, 3, periodic_v=True)


def test_hemisphere_volume(hemisphere):
    assert abs(hemisphere.volume() / (2 * np.pi / 3) - 1) < 5e-6


def test_hemisphere_mean_curvature_everywhere(hemisphere):
    """|H - 1| < 2e-3 on a fine tensor grid including the apex row u = 0 and the contact line u = 1,
    and at the data parameters and half-way between them."""
    lofter = Lofter.from_points(grids.hemisphere_polar_grid(33, 32), 3, 3, periodic_v=True)
    tu = np.concatenate([lofter.params_u, 0.5 * (lofter.params_u[1:] + lofter.params_u[:-1])])
    u = np.unique(np.concatenate([np.linspace(0, 1, 641), tu]))
    v = np.unique(np.concatenate([np.linspace(0, 1, 257), lofter.params_v]))
    H = hemisphere.curvature_grid(u, v).mean
    assert np.all(np.isfinite(H))
    assert np.abs(H - 1).max() < 2e-3
    assert np.abs(hemisphere.curvature(np.zeros(5), np.linspace(0, 1, 5)).mean - 1).max() < 2e-3  # apex
    # the surface is a unit hemisphere to the same order: |x| = 1 and z = 0 on the contact line
    x = hemisphere.evaluate_grid(u, v)
    assert np.abs(np.linalg.norm(x, axis=-1) - 1).max() < 1e-5
    np.testing.assert_allclose(x[-1, :, 2], 0.0, atol=1e-14)


def test_hemisphere_apex_normal(hemisphere):
    v = np.linspace(0, 1, 17)
    for n in (hemisphere.normal(np.zeros_like(v), v), hemisphere.normal_grid([0.0], v)[0]):
        # one normal at the apex point (not one per direction), vertical by the grid's symmetry
        np.testing.assert_allclose(n, np.broadcast_to([0.0, 0.0, 1.0], n.shape), rtol=0, atol=1e-12)
    # and outward (along the position) everywhere else
    u = np.linspace(0.01, 1, 50)
    x, n = hemisphere.evaluate_grid(u, v), hemisphere.normal_grid(u, v)
    np.testing.assert_allclose(n, x / np.linalg.norm(x, axis=-1, keepdims=True), rtol=0, atol=1e-4)


def test_apex_stays_collapsed_at_high_degree():
    """Degree 21 on 100 x 100 (condition 3e7, below the warning): the apex control row must be the
    apex exactly, so the apex normal is the limit (0, 0, 1), not rounding noise."""
    pts = grids.hemisphere_polar_grid(100, 100)
    s = interpolate_surface(pts, 21, 21, periodic_v=True)
    assert "u0" in s.collapsed_edges
    np.testing.assert_array_equal(s.control_points[0], np.broadcast_to(pts[0, 0], s.control_points[0].shape))
    v = np.linspace(0, 1, 9)
    np.testing.assert_allclose(s.normal(np.zeros_like(v), v), np.broadcast_to([0.0, 0.0, 1.0], (9, 3)), atol=1e-12)
    assert np.abs(s.curvature(np.array([0.0, 1e-4, 1e-2]), 0.3).mean - 1).max() < 1e-4


# ---------------------------------------------------------------- periodic directions: no seam
def seam_jumps(d_start, d_end):
    """Relative jumps of the derivatives (order on axis -2) between the two sides of a seam."""
    scale = np.abs(d_start).max(axis=tuple(range(d_start.ndim - 2)) + (-1,))
    return np.abs(d_start - d_end).max(axis=tuple(range(d_start.ndim - 2)) + (-1,)) / scale


def closed_curve_points(n=14, seed=7):
    rng = np.random.default_rng(seed)
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 1 + 0.3 * np.cos(3 * a)
    return np.column_stack([r * np.cos(a), r * np.sin(a), 0.2 * np.sin(2 * a)])


@pytest.mark.parametrize("degree", [3, 5])
def test_periodic_curve_equals_scipy_periodic_spline(degree):
    """Odd degree: knots at the parameters, exactly scipy's periodic interpolating spline."""
    pts = closed_curve_points()
    for kind in KINDS:
        c = interpolate_curve(pts, degree, kind, periodic=True)
        t = own_params([pts], kind, closed=True)
        reference = make_interp_spline(np.r_[t, 1.0], np.vstack([pts, pts[:1]]), k=degree, bc_type="periodic")
        s = np.linspace(0, 1, 401)
        np.testing.assert_allclose(c.evaluate(s), reference(s), rtol=0, atol=1e-12)
        np.testing.assert_allclose(c.derivatives(s, 2)[:, 2], reference(s, nu=2), rtol=0,
                                   atol=1e-10 * np.abs(reference(s, nu=2)).max())


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_periodic_curve_is_c2_across_the_seam_and_open_is_not(degree):
    pts = closed_curve_points()
    end = 1.0 - 1e-13
    c = interpolate_curve(pts, degree, periodic=True)
    jumps = seam_jumps(c.derivatives(0.0, degree - 1), c.derivatives(end, degree - 1))
    assert np.all(jumps < 1e-9), jumps
    # a closing point repeated (the grid given closed) is dropped, not interpolated twice
    c_closed = interpolate_curve(np.vstack([pts, pts[:1]]), degree, periodic=True)
    np.testing.assert_allclose(c_closed.control_points, c.control_points, atol=1e-14)
    # the same points interpolated as an open curve through the closing point: a kink at the seam
    open_curve = interpolate_curve(np.vstack([pts, pts[:1]]), degree)
    open_jumps = seam_jumps(open_curve.derivatives(0.0, 1), open_curve.derivatives(1.0, 1))
    assert open_jumps[0] < 1e-12 and open_jumps[1] > 1e-3


def test_periodic_surface_has_no_seam(hemisphere):
    """C2 across v = 0 for the periodic cubic hemisphere, at every u (the open loft has a kink)."""
    u = np.linspace(0, 1, 33)
    start = hemisphere.derivatives(u, np.zeros_like(u), 2)  # (33, 3, 3, 3)
    end = hemisphere.derivatives(u, np.full_like(u, 1 - 1e-13), 2)
    for k, l in [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]:
        scale = np.abs(start[:, k, l]).max()
        assert np.abs(start[:, k, l] - end[:, k, l]).max() < 1e-9 * scale, (k, l)
    pts = grids.hemisphere_polar_grid(33, 32)
    open_surface = interpolate_surface(np.concatenate([pts, pts[:, :1]], axis=1), 3, 3)
    sv0 = open_surface.derivatives(u[1:], 0.0, 1)[:, 0, 1]
    sv1 = open_surface.derivatives(u[1:], 1.0, 1)[:, 0, 1]
    assert np.abs(sv0 - sv1).max() > 1e-3 * np.abs(sv0).max()


# ---------------------------------------------------------------- the re-loft path
def scipy_loft(points, tu, tv, p, q, ku, kv):
    """Two passes of scipy's make_interp_spline with given parameters and knots (A9.4 by another solver)."""
    rows = make_interp_spline(tu, points, k=p, t=ku).c  # control rows, (m, n, 3)
    return np.swapaxes(make_interp_spline(tv, np.swapaxes(rows, 0, 1), k=q, t=kv).c, 0, 1)


@pytest.mark.parametrize("kind", KINDS)
def test_reloft_of_perturbed_grid_matches_independent_solver(kind, monkeypatch):
    pts = wavy_grid(12, 10, seed=3)
    lofter = Lofter.from_points(pts, 3, 3, kind)
    rng = np.random.default_rng(11)
    perturbed = pts + 0.05 * rng.normal(size=pts.shape)

    built = []
    original_init = collocation_module.Collocation.__init__

    def counting_init(self, *args, **kwargs):
        built.append(args)
        original_init(self, *args, **kwargs)
    monkeypatch.setattr(collocation_module.Collocation, "__init__", counting_init)
    s = lofter.loft(perturbed)
    assert built == [], "re-lofting must reuse the factorisations, not build new ones"

    tu, tv = grid_params(pts, kind)  # the parameters of the reference grid, frozen
    reference = scipy_loft(perturbed, tu, tv, 3, 3, own_knots(tu, 3), own_knots(tv, 3))
    np.testing.assert_allclose(s.control_points, reference, rtol=0, atol=1e-11 * np.abs(reference).max())
    np.testing.assert_allclose(s.evaluate_grid(tu, tv), perturbed, rtol=0, atol=1e-12)
    if kind == "uniform":  # parameters do not depend on the points: a fresh loft is the same surface
        fresh = interpolate_surface(perturbed, 3, 3, "uniform")
        np.testing.assert_allclose(s.control_points, fresh.control_points, rtol=0, atol=1e-13)
        np.testing.assert_array_equal(s.knots_u, fresh.knots_u)


def test_reloft_periodic_matches_fresh_loft_with_same_parameters():
    pts = grids.hemisphere_polar_grid(17, 16)
    lofter = Lofter.from_points(pts, 3, 3, periodic_v=True)
    rng = np.random.default_rng(5)
    perturbed = pts * (1 + 0.02 * rng.normal(size=pts.shape[:2]))[..., None]
    perturbed[0] = perturbed[0, 0]  # the apex stays one point
    s = lofter.loft(perturbed)
    fresh = Lofter(lofter.params_u, lofter.params_v, 3, 3, periodic_v=True).loft(perturbed)
    np.testing.assert_allclose(s.control_points, fresh.control_points, rtol=0, atol=1e-14)
    tu, tv = grid_params(pts, "chord", periodic_v=True)
    np.testing.assert_allclose(s.evaluate_grid(tu, tv), perturbed, rtol=0, atol=1e-12)
    # v direction against scipy's periodic spline through the control rows of the u pass
    rows = make_interp_spline(tu, perturbed, k=3, t=own_knots(tu, 3)).c
    closed = np.concatenate([rows, rows[:, :1]], axis=1)
    ref = make_interp_spline(np.r_[tv, 1.0], np.swapaxes(closed, 0, 1), k=3, bc_type="periodic")
    v = np.linspace(0, 1, 50)
    u = np.linspace(0, 1, 40)
    Nu = BSpline(own_knots(tu, 3), np.eye(len(tu)), 3)(u)
    expected = np.einsum("ia,jac->ijc", Nu, ref(v))
    np.testing.assert_allclose(s.evaluate_grid(u, v), expected, rtol=0, atol=1e-12)


# ---------------------------------------------------------------- high degree: the report's 99
def _condition_in(message: str) -> float:
    match = re.search(r"condition estimate ([0-9.]+e[+-]\d+)", message)
    assert match, message
    return float(match.group(1))


def test_degree_99_warns_with_the_estimate():
    pts = grids.hemisphere_polar_grid(100, 100)
    with pytest.warns(IllConditionedWarning) as record:
        interpolate_surface(pts, 99, 99, periodic_v=True)
    messages = [str(w.message) for w in record if issubclass(w.category, IllConditionedWarning)]
    assert any(" u " in m for m in messages) and any(" v " in m for m in messages), messages
    for m in messages:
        assert _condition_in(m) > 1e10
        assert "degree 99" in m and "3 to 5" in m
    # the warning points at the caller's line, not at the engine's internals
    assert {w.filename for w in record if issubclass(w.category, IllConditionedWarning)} == {__file__}


def test_warning_states_the_true_condition_number():
    """Degree 29 on 30 points (a Bezier curve): ill-conditioned but still measurable in float64."""
    t = np.linspace(0, 1, 30)
    pts = np.column_stack([np.cos(t), np.sin(t)])
    with pytest.warns(IllConditionedWarning) as record:
        interpolate_curve(pts, 29, "uniform")
    A = BSpline(np.r_[np.zeros(30), np.ones(30)], np.eye(30), 29)(t)
    assert _condition_in(str(record[0].message)) == pytest.approx(np.linalg.cond(A, 1), rel=0.06)


def test_moderate_degrees_do_not_warn():
    pts = grids.hemisphere_polar_grid(100, 100)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        for degree in (3, 4, 5):
            lofter = Lofter.from_points(pts, degree, degree, periodic_v=True)
            assert lofter.condition < 1e6
