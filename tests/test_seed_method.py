"""The report's seed method: its trend (a spherical cap with a smaller contact angle) and its limits."""
import numpy as np
import pytest

from engine.droplet import diagnose, make_solver, spherical_cap
from reference_solutions import cap_angle_deg, cap_height


def half_spheroid(grid=12):
    """Volume 1 on the unit circle, meeting the substrate at 90 deg: flatter than the cap it relaxes to."""
    drop = spherical_cap(grid, base_radius=1.0)
    return drop.with_points(drop.points * np.array([1.0, 1.0, 1.5 / np.pi])).with_physics(volume=1.0)


def test_seed_method_lowers_the_contact_angle_and_energy_at_constant_volume():
    start = half_spheroid()
    before = diagnose(start)
    solver = make_solver(start, "seed", max_steps=600).run()
    after = solver.diagnostics
    theta_cap = cap_angle_deg(1.0, cap_height(1.0, 1.0))
    assert before.contact_angle_deg["mean"] > 80.0
    assert theta_cap < after.contact_angle_deg["mean"] < before.contact_angle_deg["mean"] - 5.0
    assert after.energy < before.energy
    assert max(abs(r.volume_rel_error) for r in solver.history) < 1e-9
    # towards a spherical cap: the curvature spread over the points it moves (its residual) halves
    assert solver.history[-1].residual < solver.history[0].residual / 1.8
    # the pinned line is where it was
    mask = start.contact_mask
    assert np.allclose(solver.state.points[mask], start.points[mask], atol=1e-15)


def test_default_method_beats_the_seed_method_on_the_same_start():
    start = half_spheroid()
    theta_cap = cap_angle_deg(1.0, cap_height(1.0, 1.0))
    default = make_solver(start).run()
    seed = make_solver(start, "seed", max_steps=600).run()
    assert default.converged and default.steps < 60
    assert abs(default.diagnostics.contact_angle_deg["mean"] - theta_cap) < 0.1
    assert default.diagnostics.energy < seed.diagnostics.energy


def test_gaussian_driver_runs_and_seed_refuses_a_free_line():
    """The report's Gaussian driver holds the volume and lowers the energy here, although a uniform
    Gaussian curvature is no equilibrium (its spread of K need not fall)."""
    solver = make_solver(half_spheroid(), "seed", driver="gaussian", max_steps=200).run()
    assert solver.steps == 200
    assert max(abs(r.volume_rel_error) for r in solver.history) < 1e-9
    assert solver.history[-1].energy < solver.start.energy
    with pytest.raises(ValueError, match="pinned"):
        make_solver(spherical_cap(12, contact_line="free"), "seed")
    with pytest.raises(ValueError, match="driver"):
        make_solver(half_spheroid(), "seed", driver="laplace")


def test_seed_method_runs_on_an_even_degree():
    drop = spherical_cap(12, 4, base_radius=1.0)
    solver = make_solver(drop.with_points(drop.points * np.array([1.0, 1.0, 1.5 / np.pi])).with_physics(volume=1.0),
                         "seed", max_steps=30).run()
    assert solver.steps == 30 and abs(solver.history[-1].volume_rel_error) < 1e-9
