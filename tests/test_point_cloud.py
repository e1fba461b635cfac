"""The report's point-cloud storage P[i][j][k] and rational lofting through weighted points."""
import numpy as np

from engine.grids import as_points, point_cloud, separable_point_cloud
from engine.loft import Lofter, interpolate_curve, interpolate_surface


def test_point_cloud_stores_coordinates_first():
    u, v = np.linspace(0, 1, 5), np.linspace(0, 2, 7)
    cloud = point_cloud(lambda U, V: np.stack(np.broadcast_arrays(U, V, U * V, 1 + U), axis=-1), u, v)
    assert cloud.shape == (4, 5, 7)
    j, k = 3, 5
    assert np.array_equal(cloud[:, j, k], [u[j], v[k], u[j] * v[k], 1 + u[j]])  # P[i][j][k] = f(u_j, v_k)
    points, weights = as_points(cloud)
    assert np.array_equal(points[j, k], cloud[:3, j, k]) and np.array_equal(weights, 1 + u[:, None] + 0 * v)


def test_separable_point_cloud_is_the_product_f_i_g_i():
    f = lambda u: np.stack([np.cos(u), np.sin(u), u, np.ones_like(u)], axis=-1)
    g = lambda v: np.stack([v, v, np.ones_like(v), np.ones_like(v)], axis=-1)
    u, v = np.linspace(0, 1, 4), np.linspace(1, 2, 3)
    cloud = separable_point_cloud(f, g, u, v)
    assert np.allclose(cloud, np.einsum("ji,ki->ijk", f(u), g(v)))
    assert np.isclose(cloud[0, 2, 1], np.cos(u[2]) * v[1])
    assert as_points(cloud)[1] is None  # every w is 1: a polynomial grid


def test_weighted_interpolation_reproduces_the_rational_quarter_circle():
    """Points at 0, 45, 90 deg with the weights the exact NURBS quarter circle has at its parameters
    0, 1/2, 1 (1, (1 + sqrt(2)/2) / 2, 1): the homogeneous quadratic is reproduced, so the rational
    interpolant is the circle itself, radius 1 everywhere."""
    s = np.sqrt(0.5)
    pts = np.array([[1.0, 0.0], [s, s], [0.0, 1.0]])
    curve = interpolate_curve(pts, 2, weights=[1.0, (1 + s) / 2, 1.0])
    t = np.linspace(0, 1, 101)
    assert np.abs(np.linalg.norm(curve(t), axis=1) - 1).max() < 1e-14
    assert np.allclose(curve.weights, [1.0, s, 1.0], atol=1e-14)


def test_weighted_surface_interpolates_its_points():
    rng = np.random.default_rng(0)
    grid = np.stack(np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 5), indexing="ij"), axis=-1)
    points = np.concatenate([grid, rng.normal(size=(6, 5, 1)) * 0.1], axis=-1)
    weights = 1 + 0.3 * rng.random((6, 5))
    surf = interpolate_surface(points, 3, 3, weights=weights)
    assert surf.rational
    lofter = Lofter.from_points(points, 3, 3)
    tu, tv = lofter.params_u, lofter.params_v
    assert np.allclose(surf.evaluate(tu[:, None], tv[None, :]), points, atol=1e-12)
