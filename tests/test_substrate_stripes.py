"""A drop on a wettable stripe: pinned on both edges in its middle, elongated along the stripe.

Stripe of width w = 0.6 at 40 deg in a 110-degree background, V = 0.2 (the free 40-degree cap of
that volume would have a base diameter 2 a = 1.39 > w, so the line must reach both edges). Gibbs:
where the line rests on an edge its angle lies between the two sides' (40 and 110 deg). The
channel closed form (circular-arc cross-section through the edges, pressure 2 sin(theta) / w) is
NOT asserted: this drop is too short for it (its pressure exceeds 2 / w, the largest a channel of
width w can have) and the polar grid does not resolve a longer one (docs/substrates.md).
"""
import numpy as np

from engine.droplet import spherical_cap
from engine.droplet.protocol import make_relaxation
from engine.substrate import substrate_from_dict
from reference_solutions import cap_of_volume_angle

W, INSIDE, OUTSIDE, V = 0.6, 40.0, 110.0, 0.2


def test_drop_on_a_stripe_rests_on_both_edges_and_elongates():
    sub = substrate_from_dict({"young_angle": OUTSIDE, "patches": [
        {"shape": "stripes", "width": W, "period": 4.0, "angle_deg": 0, "offset": 0, "young_angle": INSIDE}]})
    drop = spherical_cap(16, volume=V, contact_angle=INSIDE, contact_line="free").with_physics(substrate=sub)
    solver = make_relaxation(drop, max_steps=300).run()
    assert solver.converged, solver.message  # crept unconverged past 500 steps before edge dwelling
    s = solver.state.surface
    (u0, u1), (v0, v1) = s.domain_u, s.domain_v
    v = np.linspace(v0, v1, 801)[:-1]
    line = s.derivatives(np.full_like(v, u1), v, 0)[:, 0, 0]
    a, _, _ = cap_of_volume_angle(V, INSIDE)
    assert 2 * a > W
    length, width = np.ptp(line[:, 0]), np.ptp(line[:, 1])
    assert length > 3 * W and width < 1.02 * W  # along the stripe, not over its edges
    middle = np.abs(line[:, 0]) < 0.25 * length  # the middle half of the drop rests on the edges
    # within 0.6 % of w: the spline between the pinned control points is not quite straight
    assert np.all(np.abs(np.abs(line[middle, 1]) - W / 2) < 6e-3 * W)
    from engine.droplet.diagnostics import contact_angles
    theta = np.degrees(contact_angles(s, solver.state.layout, v[middle]))
    assert np.all((theta > INSIDE) & (theta < OUTSIDE))
