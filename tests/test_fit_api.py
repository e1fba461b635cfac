"""The fit's host API: the stepper's progress and cancel, and the FitResult's per-point arrays."""
import numpy as np
import pytest

from engine.fit import FitCancelled, Fitter, fit_droplet
from engine.fit.synthetic import spherical_cap_scan


def test_stepper_progress_and_same_result():
    pts = spherical_cap_scan(65, 1500, 0.002, seed=11)
    fitter = Fitter(pts, grid=12)
    seen = []
    while not fitter.done:
        fitter.step()
        seen.append(fitter.progress)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= 8
    direct = fit_droplet(pts, grid=12).summary()
    assert fitter.result.summary()["volume"] == direct["volume"]


def test_cancel_from_the_callback():
    pts = spherical_cap_scan(65, 1500, 0.002, seed=11)
    calls = []

    def progress(fraction, stage):
        calls.append(stage)
        return fraction < 0.3
    with pytest.raises(FitCancelled, match="cancelled"):
        fit_droplet(pts, grid=12, progress=progress)
    assert len(calls) <= 4


def test_per_point_arrays():
    pts = spherical_cap_scan(65, 1500, 0.002, seed=12)
    res = fit_droplet(pts, grid=12)
    assert res.inliers.shape == res.drop_mask.shape == res.distances.shape == (len(pts),)
    assert np.all(res.drop_mask[res.inliers])
    assert np.isnan(res.distances[~res.drop_mask]).all()
    # the inliers are the drop's points (the first 1500 of the synthetic scan), nearly all of them
    assert res.inliers[:1500].mean() > 0.97 and res.inliers[1500:].mean() < 0.01
    # distances agree with an independent distance: to the exact sphere of the cap
    R = 1 / np.sin(np.radians(65))
    centre = np.array([0, 0, -R * np.cos(np.radians(65))])
    exact = np.linalg.norm(pts[res.inliers] - centre, axis=1) - R
    assert np.corrcoef(exact, res.residuals)[0, 1] > 0.99


def test_big_cloud_path_iterates_on_a_subset(monkeypatch):
    """A cloud with more drop points than MAX_FIT_POINTS iterates on a random subset and projects
    every point at the end: same numbers as the whole fit, residuals for every point."""
    import engine.fit.fitter as fitter_module
    pts = spherical_cap_scan(110, 3000, 0.002, seed=13)
    whole = fit_droplet(pts, grid=12)
    monkeypatch.setattr(fitter_module, "MAX_FIT_POINTS", 1200)
    part = fit_droplet(pts, grid=12)
    a, b = whole.summary(), part.summary()
    assert abs(a["contact_angle_deg"]["mean"] - b["contact_angle_deg"]["mean"]) < 0.3
    assert abs(a["volume"] / b["volume"] - 1) < 2e-3
    assert abs(b["residual_rms"] / 0.002 - 1) < 0.1
    assert part.inliers.sum() > 0.97 * 3000  # every drop point was projected, not only the subset
