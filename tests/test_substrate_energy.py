"""The exact wetting integral across sharp edges, against references written here.

- two circles: the wetted area of a disk patch inside a nearly circular base is the lens area of
  two circles (closed form), up to the spline base's own deviation from a circle;
- a mixed pattern (every sharp shape, overlapping, in painting order) against a scan-line
  quadrature of the point queries over a fine polygon of the contact curve;
- the gradient against central differences of the energy (exact energy, exact gradient);
- a uniform substrate object gives exactly the numbers of the plain Young angle.
"""
import numpy as np
import pytest

from engine.droplet import bump_perturbation, spherical_cap
from engine.droplet.energy import EnergyModel
from engine.substrate import substrate_from_dict, uniform_substrate

MIXED = {"young_angle": 120, "patches": [
    {"shape": "disk", "center": [0.3, 0.1], "radius": 0.8, "young_angle": 60},
    {"shape": "ring", "center": [0.3, 0.1], "inner_radius": 0.8, "outer_radius": 0.95, "young_angle": 100},
    {"shape": "polygon", "vertices": [[-1, -0.2], [0.2, -0.9], [0.5, 0.4]], "young_angle": 30},
    {"shape": "stripes", "width": 0.2, "period": 0.7, "angle_deg": 30, "young_angle": 90},
    {"shape": "checkerboard", "period": 0.6, "young_angle": 75},
    {"shape": "pillars", "side": 0.12, "pitch": 0.3, "young_angle": 150}]}


def lens_area(r1, r2, d):
    """Area of the intersection of circles of radii r1, r2 whose centres are d apart."""
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        return np.pi * min(r1, r2) ** 2
    a1 = r1 * r1 * np.arccos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1))
    a2 = r2 * r2 * np.arccos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2))
    return a1 + a2 - 0.5 * np.sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2))


def contact_polygon(drop, count=6000):
    s = drop.surface
    v = np.linspace(*s.domain_v, count + 1)[:-1]
    return s.evaluate(np.full_like(v, s.domain_u[1]), v)[:, :2]


def scanline_integral(f, polygon, lines=1500, per_line=3000, turn=0.1):
    """integral of f over the polygon: midpoint rule in y, and along each line the polygon's
    chords (even-odd crossings) sampled by a midpoint rule in x. The lines run at ``turn``
    radians to the x axis, so that no pattern edge lies along one (a line on an edge is biased)."""
    c, s = np.cos(turn), np.sin(turn)
    polygon = polygon @ np.array([[c, -s], [s, c]])  # coordinates in the turned frame
    f_frame = f
    f = lambda x, y: f_frame(c * x - s * y, s * x + c * y)
    y0, y1 = polygon[:, 1].min(), polygon[:, 1].max()
    hy = (y1 - y0) / lines
    a, b = polygon, np.roll(polygon, -1, axis=0)
    total = 0.0
    for y in y0 + hy * (np.arange(lines) + 0.5):
        crosses = (a[:, 1] > y) != (b[:, 1] > y)
        xa, ya, xb, yb = a[crosses, 0], a[crosses, 1], b[crosses, 0], b[crosses, 1]
        xs = np.sort(xa + (y - ya) * (xb - xa) / (yb - ya))
        for lo, hi in zip(xs[::2], xs[1::2]):
            n = max(2, int(per_line * (hi - lo) / (polygon[:, 0].max() - polygon[:, 0].min())))
            x = lo + (hi - lo) * (np.arange(n) + 0.5) / n
            total += np.sum(f(x, np.full_like(x, y))) * (hi - lo) / n * hy
    return total


def test_disk_patch_against_the_lens_of_two_circles():
    drop = spherical_cap(32, base_radius=1.0, contact_angle=70.0, contact_line="free")
    theta_in, theta_out = 40.0, 110.0
    for center, radius in (((0.4, 0.3), 0.7), ((0.0, 0.0), 0.5), ((1.5, 0.0), 0.8), ((5.0, 0.0), 1.0)):
        s = substrate_from_dict({"young_angle": theta_out, "patches": [
            {"shape": "disk", "center": list(center), "radius": radius, "young_angle": theta_in}]})
        ev = EnergyModel(drop).evaluate(drop.control_points, drop.physics.with_(substrate=s), gradient=False)
        lens = lens_area(1.0, radius, np.hypot(*center))
        ref = np.cos(np.radians(theta_in)) * lens + np.cos(np.radians(theta_out)) * (ev.base_area - lens)
        # the 32 x 32 spline base is a circle to ~3e-6 in radius: that, not the integral, sets the tolerance
        assert -ev.wetting_term == pytest.approx(ref, abs=1e-5), (center, radius)


def test_mixed_pattern_against_scan_lines():
    s = substrate_from_dict(MIXED)
    drop = bump_perturbation(spherical_cap(16, volume=1.0, base_radius=1.0, contact_line="free"), 0.1, 0.4)
    P = drop.control_points
    ev = EnergyModel(drop).evaluate(P, drop.physics.with_(substrate=s), gradient=False)
    ref = scanline_integral(lambda x, y: np.cos(np.radians(s.young_angle(x, y))), contact_polygon(drop), 1000, 2000)
    assert -ev.wetting_term == pytest.approx(ref, abs=1e-4)  # the scan lines' own error: ~1e-5
    assert np.cos(np.radians(120)) * ev.base_area != pytest.approx(ref, abs=3e-2)  # the pattern matters


@pytest.mark.parametrize("pattern", [MIXED, {"young_angle": 110, "patches": [
    {"shape": "polygon", "vertices": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], "young_angle": 20}]}])
def test_gradient_matches_central_differences(pattern):
    s = substrate_from_dict(pattern)
    drop = bump_perturbation(spherical_cap(12, volume=1.0, base_radius=0.8, contact_line="free"), 0.1, 0.4)
    physics = drop.physics.with_(substrate=s)
    model = EnergyModel(drop)
    P = drop.control_points
    ev = model.evaluate(P, physics)
    rng = np.random.default_rng(5)
    for _ in range(3):
        D = rng.standard_normal(P.shape)
        D[..., 2] = 0.0
        D[:-1] = 0.0  # the contact row: where the pattern acts
        h = 1e-6
        e = lambda Q: model.evaluate(Q, physics, gradient=False).energy
        fd = (e(P + h * D) - e(P - h * D)) / (2 * h)
        assert np.sum(ev.grad_energy * D) == pytest.approx(fd, rel=1e-6, abs=1e-8)


def test_uniform_substrate_equals_the_young_angle():
    drop = bump_perturbation(spherical_cap(12, volume=1.0, contact_line="free", young_angle=70.0), 0.1, 0.4)
    model = EnergyModel(drop)
    P = drop.control_points
    a = model.evaluate(P, drop.physics)
    b = model.evaluate(P, drop.physics.with_(substrate=uniform_substrate(70.0)))
    assert a.energy == b.energy
    assert np.array_equal(a.grad_energy, b.grad_energy)


def shoelace(polygon):
    """Signed area of a closed polygon (N, 2), positive anticlockwise."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def clipped_by_half_planes(polygon, planes):
    """Area of a polygon (N, 2) inside the convex region n . x <= c of every (n, c) in ``planes``
    (Sutherland-Hodgman), by the shoelace formula."""
    pts = polygon
    for n, c in planes:
        if len(pts) < 3:
            return 0.0
        q = np.roll(pts, -1, axis=0)
        a, b = c - pts @ n, c - q @ n
        out = []
        for p0, p1, s0, s1 in zip(pts, q, a, b):
            if s0 >= 0:
                out.append(p0)
            if (s0 >= 0) != (s1 >= 0):
                out.append(p0 + (p1 - p0) * (s0 / (s0 - s1)))
        pts = np.array(out)
    return shoelace(pts) if len(pts) >= 3 else 0.0


def clipped_area(polygon, x0, x1, y0, y1):
    """Area of a polygon (N, 2) inside the rectangle [x0, x1] x [y0, y1]."""
    planes = [(np.array([-1.0, 0.0]), -x0), (np.array([1.0, 0.0]), x1),
              (np.array([0.0, -1.0]), -y0), (np.array([0.0, 1.0]), y1)]
    return clipped_by_half_planes(polygon, planes)


def test_coincident_edges_count_once():
    """Patches that share boundary pieces: A and B share part of the line x = -0.2, B's right edge
    lies on the left edge of a vertical stripe (x in [0.1, 0.5]) and D's left edge on its right
    edge. The regions are disjoint, so the exact integral is the sum of each region's cosine times
    its area inside the contact polygon (clipped exactly)."""
    rects = [((-0.7, -0.2, -0.5, 0.5), 20.0), ((-0.2, 0.1, -0.4, 0.3), 60.0),
             ((0.1, 0.5, -3.0, 3.0), 40.0), ((0.5, 0.9, -0.3, 0.4), 70.0)]
    square = lambda x0, x1, y0, y1: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    sub = substrate_from_dict({"young_angle": 110, "patches": [
        {"shape": "polygon", "vertices": square(*rects[0][0]), "young_angle": 20},
        {"shape": "polygon", "vertices": square(*rects[1][0]), "young_angle": 60},
        {"shape": "stripes", "width": 0.4, "period": 10.0, "angle_deg": 90, "offset": -0.3, "young_angle": 40},
        {"shape": "polygon", "vertices": square(*rects[3][0]), "young_angle": 70}]})
    drop = bump_perturbation(spherical_cap(24, volume=1.0, base_radius=1.0, contact_line="free"), 0.1, 0.4)
    ev = EnergyModel(drop).evaluate(drop.control_points, drop.physics.with_(substrate=sub), gradient=False)
    polygon = contact_polygon(drop, 20000)
    total = shoelace(polygon)
    ref, rest = 0.0, total
    for box, angle in rects:
        area = clipped_area(polygon, *box)
        assert area > 0.05  # every region lies under the base
        ref += np.cos(np.radians(angle)) * area
        rest -= area
    ref += np.cos(np.radians(110.0)) * rest
    # the polygon of 20000 sides misses ~1e-8 of the area; a shared piece counted twice adds
    # (cos_left - cos_right) x times its length, ~0.1 here
    assert -ev.wetting_term == pytest.approx(ref, abs=1e-6)


def test_even_odd_test_against_the_curve_it_samples():
    """point_in_closed_curve against the closed form of a star r(phi) = 1 + 0.3 sin(3 phi) sampled
    by 512 points, for points off the boundary by more than the sampling's chord error, and
    against a square whose vertices' heights the query points share (sides at a point's height)."""
    from engine.substrate.clipping import point_in_closed_curve
    phi = np.linspace(0.0, 2 * np.pi, 512, endpoint=False)
    r = 1 + 0.3 * np.sin(3 * phi)
    star = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    Q = np.random.default_rng(3).uniform(-1.4, 1.4, (400, 2))
    rho, angle = np.hypot(Q[:, 0], Q[:, 1]), np.arctan2(Q[:, 1], Q[:, 0])
    edge = 1 + 0.3 * np.sin(3 * angle)
    clear = np.abs(rho - edge) > 1e-3
    assert clear.sum() > 350
    assert np.array_equal(point_in_closed_curve(Q, star)[clear], (rho < edge)[clear])
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    Q = np.array([[0.5, 0.0], [0.5, 0.5], [1.5, 0.5], [-0.5, 1.0], [0.5, 1.0], [0.5, -0.1]])
    assert point_in_closed_curve(Q, square).tolist() == [True, True, False, False, False, False]
    assert point_in_closed_curve(np.zeros((0, 2)), square).shape == (0,)


def test_an_edge_grazing_the_line_is_cut_at_both_crossings():
    """A straight edge that cuts a sliver 1e-6 deep off the base: its two crossings lie 1.4e-3 of
    the circumference apart, between two of the 16 samples per knot span a sign test would take,
    in a knot span that a wedge's radial edge also cuts, so that the curve piece beyond the wedge's
    crossing has its midpoint inside the sliver. Read there, the sliver's angle would stand for the
    whole piece. Against the areas of the base clipped by each region (exact for convex regions)."""
    from engine.nurbs.quadrature import span_breaks
    drop = spherical_cap(32, base_radius=1.0, contact_angle=70.0, contact_line="free")
    surface = drop.surface
    breaks = span_breaks(drop.lofter.knots_v, drop.degree)
    h = breaks[6] - breaks[5]
    on_line = lambda v: surface.evaluate(np.array([surface.domain_u[1]]), np.array([v]))[0, :2]
    cut, graze = on_line(breaks[5] + 0.2 * h), on_line(breaks[5] + 0.6 * h)  # the sliver at 0.6 of the span
    tangent = on_line(breaks[5] + 0.6 * h + 1e-7) - on_line(breaks[5] + 0.6 * h - 1e-7)
    n = np.array([tangent[1], -tangent[0]]) / np.hypot(*tangent)  # outward normal at the sliver
    depth = 1e-6
    level = n @ graze - depth
    t = np.array([-n[1], n[0]])
    rect = [level * n + 2 * t, level * n - 2 * t, (level + 2) * n - 2 * t, (level + 2) * n + 2 * t]  # ccw
    a0 = np.arctan2(cut[1], cut[0])
    wedge = [[0.0, 0.0], [3 * np.cos(a0 - 1.0), 3 * np.sin(a0 - 1.0)], [3 * np.cos(a0), 3 * np.sin(a0)]]
    theta_out, theta_wedge, theta_rect = 110.0, 60.0, 30.0
    sub = substrate_from_dict({"young_angle": theta_out, "patches": [
        {"shape": "polygon", "vertices": wedge, "young_angle": theta_wedge},
        {"shape": "polygon", "vertices": [list(p) for p in rect], "young_angle": theta_rect}]})
    ev = EnergyModel(drop).evaluate(drop.control_points, drop.physics.with_(substrate=sub), gradient=False)
    polygon = contact_polygon(drop, 40000)
    total = shoelace(polygon)
    sides = lambda pts: [(np.array([q[1] - p[1], p[0] - q[0]]), np.array([q[1] - p[1], p[0] - q[0]]) @ p)
                         for p, q in zip(pts, pts[1:] + pts[:1])]  # ccw vertices: inside on the left
    in_wedge = clipped_by_half_planes(polygon, sides([np.array(p) for p in wedge]))
    in_rect = clipped_by_half_planes(polygon, sides(rect))
    assert in_wedge > 0.3 and 0.0 < in_rect < 1e-8  # a sliver: (4 / 3) of its chord times its depth
    cos = lambda deg: np.cos(np.radians(deg))
    ref = cos(theta_out) * total + (cos(theta_wedge) - cos(theta_out)) * in_wedge
    ref += (cos(theta_rect) - cos(theta_out)) * in_rect
    # a missed pair of crossings gives the piece from the wedge's edge onwards 30 deg: ~0.05 off
    assert -ev.wetting_term == pytest.approx(ref, abs=1e-7)


def test_an_edge_is_inside_between_its_entering_and_leaving_crossings():
    """Sides of edge pieces from the crossings' directions: inside after an entering crossing,
    outside before it; two crossings at one position (a tangency, their order rounding's) cancel,
    and crossings that do not alternate leave the edge to the point test (0)."""
    from engine.substrate.clipping import _sides
    rows = np.zeros(4, int)
    ends = np.array([0.0, 0.3, 0.7, 1.0])
    assert _sides(rows, ends, np.array([0.0, 1.0, -1.0, 0.0]), cyclic=False).tolist() == [-1, 1, -1, -1]
    assert _sides(rows, ends, np.array([0.0, -1.0, 1.0, 0.0]), cyclic=False).tolist() == [1, -1, 1, 1]
    tangency = np.array([0.0, 0.5, 0.5, 1.0])
    assert _sides(rows, tangency, np.array([0.0, -1.0, 1.0, 0.0]), cyclic=False).tolist() == [0, 0, 0, 0]
    assert _sides(rows, ends, np.array([0.0, 1.0, 1.0, 0.0]), cyclic=False).tolist() == [0, 0, 0, 0]
    circle = np.array([0.5, 2.0, 4.0, 5.0])  # a circle's cuts: before the first, the side the last left
    sides = _sides(rows, circle, np.array([1.0, 0.0, -1.0, 0.0]), cyclic=True)
    assert sides.tolist() == [1, 1, -1, -1]
    two = np.array([0, 0, 1, 1])  # runs of two boundaries are kept apart
    sides = _sides(two, np.array([0.0, 0.4, 0.0, 1.0]), np.array([0.0, -1.0, 0.0, 0.0]), cyclic=False)
    assert sides.tolist() == [1, -1, 0, 0]
