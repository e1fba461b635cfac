"""A drop on a wettable stripe: pinned on both edges over its middle, a channel there.

Stripe of width w = 0.6 at 20 deg in a 110-degree background (period 4), V = 0.15, started as
the 20-degree cap stretched 2.5 times along the stripe. The drop lengthens to an aspect of ~7
(length over w), resting on both edges over its middle (Gibbs: there its angle lies between the
two sides', 20 and 110 deg), with its ends free on the stripe.

Reference (Brinkmann & Lipowsky, J. Appl. Phys. 2002), written here: a channel pinned on both
edges of a stripe of width w is a circular arc through the edges; with edge angle theta its
cross-section area is (w^2 / 4)(theta - sin theta cos theta) / sin^2 theta and its curvature
2 sin(theta) / w. A drop of finite length is also curved along the stripe, so its pressure is
2 sin(theta) / w + kappa_along (kappa_along measured on the drop's crest). The test compares the
middle cross-section (the plane x = 0), with theta the edge angle measured there, against these.
The edge angle itself depends on the drop's length, which its ends set; on the polar grid it is
not converged in the grid (docs/substrates.md: 42.4, 39.6, 36.9 deg on 16, 24, 32).

``python tests/test_substrate_stripes.py 16 24 32`` prints the table of docs/substrates.md.
"""
import sys

import numpy as np
import pytest

from engine.droplet import spherical_cap
from engine.droplet.diagnostics import contact_angles
from engine.droplet.protocol import make_relaxation
from engine.substrate import substrate_from_dict

W, INSIDE, OUTSIDE, V, STRETCH = 0.6, 20.0, 110.0, 0.15, 2.5


def channel_area(theta: float) -> float:
    """Cross-section of the circular arc through the edges at angle theta (radians)."""
    return W * W / 4 * (theta - np.sin(theta) * np.cos(theta)) / np.sin(theta) ** 2


def relaxed(grid: int, max_steps: int = 600):
    sub = substrate_from_dict({"young_angle": OUTSIDE, "patches": [
        {"shape": "stripes", "width": W, "period": 4.0, "angle_deg": 0, "offset": 0, "young_angle": INSIDE}]})
    drop = spherical_cap(grid, volume=V, contact_angle=INSIDE, contact_line="free")
    pts = drop.points.copy()
    pts[..., 0] *= STRETCH
    pts[..., 1] /= STRETCH
    return make_relaxation(drop.with_points(pts).with_physics(substrate=sub), max_steps=max_steps).run()


def middle_cross_section(surface, nu=150, nv=1200):
    """(y, z) of the surface's section by the plane x = 0 (sign changes of x on a fine (u, v) grid)."""
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    U, Vv = np.meshgrid(np.linspace(u0, u1, nu), np.linspace(v0, v1, nv + 1)[:-1], indexing="ij")
    P = surface.evaluate(U.ravel(), Vv.ravel()).reshape(nu, nv, 3)
    Q = np.roll(P, -1, axis=1)
    i, j = np.nonzero((P[..., 0] > 0) != (Q[..., 0] > 0))
    t = (P[i, j, 0] / (P[i, j, 0] - Q[i, j, 0]))[:, None]
    S = P[i, j] * (1 - t) + Q[i, j] * t
    order = np.argsort(S[:, 1])
    return S[order, 1], S[order, 2]


def measure(solver) -> dict:
    """Shape of the relaxed drop, its middle cross-section and the channel references."""
    s = solver.state.surface
    (u0, u1), (v0, v1) = s.domain_u, s.domain_v
    v = np.linspace(v0, v1, 4001)[:-1]
    line = s.evaluate(np.full_like(v, u1), v)
    x, nxt = line[:, 0], np.roll(line[:, 0], -1)
    k = np.flatnonzero((x > 0) != (nxt > 0))  # the line crosses x = 0 on both edges
    vk = v[k] + (v[(k + 1) % len(v)] - v[k]) * x[k] / (x[k] - nxt[k])
    theta = np.radians(np.degrees(contact_angles(s, solver.state.layout, vk)).mean())
    y, z = middle_cross_section(s)
    R = W / (2 * np.sin(theta))
    arc = np.sqrt(np.maximum(R * R - y * y, 0.0)) - R * np.cos(theta)  # through the edges at theta
    # curvature along the stripe on the crest: a quadratic fit of the surface around (0, 0)
    U, Vv = np.meshgrid(np.linspace(u0, u1, 100), v[::8], indexing="ij")
    X, Y, Z = s.evaluate(U.ravel(), Vv.ravel()).T
    length = float(np.ptp(x))
    near = (np.abs(X) < 0.15 * length) & (np.abs(Y) < 0.15 * W)
    A = np.stack([np.ones(near.sum()), X[near], Y[near], X[near] ** 2, Y[near] ** 2, X[near] * Y[near]], axis=1)
    kappa_along = -2.0 * np.linalg.lstsq(A, Z[near], rcond=None)[0][3]
    d = solver.diagnostics
    middle = np.abs(x) < 0.25 * length
    return dict(steps=solver.steps, converged=solver.converged, volume_rel_error=d.volume_rel_error,
                length=length, width=float(np.ptp(line[:, 1])), aspect=length / W,
                edge_offset=float(np.abs(np.abs(line[middle, 1]) - W / 2).max()),
                middle_angles=np.degrees(contact_angles(s, solver.state.layout, v[middle])),
                theta=np.degrees(theta), height=float(z.max()),
                arc_deviation=float(np.abs(z - arc).max() / z.max()),
                area=float(np.trapz(z, y)), channel_area=channel_area(theta),
                pressure=d.young_laplace["pressure"], kappa_along=kappa_along,
                corrected_pressure=2 * np.sin(theta) / W + kappa_along, energy=d.energy,
                young_laplace_rms=d.young_laplace["rms"])


# tolerances from the measured numbers (docs/substrates.md); the 24 x 24 ones failed before a
# partly pinned line was resampled (arc 0.89 %, area 0.92 %, pressure 1.1 % off then)
@pytest.mark.parametrize("grid, arc_tol, area_tol, pressure_tol", [
    (16, 0.015, 0.01, 0.015),  # measured 0.86 %, 0.13 %, 0.87 %
    pytest.param(24, 0.006, 0.006, 0.006, marks=pytest.mark.slow)])  # measured 0.24 %, 0.22 %, 0.13 %
def test_drop_on_a_stripe_has_the_channel_cross_section_in_its_middle(grid, arc_tol, area_tol, pressure_tol):
    m = measure(relaxed(grid))
    assert m["converged"]
    assert abs(m["volume_rel_error"]) < 1e-9
    # resting on both edges over its middle half, elongated along the stripe
    assert m["aspect"] > 5 and m["width"] < 1.01 * W
    assert m["edge_offset"] < 6e-3 * W
    assert np.all((m["middle_angles"] > INSIDE) & (m["middle_angles"] < OUTSIDE))  # Gibbs on the edges
    assert m["theta"] < 60  # well below 90 deg: a stable channel
    # the middle cross-section is the circular arc through the edges at the measured edge angle,
    assert m["arc_deviation"] < arc_tol
    # its area is the channel's,
    assert abs(m["area"] / m["channel_area"] - 1) < area_tol
    # and the pressure the channel's plus the curvature along the stripe
    assert abs(m["pressure"] / m["corrected_pressure"] - 1) < pressure_tol


def test_a_drop_too_wide_for_its_stripe_meets_the_background_beside_it():
    """V = 1.4 on a stripe of width 0.6 at 40 deg in 110 deg (period 2), from the 90-degree cap on
    32 x 32. Too wide for the stripe, the drop's flanks pass onto the background and meet it at
    110 deg while its ends rest on the stripe at 40 deg. The flanks run close beside the edges: a
    crossing test by signs at 16 samples per knot span missed pairs of crossings a sliver apart,
    gave whole pieces of the line the stripe's angle, and the relaxation settled into that error
    (3e-3 of the energy too low) and stalled there. Against the areas of the base on and off the
    stripe, clipped from a fine polygon of the contact line (exact for a band)."""
    from test_substrate_energy import clipped_area, contact_polygon, shoelace
    from engine.droplet.energy import EnergyModel
    sub = substrate_from_dict({"young_angle": 110, "patches": [
        {"shape": "stripes", "width": 0.6, "period": 2.0, "young_angle": 40}]})
    drop = spherical_cap(32, volume=1.4, contact_angle=90.0, contact_line="free", young_angle=90.0)
    solver = make_relaxation(drop.with_physics(substrate=sub)).run()
    assert solver.converged, solver.message
    state, P = solver.state, solver.inner.P
    wetting = -EnergyModel(state).evaluate(P, state.physics, gradient=False).wetting_term
    polygon = contact_polygon(state, 40000)
    base = shoelace(polygon)
    band = clipped_area(polygon, -10.0, 10.0, -0.3, 0.3)
    assert np.ptp(polygon[:, 1]) > 0.6 + 0.2  # wider than the stripe
    ref = np.cos(np.radians(40)) * band + np.cos(np.radians(110)) * (base - band)
    assert wetting == pytest.approx(ref, abs=1e-7)
    angles = solver.diagnostics.contact_angle_deg
    assert abs(angles["max"] - 110) < 2.5 and abs(angles["min"] - 40) < 2.5


if __name__ == "__main__":
    print("| grid | steps | aspect | edge angle (deg) | arc deviation / h | area / channel area | kappa_along "
          "| pressure | 2 sin(theta)/w + kappa_along | Young-Laplace rms | energy |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for g in map(int, sys.argv[1:] or ["16", "24", "32"]):
        m = measure(relaxed(g, max_steps=1500))
        print(f"| {g} x {g} | {m['steps']}{'' if m['converged'] else ' (not converged)'} | {m['aspect']:.2f} "
              f"| {m['theta']:.2f} | {100 * m['arc_deviation']:.2f} % | {m['area'] / m['channel_area']:.4f} "
              f"| {m['kappa_along']:.4f} | {m['pressure']:.4f} | {m['corrected_pressure']:.4f} | {m['young_laplace_rms']:.3f} "
              f"| {m['energy']:.5f} |",
              flush=True)
