"""The default solver against closed forms and the Young-Laplace ODE.

Every case starts from a perturbed shape (random smooth bumps along the normals) and runs with
default settings. Tolerances: heights and radii 1e-4 relative (5e-4 with gravity), angles
0.05 degrees, energy 1e-5, volume 1e-9.
"""
import numpy as np
import pytest

from engine.cli.relax import random_bumps
from engine.droplet import diagnose, grid_quality, make_solver, spherical_cap
from reference_solutions import cap_angle_deg, cap_height, free_cap_minimiser, young_laplace_free


def relaxed(drop, seed=1, amplitude=0.04, **options):
    solver = make_solver(random_bumps(drop, amplitude, seed), **options).run()
    assert solver.converged, solver.message
    assert grid_quality(solver.state) < 0.1  # converged on a grid near its target spacing (no drift)
    return solver


def assert_rel(value, ref, rtol):
    assert abs(value - ref) <= rtol * abs(ref), f"{value} vs {ref} (relative error {abs(value - ref) / abs(ref):.1e})"


def assert_line(stats: dict, ref: float, atol: float):
    for key in ("mean", "min", "max"):
        assert abs(stats[key] - ref) <= atol, f"{key} {stats[key]} vs {ref}"


def test_pinned_hemisphere():
    solver = relaxed(spherical_cap(32, base_radius=1.0, volume=2 * np.pi / 3))
    d = solver.diagnostics
    assert_rel(d.apex_height, 1.0, 1e-4)
    assert_line(d.contact_angle_deg, 90.0, 0.05)
    assert_line(d.base_radius, 1.0, 1e-4)
    assert abs(d.volume_rel_error) < 1e-9


def test_pinned_cap_of_volume_one():
    h = cap_height(1.0, 1.0)
    solver = relaxed(spherical_cap(32, base_radius=1.0, volume=1.0))
    d = solver.diagnostics
    assert_rel(d.apex_height, h, 1e-4)
    assert_rel(h, 0.573684, 1e-6)  # the reference itself against the issue's number
    assert_line(d.contact_angle_deg, cap_angle_deg(1.0, h), 0.05)
    assert abs(d.volume_rel_error) < 1e-9


def test_free_line_young_angle_60():
    ref = free_cap_minimiser(1.0, 60.0)
    solver = relaxed(spherical_cap(32, volume=1.0, contact_line="free", young_angle=60.0))
    d = solver.diagnostics
    assert abs(ref["theta"] - 60.0) < 1e-4  # minimising over caps returns Young's angle
    for key, issue in (("a", 0.997458), ("h", 0.575882), ("E", 2.604699)):  # the issue's numbers
        assert_rel(ref[key], issue, 1e-6)
    assert_rel(d.base_radius["mean"], ref["a"], 1e-4)
    assert_rel(d.base_radius["min"], ref["a"], 1e-4)
    assert_rel(d.base_radius["max"], ref["a"], 1e-4)
    assert_rel(d.apex_height, ref["h"], 1e-4)
    assert abs(d.energy - ref["E"]) < 1e-5
    assert_line(d.contact_angle_deg, 60.0, 0.05)
    assert abs(d.volume_rel_error) < 1e-9


def test_free_line_with_gravity_matches_young_laplace():
    ref = young_laplace_free(4.18879, 90.0, 1.0)
    assert_rel(ref["h"], 1.04291, 5e-6)  # the ODE against the issue's numbers
    assert_rel(ref["a"], 1.38849, 5e-6)
    solver = relaxed(spherical_cap(32, volume=4.18879, contact_line="free", young_angle=90.0, gravity=1.0))
    d = solver.diagnostics
    assert_rel(d.apex_height, ref["h"], 5e-4)
    assert_rel(d.base_radius["mean"], ref["a"], 5e-4)
    assert_line(d.contact_angle_deg, 90.0, 0.05)
    assert abs(d.volume_rel_error) < 1e-9
    assert d.young_laplace["rms"] < 5e-3  # 2H + G z is constant over the surface


@pytest.mark.parametrize("young", [60.0, 120.0])
def test_energy_never_increases_and_volume_is_held_every_step(young):
    drop = random_bumps(spherical_cap(24, volume=1.0, contact_line="free", young_angle=young), 0.05, 3)
    solver = make_solver(drop)

    def direct_volume_error() -> float:  # the volume rule's own quadrature, not the restoring cubic's value
        volume = solver.model.evaluate(solver.P, drop.physics, gradient=False).volume
        return abs(volume - 1.0)

    errors = [direct_volume_error()]
    while not solver.done:
        solver.step()
        errors.append(direct_volume_error())
    assert max(errors) < 1e-10
    assert solver.resamples > 0  # the restorations after resampling are among those checked
    energies = np.array([solver.start.energy] + [r.energy for r in solver.history])  # step 0 first
    assert np.all(np.diff(energies) <= 1e-12 * abs(energies[0]))
    assert max(abs(r.volume_rel_error) for r in solver.history) < 1e-10
    assert energies[-1] < energies[0]


def test_patterned_substrate_young_angle_field():
    """An axisymmetric pattern theta_Y(r): the equilibrium is the cap whose angle at its own base
    radius equals theta_Y there (solved here by brentq over the cap family)."""
    from scipy.optimize import brentq
    from reference_solutions import cap_of_volume_angle
    field = lambda x, y: 50.0 + 20.0 * np.hypot(x, y)
    theta = brentq(lambda t: t - field(cap_of_volume_angle(1.0, t)[0], 0.0), 20.0, 120.0)
    a_ref = cap_of_volume_angle(1.0, theta)[0]
    drop = spherical_cap(32, volume=1.0, contact_line="free").with_physics(young_angle_field=field)
    solver = relaxed(drop)
    d = solver.diagnostics
    assert_rel(d.base_radius["mean"], a_ref, 1e-4)
    assert_line(d.contact_angle_deg, theta, 0.05)


@pytest.mark.parametrize("degree", [2, 4, 5])
def test_other_degrees_reach_the_same_cap(degree):
    """Even degrees put the periodic knots half-way between the azimuth parameters: same answer."""
    ref = free_cap_minimiser(1.0, 60.0)
    solver = relaxed(spherical_cap(24, degree, volume=1.0, contact_line="free", young_angle=60.0))
    d = solver.diagnostics
    assert_rel(d.base_radius["mean"], ref["a"], 1e-4)
    assert_rel(d.apex_height, ref["h"], 1e-4)
    assert_line(d.contact_angle_deg, 60.0, 0.05)


@pytest.mark.parametrize("degree", [3, 5])
def test_coarse_grid_free_line_recedes_to_the_young_angle(degree):
    """From a 45-degree cap of volume 1, Young angle 90: the line recedes to the hemisphere.

    On 8 azimuths a degree-5 periodic basis numbers its control points two azimuth steps before the
    data points. Motion directions taken at the data points were a quarter turn off there: the
    contact line could only slide along itself, and the 45-degree cap was reported as converged
    (energy 23 % too high). Coarse grid, so coarse tolerances (the issue's are for the default grid).
    """
    R = (3.0 / (2.0 * np.pi)) ** (1.0 / 3.0)
    drop = spherical_cap(8, degree, volume=1.0, contact_angle=45.0, contact_line="free", young_angle=90.0)
    d = relaxed(drop).diagnostics
    assert_rel(d.energy, 2.0 * np.pi * R * R, 1e-5)
    assert_rel(d.apex_height, R, 2e-4)
    assert_line(d.contact_angle_deg, 90.0, 0.1)


def test_a_wrong_area_rule_volume_gradient_cannot_change_the_result(monkeypatch):
    """On large grids the solver may take the volume's gradient from the area rule while the
    residual is large; convergence is decided with the exact one. With that gradient made wrong by
    1e-4 (a thousand times its real error on a smooth cap) the relaxation must end where the
    exact one does."""
    from engine.droplet.energy import EnergyModel
    from engine.droplet.solvers import equilibrium
    drop = spherical_cap(32, base_radius=1.0, volume=1.0)
    reference = relaxed(drop)
    real_pair = EnergyModel._area_pair
    calls = []

    class WrongVolumeGradient:
        def __init__(self, grid):
            self.grid = grid

        def pull_back(self, adjoints):
            calls.append(1)
            energy, volume = self.grid.pull_back(adjoints)
            return energy, volume * (1.0 + 1e-4 * np.cos(np.arange(volume.size)).reshape(volume.shape))

    monkeypatch.setattr(EnergyModel, "_area_pair", lambda self: WrongVolumeGradient(real_pair(self)))
    solver = relaxed(drop)
    assert len(calls) > 3, "the area rule was not used on 32 x 32"
    assert equilibrium._AREA_GRADIENT_POINTS <= 32 * 32
    assert solver.eval.exact_volume_gradient
    assert_rel(solver.diagnostics.apex_height, cap_height(1.0, 1.0), 1e-4)
    assert abs(solver.diagnostics.apex_height - reference.diagnostics.apex_height) < 1e-6
