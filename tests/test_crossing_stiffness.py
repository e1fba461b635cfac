"""The wetting term's stiffness where the contact line crosses a step edge at a small angle, and
the metric that carries it (``SharpWetting.crossing_stiffness``, ``_StiffenedMetric``).

References: second differences of the exact wetting integral, a dense solve, and a relaxation
continued in the plain metric."""
import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.protocol import make_relaxation
from engine.droplet.solvers import equilibrium
from engine.droplet.wetting import SharpWetting
from engine.substrate import substrate_from_dict


def square_line(n: int) -> np.ndarray:
    """n control points evenly around the square [-1, 1]^2, counter-clockwise: a closed cubic
    whose sides are straight between their corners' roundings."""
    s = (np.arange(n) * 8.0 / n + 1.0) % 8.0
    side, t = np.divmod(s, 2.0)
    x = np.select([side == 0, side == 1, side == 2], [np.ones(n), 1.0 - t, -np.ones(n)], -1.0 + t)
    y = np.select([side == 0, side == 1, side == 2], [-1.0 + t, np.ones(n), 1.0 - t], -np.ones(n))
    return np.stack([x, y, np.zeros(n)], axis=1)


def below_a_tilted_line(alpha: float):
    """A wettable half-plane (40 deg) under the line through (0.6, 1) at angle alpha to the x axis,
    in a 110 deg background: the square's top side crosses its edge once, at angle alpha."""
    k = np.tan(alpha)
    y = lambda x: 1.0 + (x - 0.6) * k
    verts = [[-5, -5], [5, -5], [5, y(5)], [-5, y(-5)]]
    return substrate_from_dict({"young_angle": 110, "patches": [{"shape": "polygon", "vertices": verts,
                                                                "young_angle": 40}]})


@pytest.mark.parametrize("alpha", [0.02, 0.1])
def test_a_shallow_crossing_is_as_stiff_as_the_energy_s_second_difference(alpha):
    drop = spherical_cap(32, volume=1.0, contact_angle=90.0, contact_line="free")
    substrate = below_a_tilted_line(alpha)
    f = drop.with_physics(substrate=substrate).physics.cos_theta
    patches = substrate.wettability.patches
    wetting = SharpWetting(drop.lofter)
    line = square_line(drop.shape[1])
    N, normal, sigma = wetting.crossing_stiffness(line, patches, f)
    c = int(np.argmax(sigma))
    jump = np.cos(np.radians(40)) - np.cos(np.radians(110))
    assert sigma[c] == pytest.approx(jump / np.tan(alpha), rel=1e-3)  # (nu . n) / sin(alpha) = cot(alpha)
    # moving the control points by N_k(v_c) n: the energy's curvature along it is sigma (N . N)^2
    delta = np.zeros_like(line)
    delta[:, :2] = N[c][:, None] * normal[c][None, :]
    energy = lambda h: -wetting.integral(line + h * delta, patches, f)[0]
    h = 1e-4
    second = (energy(h) - 2.0 * energy(0.0) + energy(-h)) / h ** 2
    assert second == pytest.approx(sigma[c] * float(N[c] @ N[c]) ** 2, rel=1e-4)


def test_a_line_crossing_no_edge_has_no_stiffness():
    drop = spherical_cap(32, volume=1.0, contact_angle=90.0, contact_line="free")
    substrate = substrate_from_dict({"young_angle": 110, "patches": [{"shape": "disk", "center": [0, 0],
                                                                     "radius": 3, "young_angle": 40}]})
    f = drop.with_physics(substrate=substrate).physics.cos_theta
    wetting = SharpWetting(drop.lofter)
    assert wetting.crossing_stiffness(square_line(32), substrate.wettability.patches, f) is None


def test_the_stiffened_metric_solves_the_metric_plus_the_crossing_terms():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((40, 40))
    K = A @ A.T + 40 * np.eye(40)

    class Dense:
        def solve(self, g):
            return np.linalg.solve(K, g)

    B = rng.standard_normal((40, 3))
    sigma = np.array([0.5, 20.0, 300.0])
    G = rng.standard_normal((40, 2))
    stiff = equilibrium._StiffenedMetric(Dense(), B, sigma)
    expected = np.linalg.solve(K + B @ np.diag(sigma) @ B.T, G)
    assert np.abs(stiff.solve(G) - expected).max() < 1e-12 * np.abs(expected).max()
    assert np.abs(stiff.solve(G[:, 0]) - expected[:, 0]).max() < 1e-12 * np.abs(expected).max()


def test_a_stop_found_in_the_stiffened_metric_is_a_minimum_in_the_plain_one(monkeypatch):
    """On a checkerboard a bulge grazing an edge is stiff only until it retracts: relaxed in the
    stiffened metric alone, this drop stopped 0.021 (0.6 %) above where the plain metric then took
    it. Continued in the plain metric from where the relaxation ends, it must not move on."""
    substrate = substrate_from_dict({"young_angle": 100, "patches": [{"shape": "checkerboard", "period": 0.5,
                                                                     "young_angle": 50}]})
    drop = spherical_cap(32, volume=1.0, contact_angle=90.0, contact_line="free",
                         young_angle=90.0).with_physics(substrate=substrate)
    relaxed = make_relaxation(drop).run()
    assert relaxed.converged
    monkeypatch.setattr(equilibrium, "_STIFFEN_CROSSINGS", False)
    again = make_relaxation(relaxed.state).run()
    assert again.converged
    E0, E1 = relaxed.history[-1].energy, again.history[-1].energy
    assert E0 - E1 < 1e-7 * abs(E0)
