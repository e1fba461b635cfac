"""NurbsSurface against closed forms: the rational sphere and torus (engine.nurbs.primitives), the
report's quartic dome as an exact Bezier patch (a Monge patch z = f(x, y) with known curvature),
and scipy's BSpline bases for the tensor-product derivatives of random polynomial surfaces."""
import numpy as np
import pytest
from scipy.integrate import dblquad
from scipy.interpolate import BSpline

from engine.nurbs import NurbsSurface
from engine.nurbs.primitives import sphere, torus

# parameters including both ends of both directions (the poles of the sphere are u = 0 and u = 1)
U_FINE = np.linspace(0.0, 1.0, 121)
V_FINE = np.linspace(0.0, 1.0, 97)


# ---------------------------------------------------------------- sphere
@pytest.mark.parametrize("R", [1.0, 2.5])
def test_sphere_curvature_everywhere_including_poles(R):
    s = sphere(R)
    c = s.curvature_grid(U_FINE, V_FINE)
    assert c.gaussian.shape == (U_FINE.size, V_FINE.size)
    np.testing.assert_allclose(c.gaussian, 1 / R ** 2, rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.mean, 1 / R, rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.k1, 1 / R, rtol=0, atol=1e-6)  # umbilic: k1 = k2 = H (sqrt of rounding)
    np.testing.assert_allclose(c.k2, 1 / R, rtol=0, atol=1e-6)
    # scattered path, poles included
    u = np.array([0.0, 1.0, 0.0, 1.0, 0.123, 0.5])
    v = np.array([0.0, 0.3, 0.77, 1.0, 0.9, 0.0])
    cs = s.curvature(u, v)
    np.testing.assert_allclose(cs.gaussian, 1 / R ** 2, rtol=0, atol=1e-9)
    np.testing.assert_allclose(cs.mean, 1 / R, rtol=0, atol=1e-9)


@pytest.mark.parametrize("R", [1.0, 2.5])
def test_sphere_area_and_volume(R):
    s = sphere(R)
    assert s.area() == pytest.approx(4 * np.pi * R ** 2, rel=1e-10)
    assert s.volume() == pytest.approx(4 / 3 * np.pi * R ** 3, rel=1e-10)


def test_sphere_points_and_normals_outward():
    R = 1.7
    s = sphere(R)
    x = s.evaluate_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(np.linalg.norm(x, axis=-1), R, rtol=0, atol=1e-14)
    n = s.normal_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(n, x / R, rtol=0, atol=1e-13)


def test_sphere_limit_normals_at_poles_are_exact():
    """At the poles Su = 0: the normal is the limit, (0, 0, +1) and (0, 0, -1) to rounding, for every v."""
    for R in (1.0, 3.0, 0.01):
        s = sphere(R)
        v = np.linspace(0.0, 1.0, 33)
        for u0, z in ((0.0, 1.0), (1.0, -1.0)):
            for n in (s.normal(np.full_like(v, u0), v), s.normal_grid([u0], v)[0]):
                np.testing.assert_allclose(n, np.broadcast_to([0.0, 0.0, z], n.shape), rtol=0, atol=1e-15)
        # the raw Su x Sv there is rounding noise (no direction at all), which is why the limit is needed
        d = s.derivatives(0.0, 0.4, 1)
        assert np.linalg.norm(np.cross(d[1, 0], d[0, 1])) < 1e-12 * R * R


def test_sphere_curvature_next_to_the_poles():
    """Within 1e-3 .. 1e-14 of a pole the parameterisation degenerates (Sv ~ distance): K, H and the
    normal must stay exact to 1e-9, on both evaluation paths (raw evaluation loses ~1e-16 / t^2)."""
    s = sphere(2.0)
    t = np.array([1e-3, 1e-5, 1e-7, 1e-8, 1e-10, 1e-12, 1e-14])
    u = np.concatenate([t, 1 - t])
    v = np.linspace(0.0, 1.0, 29)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    for c in (s.curvature_grid(u, v), s.curvature(uu, vv)):
        np.testing.assert_allclose(c.gaussian, 0.25, rtol=0, atol=1e-9)
        np.testing.assert_allclose(c.mean, 0.5, rtol=0, atol=1e-9)
    x = s.evaluate_grid(u, v)
    np.testing.assert_allclose(s.normal_grid(u, v), x / 2.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.normal(uu, vv), x / 2.0, rtol=0, atol=1e-12)


@pytest.mark.parametrize("make", [lambda: sphere(1.5), lambda: torus(3.0, 1.0)], ids=["sphere", "torus"])
def test_geometry_in_one_pass_matches_closed_forms(make):
    """geometry()/geometry_grid(): points, normals and K, H from one evaluation, poles included."""
    s = make()
    g = s.geometry_grid(U_FINE, V_FINE)
    x = s.evaluate_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(g.points, x, rtol=0, atol=1e-14)  # dense vs sparse kernels: 1 ulp
    if s.collapsed_edges:  # the sphere: n = x / R, K = 1/R^2, H = 1/R
        np.testing.assert_allclose(g.normals, x / 1.5, rtol=0, atol=1e-13)
        np.testing.assert_allclose(g.curvature.gaussian, 1 / 1.5 ** 2, rtol=0, atol=1e-9)
        np.testing.assert_allclose(g.curvature.mean, 1 / 1.5, rtol=0, atol=1e-9)
    else:
        rho = np.hypot(x[..., 0], x[..., 1])
        np.testing.assert_allclose(g.curvature.mean, (2 * rho - 3.0) / (2 * rho), rtol=0, atol=1e-12)
        np.testing.assert_allclose(g.curvature.gaussian, (rho - 3.0) / rho, rtol=0, atol=1e-12)
    uu, vv = np.meshgrid(U_FINE[::7], V_FINE[::5], indexing="ij")
    scattered = s.geometry(uu, vv)
    np.testing.assert_allclose(scattered.points, g.points[::7, ::5], rtol=0, atol=1e-14)
    np.testing.assert_allclose(scattered.normals, g.normals[::7, ::5], rtol=0, atol=1e-13)
    np.testing.assert_allclose(scattered.curvature.mean, g.curvature.mean[::7, ::5], rtol=0, atol=1e-11)
    assert scattered.curvature.k1.shape == uu.shape


# ---------------------------------------------------------------- torus
@pytest.mark.parametrize("R, r", [(3.0, 1.0), (2.0, 1.5)])
def test_torus_curvature_closed_forms(R, r):
    """K = (rho - R) / (r^2 rho), H = (2 rho - R) / (2 r rho), rho = distance from the axis."""
    t = torus(R, r)
    x = t.evaluate_grid(U_FINE, V_FINE)
    rho = np.hypot(x[..., 0], x[..., 1])
    c = t.curvature_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(c.gaussian, (rho - R) / (r * r * rho), rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.mean, (2 * rho - R) / (2 * r * rho), rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.k1, 1 / r, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.k2, (rho - R) / (r * rho), rtol=0, atol=1e-12)
    # the point is on the torus and the normal points away from the tube's centre circle
    centre = np.stack([R * x[..., 0] / rho, R * x[..., 1] / rho, np.zeros_like(rho)], axis=-1)
    np.testing.assert_allclose(np.linalg.norm(x - centre, axis=-1), r, rtol=0, atol=1e-13)
    np.testing.assert_allclose(t.normal_grid(U_FINE, V_FINE), (x - centre) / r, rtol=0, atol=1e-12)


def test_torus_area_and_volume():
    R, r = 3.0, 1.0
    t = torus(R, r)
    assert t.area() == pytest.approx(4 * np.pi ** 2 * R * r, rel=1e-10)
    assert t.volume() == pytest.approx(2 * np.pi ** 2 * R * r * r, rel=1e-10)


# ---------------------------------------------------------------- the report's dome, exact
def dome(a: float = 1.3, h: float = 0.8) -> NurbsSurface:
    """x = a u, y = a v, z = h (1 - u^2)(1 - v^2), u, v in [-1, 1], as a biquadratic Bezier patch.

    With u = 2 s - 1: a u has Bernstein coefficients a (-1, 0, 1) and 1 - u^2 = 4 s (1 - s) has (0, 2, 0).
    """
    cx, cz = np.array([-1.0, 0.0, 1.0]), np.array([0.0, 2.0, 0.0])
    P = np.empty((3, 3, 3))
    P[..., 0] = a * cx[:, None]
    P[..., 1] = a * cx[None, :]
    P[..., 2] = h * np.outer(cz, cz)
    knots = [0, 0, 0, 1, 1, 1]
    return NurbsSurface(P, knots, knots, 2, 2)


def test_dome_points_and_monge_curvature():
    a, h = 1.3, 0.8
    s = dome(a, h)
    uu, vv = np.meshgrid(2 * U_FINE - 1, 2 * V_FINE - 1, indexing="ij")
    x = s.evaluate_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(x[..., 0], a * uu, atol=1e-15)
    np.testing.assert_allclose(x[..., 2], h * (1 - uu ** 2) * (1 - vv ** 2), atol=1e-15)
    # Monge patch z = f(x, y) with x = a u, y = a v; the normal (-f_x, -f_y, 1) points up, out of the dome
    fx = -2 * h * uu * (1 - vv ** 2) / a
    fy = -2 * h * vv * (1 - uu ** 2) / a
    fxx = -2 * h * (1 - vv ** 2) / a ** 2
    fyy = -2 * h * (1 - uu ** 2) / a ** 2
    fxy = 4 * h * uu * vv / a ** 2
    W2 = 1 + fx ** 2 + fy ** 2
    K = (fxx * fyy - fxy ** 2) / W2 ** 2
    H = -((1 + fy ** 2) * fxx - 2 * fx * fy * fxy + (1 + fx ** 2) * fyy) / (2 * W2 ** 1.5)
    c = s.curvature_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(c.gaussian, K, rtol=0, atol=1e-13)
    np.testing.assert_allclose(c.mean, H, rtol=0, atol=1e-13)
    n = s.normal_grid(U_FINE, V_FINE)
    np.testing.assert_allclose(n, np.stack([-fx, -fy, np.ones_like(fx)], -1) / np.sqrt(W2)[..., None], atol=1e-14)


def test_dome_volume_exact_and_area_converged():
    a, h = 1.3, 0.8
    s = dome(a, h)
    assert s.volume() == pytest.approx(16 / 9 * a * a * h, rel=1e-14)  # a^2 h (4/3)^2, polynomial: exact

    def element(y, x):
        u, v = x / a, y / a
        fx, fy = -2 * h * u * (1 - v * v) / a, -2 * h * v * (1 - u * u) / a
        return np.sqrt(1 + fx * fx + fy * fy)
    area, err = dblquad(element, -a, a, -a, a, epsabs=1e-13, epsrel=1e-13)
    assert s.area() == pytest.approx(area, rel=1e-12)


# ---------------------------------------------------------------- random polynomial and rational surfaces
def random_surface(seed: int, p: int = 3, q: int = 2, nu: int = 7, nv: int = 6, rational: bool = False):
    rng = np.random.default_rng(seed)
    Uu = np.concatenate([np.zeros(p + 1), np.sort(rng.random(nu - p - 1)), np.ones(p + 1)])
    Uv = np.concatenate([np.zeros(q + 1), np.sort(rng.random(nv - q - 1)), np.ones(q + 1)])
    P = rng.normal(size=(nu, nv, 3))
    w = rng.uniform(0.5, 2.0, size=(nu, nv)) if rational else None
    return NurbsSurface(P, Uu, Uv, p, q, w), (P, Uu, Uv, p, q)


def test_polynomial_derivatives_match_scipy_tensor_product():
    """Every entry [k, l] (also k + l > order, documented as exact) equals sum N_i^(k) M_j^(l) P_ij."""
    s, (P, Uu, Uv, p, q) = random_surface(5)
    rng = np.random.default_rng(6)
    u = np.concatenate([[0.0, 1.0], rng.random(30)])
    v = np.concatenate([[1.0, 0.0], rng.random(20)])
    order = 3
    grid = s.derivatives_grid(u, v, order)
    assert grid.shape == (u.size, v.size, order + 1, order + 1, 3)
    bu, bv = BSpline(Uu, np.eye(len(Uu) - p - 1), p), BSpline(Uv, np.eye(len(Uv) - q - 1), q)
    for k in range(order + 1):
        for l in range(order + 1):
            expected = np.einsum("ia,jb,abc->ijc", bu(u, nu=k), bv(v, nu=l), P)
            tol = 1e-11 * max(1.0, np.abs(expected).max())
            np.testing.assert_allclose(grid[:, :, k, l], expected, rtol=0, atol=tol, err_msg=f"[{k}, {l}]")
            # scattered path, on the diagonal of the grid
            m = min(u.size, v.size)
            scattered = s.derivatives(u[:m], v[:m], order)[:, k, l]
            np.testing.assert_allclose(scattered, expected[np.arange(m), np.arange(m)], rtol=0, atol=tol)


def test_rational_surface_matches_homogeneous_quotient():
    """S = A / w with A and w tensor-product splines (scipy bases): values and first derivatives."""
    s, (P, Uu, Uv, p, q) = random_surface(8, rational=True)
    w = s.weights
    rng = np.random.default_rng(9)
    u, v = rng.random(25), rng.random(25)
    bu, bv = BSpline(Uu, np.eye(len(Uu) - p - 1), p), BSpline(Uv, np.eye(len(Uv) - q - 1), q)
    Nu = [bu(u, nu=k) for k in range(2)]
    Nv = [bv(v, nu=k) for k in range(2)]
    A = [[np.einsum("na,nb,abc->nc", Nu[k], Nv[l], P * w[..., None]) for l in range(2)] for k in range(2)]
    W = [[np.einsum("na,nb,ab->n", Nu[k], Nv[l], w)[:, None] for l in range(2)] for k in range(2)]
    S = A[0][0] / W[0][0]
    Su = (A[1][0] - W[1][0] * S) / W[0][0]
    Sv = (A[0][1] - W[0][1] * S) / W[0][0]
    d = s.derivatives(u, v, 1)
    np.testing.assert_allclose(d[:, 0, 0], S, rtol=0, atol=1e-13)
    np.testing.assert_allclose(d[:, 1, 0], Su, rtol=0, atol=1e-12 * np.abs(Su).max())
    np.testing.assert_allclose(d[:, 0, 1], Sv, rtol=0, atol=1e-12 * np.abs(Sv).max())


def test_grid_and_broadcast_shapes():
    s, _ = random_surface(2, rational=True)
    u, v = np.linspace(0, 1, 5), np.linspace(0, 1, 4)
    assert s.evaluate(0.2, 0.3).shape == (3,)
    assert s.evaluate(u[:, None], v[None, :]).shape == (5, 4, 3)  # the tensor-grid fast path
    assert s.evaluate(u[:, None, None], np.zeros((1, 2, 3))).shape == (5, 2, 3, 3)  # generic broadcast
    assert s.derivatives(u, 0.5, 2).shape == (5, 3, 3, 3)
    assert s.normal(u, 0.5).shape == (5, 3)
    assert s.curvature(u[:, None], v[None, :]).mean.shape == (5, 4)
    np.testing.assert_allclose(s.evaluate(u[:, None], v[None, :]), s.evaluate_grid(u, v), atol=1e-14)
    np.testing.assert_allclose(s.evaluate(*np.meshgrid(u, v, indexing="ij")), s.evaluate_grid(u, v), atol=1e-14)
    assert s.control_points.shape == (7, 6, 3) and s.weights.shape == (7, 6)
    assert (s.degree_u, s.degree_v) == (3, 2)
    assert s.knots_u.size == 7 + 3 + 1 and s.knots_v.size == 6 + 2 + 1
