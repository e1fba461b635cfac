"""The drop on grooves tends to Wenzel's state as the wavelength shrinks (examples/grooves_wenzel.py's
set-up: theta_Y = 60, V = 1, grooves s = A cos(2 pi x / L) of max slope 1, 48 x 48).

Wenzel's global minimum, homogenised: the cap of angle theta_W (cos theta_W = r cos theta_Y, r by
quadrature in tests/references/wenzel.py) of energy E_W = A_lv - r cos(theta_Y) A_base, written here
from the cap formulas. At a finite wavelength the line picks where it sits within a period (the
strip of substrate next to it is not wetted at the average ratio r), so the lowest energy lies BELOW
E_W by about 0.25 ... 0.37 times L (six starts, 96 x 96 and 128 x 128, L = 0.7 ... 0.18, in
docs/substrates.md). Here two starts per wavelength (the Wenzel cap and the theta_Y + 10 cap, in a
trough) at L = 0.7 and 0.35, measured: gaps -0.2013 and -0.0936, extrapolated to L = 0 0.014 above
E_W, theta_cap 48.4 and 53.9 deg (theta_W 52.55):

- the lowest energy lies below E_W, its gap about halves with L (ratio < 0.65; linear: 0.5), and the
  straight line through the two points meets L = 0 within 0.03 of E_W (the unroughened
  theta_Y cap lies 0.36 above it: the drop wets r times its base);
- the apparent angle of the lowest state (the cap of its volume above the mean plane over a disk
  of its plan base area) is nearer theta_W at the shorter wavelength, within 2 deg of it there
  (theta_Y lies 7.4 deg away).
The measures themselves are checked: the volume above the mean plane (Green's theorem on the line)
against a triangulation of the world surface, the cap angle against the cap formulas.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

from example_scripts import load_example
from references.wenzel import roughness_grooves, wenzel_angle_deg

GRID = 48


EX = load_example("grooves_wenzel")
R_W = roughness_grooves(EX.SLOPE / (2 * np.pi), 1.0)
THETA_W = wenzel_angle_deg(EX.YOUNG, R_W)


def cap(theta_deg: float, volume: float) -> tuple[float, float]:
    """(liquid area, base area) of the spherical cap of `volume` at contact angle theta."""
    c = np.cos(np.radians(theta_deg))
    R = (3 * volume / (np.pi * (2 - 3 * c + c ** 3))) ** (1 / 3)
    return 2 * np.pi * R * R * (1 - c), np.pi * R * R * (1 - c * c)


def homogenised_energy(theta_deg: float, r: float) -> float:
    a_lv, base = cap(theta_deg, EX.VOLUME)
    return a_lv - r * np.cos(np.radians(EX.YOUNG)) * base


E_W = homogenised_energy(THETA_W, R_W)


@lru_cache(maxsize=None)
def _lowest(wavelength: float) -> dict:
    rows = [EX.relax_start(wavelength, a, "trough", GRID) for a in (THETA_W, EX.YOUNG + 10.0)]
    for row in rows:
        print(wavelength, {k: row[k] for k in ("start_angle", "converged", "energy_gap", "theta_cap")})
    conv = [row for row in rows if row["converged"]]
    assert conv, rows[0]["message"]
    return min(conv, key=lambda row: row["energy"])


def test_wenzel_energy_is_the_minimum_of_the_homogenised_caps():
    thetas = np.linspace(30.0, 80.0, 501)
    energies = [homogenised_energy(t, R_W) for t in thetas]
    assert thetas[int(np.argmin(energies))] == pytest.approx(THETA_W, abs=0.1)
    assert EX.wenzel_energy() == pytest.approx(E_W, rel=1e-9)


def test_cap_angle_inverts_the_cap_formulas():
    for theta in (20.0, THETA_W, 90.0, 140.0):
        _, base = cap(theta, 0.7)
        assert EX.cap_angle(0.7, base) == pytest.approx(theta, abs=1e-9)


def test_lowest_energy_tends_to_wenzels_linearly_in_the_wavelength():
    long, short = _lowest(0.7), _lowest(0.35)
    g_long, g_short = long["energy_gap"], short["energy_gap"]
    assert g_long == pytest.approx(long["energy"] - E_W, abs=1e-12)
    assert g_long < g_short < 0.0
    assert g_short / g_long < 0.65
    e0 = (0.7 * short["energy"] - 0.35 * long["energy"]) / (0.7 - 0.35)
    print(f"gaps {g_long:+.5f} {g_short:+.5f}, extrapolated to L = 0: {e0:.5f} (E_W {E_W:.5f})")
    assert abs(e0 - E_W) < 0.03
    assert homogenised_energy(EX.YOUNG, 1.0) - E_W > 0.3


def test_apparent_angle_of_the_lowest_state_tends_to_wenzels():
    long, short = _lowest(0.7), _lowest(0.35)
    print(f"theta_cap {long['theta_cap']:.2f} -> {short['theta_cap']:.2f} (theta_W {THETA_W:.2f})")
    assert abs(short["theta_cap"] - THETA_W) < abs(long["theta_cap"] - THETA_W)
    assert abs(short["theta_cap"] - THETA_W) < 2.0


def test_volume_above_the_mean_plane_against_a_triangulation():
    from engine.droplet.frame import to_world
    solver, sub = EX.relax_on_grooves(0.7, 24, max_steps=60)    # any drop crossing several grooves
    b = EX.base_measures(solver.state, sub.topography)
    surf = solver.state.surface
    U, V = np.meshgrid(np.linspace(*surf.domain_u, 401), np.linspace(*surf.domain_v, 801), indexing="ij")
    W = to_world(surf.evaluate(U.ravel(), V.ravel()).reshape(U.shape + (3,)), sub.topography)

    def prism(a, b, c):     # signed volume between the world triangle and z = 0
        return np.sum(np.cross(b - a, c - a)[..., 2] * (a[..., 2] + b[..., 2] + c[..., 2]) / 6)

    p00, p10, p11, p01 = W[:-1, :-1], W[1:, :-1], W[1:, 1:], W[:-1, 1:]
    volume = prism(p00, p10, p11) + prism(p00, p11, p01)
    assert abs(b["mean_volume"] - 1.0) > 1e-3       # the correction is really there
    assert b["mean_volume"] == pytest.approx(volume, abs=1e-4)
