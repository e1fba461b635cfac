"""Agreement with geomdl (NURBS-Python 5.4.0, an independent pure-Python implementation).

Random rational curves and surfaces: points and derivatives (A4.2, A4.4) to 1e-10 relative to the
size of each derivative; geomdl's SKL table is only meaningful for k + l <= order. Interpolation
(A9.1, A9.4 with knot averaging): the same knots and control points as geomdl.fitting on
non-degenerate data, chord length and centripetal (geomdl has no uniform option).
"""
import numpy as np
import pytest
from geomdl import NURBS, fitting

from engine.loft import interpolate_curve, interpolate_surface
from engine.nurbs import NurbsCurve, NurbsSurface


def random_knots(rng, degree, n):
    interior = np.sort(rng.random(n - degree - 1))
    if interior.size >= 2:
        interior[1] = interior[0]  # a double knot (allowed for degree >= 2)
    return np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])


def geomdl_curve(P, w, U, p):
    c = NURBS.Curve()
    c.degree = p
    c.ctrlptsw = np.column_stack([P * w[:, None], w]).tolist()
    c.knotvector = U.tolist()
    return c


def geomdl_surface(P, w, Uu, Uv, p, q):
    s = NURBS.Surface()
    s.degree_u, s.degree_v = p, q
    s.ctrlpts_size_u, s.ctrlpts_size_v = P.shape[:2]
    s.ctrlptsw = np.concatenate([P * w[..., None], w[..., None]], axis=-1).reshape(-1, 4).tolist()
    s.knotvector_u, s.knotvector_v = Uu.tolist(), Uv.tolist()
    return s


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("degree", [2, 3, 5])
def test_random_rational_curves(seed, degree):
    rng = np.random.default_rng(1000 * degree + seed)
    n = degree + 5
    U = random_knots(rng, degree, n)
    P = rng.normal(size=(n, 3))
    w = rng.uniform(0.3, 3.0, n)
    ours = NurbsCurve(P, U, degree, w)
    theirs = geomdl_curve(P, w, U, degree)
    order = degree + 1
    u = np.concatenate([[0.0, 1.0], U[degree + 1:n], rng.random(20)])  # ends, knots, random
    expected = np.array([theirs.derivatives(float(x), order) for x in u])  # (N, order + 1, 3)
    got = ours.derivatives(u, order)
    for k in range(order + 1):
        scale = max(1.0, np.abs(expected[:, k]).max())
        np.testing.assert_allclose(got[:, k], expected[:, k], rtol=0, atol=1e-10 * scale, err_msg=f"order {k}")
    np.testing.assert_allclose(ours.evaluate(u), np.array(theirs.evaluate_list(u.tolist())), rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("p, q", [(2, 2), (3, 2), (3, 3), (4, 5)])
def test_random_rational_surfaces(seed, p, q):
    rng = np.random.default_rng(100 * p + 10 * q + seed)
    nu, nv = p + 4, q + 3
    Uu, Uv = random_knots(rng, p, nu), random_knots(rng, q, nv)
    P = rng.normal(size=(nu, nv, 3))
    w = rng.uniform(0.3, 3.0, (nu, nv))
    ours = NurbsSurface(P, Uu, Uv, p, q, w)
    theirs = geomdl_surface(P, w, Uu, Uv, p, q)
    order = 3
    u = np.concatenate([[0.0, 1.0, 0.0], rng.random(12)])
    v = np.concatenate([[0.0, 1.0, 1.0], rng.random(12)])
    expected = np.array([theirs.derivatives(float(a), float(b), order=order) for a, b in zip(u, v)])
    scattered = ours.derivatives(u, v, order)
    grid = ours.derivatives_grid(u, v, order)[np.arange(u.size), np.arange(u.size)]
    for k in range(order + 1):
        for l in range(order + 1 - k):  # geomdl's SKL holds junk where k + l > order
            scale = max(1.0, np.abs(expected[:, k, l]).max())
            for got, path in ((scattered, "scattered"), (grid, "grid")):
                np.testing.assert_allclose(got[:, k, l], expected[:, k, l], rtol=0, atol=1e-10 * scale,
                                           err_msg=f"[{k}, {l}] {path}")


def test_surface_points_on_a_grid():
    rng = np.random.default_rng(77)
    p, q, nu, nv = 3, 3, 8, 9
    Uu, Uv = random_knots(rng, p, nu), random_knots(rng, q, nv)
    P, w = rng.normal(size=(nu, nv, 3)), rng.uniform(0.3, 3.0, (nu, nv))
    theirs = geomdl_surface(P, w, Uu, Uv, p, q)
    u, v = np.linspace(0, 1, 13), np.linspace(0, 1, 11)
    expected = np.array(theirs.evaluate_list([(a, b) for a in u for b in v])).reshape(13, 11, 3)
    np.testing.assert_allclose(NurbsSurface(P, Uu, Uv, p, q, w).evaluate_grid(u, v), expected, rtol=0, atol=1e-12)


# ---------------------------------------------------------------- interpolation
def bumpy_grid(m, n, seed):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.3, 1.0, m))
    y = np.cumsum(rng.uniform(0.3, 1.0, n))
    X, Y = np.meshgrid(x, y, indexing="ij")
    return np.stack([X + 0.2 * np.sin(Y), Y + 0.1 * X, np.sin(X) * np.cos(Y) + 0.05 * rng.normal(size=X.shape)], -1)


@pytest.mark.parametrize("kind", ["chord", "centripetal"])
@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
def test_interpolate_curve_matches_geomdl(kind, degree):
    rng = np.random.default_rng(degree)
    pts = np.cumsum(rng.normal(size=(12, 3)), axis=0)
    theirs = fitting.interpolate_curve(pts.tolist(), degree, centripetal=kind == "centripetal")
    ours = interpolate_curve(pts, degree, kind)
    np.testing.assert_allclose(ours.knots, theirs.knotvector, rtol=0, atol=1e-12)
    ctrl = np.array(theirs.ctrlpts)
    np.testing.assert_allclose(ours.control_points, ctrl, rtol=0, atol=1e-9 * np.abs(ctrl).max())


@pytest.mark.parametrize("kind", ["chord", "centripetal"])
@pytest.mark.parametrize("p, q, m, n", [(3, 3, 10, 9), (2, 4, 8, 11), (5, 3, 12, 7), (1, 2, 5, 6)])
def test_interpolate_surface_matches_geomdl(kind, p, q, m, n):
    pts = bumpy_grid(m, n, seed=p * 10 + q)
    theirs = fitting.interpolate_surface(pts.reshape(-1, 3).tolist(), m, n, p, q, centripetal=kind == "centripetal")
    ours = interpolate_surface(pts, p, q, kind)
    np.testing.assert_allclose(ours.knots_u, theirs.knotvector_u, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours.knots_v, theirs.knotvector_v, rtol=0, atol=1e-12)
    ctrl = np.array(theirs.ctrlpts).reshape(m, n, 3)
    np.testing.assert_allclose(ours.control_points, ctrl, rtol=0, atol=1e-9 * np.abs(ctrl).max())
    assert ours.weights is None or np.all(ours.weights == 1)
