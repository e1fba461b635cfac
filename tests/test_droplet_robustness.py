"""Hard cases converge or stop with a clear message; nothing turns into NaN."""
import math

import numpy as np
import pytest

from engine.cli.relax import random_bumps
from engine.droplet import diagnose, make_solver, quartic_dome, spherical_cap
from reference_solutions import free_cap_minimiser, young_laplace_free


def finite_history(solver):
    return all(math.isfinite(v) for r in solver.history for v in r.as_dict().values())


@pytest.mark.parametrize("young", [10.0, 170.0])
def test_extreme_young_angles(young):
    ref = free_cap_minimiser(1.0, young)
    solver = make_solver(spherical_cap(24, volume=1.0, contact_line="free", young_angle=young)).run()
    assert solver.converged, solver.message
    d = solver.diagnostics
    assert abs(d.contact_angle_deg["mean"] - young) < 0.05
    assert abs(d.base_radius["mean"] - ref["a"]) < 1e-3 * ref["a"]
    assert finite_history(solver)


@pytest.mark.parametrize("volume", [1e-6, 1e3])
def test_tiny_and_large_volumes_scale(volume):
    ref = free_cap_minimiser(volume, 60.0)
    solver = make_solver(spherical_cap(20, volume=volume, contact_line="free", young_angle=60.0)).run()
    assert solver.converged, solver.message
    d = solver.diagnostics
    assert abs(d.base_radius["mean"] / ref["a"] - 1) < 1e-4
    assert abs(d.volume_rel_error) < 1e-9


def test_puddle_under_strong_gravity():
    """G = 10, V = 20: a puddle much wider than high, against the Young-Laplace ODE (its height is
    already within 4 % of the large-drop limit 2 l_c sin(theta / 2))."""
    ref = young_laplace_free(20.0, 90.0, 10.0)
    solver = make_solver(spherical_cap(24, volume=20.0, contact_line="free", young_angle=90.0, gravity=10.0)).run()
    assert solver.converged, solver.message
    d = solver.diagnostics
    assert abs(d.apex_height / ref["h"] - 1) < 5e-4
    assert abs(d.base_radius["mean"] / ref["a"] - 1) < 5e-4
    assert d.base_radius["mean"] > 5 * d.apex_height
    assert abs(ref["h"] / (2 / np.sqrt(10.0) * np.sin(np.radians(45.0))) - 1) < 0.05
    assert finite_history(solver)


def test_pinned_drop_that_would_spill_stops_with_a_message():
    solver = make_solver(spherical_cap(24, volume=4.18879, gravity=10.0)).run()
    assert solver.done and not solver.converged
    assert "180 deg" in solver.message
    assert finite_history(solver)
    assert abs(solver.diagnostics.volume_rel_error) < 1e-9


def test_dome_over_a_square_keeps_its_volume_and_settles():
    """The report's quartic dome, pinned on its square: volume held every step, the energy falls to
    a value two grids agree on, and 2H + G z becomes uniform except near the square's corners
    (where the capillary surface is singular)."""
    results = []
    for grid in (12, 16):
        drop = quartic_dome(grid)
        start = diagnose(drop)
        solver = make_solver(drop).run()
        assert solver.converged, solver.message
        energies = np.array([solver.start.energy] + [r.energy for r in solver.history])
        assert np.all(np.diff(energies) <= 1e-12 * energies[0])
        assert max(abs(r.volume_rel_error) for r in solver.history) < 1e-10
        d = solver.diagnostics
        assert d.young_laplace["rms"] < start.young_laplace["rms"] / 10
        mask = drop.contact_mask
        assert np.array_equal(solver.state.points[mask], drop.points[mask])  # the pinned square is kept
        results.append(d)
    assert abs(results[0].energy / results[1].energy - 1) < 1e-5
    assert abs(results[0].apex_height / results[1].apex_height - 1) < 1e-4


@pytest.mark.slow
def test_ten_thousand_steps_stay_finite_and_keep_the_volume():
    drop = spherical_cap(10, base_radius=1.0, volume=1.0)
    solver = make_solver(drop, "seed", max_steps=10_000, patience=20_000, tol=1e-12).run()
    assert solver.steps == 10_000
    assert finite_history(solver)
    assert max(abs(r.volume_rel_error) for r in solver.history) < 1e-9


def test_free_line_on_the_square_grid_is_refused_clearly():
    with pytest.raises(ValueError, match="polar grid"):
        make_solver(quartic_dome(10, contact_line="free"))


def test_free_line_recedes_from_a_start_that_dips_below_the_substrate():
    """A 30-degree cap whose bumps leave its spline 1.1 % of a spacing below z = 0 next to the line,
    Young angle 140: the line must recede to the 140-degree cap. Every trial step deepened that dip
    a little, and a dip was never allowed to deepen, so this used to stop after one step."""
    drop = random_bumps(spherical_cap(12, volume=1.0, contact_angle=30.0, contact_line="free",
                                      young_angle=140.0), 0.03, 2)
    solver = make_solver(drop)
    assert solver.eval.lowest_z < 0  # the start does dip below the substrate
    solver.run()
    assert solver.converged, solver.message
    d = solver.diagnostics
    ref = free_cap_minimiser(1.0, 140.0)
    assert abs(d.energy - ref["E"]) <= 1e-4 * abs(ref["E"])
    assert abs(d.contact_angle_deg["mean"] - 140.0) < 0.2
    assert solver.eval.lowest_z > 0


def test_a_stationary_point_off_the_young_angle_is_not_reported_as_converged(monkeypatch):
    """A free line's equilibrium has theta = theta_Y. A 60-degree cap is one for theta_Y = 60 and
    far from one for theta_Y = 90: if the iteration stops there (as on a contact line that has
    collapsed to a point), the solver must say so instead of reporting convergence."""
    from engine.droplet.solvers.equilibrium import EquilibriumSolver
    cap = spherical_cap(16, volume=1.0, contact_angle=60.0, contact_line="free", young_angle=60.0)
    assert make_solver(cap)._young_mismatch() < 0.05  # the closed-form cap meets Young's condition
    wrong = make_solver(cap.with_physics(young_angle=90.0))
    assert abs(wrong._young_mismatch() - 30.0) < 0.05
    monkeypatch.setattr(EquilibriumSolver, "_iterate", lambda self: (0.0, "converged"))
    wrong.step()
    assert wrong.done and not wrong.converged
    assert "Young angle" in wrong.message


def test_a_start_below_the_substrate_stops_with_a_message_that_says_so():
    """Bumps on a flat 15-degree cap push data points 0.03 below z = 0: the solver must not make it
    worse, and it must say that the start is the problem (not the grid, not a pinned line)."""
    drop = random_bumps(spherical_cap(32, volume=1.0, contact_angle=15.0, contact_line="free",
                                      young_angle=165.0), 0.05, 3)
    assert drop.points[..., 2].min() < -0.02
    solver = make_solver(drop).run()
    assert solver.done and not solver.converged
    assert "below the substrate" in solver.message and "start from a shape above" in solver.message
    assert abs(solver.diagnostics.volume_rel_error) < 1e-9


def test_a_drop_pulled_off_the_substrate_stops_with_a_message_and_finite_numbers(monkeypatch):
    """G = -2 pulls a free drop of volume 2 away from the substrate: it has no equilibrium there, its
    contact line shrinks to a point and the drop stretches. The solver must stop and say so (it used
    to run to max_steps), and no diagnostic may be NaN or infinite (the pinched nodes had H = inf)."""
    drop = random_bumps(spherical_cap(20, volume=2.0, contact_line="free", young_angle=90.0, gravity=-2.0), 0.03, 1)
    solver = make_solver(drop).run()
    assert solver.done and not solver.converged and solver.steps < 100
    assert "detaches" in solver.message
    d = solver.diagnostics.as_dict()
    flat = [v for v in d.values() if isinstance(v, float)]
    flat += [x for v in d.values() if isinstance(v, dict) for x in v.values()]
    assert all(math.isfinite(x) for x in flat), d
    assert abs(solver.diagnostics.volume_rel_error) < 1e-9
    # left to stretch, the neck pinches: the diagnostics of that shape must still be finite numbers
    from engine.droplet.solvers.equilibrium import EquilibriumSolver
    monkeypatch.setattr(EquilibriumSolver, "_line_collapsed", lambda self: False)
    stretched = make_solver(drop, max_steps=3000).run()  # about 3 s: the pinch takes that long
    assert "detach" in stretched.message  # the max_steps message says why, for G < 0
    d = stretched.diagnostics.as_dict()
    flat = [v for v in d.values() if isinstance(v, float)]
    flat += [x for v in d.values() if isinstance(v, dict) for x in v.values()]
    assert all(math.isfinite(x) for x in flat), d


def test_a_flat_bumpy_start_rising_to_160_degrees_converges():
    """A 30-degree cap with bumps relaxing to Young angle 160 resamples some 70 times on the way.
    Resampling leaves a direction alone only when its points are within 1 % of a spacing of their
    targets: at 3 % (the converged grid's tolerance) the ring drift it left piled up, a
    redistribution was rejected, and the drop stalled at 116 degrees until max_steps."""
    drop = spherical_cap(32, 4, volume=1.0, contact_angle=30.0, contact_line="free", young_angle=160.0)
    solver = make_solver(random_bumps(drop, 0.05, 2)).run()
    assert solver.converged, solver.message
    angles = solver.diagnostics.contact_angle_deg
    assert abs(angles["min"] - 160.0) < 0.5 and abs(angles["max"] - 160.0) < 0.5
    assert solver.resamples > 20
