"""Equilibria on patterned substrates and with hysteresis, against spherical caps and the Gibbs rule.

References are written here (reference note on substrates): without gravity every state is a
spherical cap, so

- a disk patch of radius 1 at theta_in in a theta_out background, drop centred on it: for
  V < g(theta_in) a free theta_in cap inside the patch; for g(theta_in) < V < g(theta_out) the
  line rests on the edge with V = g(theta) (Gibbs: any angle between the two); above, a free
  theta_out cap outside. g(theta) = pi (1 - cos)^2 (2 + cos) / (3 sin^3) (base radius 1);
- a hysteresis cycle on a uniform substrate: pinned while theta_R <= theta <= theta_A, else the
  free cap at theta_A (advancing) or theta_R (receding), the line's radius carried from state to state.
Energies: A_lv = 2 pi R h of the cap, minus the cosines times the wetted areas of each region.
"""
import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.protocol import make_relaxation, run_protocol
from engine.substrate import substrate_from_dict, uniform_substrate
from reference_solutions import cap_angle_deg, cap_height, cap_of_volume_angle

ANGLE, RADIUS, CENTRE, ENERGY, VOLUME = 0.5, 5e-3, 1e-2, 2e-3, 1e-9


def g(theta_deg):
    c, s = np.cos(np.radians(theta_deg)), np.sin(np.radians(theta_deg))
    return np.pi * (1 - c) ** 2 * (2 + c) / (3 * s ** 3)


def disk_reference(V, theta_in, theta_out):
    """(base radius, contact angle, energy) of the centred drop on the unit disk patch."""
    ci, co = np.cos(np.radians(theta_in)), np.cos(np.radians(theta_out))
    if V <= g(theta_in):
        a, h, R = cap_of_volume_angle(V, theta_in)
        return a, theta_in, 2 * np.pi * R * h - ci * np.pi * a * a
    if V >= g(theta_out):
        a, h, R = cap_of_volume_angle(V, theta_out)
        return a, theta_out, 2 * np.pi * R * h - ci * np.pi - co * np.pi * (a * a - 1)
    h = cap_height(1.0, V)
    return 1.0, cap_angle_deg(1.0, h), np.pi * (1 + h * h) - ci * np.pi


def disk(theta_in, theta_out, center=(0.0, 0.0)):
    return substrate_from_dict({"young_angle": theta_out, "patches": [
        {"shape": "disk", "center": list(center), "radius": 1.0, "young_angle": theta_in}]})


def relax_on(substrate, V, start_angle, grid=16, shift=(0.0, 0.0)):
    drop = spherical_cap(grid, volume=V, contact_angle=start_angle, contact_line="free")
    if shift != (0.0, 0.0):
        pts = drop.points.copy()
        pts[..., 0] += shift[0]
        pts[..., 1] += shift[1]
        drop = drop.with_points(pts)
    solver = make_relaxation(drop.with_physics(substrate=substrate)).run()
    assert solver.converged, solver.message
    return solver


@pytest.mark.parametrize("theta_in, theta_out, V", [
    (60, 120, 0.5), (60, 120, 3.0), (60, 120, 8.0), (40, 100, 0.2), (40, 100, 1.5)])
def test_disk_patch_regimes(theta_in, theta_out, V):
    a, theta, E = disk_reference(V, theta_in, theta_out)
    d = relax_on(disk(theta_in, theta_out), V, 90.0).diagnostics
    assert abs(d.volume_rel_error) < VOLUME
    assert d.base_radius["mean"] == pytest.approx(a, rel=RADIUS)
    assert d.contact_angle_deg["mean"] == pytest.approx(theta, abs=ANGLE)
    assert d.energy == pytest.approx(E, rel=ENERGY)
    assert np.hypot(*d.base_center) < CENTRE


def test_regimes_are_distinct():
    """The three disk references differ (so the test above can tell them apart)."""
    r = [disk_reference(V, 60, 120) for V in (0.5, 3.0, 8.0)]
    assert r[0][0] < 0.9 and r[1][0] == 1.0 and r[2][0] > 1.1
    assert r[1][1] not in (60, 120)


@pytest.mark.slow
def test_drop_started_half_off_the_patch_ends_centred():
    """Start centred at (0.8, 0.3) on a patch at the origin: the energy pulls it onto the patch."""
    d = relax_on(disk(60, 120), 3.0, 90.0, shift=(0.8, 0.3)).diagnostics
    a, theta, E = disk_reference(3.0, 60, 120)
    assert np.hypot(*d.base_center) < CENTRE
    assert d.contact_angle_deg["mean"] == pytest.approx(theta, abs=ANGLE)
    assert d.energy == pytest.approx(E, rel=ENERGY)


def test_drop_sliding_onto_the_patch_stops_touching_its_edge():
    """V = 0.5 < g(60): the free 60-degree cap (base radius a = 0.79168) fits inside the unit
    patch, and every position of it inside has the same energy (a neutral family). Started as the
    120-degree cap at (0.6, 0), its line first lies over the background on the right; the energy
    drives the drop left until the whole line is on the patch, where the drive vanishes: it stops
    with its line touching the edge from inside, centre at (1 - a, 0). This used to stall with a
    stretch of the line pinned on the edge beside the touching point (20 x 20: 500 steps,
    unconverged, angles 31-130 deg)."""
    sub = disk(60, 120)
    a, _, E = disk_reference(0.5, 60, 120)
    solver = relax_on(sub, 0.5, 120.0, grid=20, shift=(0.6, 0.0))
    d = solver.diagnostics
    assert abs(d.volume_rel_error) < VOLUME
    for key in ("mean", "min", "max"):
        assert d.contact_angle_deg[key] == pytest.approx(60.0, abs=ANGLE), key
        assert d.base_radius[key] == pytest.approx(a, rel=RADIUS), key
    assert d.energy == pytest.approx(E, rel=ENERGY)
    assert np.hypot(d.base_center[0] - (1 - a), d.base_center[1]) < CENTRE
    s = solver.state.surface
    v = np.linspace(*s.domain_v, 400)
    line = s.evaluate(np.full_like(v, s.domain_u[1]), v)
    assert np.hypot(line[:, 0], line[:, 1]).max() < 1 + 1e-3  # wholly on the patch


def hysteresis_reference(a0, volumes, advancing, receding):
    """States (a, theta) of a quasi-static cycle on a uniform substrate, from base radius a0."""
    a, out = a0, []
    for V in volumes:
        theta = cap_angle_deg(a, cap_height(a, V))
        if theta > advancing:
            theta, a = advancing, cap_of_volume_angle(V, advancing)[0]
        elif theta < receding:
            theta, a = receding, cap_of_volume_angle(V, receding)[0]
        out.append((a, theta))
    return out


def test_hysteresis_cycle_on_a_uniform_substrate():
    """theta_A = 100, theta_R = 50, start: the cap of base radius 1 at 75 deg; inflate, deflate."""
    start = spherical_cap(16, base_radius=1.0, contact_angle=75.0, contact_line="free")
    V0 = start.physics.volume
    volumes = V0 * np.array([1.0, 2.0, 3.0, 4.0, 2.5, 1.5, 0.7, 0.4])
    proto = run_protocol(start.with_physics(substrate=uniform_substrate(75, 100, 50)), volumes)
    assert proto.converged, proto.message
    ref = hysteresis_reference(1.0, volumes, 100.0, 50.0)
    regimes = set()
    for st, (a, theta), V in zip(proto.states, ref, volumes):
        assert abs(st["volume"] - V) < VOLUME * V
        assert st["base_radius"]["mean"] == pytest.approx(a, rel=RADIUS)
        assert st["contact_angle_deg"]["mean"] == pytest.approx(theta, abs=ANGLE)
        h = cap_height(a, V)
        assert st["apex_height"] == pytest.approx(h, rel=RADIUS)
        regimes.add("A" if theta == 100 else "R" if theta == 50 else "pinned")
    assert regimes == {"A", "R", "pinned"}  # every branch of the loop was visited
    assert proto.jumps == []  # steps small enough to follow the line continuously


def test_without_hysteresis_keys_results_equal_the_free_line():
    plain = spherical_cap(16, volume=1.0, contact_angle=90.0, contact_line="free", young_angle=70.0)
    a = make_relaxation(plain).run()
    b = make_relaxation(plain.with_physics(substrate=uniform_substrate(70.0))).run()
    assert type(a) is type(b)
    assert a.diagnostics.energy == b.diagnostics.energy
    assert np.array_equal(a.state.points, b.state.points)


def ring_reference(V, branch):
    """(base radius, angle, energy) on a 120-degree ring (1 < r < 1.5) in a 60-degree background:
    ``pinned`` on the inner edge, ``ring`` (a free 120 cap inside the ring), ``outside`` (a free
    60 cap beyond it)."""
    c60, c120 = 0.5, -0.5
    if branch == "pinned":
        h = cap_height(1.0, V)
        return 1.0, cap_angle_deg(1.0, h), np.pi * (1 + h * h) - c60 * np.pi
    theta = 120.0 if branch == "ring" else 60.0
    a, h, R = cap_of_volume_angle(V, theta)
    wet = c60 * np.pi + c120 * np.pi * (min(a, 1.5) ** 2 - 1) + (c60 * np.pi * (a * a - 2.25) if a > 1.5 else 0.0)
    return a, theta, 2 * np.pi * R * h - wet


@pytest.mark.slow
def test_ring_followed_up_and_down_in_volume():
    """Inflating: pinned on the inner edge until 120 deg, then a 120-degree cap on the ring; past
    the outer edge (whose inside is less wettable: no rest) the line jumps out to the 60-degree
    cap. Deflating: the 60-degree cap until it would end on the ring, then a jump back to the
    inner edge. At V = 8 the two branches coexist; the deflated one is lower."""
    s = substrate_from_dict({"young_angle": 60, "patches": [
        {"shape": "ring", "center": [0, 0], "inner_radius": 1.0, "outer_radius": 1.5, "young_angle": 120}]})
    start = spherical_cap(16, volume=2.0, contact_angle=90.0, contact_line="free").with_physics(substrate=s)
    volumes = [2.0, 4.0, 6.0, 8.0, 20.0, 8.0, 3.0]
    branches = ["pinned", "pinned", "ring", "ring", "outside", "outside", "pinned"]
    proto = run_protocol(start, volumes)
    assert proto.converged, proto.message
    for st, V, b in zip(proto.states, volumes, branches):
        a, theta, E = ring_reference(V, b)
        assert abs(st["volume_rel_error"]) < VOLUME
        assert st["base_radius"]["mean"] == pytest.approx(a, rel=RADIUS), (V, b)
        assert st["contact_angle_deg"]["mean"] == pytest.approx(theta, abs=ANGLE), (V, b)
        assert st["energy"] == pytest.approx(E, rel=ENERGY), (V, b)
    up, down = proto.states[3]["energy"], proto.states[5]["energy"]
    assert down < up
    assert [j["volume"] for j in proto.jumps] == [20.0, 3.0]


@pytest.mark.parametrize("V", [0.005, 0.01])
def test_square_patch_at_small_volume_against_linear_theory(V):
    """A drop on a strongly wettable unit square patch at small volume rests on the square's
    edges (Gibbs) and is a small perturbation of the flat square: z solves Laplace's equation
    nabla^2 z = -p with z = 0 on the edges, so V = p J with J = 0.035144 the torsion integral of
    the unit square, and A_lv - 1 = V^2 / (2 J) = 14.227 V^2; the angle at mid-edge is
    |dz/dn| = 9.593 V (radians) and zero at the corners. Here on the square grid, whose boundary
    is the patch outline (corners included: the polar grid's smooth line cannot have them)."""
    from engine.droplet import make_solver, quartic_dome
    from engine.droplet.diagnostics import contact_angles
    solver = make_solver(quartic_dome(16, half_width=0.5, volume=V)).run()
    assert solver.converged, solver.message
    d = solver.diagnostics
    assert abs(d.volume_rel_error) < VOLUME
    assert (d.area_lv - 1.0) / V ** 2 == pytest.approx(14.227, rel=2e-3)
    surface = solver.state.surface
    (u0, u1), (v0, _) = surface.domain_u, surface.domain_v
    mid_edge = contact_angles(surface, "square", (np.array([0.5 * (u0 + u1)]), np.array([v0])))[0]
    assert mid_edge / V == pytest.approx(9.593, rel=2e-3)
    assert d.contact_angle_deg["min"] < 0.1 * d.contact_angle_deg["max"]  # near the corners


def test_hysteresis_on_a_disk_patch():
    """A 60-degree disk (theta_A 70, theta_R 50) in a 120-degree background (130, 110): from the
    free 60-degree cap at V = 0.5, inflating advances at 70 inside the patch, then rests on the edge
    (any angle in [theta_R inside, theta_A outside] = [50, 130]: here up to 125.9 deg at V = 7);
    deflating keeps the edge until the angle falls below 50, then recedes at 50 inside."""
    s = substrate_from_dict({"young_angle": 120, "advancing_angle": 130, "receding_angle": 110, "patches": [
        {"shape": "disk", "center": [0, 0], "radius": 1, "young_angle": 60, "advancing_angle": 70,
         "receding_angle": 50}]})
    start = spherical_cap(16, volume=0.5, contact_angle=60.0, contact_line="free").with_physics(substrate=s)
    volumes = [0.5, 1.0, 3.0, 7.0, 3.0, 0.5]
    proto = run_protocol(start, volumes)
    assert proto.converged, proto.message
    refs = [cap_of_volume_angle(0.5, 60.0)[0], cap_of_volume_angle(1.0, 70.0)[0], 1.0, 1.0, 1.0,
            cap_of_volume_angle(0.5, 50.0)[0]]
    for st, V, a in zip(proto.states, volumes, refs):
        theta = cap_angle_deg(a, cap_height(a, V))
        assert st["base_radius"]["mean"] == pytest.approx(a, rel=RADIUS), V
        assert st["contact_angle_deg"]["mean"] == pytest.approx(theta, abs=ANGLE), V
    assert [round(st["contact_angle_deg"]["mean"]) for st in proto.states[1:4]] == [70, 103, 126]


def test_a_solver_reusing_anothers_caches_steps_as_a_fresh_one():
    """``caches_from`` (a hysteresis relaxation's next active set on the same lofting) hands over the
    energy model and metric assembler; the steps must be those of a solver that built its own: the
    same energies to rounding, on a disk's edge with part of the line pinned (the sharp wetting
    integral and its edge cache in use). Another lofting builds its own model."""
    from engine.droplet.solvers.equilibrium import EquilibriumSolver
    sub = substrate_from_dict({"young_angle": 120, "patches": [
        {"shape": "disk", "center": [0, 0], "radius": 1, "young_angle": 60}]})
    drop = spherical_cap(16, volume=3.0, contact_angle=100.0, contact_line="free").with_physics(substrate=sub)
    pinned = np.zeros(16, dtype=bool)
    pinned[::4] = True
    donor = EquilibriumSolver(drop.with_physics(wetting_kind="advancing"), memory=40)
    for _ in range(6):  # the donor's caches see other shapes first
        donor.step()
    fresh = EquilibriumSolver(drop, memory=40, pinned_points=pinned)
    reused = EquilibriumSolver(drop, memory=40, pinned_points=pinned, caches_from=donor)
    assert reused.model is donor.model and fresh.model is not donor.model
    for _ in range(8):
        a, b = fresh.step(), reused.step()
        assert b.energy == pytest.approx(a.energy, rel=1e-13, abs=0)
    other = EquilibriumSolver(drop.reparameterized(), caches_from=donor)
    assert other.model is not donor.model
