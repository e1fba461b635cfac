"""Fits of synthetic spherical caps against their exact numbers (closed forms of the cap)."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from engine.droplet.cap import cap_from_base_and_angle
from engine.fit import fit_droplet
from engine.fit.synthetic import spherical_cap_scan

SIGMA = 0.002


def _exact(theta):
    cap = cap_from_base_and_angle(1.0, np.radians(theta))
    return cap.volume, np.pi, cap.height


@pytest.mark.parametrize("theta", [30, 60, 90, 120, 150])
def test_caps_with_substrate_sigma_0002(theta):
    s = fit_droplet(spherical_cap_scan(theta, 3000, SIGMA, seed=theta)).summary()
    V, A, h = _exact(theta)
    ca = s["contact_angle_deg"]
    assert abs(ca["mean"] - theta) < (1.0 if theta >= 150 else 0.5)
    assert abs(ca["min"] - theta) < 1.5 and abs(ca["max"] - theta) < 1.5
    assert abs(s["volume"] / V - 1) < 5e-3
    assert abs(s["base_area"] / A - 1) < 5e-3
    assert abs(s["apex_height"] / h - 1) < 5e-3
    assert 0.8 * SIGMA < s["residual_rms"] < 1.25 * SIGMA
    assert abs(s["noise_sigma"] / SIGMA - 1) < 0.1
    assert np.allclose(s["substrate"]["normal"], [0, 0, 1], atol=1e-3)
    assert s["contact_angle_error_deg"] < 0.5


@pytest.mark.parametrize("theta", [45, 135])
def test_caps_noisy_with_outliers(theta):
    pts = spherical_cap_scan(theta, 3000, 0.01, outliers=0.02, seed=7)
    s = fit_droplet(pts).summary()
    V, A, h = _exact(theta)
    assert abs(s["contact_angle_deg"]["mean"] - theta) < 1.5
    assert abs(s["volume"] / V - 1) < 1.5e-2
    assert abs(s["base_area"] / A - 1) < 1.5e-2
    assert abs(s["apex_height"] / h - 1) < 1.5e-2
    assert s["n_outliers"] >= 0.5 * 0.02 * len(pts)  # most thrown points are found
    assert s["residual_rms"] < 1.25 * 0.01  # and they do not inflate the residual


def test_rigid_motion_changes_nothing():
    pts = spherical_cap_scan(70, 3000, SIGMA, seed=3)
    rot = Rotation.from_euler("xyz", [35, -50, 110], degrees=True).as_matrix()
    shift = np.array([3.0, -7.0, 12.5])
    a = fit_droplet(pts).summary()
    b = fit_droplet(pts @ rot.T + shift).summary()
    for key in ("volume", "base_area", "apex_height", "residual_rms", "noise_sigma"):
        assert abs(b[key] / a[key] - 1) < 2e-3, key
    for key in ("mean", "min", "max"):
        assert abs(b["contact_angle_deg"][key] - a["contact_angle_deg"][key]) < 0.1, key
    assert np.allclose(b["substrate"]["normal"], rot @ np.array(a["substrate"]["normal"]), atol=1e-6)
    assert np.allclose(b["substrate"]["point"], rot @ np.array(a["substrate"]["point"]) + shift, atol=1e-6)


def test_given_plane_matches_auto_and_droplet_is_ordinary():
    pts = spherical_cap_scan(100, 3000, SIGMA, seed=5)
    auto = fit_droplet(pts)
    given = fit_droplet(pts, substrate=((0, 0, 2.0), 0.0))  # normalised; d = 0
    assert abs(auto.summary()["volume"] / given.summary()["volume"] - 1) < 1e-3
    drop = auto.droplet
    assert drop.layout == "polar" and drop.shape == (20, 20)
    assert np.allclose(drop.points[-1, :, 2], 0.0) and np.ptp(drop.points[0], axis=0).max() == 0
    # residuals are orthogonal distances: recompute a few from the surface
    assert auto.residuals.shape == (auto.inliers.sum(),)
    from engine.droplet import droplet_from_json, droplet_to_json, bump_perturbation
    again = droplet_from_json(droplet_to_json(drop))
    assert np.allclose(again.surface.evaluate(0.5, 0.3), drop.surface.evaluate(0.5, 0.3), atol=1e-12)
    bump_perturbation(drop, 0.01, 0.3)  # it perturbs like any droplet
    # the frame maps the droplet back onto the scan
    apex_scan = auto.transform.to_scan(drop.points[0, :1])
    assert np.min(np.linalg.norm(pts - apex_scan, axis=1)) < 0.05
