"""engine.nurbs.scattered against independent references: scipy's BSpline / NdBSpline, The NURBS
Book's Ex2.3, and the exact sphere (rational, A4.4)."""
import numpy as np
import pytest
from scipy.interpolate import BSpline, NdBSpline

from engine.droplet import spherical_cap
from engine.nurbs.primitives import sphere
from engine.nurbs.scattered import PAIRS, ScatteredEvaluator, basis_derivatives, spans


def test_basis_derivatives_ex2_3():
    U = np.array([0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5], dtype=float)
    t = np.array([2.5])
    s = spans(2, U, 8, t)
    assert s[0] == 4
    B = basis_derivatives(2, U, s, t, 2)
    assert np.allclose([b[0] for b in B[0]], [1 / 8, 3 / 4, 1 / 8])
    assert np.allclose([b[0] for b in B[1]], [-0.5, 0, 0.5])
    assert np.allclose([b[0] for b in B[2]], [1, -2, 1])


@pytest.mark.parametrize("p", [1, 2, 3, 5])
def test_basis_derivatives_against_scipy(p):
    rng = np.random.default_rng(p)
    U = np.concatenate([np.zeros(p), np.sort(rng.uniform(0, 1, 9)), [0.5, 0.5], np.ones(p)])
    U = np.sort(np.concatenate([[0.0], U, [1.0]]))
    n = U.size - p - 1
    t = rng.uniform(0, 1, 500)
    t[:3] = [0.0, 1.0, 0.5]
    s = spans(p, U, n, t)
    B = basis_derivatives(p, U, s, t, 2)
    for k in range(3):
        for r in range(p + 1):
            coef = np.zeros(n)
            idx = s - p + r
            ref = np.empty(t.size)
            for i in np.unique(idx):
                coef[:] = 0
                coef[i] = 1
                sel = idx == i
                ref[sel] = BSpline(U, coef, p, extrapolate=False)(t[sel], nu=k) if k <= p else 0.0
            assert np.allclose(B[k][r], np.nan_to_num(ref), atol=1e-9 * max(1, np.abs(ref).max())), (k, r)


def test_polynomial_surface_against_ndbspline():
    s = spherical_cap(12, 3, contact_angle=120).surface  # periodic in v, a collapsed apex
    rng = np.random.default_rng(0)
    u = rng.uniform(*s.domain_u, 2000)
    v = rng.uniform(*s.domain_v, 2000)
    nd = NdBSpline((s.knots_u, s.knots_v), s.control_points, (s.degree_u, s.degree_v))
    out = ScatteredEvaluator(s).evaluate(u, v, 2)
    assert set(out) == set(PAIRS)
    x = np.stack([u, v], axis=1)
    for kl in PAIRS:
        ref = nd(x, nu=kl)
        assert np.allclose(out[kl], ref, atol=1e-10 * np.abs(ref).max()), kl


def test_rational_sphere_points_and_derivatives():
    R = 1.7
    s = sphere(R)
    rng = np.random.default_rng(1)
    u = rng.uniform(*s.domain_u, 500)
    v = rng.uniform(*s.domain_v, 500)
    out = ScatteredEvaluator(s).evaluate(u, v, 2)
    assert np.allclose(np.linalg.norm(out[0, 0], axis=1), R, atol=1e-12)
    # tangents are orthogonal to the radius on a sphere centred at the origin
    for kl in ((1, 0), (0, 1)):
        assert np.allclose(np.einsum("ij,ij->i", out[kl], out[0, 0]), 0, atol=1e-9)
    ref = s.derivatives(u, v, 2)
    for k, l in PAIRS:
        assert np.allclose(out[k, l], ref[:, k, l], atol=1e-8 * np.abs(ref[:, k, l]).max()), (k, l)


def test_wraps_periodic_and_rejects_order():
    s = spherical_cap(8, 3).surface
    ev = ScatteredEvaluator(s)
    lo, hi = s.domain_v
    a = ev.evaluate([0.3], [lo + 0.1], 1)
    b = ev.evaluate([0.3], [hi + 0.1], 1)
    assert np.allclose(a[0, 0], b[0, 0])
    with pytest.raises(ValueError, match="order"):
        ev.evaluate([0.1], [0.1], 3)
