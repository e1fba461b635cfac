"""A drop on square posts against Cassie-Baxter as the pitch shrinks (flat model).

Posts of side b = pitch / 2 at theta_Y = 110 deg, gaps at 180 deg (a wetted gap costs +1 per
area: a flat meniscus), so f = (b / p)^2 = 1/4 and cos theta_CB = f (cos theta_Y + 1) - 1
(Cassie-Baxter). Homogenised, a cap of volume V at angle theta has the energy
E_hom(theta) = A_lv - cos(theta_CB) pi a^2 (written here from the cap formulas), least at theta_CB.

A relaxed drop is a quasi-static state pinned on post edges; which one depends on the start (the
pinning spread, which need not shrink with the pitch at a fixed f). What tends to Cassie-Baxter is
the energy: each state's energy lies close to E_hom at its apparent angle (the goniometer's, a
circle fitted to the side profile), closer as the pitch shrinks, and the lowest states lie below
E_CB. Measured from these starts: the largest pinning gain E_hom - E is 0.0204 at p = 0.25 and
0.0127 at p = 0.125 (0.08 p and 0.10 p; the study in docs/substrates.md, from
``docs/images/make_pillar_figure.py``, found at most 0.104 p over 78 states and six pitches, and
0.0204 and 0.0129 at these two), so each state is asserted within 0.12 p below E_hom, and the gain
at the smaller pitch below 0.75 of the other's. The contact line gets about two control points per pitch
(16 rows, more azimuthal columns).
"""
import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.diagnostics import diagnose
from engine.droplet.goniometer import side_view_angles
from engine.droplet.protocol import make_relaxation
from engine.droplet.regrid import with_columns
from engine.substrate import substrate_from_dict

YOUNG, V, F = 110.0, 1.0, 0.25
COS_CB = F * (np.cos(np.radians(YOUNG)) + 1) - 1


def homogenised_energy(theta_deg: float) -> float:
    """A_lv - cos(theta_CB) pi a^2 of the cap of volume V at angle theta."""
    c = np.cos(np.radians(theta_deg))
    R = (3 * V / (np.pi * (2 + c) * (1 - c) ** 2)) ** (1 / 3)
    a, h = R * np.sqrt(1 - c * c), R * (1 - c)
    return float(2 * np.pi * R * h - COS_CB * np.pi * a * a)


THETA_CB = float(np.degrees(np.arccos(COS_CB)))
E_CB = homogenised_energy(THETA_CB)


def relaxed_states(pitch: float, columns: int, starts=(135.0, 150.0, 165.0)) -> list[tuple[float, object]]:
    """(side-view apparent angle, diagnostics) of the drop relaxed from each centred start cap."""
    sub = substrate_from_dict({"young_angle": 180, "patches": [
        {"shape": "pillars", "side": pitch / 2, "pitch": pitch, "young_angle": YOUNG}]})
    out = []
    for start in starts:
        drop = with_columns(spherical_cap(16, volume=V, contact_angle=start, contact_line="free"), columns)
        solver = make_relaxation(drop.with_physics(substrate=sub), max_steps=1000).run()
        assert solver.converged, (pitch, start, solver.message)
        d = diagnose(solver.state)
        out.append((float(side_view_angles(solver.state, d.base_center).mean()), d))
    return out


def test_cassie_reference():
    assert THETA_CB == pytest.approx(146.668, abs=1e-3)
    assert E_CB == pytest.approx(4.80485, abs=1e-5)
    assert E_CB < 4 * np.pi * (3 * V / (4 * np.pi)) ** (2 / 3)  # below the free sphere's area
    th = np.linspace(120.0, 175.0, 221)
    assert th[np.argmin([homogenised_energy(t) for t in th])] == pytest.approx(THETA_CB, abs=0.25)


@pytest.mark.slow
def test_pinned_states_tend_to_the_cassie_baxter_energy_as_the_pitch_shrinks():
    gains = []
    for pitch, columns in ((0.25, 24), (0.125, 40)):
        states = relaxed_states(pitch, columns)
        angles = [a for a, _ in states]
        pin = [d.energy - homogenised_energy(a) for a, d in states]
        for a, d in states:
            assert abs(d.volume_rel_error) < 1e-9
            assert d.contact_angle_deg["min"] > YOUNG - 0.5  # resting on post tops and edges (Gibbs)
        # the pinning spread holds theta_CB: started low the drop stays below it, started high above
        assert angles[0] < THETA_CB < angles[-1], (pitch, angles)
        # each state lies near the homogenised energy at its apparent angle, just below it
        assert all(-0.12 * pitch < g < 0.0 for g in pin), (pitch, pin)  # study: <= 0.104 p
        # and the lowest state below E_CB: pinning lowers the energy at a finite pitch
        assert min(d.energy for _, d in states) < E_CB
        gains.append(-min(pin))
    assert gains[1] < 0.75 * gains[0], gains  # the gain shrinks with p (study: 0.63)
