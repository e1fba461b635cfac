"""Drops on a tilting plate: pinned, deformed, sliding (the tilt protocol), against independent references.

References written here, none fitted to the engine's numbers:

- without gravity a tilted plate holds exactly the flat cap (rotation invariance), at any tilt;
- the force balance along the slope of any equilibrium drop held by its contact line,
  G V sin(alpha) = -closed integral of cos(theta) (nu . e_down) ds on the plate (nu the line's
  outward normal in the plate, e_down the downhill direction): Newton's law, so it checks the
  pinned states' angle distribution quantitatively, whatever the algorithm;
- without hysteresis nothing holds a drop on a tilted plate with gravity: it slides at once;
- Furmidge's relation G V sin(alpha_c) = k w (cos theta_R - cos theta_A), with k within the band of
  published shape factors for round footprints: from 24/pi^3 = 0.77 (the cubic azimuthal angle
  distribution of ElSherbini & Jacobi 2006, their 48/pi^3 per base radius) and pi/4 = 0.785 (De
  Coninck, Dunlop & Huillet 2017, pi/2 per radius) to 1 (Furmidge 1962: the front at theta_A, the
  rear at theta_R); widened to [0.7, 1.2] because the model's angles at the critical tilt overshoot
  theta_A and theta_R by up to about 1.5 degrees, which changes the effective hysteresis by up to a
  quarter for small hysteresis (measured k: 0.86 to 1.13 on 10 x 24 grids before the tilt
  protocol refused pinned states above the k = 1 bound; 0.83 to 1.00 since);
- the critical tilt rises with the hysteresis (cos theta_R - cos theta_A) and falls with drop size.
"""
import math

import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.incline import line_angles
from engine.droplet.protocol import Protocol
from engine.substrate import uniform_substrate
from engine.substrate.topography import PlaneTopography

YOUNG = 80.0
K_BAND = (0.7, 1.2)
GRID = {"rows": 10, "columns": 24}


def drop_on(substrate, volume=1.0, gravity=1.5, azimuth=0.0):
    d = spherical_cap(volume=volume, contact_angle=YOUNG, contact_line="free", gravity=gravity, **GRID)
    return d.with_physics(substrate=substrate.with_topography(PlaneTopography(0.0, azimuth)))


def cap_radius(volume, theta_deg):
    c = math.cos(math.radians(theta_deg))
    R = (3 * volume / (math.pi * (1 - c) ** 2 * (2 + c))) ** (1 / 3)
    return R * math.sin(math.radians(theta_deg))


def line_force(state, tilt, azimuth=0.0):
    """-closed integral of cos(theta) (nu . e_down) ds on the plate (plate coordinates written here)."""
    xy, theta = line_angles(state, 1024)
    e = np.array([math.cos(math.radians(azimuth)), math.sin(math.radians(azimuth))])
    a = np.array([-e[1], e[0]])
    t = np.stack([xy @ e / math.cos(math.radians(tilt)), xy @ a], axis=1)  # up the slope, across
    d = np.roll(t, -1, axis=0) - t
    mid_cos = 0.5 * (np.cos(np.radians(theta)) + np.roll(np.cos(np.radians(theta)), -1))
    area = 0.5 * np.sum(t[:, 0] * np.roll(t[:, 1], -1) - np.roll(t[:, 0], -1) * t[:, 1])
    outward_t = d[:, 1] * np.sign(area)  # (nu ds) up the slope: (dy, -dx) for a counter-clockwise line
    return float(np.sum(mid_cos * outward_t))  # -cos (nu . e_down) ds = +cos (nu . e_up) ds


@pytest.fixture(scope="module")
def tilting_90_70():
    """theta_A = 90, theta_R = 70, G = 1.5, V = 1: tilted 0, 10, 20, 30 degrees, bracketed to 1 degree."""
    drop = drop_on(uniform_substrate(YOUNG, 90, 70))
    return Protocol(drop, tilts=[0, 10, 20, 30], tolerance=1.0).run()


@pytest.mark.parametrize("hysteresis", [False, True])
def test_without_gravity_any_tilt_keeps_the_flat_cap(hysteresis):
    sub = uniform_substrate(YOUNG, 100, 60) if hysteresis else uniform_substrate(YOUNG)
    proto = Protocol(drop_on(sub, gravity=0.0, azimuth=30.0), tilts=[0, 30, 60]).run()
    assert proto.sliding is None and proto.converged, proto.message
    a = cap_radius(1.0, YOUNG)
    for st in proto.states:
        assert st["line_angle_min_deg"] == pytest.approx(YOUNG, abs=0.1)
        assert st["line_angle_max_deg"] == pytest.approx(YOUNG, abs=0.1)
        assert st["width"] == pytest.approx(2 * a, rel=5e-3)
        assert st["length"] == pytest.approx(2 * a, rel=5e-3)
        assert abs(st["slope_position"]) < (1e-6 if hysteresis else 1e-2)  # a free line may drift: any place is an equilibrium
        assert st["volume_rel_error"] < 1e-9
    assert proto.jumps == []


def test_without_hysteresis_a_drop_slides_at_once():
    proto = Protocol(drop_on(uniform_substrate(YOUNG), gravity=1.0), tilts=[0, 5], tolerance=0.5).run()
    assert proto.sliding is not None, proto.message
    lo, hi = proto.sliding["bracket"]
    assert lo == 0.0 and hi <= 0.5
    assert all(t["sliding"] for t in proto.sliding["trials"][1:])


@pytest.mark.parametrize("tilt, gravity", [(10.0, 1.5), (2.0, 1.5), (25.0, 0.5)])
def test_a_pinned_circle_balances_gravity_along_the_slope(tilt, gravity):
    """A drop whose whole line is pinned (the circle it was placed on): Newton's law along the slope
    from its angles (measured 0.5% on 10 x 24, 0.02% on 20 x 48)."""
    from engine.droplet.plate_rotation import rotate_with_plate
    from engine.droplet.solvers import make_solver
    plane = PlaneTopography(0.0, 0.0)
    d = spherical_cap(volume=1.0, contact_angle=YOUNG, contact_line="pinned", gravity=gravity, **GRID)
    d = rotate_with_plate(d.with_physics(substrate=uniform_substrate(YOUNG).with_topography(plane)), plane,
                          plane.with_tilt(tilt))
    solver = make_solver(d).run()
    assert solver.converged, solver.message
    assert line_force(solver.state, tilt) == pytest.approx(gravity * math.sin(math.radians(tilt)), rel=1e-2)


def test_pinned_states_balance_gravity_along_the_slope(tilting_90_70):
    """Newton's law along the slope for every pinned state of the protocol (the line's angles carry
    the weight; measured 2%, not shrinking with the grid: the kinks where an advanced arc meets the
    pinned line)."""
    proto = tilting_90_70
    G, V = 1.5, 1.0
    assert len(proto.droplets) == len(proto.states) >= 4
    for st, state in zip(proto.states, proto.droplets):
        weight = G * V * math.sin(math.radians(st["tilt_deg"]))
        assert line_force(state, st["tilt_deg"]) == pytest.approx(weight, rel=0.03, abs=2e-3)


def test_each_state_records_the_share_of_its_weight_its_angles_carry(tilting_90_70):
    """The states' ``line_share`` is Newton's law along the slope as the engine measures it: the
    line's pull over G V sin(tilt), against the line force written here (1e-3)."""
    for st, state in zip(tilting_90_70.states, tilting_90_70.droplets):
        if st["tilt_deg"] > 0:
            weight = 1.5 * math.sin(math.radians(st["tilt_deg"]))
            assert st["line_share"] == pytest.approx(line_force(state, st["tilt_deg"]) / weight, abs=1e-3)


def test_the_critical_tilt_lies_below_furmidge_bound(tilting_90_70):
    """No line of width w holds more than w (cos theta_R - cos theta_A) (every angle at its limit):
    the reported bound is arcsin of that over G V (w the last pinned state's width, closed form here),
    and the critical tilt lies below it."""
    s = tilting_90_70.sliding
    w = s["state_before"]["width"]
    bound = math.degrees(math.asin(w * (math.cos(math.radians(70)) - math.cos(math.radians(90))) / 1.5))
    assert s["furmidge_bound_deg"] == pytest.approx(bound, rel=2e-3)
    assert s["bracket"][0] <= s["furmidge_bound_deg"]


def test_angles_rise_and_fall_within_the_limits_then_the_drop_slides(tilting_90_70):
    proto = tilting_90_70
    sweep = [st for st in proto.states if st["phase"] == "sweep"]
    down = np.array([st["downhill_angle_deg"] for st in sweep])
    up = np.array([st["uphill_angle_deg"] for st in sweep])
    assert np.all(np.diff(down) > -0.5) and np.all(np.diff(up) < 0.5)  # monotone (to the line's wiggle)
    assert down[-1] - down[0] > 4 and up[0] - up[-1] > 10
    assert np.all(down <= 90 + 3) and np.all(up >= 70 - 3)
    sliding = proto.sliding
    assert sliding is not None, proto.message
    lo, hi = sliding["bracket"]
    assert hi - lo <= 1.0 and lo <= sliding["critical_tilt_deg"] <= hi
    before = sliding["state_before"]
    assert before["tilt_deg"] == pytest.approx(lo)
    assert before["downhill_angle_deg"] == pytest.approx(90, abs=3)
    assert before["uphill_angle_deg"] == pytest.approx(70, abs=2)
    assert before["converged"]


def furmidge_k(proto, G, V, advancing, receding):
    alpha = proto.sliding["critical_tilt_deg"]
    w = proto.sliding["state_before"]["width"]
    return G * V * math.sin(math.radians(alpha)) / (w * (math.cos(math.radians(receding)) - math.cos(math.radians(advancing))))


def test_critical_tilt_follows_furmidge_with_a_published_shape_factor(tilting_90_70):
    k = furmidge_k(tilting_90_70, 1.5, 1.0, 90, 70)
    assert K_BAND[0] <= k <= K_BAND[1], k


def test_critical_tilt_agrees_on_24_and_32_columns_and_follows_furmidge():
    """V = 1, 90/70, G = 1.5 on 10 x 24 and 10 x 32 (tilts every 5 degrees, bracket 0.25): the
    critical tilts agree within 4% (measured 22.58 and 22.73; 21.95 on 10 x 48), and Furmidge's k
    lies between 24/pi^3 = 0.774 (the smallest published shape factor, ElSherbini & Jacobi) and 1
    (no line holds more than w (cos theta_R - cos theta_A): Newton's law along the slope). Only
    the columns are refined here: more rows crease the line earlier (docs/substrates.md)."""
    tilts = [0, 5, 10, 15, 20, 25, 30]
    critical = []
    for columns in (24, 32):
        d = spherical_cap(volume=1.0, contact_angle=YOUNG, contact_line="free", gravity=1.5, rows=10, columns=columns)
        d = d.with_physics(substrate=uniform_substrate(YOUNG, 90, 70).with_topography(PlaneTopography(0.0, 0.0)))
        proto = Protocol(d, tilts=tilts, tolerance=0.25).run()
        assert proto.sliding is not None, proto.message
        k = furmidge_k(proto, 1.5, 1.0, 90, 70)
        assert 24 / math.pi ** 3 <= k <= 1.0 + 1e-3, (columns, k)
        assert proto.sliding["bracket"][0] <= proto.sliding["furmidge_bound_deg"]
        critical.append(proto.sliding["critical_tilt_deg"])
    assert abs(critical[0] - critical[1]) <= 0.04 * np.mean(critical), critical


@pytest.mark.slow
def test_critical_tilt_rises_with_hysteresis_and_falls_with_size(tilting_90_70):
    """theta_A/theta_R 95/65 holds the drop to a steeper tilt than 90/70; a drop twice the volume slides earlier."""
    base = tilting_90_70.sliding["critical_tilt_deg"]
    more = Protocol(drop_on(uniform_substrate(YOUNG, 95, 65)), tilts=[0, 10, 20, 30, 40], tolerance=1.0).run()
    bigger = Protocol(drop_on(uniform_substrate(YOUNG, 90, 70), volume=2.0), tilts=[0, 10, 20, 30],
                      tolerance=1.0).run()
    assert more.sliding["critical_tilt_deg"] > base + 4
    assert bigger.sliding["critical_tilt_deg"] < base - 4
    for proto, V, A, R in ((more, 1.0, 95, 65), (bigger, 2.0, 90, 70)):
        k = furmidge_k(proto, 1.5, V, A, R)
        assert K_BAND[0] <= k <= K_BAND[1], k
