"""A drop on square posts against Cassie-Baxter as the pitch shrinks (flat model).

Posts of side b = pitch / 2 at theta_Y = 110 deg, gaps at 180 deg (a wetted gap costs +1 per
area: a flat meniscus), so f = (b / p)^2 = 1/4 and cos theta_CB = f (cos theta_Y + 1) - 1
(Cassie-Baxter). Homogenised, the energy of a drop of volume V is that of the theta_CB cap:
E_CB = A_lv - cos(theta_CB) pi a^2, written here from the cap formulas. At a finite pitch the
drop can place its base where the local post fraction is above f, so the lowest energy reached
lies below E_CB, by an amount that shrinks with the pitch (measured on 16 x 16 from these three
starts: 0.0199 at p = 0.25, 0.0045 at p = 0.125; ~0.32 p^2 over five pitches with more starts in
docs/substrates.md). Every state rests on post edges: its line's angles lie
in the Gibbs interval [theta_Y, 180].
"""
import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.diagnostics import diagnose
from engine.droplet.protocol import make_relaxation
from engine.substrate import substrate_from_dict

YOUNG, V = 110.0, 1.0


def cassie_energy(f: float) -> tuple[float, float]:
    c = f * (np.cos(np.radians(YOUNG)) + 1) - 1
    R = (3 * V / (np.pi * (2 + c) * (1 - c) ** 2)) ** (1 / 3)
    a, h = R * np.sqrt(1 - c * c), R * (1 - c)
    return float(np.degrees(np.arccos(c))), 2 * np.pi * R * h - c * np.pi * a * a


def lowest_state(pitch: float):
    sub = substrate_from_dict({"young_angle": 180, "patches": [
        {"shape": "pillars", "side": pitch / 2, "pitch": pitch, "young_angle": YOUNG}]})
    states = []
    for start in (135.0, 150.0, 165.0):
        drop = spherical_cap(16, volume=V, contact_angle=start, contact_line="free")
        solver = make_relaxation(drop.with_physics(substrate=sub), max_steps=600).run()
        assert solver.converged, (pitch, start, solver.message)
        states.append(diagnose(solver.state))
    return states


def test_cassie_reference():
    theta, E = cassie_energy(0.25)
    assert theta == pytest.approx(146.668, abs=1e-3)
    assert E == pytest.approx(4.80485, abs=1e-5)
    assert E < 4 * np.pi * (3 * V / (4 * np.pi)) ** (2 / 3)  # below the free sphere's area


@pytest.mark.slow
def test_pillars_tend_to_cassie_baxter_as_the_pitch_shrinks():
    _, E_cb = cassie_energy(0.25)
    gaps = []
    for pitch in (0.25, 0.125):
        states = lowest_state(pitch)
        for d in states:
            assert abs(d.volume_rel_error) < 1e-9
            assert d.contact_angle_deg["min"] > YOUNG - 0.5  # pinned on post edges (Gibbs)
        gap = E_cb - min(d.energy for d in states)
        assert -1e-3 < gap < 0.4 * pitch ** 2, (pitch, gap)
        gaps.append(gap)
    assert gaps[1] < 0.5 * gaps[0]  # the approach to E_CB: at least linear in the pitch
