"""A drop on sinusoidal grooves (examples/grooves_wenzel.py's set-up, two wavelengths, 48 x 48):
it elongates along the grooves, and its apparent angle along them moves towards Wenzel's as the
wavelength shrinks while the line stays pinned across them.

Wenzel's angle from tests/references/wenzel.py (the script's own number is checked against it).
Tolerances from the measured numbers (docs/substrates.md): at L = 0.5 and 0.35 (flat base radius 1)
the aspect ratios are 1.76 and 1.38 (> 1.2 asserted), theta_par 45.8 and 49.7 deg with
theta_W = 52.55 (asserted: below theta_Y - 5, nearer theta_W at the shorter wavelength, within 4 deg
of it there: 32 x 32 moves theta_par by ~2 deg, so 4 deg is what the resolution allows), theta_perp
66.3 and 59.9 (asserted above theta_par + 5: the anisotropy). On a flat substrate the same circle
fit returns the Young angle to 1e-4 deg. The engine's true wetted area on the grooves is checked
against Green's theorem on its own contact line (measured 2.4e-7 relative).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

from example_scripts import load_example
from references.wenzel import roughness_grooves, wenzel_angle_deg




EX = load_example("grooves_wenzel")
THETA_W = wenzel_angle_deg(EX.YOUNG, roughness_grooves(EX.SLOPE / (2 * np.pi), 1.0))


@lru_cache(maxsize=None)
def _relaxed(wavelength: float):
    solver, sub = EX.relax_on_grooves(wavelength, grid=48)
    assert solver.converged, solver.message
    return solver, sub


def _measured(wavelength: float) -> dict:
    solver, sub = _relaxed(wavelength)
    return EX.apparent_angles(solver.state, sub.topography, wavelength / 2)


def test_the_examples_wenzel_angle_is_the_references():
    assert EX.wenzel_angle() == pytest.approx(THETA_W, abs=1e-9)


def test_circle_fit_reads_the_young_angle_on_a_flat_substrate():
    from engine.droplet import make_solver
    from engine.droplet.placement import cap_on_substrate
    from engine.substrate import substrate_from_dict
    solver = make_solver(cap_on_substrate(substrate_from_dict({"young_angle": 60.0}), 24, 3, 1.0, 70.0))
    solver.run()
    m = EX.apparent_angles(solver.state, None, 0.0)
    assert m["theta_par"] == pytest.approx(60.0, abs=1e-3)
    assert m["theta_perp"] == pytest.approx(60.0, abs=1e-3)
    assert m["aspect"] == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("wavelength", [0.5, 0.35])
def test_drop_elongates_along_the_grooves(wavelength):
    m = _measured(wavelength)
    print(wavelength, m)
    assert m["aspect"] > 1.2
    assert m["theta_perp"] > m["theta_par"] + 5.0
    assert m["theta_par"] < EX.YOUNG - 5.0


def test_apparent_angle_along_the_grooves_approaches_wenzel():
    long, short = _measured(0.5), _measured(0.35)
    assert abs(short["theta_par"] - THETA_W) < abs(long["theta_par"] - THETA_W)
    assert abs(short["theta_par"] - THETA_W) < 4.0


def test_true_wetted_area_on_grooves_by_greens_theorem():
    """The engine's true wetted area against an independent quadrature: the metric of one-way grooves
    f(x) = sqrt(1 + (A k sin k x)^2) depends on x only, so its integral over the base is the line
    integral of F(x) dy around the contact line (Green), F the antiderivative of f (cumulative
    Simpson on a fine grid); the line sampled at 4000 points. Also the volume, exact by the frame."""
    from scipy.integrate import cumulative_simpson
    solver, sub = _relaxed(0.5)
    topo = sub.topography
    surf = solver.state.surface
    v = np.linspace(*surf.domain_v, 4001)[:-1]
    line = surf.evaluate(np.full_like(v, surf.domain_u[1]), v)[:, :2]
    xs = np.linspace(line[:, 0].min() - 0.01, line[:, 0].max() + 0.01, 20001)
    F = cumulative_simpson(topo.metric(xs, 0 * xs), x=xs, initial=0.0)
    x, y = line[:, 0], line[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    xm = 0.5 * (x + x1)
    area = float(np.sum(np.interp(xm, xs, F) * (y1 - y)))
    plan = float(0.5 * np.sum(x * y1 - x1 * y))
    d = solver.diagnostics
    print(f"true wetted area {d.area_sl:.6f} (Green {area:.6f}), plan {plan:.6f}, ratio {area / plan:.4f}")
    assert abs(d.area_sl / area - 1) < 1e-5     # measured 2.4e-7
    assert 1.02 < area / plan < roughness_grooves(EX.SLOPE / (2 * np.pi), 1.0) + 0.05
    assert abs(d.volume / EX.VOLUME - 1) < 1e-9
