"""The droplet model: starting shapes, perturbations, diagnostics, meshes and saved state."""
import json

import numpy as np
import pytest

from engine.droplet import (bump_perturbation, control_grid, diagnose, droplet_from_json, droplet_to_json,
                            move_points, move_selected, points_from_control_grid, quartic_dome,
                            random_perturbation, resample, spherical_cap, surface_from_dict, surface_to_dict,
                            tessellate, Tessellator)
from reference_solutions import cap_of_volume_angle


@pytest.mark.parametrize("angle", [30.0, 90.0, 140.0])
def test_spherical_cap_diagnostics_match_the_closed_form(angle):
    a, h, R = cap_of_volume_angle(1.0, angle)
    d = diagnose(spherical_cap(48, volume=1.0, contact_angle=angle))
    assert abs(d.volume - 1.0) < 1e-5  # interpolation error of the lofted cap
    assert abs(d.apex_height - h) < 1e-6 * h
    assert abs(d.base_radius["mean"] - a) < 1e-6 * a
    assert abs(d.contact_angle_deg["mean"] - angle) < 1e-2
    assert abs(d.mean_curvature["mean"] - 1 / R) < 1e-3 / R
    assert abs(d.area_lv - 2 * np.pi * R * h) < 1e-4 * R * h
    assert abs(d.area_sl / (np.pi * a * a) - 1) < 2e-6  # the 48-point periodic spline circle


def test_caps_above_ninety_degrees_overhang_their_base():
    drop = spherical_cap(32, volume=1.0, contact_angle=150.0)
    radius = np.hypot(drop.points[..., 0], drop.points[..., 1])
    assert radius.max() > radius[-1].max() * 1.5


def test_diagnostic_volume_equals_the_surface_volume():
    """Two separate quadratures of the same integral (the energy model's and NurbsSurface's)."""
    drop = bump_perturbation(spherical_cap(20), 0.1, 0.3)
    assert abs(diagnose(drop).volume - drop.surface.volume()) < 1e-13


def test_perturbations_keep_the_contact_line_on_the_substrate():
    pinned = spherical_cap(20)
    for moved in (random_perturbation(pinned, 0.05, seed=3), bump_perturbation(pinned, 0.1, 0.5),
                  move_points(pinned, np.full(pinned.shape, 0.02))):
        mask = pinned.contact_mask
        assert np.array_equal(moved.points[mask], pinned.points[mask])  # pinned: not moved at all
        assert not np.allclose(moved.points, pinned.points)
    free = spherical_cap(20, contact_line="free")
    moved = move_points(free, np.full(free.shape, 0.02))
    line = moved.points[free.contact_mask]
    assert np.all(line[:, 2] == 0.0)
    assert np.allclose(np.hypot(line[:, 0], line[:, 1]), 1.02)  # outward in the substrate plane


def test_perturbation_moves_along_the_normal_and_relofts_through_the_points():
    drop = spherical_cap(20)
    moved = move_selected(drop, [(10, 3)], 0.05)
    delta = moved.points - drop.points
    assert np.count_nonzero(np.linalg.norm(delta, axis=-1)) == 1
    p = drop.points[10, 3]
    assert np.allclose(delta[10, 3], 0.05 * p / np.linalg.norm(p), atol=1e-5)  # the sphere's normal
    u, v = moved.params
    assert np.allclose(moved.surface.evaluate(u[:, None], v[None, :]), moved.points, atol=1e-12)


def test_random_perturbation_count_and_seed():
    drop = spherical_cap(16)
    a = random_perturbation(drop, 0.03, count=5, seed=7)
    b = random_perturbation(drop, 0.03, count=5, seed=7)
    assert np.array_equal(a.points, b.points)
    assert np.count_nonzero(np.linalg.norm(a.points - drop.points, axis=-1)) == 5


def test_tessellation_lies_on_the_surface_and_shows_its_curvature():
    drop = spherical_cap(16)
    mesh = tessellate(drop, 3)
    assert np.abs(np.linalg.norm(mesh.vertices, axis=1) - 1).max() < 1e-4
    assert np.abs(mesh.mean - 1).max() < 1e-2 and np.abs(mesh.gaussian - 1).max() < 2e-2
    v, q = mesh.vertices, mesh.quads
    face_normal = np.cross(v[q[:, 1]] - v[q[:, 0]], v[q[:, 3]] - v[q[:, 0]])
    assert np.all(np.einsum("ij,ij->i", face_normal, mesh.normals[q[:, 0]]) > 0)  # faces point outward
    assert mesh.vertices.shape[0] == 1 + 15 * 3 * 16 * 3


@pytest.mark.parametrize("drop", [bump_perturbation(spherical_cap(24), 0.05, 0.3),
                                  bump_perturbation(quartic_dome(12), 0.05, 0.3),
                                  spherical_cap(10, degree=5)], ids=["polar", "square", "polar-degree-5"])
def test_tessellator_agrees_with_the_surface_evaluation(drop):
    """The Tessellator (cached bases, the net relative to the apex, one apex vertex) against
    NurbsSurface.geometry_grid at the same parameters: to rounding at every vertex but the apex
    (measured: 6e-16 points, 1.1e-14 normals, 1.2e-12 of the largest |H| and |K|); the apex, where the
    two estimate the limit from different sets of directions, to 1e-8 (normal) and 1e-5 (curvature)."""
    tess = Tessellator(drop, 2)
    mesh = tess.update(drop)
    g = drop.surface.geometry_grid(tess.u, tess.v)
    polar = drop.layout == "polar"
    rows = slice(1 if polar else 0, None)  # the polar apex row is one vertex, checked below
    H, K = g.curvature.mean[rows].ravel(), g.curvature.gaussian[rows].ravel()
    np.testing.assert_allclose(mesh.vertices[int(polar):], g.points[rows].reshape(-1, 3), rtol=0, atol=1e-14)
    np.testing.assert_allclose(mesh.normals[int(polar):], g.normals[rows].reshape(-1, 3), rtol=0, atol=1e-12)
    np.testing.assert_allclose(mesh.mean[int(polar):], H, rtol=0, atol=1e-10 * np.abs(H).max())
    np.testing.assert_allclose(mesh.gaussian[int(polar):], K, rtol=0, atol=1e-10 * np.abs(K).max())
    np.testing.assert_allclose(mesh.k1 - mesh.k2, 2 * np.sqrt(np.maximum(mesh.mean ** 2 - mesh.gaussian, 0)))
    if polar:
        np.testing.assert_allclose(mesh.vertices[0], g.points[0, 0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(mesh.normals[0], g.normals[0, 0], rtol=0, atol=1e-8)
        assert mesh.mean[0] == pytest.approx(g.curvature.mean[0, 0], rel=1e-5)
        assert mesh.gaussian[0] == pytest.approx(g.curvature.gaussian[0, 0], rel=1e-5)


def test_tessellation_next_to_the_apex_is_as_accurate_as_elsewhere():
    """On the exact unit hemisphere lofted at 64 x 64 the first ring of vertices, a 126th of the
    meridian from the apex, has H and K as close to the surface's own (apex-relative) evaluation as
    the rest: the net is evaluated relative to the apex, so Sv there is no small difference of large
    control points (measured: equal to the last bit; 1.4e-10 off when evaluated as is)."""
    drop = spherical_cap(64)
    tess = Tessellator(drop, 2)
    mesh = tess.update(drop)
    ring = slice(1, 1 + tess.v.size)
    c = drop.surface.curvature_grid(tess.u[1:2], tess.v)
    np.testing.assert_allclose(mesh.mean[ring], c.mean[0], rtol=1e-13)
    np.testing.assert_allclose(mesh.gaussian[ring], c.gaussian[0], rtol=1e-13)


def test_control_grid_round_trip():
    for drop in (spherical_cap(12), quartic_dome(10)):
        grid = control_grid(drop)
        assert np.array_equal(points_from_control_grid(drop, grid.vertices), drop.points)
        assert grid.edges.max() < len(grid.vertices)


def test_state_survives_json_and_damage_is_reported():
    drop = bump_perturbation(spherical_cap(12, contact_line="free", young_angle=70.0, gravity=0.5), 0.05, 0.3)
    again = droplet_from_json(droplet_to_json(drop))
    assert np.array_equal(again.points, drop.points)
    assert np.array_equal(again.surface.control_points, drop.surface.control_points)
    assert again.physics == drop.physics
    data = json.loads(droplet_to_json(drop))
    for damage, word in [(lambda d: d.pop("points"), "points"), (lambda d: d.update(layout="hex"), "layout"),
                         (lambda d: d["physics"].update(young_angle=500), "young_angle"),
                         (lambda d: d.update(params_u=[0, 1]), "params_u"), (lambda d: d.update(format="x"), "state")]:
        broken = json.loads(json.dumps(data))
        damage(broken)
        with pytest.raises(ValueError, match=word):
            droplet_from_json(json.dumps(broken))
    with pytest.raises(ValueError, match="JSON"):
        droplet_from_json("{not json")


def test_nurbs_export_round_trip():
    surface = spherical_cap(12).surface
    again = surface_from_dict(json.loads(json.dumps(surface_to_dict(surface))))
    u, v = np.linspace(0, 1, 7), np.linspace(0, 1, 9)
    assert np.allclose(again.evaluate_grid(u, v), surface.evaluate_grid(u, v), atol=1e-14)


def test_resampling_puts_points_back_at_their_target_angles_on_the_surface():
    """A hemisphere sampled at skewed polar angles: the resampled points lie on the unit sphere (to
    the interpolation error) at the target polar angles, and a pinned line keeps its points."""
    from engine.droplet import grid_quality
    from engine.droplet.model import Droplet, Physics
    from engine.grids import polar_angles, spherical_cap_polar_grid
    m = n = 20
    target, phi = polar_angles(m, n)
    skewed = spherical_cap_polar_grid(m, n, 1.0, np.pi / 2, s=target ** 1.4, phi=phi)
    drop = Droplet(skewed, "polar", 3, Physics(volume=2 * np.pi / 3))
    again = resample(drop)
    radius = np.linalg.norm(again.points, axis=-1)
    assert np.abs(radius - 1).max() < 1e-4
    polar = np.arctan2(np.hypot(again.points[..., 0], again.points[..., 1]), again.points[..., 2])
    step = np.diff(target).min() * np.pi / 2
    assert np.abs(polar - (np.pi / 2) * target[:, None]).max() < 0.02 * step
    assert grid_quality(again) < 0.02 < grid_quality(drop)
    assert np.array_equal(again.points[drop.contact_mask], drop.points[drop.contact_mask])
    assert abs(again.surface.volume() / drop.surface.volume() - 1) < 1e-4


def test_resampling_leaves_a_direction_that_is_on_target(monkeypatch):
    """A hemisphere at skewed polar angles has drifted along its meridians only: resampling moves
    the rows back and leaves the rings (already at equal azimuth steps) alone; turning the rings
    instead leaves the meridians alone. Either way the grid ends on target."""
    import importlib
    from engine.droplet import grid_quality
    from engine.droplet.model import Droplet, Physics
    from engine.grids import polar_angles, spherical_cap_polar_grid
    resample_module = importlib.import_module("engine.droplet.resample")
    m = n = 16
    target, phi = polar_angles(m, n)
    calls = []
    for name in ("_redistribute_along_u", "_redistribute_along_v"):
        real = getattr(resample_module, name)
        monkeypatch.setattr(resample_module, name, lambda *a, _real=real, _name=name, **k: calls.append(_name) or _real(*a, **k))
    skewed = Droplet(spherical_cap_polar_grid(m, n, 1.0, np.pi / 2, s=target ** 1.4, phi=phi), "polar", 3,
                     Physics(volume=2 * np.pi / 3))
    again = resample(skewed)
    assert calls == ["_redistribute_along_u"] and grid_quality(again) < 0.03 < grid_quality(skewed)
    calls.clear()
    turn = phi + 0.3 * (2 * np.pi / n) * np.sin(2 * phi)  # uneven azimuth steps, the same on every ring
    turned = Droplet(spherical_cap_polar_grid(m, n, 1.0, np.pi / 2, s=target, phi=turn), "polar", 3,
                     Physics(volume=2 * np.pi / 3, contact_line="free"))  # a pinned line would keep its steps
    again = resample(turned)
    assert calls == ["_redistribute_along_v"] and grid_quality(again) < 0.03 < grid_quality(turned)


def test_a_leaning_drop_resamples_to_an_untwisted_grid():
    """Shear a cap so its apex stands off the base centre by more than the first rings' radii: each
    ring's azimuths are taken around its own centre, so resampling leaves no twist to trigger the
    next resampling (around the base centre those rings would look turned by several steps)."""
    from engine.droplet import grid_quality
    drop = spherical_cap(32, volume=1.0, contact_angle=60.0)
    pts = drop.points.copy()
    pts[..., 1] += 0.3 * pts[..., 2]  # the contact line (z = 0) stays, the apex moves by 0.3 h along y
    leaning = drop.with_points(pts)
    again = resample(leaning)
    assert grid_quality(again) < 0.1 < grid_quality(leaning)
    apex_ring = again.points[1, :, :2] - again.points[1, :, :2].mean(axis=0)
    line = again.points[-1, :, :2] - again.points[-1, :, :2].mean(axis=0)
    turn = np.angle(np.exp(1j * (np.arctan2(apex_ring[:, 1], apex_ring[:, 0]) - np.arctan2(line[:, 1], line[:, 0]))))
    assert np.abs(turn).max() < 0.05 * (2 * np.pi / 32)  # every meridian starts where the line's does


@pytest.mark.parametrize("bad, word", [
    (dict(volume=-1.0), "volume"), (dict(young_angle=0.0), "young_angle"), (dict(gravity=1e9), "gravity"),
    (dict(contact_line="loose"), "contact_line"), (dict(grid=3), "rows"), (dict(degree=40), "degree"),
    (dict(base_radius=1.0, volume=1.0, contact_angle=30.0), "disagree"),
])
def test_bad_droplet_parameters(bad, word):
    with pytest.raises(ValueError, match=word):
        spherical_cap(**bad)


@pytest.mark.parametrize("bad, word", [
    (dict(max_steps=0), "max_steps"), (dict(tol=0.0), "tol"), (dict(memory=0), "memory"),
    (dict(memory=2.5), "memory"), (dict(points_per_span=2.5), "points_per_span"),
    (dict(points_per_span="x"), "points_per_span"), (dict(method="fast"), "method"),
])
def test_bad_solver_options(bad, word):
    from engine.droplet import make_solver
    with pytest.raises(ValueError, match=word):
        make_solver(spherical_cap(8, volume=1.0), **bad)


@pytest.mark.parametrize("call, word", [
    (lambda d: move_selected(d, [(1, 0)], [0.1, 0.2]), "amplitudes"),  # two amplitudes for one point
    (lambda d: move_selected(d, [(20, 0)], 0.1), "indices"),
    (lambda d: random_perturbation(d, 0.05, seed=-1), "seed"),
    (lambda d: random_perturbation(d, 0.05, count=0), "count"),
    (lambda d: bump_perturbation(d, 0.05, 0.0), "width"),
    (lambda d: bump_perturbation(d, 5.0, 0.3), "amplitude"),
])
def test_bad_perturbation_arguments(call, word):
    with pytest.raises(ValueError, match=word):
        call(spherical_cap(12, volume=1.0))


@pytest.mark.parametrize("bad, word", [(dict(patience=0), "patience"), (dict(patience=2.5), "patience"),
                                       (dict(driver="x"), "driver")])
def test_bad_seed_method_options(bad, word):
    from engine.droplet import make_solver
    with pytest.raises(ValueError, match=word):
        make_solver(spherical_cap(8, volume=1.0), method="seed", **bad)


def test_grid_indices_and_vertices_of_the_control_grid():
    from engine.droplet import control_grid_vertices, grid_indices
    drop = spherical_cap(8)
    grid = control_grid(drop)
    assert np.array_equal(control_grid_vertices(drop), grid.vertices)
    m, n = drop.shape
    assert grid_indices(drop, [1 + 2 * n + 3]).tolist() == [[3, 3]]  # vertex 1 is (1, 0), rows of n
    apex = grid_indices(drop, [0])
    assert sorted(map(tuple, apex)) == [(0, j) for j in range(n)]  # the apex is its whole row
    with pytest.raises(ValueError, match="vertex_ids"):
        grid_indices(drop, [len(grid.vertices)])


def test_tessellator_fits_only_its_own_lofting():
    from engine.droplet import Tessellator
    drop = spherical_cap(10)
    tess = Tessellator(drop, 2)
    assert tess.fits(drop.with_points(drop.points * 1.01))  # same lofting
    other = spherical_cap(10, clustering=0.2)  # other parameters, hence other knots
    assert not np.array_equal(other.lofter.knots_u, drop.lofter.knots_u)
    assert not tess.fits(other)
    with pytest.raises(ValueError, match="lofting"):
        tess.update(other)


def test_bump_has_its_amplitude_at_the_centre_and_its_width():
    """amplitude * exp(-d^2 / (2 width^2)) along the normal: on the unit hemisphere the radius grows by
    exactly that (the normal is radial)."""
    drop = spherical_cap(24)
    centre = drop.points[12, 5]
    moved = bump_perturbation(drop, 0.03, 0.2, centre)
    d = np.linalg.norm(drop.points - centre, axis=-1)
    grown = np.linalg.norm(moved.points, axis=-1) - np.linalg.norm(drop.points, axis=-1)
    interior = ~drop.contact_mask & ~(np.arange(24)[:, None] == 0)
    expected = 0.03 * np.exp(-0.5 * d ** 2 / 0.2 ** 2)
    assert abs(grown[12, 5] - 0.03) < 1e-5
    assert np.abs(grown[interior] - expected[interior]).max() < 1e-5


@pytest.mark.parametrize("degree", [2, 3, 4, 5, 6])
@pytest.mark.parametrize("n", [8, 12])
def test_free_contact_line_control_points_move_radially(degree, n):
    """On a spherical cap every contact-line control point sits on a ray from the axis (at its own
    Greville azimuth, which for degree >= 3 is not its data point's): its unknown moves it along that
    ray, the outward normal of the line there, whatever the degree."""
    from engine.droplet.dofs import NormalDofs
    drop = spherical_cap(n, degree, volume=1.0, contact_angle=45.0, contact_line="free")
    dofs = NormalDofs(drop)
    line = drop.control_points[-1]
    radial = line[:, :2] / np.linalg.norm(line[:, :2], axis=1)[:, None]
    np.testing.assert_allclose(dofs.directions[-1, :, :2], radial, atol=1e-12)
    np.testing.assert_allclose(dofs.directions[-1, :, 2], 0.0, atol=1e-15)
