"""Fits of drops that are not spherical caps, against exact references written in tests/fit_shapes.py
(an ellipsoidal cap's theta(phi); a Young-Laplace gravity profile integrated here), and the
equilibrium check (a drop at rest is at distance ~0 from its relaxed self, an ellipsoid is not)."""
import numpy as np
import pytest

from engine.fit import fit_droplet
from engine.fit.synthetic import spherical_cap_scan
from fit_shapes import ellipsoid_cap_scan, gravity_drop_scan, young_laplace_profile


def test_young_laplace_profile_without_gravity_is_a_sphere():
    L, sol = young_laplace_profile(0.0, 0.8, 120)
    x, zeta, psi = sol(np.linspace(0, L, 50))
    assert np.allclose(x ** 2 + (zeta - 0.8) ** 2, 0.64, atol=1e-8)


def test_ellipsoidal_cap_min_and_max_angle():
    pts, ex = ellipsoid_cap_scan(1.3, 0.9, 1.0, 0.4, n_drop=3000, seed=1)
    s = fit_droplet(pts).summary()
    ca = s["contact_angle_deg"]
    assert abs(ca["mean"] - ex["theta_mean"]) < 0.75  # arc-length mean; measured -0.62
    assert abs(ca["min"] - ex["theta_min"]) < 1.0     # measured +0.33
    assert abs(ca["max"] - ex["theta_max"]) < 1.0     # measured -0.61
    assert abs(s["volume"] / ex["volume"] - 1) < 5e-3
    assert abs(s["base_area"] / ex["base_area"] - 1) < 5e-3
    assert abs(s["apex_height"] / ex["apex_height"] - 1) < 5e-3


@pytest.mark.parametrize("theta", [60, 120])
def test_gravity_drop(theta):
    pts, ex = gravity_drop_scan(4.0, 0.8, theta, n_drop=3000, seed=2)
    res = fit_droplet(pts)
    s = res.summary()
    ca = s["contact_angle_deg"]
    assert abs(ca["mean"] - theta) < 0.5  # measured -0.02 (60), -0.12 (120)
    assert abs(ca["min"] - theta) < 1.0 and abs(ca["max"] - theta) < 1.0  # measured within 0.69
    assert abs(s["volume"] / ex["volume"] - 1) < 5e-3
    assert abs(s["base_area"] / ex["base_area"] - 1) < 1e-2
    assert abs(s["apex_height"] / ex["apex_height"] - 1) < 5e-3
    # the 2H-on-z regression sees gravity flatten the drop (G = 4 exactly; a sphere gives 0)
    assert 2.0 < s["young_laplace_fit"]["gravity_G"] < 6.0


def test_equilibrium_check_tells_rest_from_not():
    cap = fit_droplet(spherical_cap_scan(80, 3000, 0.002, seed=4))
    ell = fit_droplet(ellipsoid_cap_scan(1.3, 0.9, 1.0, 0.4, n_drop=3000, seed=1)[0])
    e_cap, e_ell = cap.relax(max_steps=200), ell.relax(max_steps=200)
    assert e_cap["distance_rms"] < 1e-3
    assert e_ell["distance_rms"] > 5 * e_cap["distance_rms"]
    assert e_ell["map"].shape == (40, 80)
    assert "equilibrium" in ell.summary()
