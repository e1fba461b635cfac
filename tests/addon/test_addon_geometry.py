"""droplet.create's objects against closed forms and against an independent NURBS evaluator:
the hemisphere's radius, caps of given angle, the dome, and every mesh vertex on the exported NURBS."""
from __future__ import annotations

import importlib
import json
import math

import numpy as np
import pytest

from addon_helpers import cage, cap_height, cap_volume, create, point_floats, points, vertices
from addon_nurbs_reference import domain, evaluate

pytestmark = pytest.mark.bpy


def exported_surface(bpy, tmp_path) -> dict:
    path = tmp_path / "surface.json"
    assert bpy.ops.droplet.export_nurbs(filepath=str(path)) == {"FINISHED"}
    return json.loads(path.read_text())


def test_create_without_arguments_is_a_unit_hemisphere_on_a_32_grid(bpy):
    assert len(bpy.data.objects) == 0
    obj = create(bpy)
    assert obj is bpy.context.view_layer.objects.active and obj.type == "MESH"
    s = json.loads(obj.droplet.state)
    assert np.asarray(s["points"]).shape == (32, 32, 3) and s["degree"] == 3 and s["layout"] == "polar"
    v = vertices(obj)
    r = np.linalg.norm(v, axis=1)
    np.testing.assert_allclose(r, 1.0, atol=1e-5)         # on the unit sphere
    assert v[:, 2].min() >= -1e-7                            # above the substrate
    np.testing.assert_allclose(v[np.argmax(v[:, 2])], [0, 0, 1], atol=1e-6)  # apex
    assert s["physics"]["volume"] == pytest.approx(2 * math.pi / 3, rel=1e-12)
    assert obj.droplet.target_volume == pytest.approx(2 * math.pi / 3, rel=1e-6)  # float32 display copy
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(90.0, abs=0.01)
    # tessellated finer than the grid; the control grid is its own visible object
    grid = cage(obj)
    assert grid.name in bpy.context.scene.objects and grid.parent is obj and grid.visible_get()
    assert len(grid.data.vertices) == 1 + 31 * 32 and len(grid.data.edges) > 0
    assert len(obj.data.vertices) > 4 * len(grid.data.vertices)
    assert len(obj.data.polygons) > 0 and obj.data.polygons[0].use_smooth


def test_control_grid_vertices_are_the_data_points(bpy):
    obj = create(bpy, grid=12)
    p = points(obj)
    g = vertices(cage(obj))
    np.testing.assert_allclose(g[0], p[0, 0], atol=1e-6)              # the apex is one vertex
    np.testing.assert_allclose(g[1:], p[1:].reshape(-1, 3), atol=1e-6)


@pytest.mark.parametrize("grid, degree", [(32, 3), (10, 4), (10, 5)])
def test_every_mesh_vertex_lies_on_the_exported_nurbs(bpy, tmp_path, grid, degree):
    obj = create(bpy, grid=grid, degree=degree)
    assert bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.08, width=0.4) == {"FINISHED"}
    doc = exported_surface(bpy, tmp_path)["surface"]
    (u0, u1), (v0, v1) = domain(doc)
    v = vertices(obj)
    # the tessellation samples rows u = linspace(u0, u1, (m-1) r + 1) and n r azimuths (apex: one vertex)
    ring = (len(v) - 1)
    res = next(r for r in range(1, 17) if ((grid - 1) * r) * (grid * r) == ring)
    us = np.linspace(u0, u1, (grid - 1) * res + 1)
    vs = np.linspace(v0, v1, grid * res, endpoint=False)
    rng = np.random.default_rng(0)
    for k in rng.choice(np.arange(1, len(v)), size=60, replace=False):
        i, j = divmod(k - 1, grid * res)
        np.testing.assert_allclose(v[k], evaluate(doc, us[i + 1], vs[j]), atol=2e-6)
    np.testing.assert_allclose(v[0], evaluate(doc, u0, v0), atol=2e-6)


def test_the_surface_interpolates_the_data_points(bpy, tmp_path):
    obj = create(bpy, grid=9)
    bpy.ops.droplet.perturb(kind="RANDOM", amplitude=0.03, seed=4)
    doc = exported_surface(bpy, tmp_path)["surface"]
    st = json.loads(obj.droplet.state)
    P, pu, pv = np.asarray(st["points"]), np.asarray(st["params_u"]), np.asarray(st["params_v"])
    for i in range(0, 9, 2):
        for j in range(0, 9, 3):
            np.testing.assert_allclose(evaluate(doc, pu[i], pv[j]), P[i, j], atol=1e-9)


@pytest.mark.parametrize("angle", [60.0, 120.0])
def test_cap_by_contact_angle_is_a_sphere_piece(bpy, angle):
    obj = create(bpy, size_by="ANGLE", contact_angle=math.radians(angle), base_radius=0.5, grid=24)
    t = float(np.float32(math.radians(angle)))  # what the (single precision) property passed on
    angle = math.degrees(t)
    R = 0.5 / math.sin(t)
    center = np.array([0.0, 0.0, -R * math.cos(t)])
    v = vertices(obj)
    np.testing.assert_allclose(np.linalg.norm(v - center, axis=1), R, rtol=2e-5)
    assert v[:, 2].max() == pytest.approx(cap_height(0.5, angle), rel=1e-5)
    assert json.loads(obj.droplet.state)["physics"]["volume"] == pytest.approx(cap_volume(0.5, angle),
                                                                               rel=1e-10)
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(angle, abs=0.05)
    if angle > 90:  # overhangs its base
        assert np.hypot(v[:, 0], v[:, 1]).max() == pytest.approx(R, rel=1e-4)


def test_cap_by_volume_and_base_radius(bpy):
    obj = create(bpy, size_by="VOLUME", volume=1.0, base_radius=1.0)
    # closed form: theta = 59.6844 deg, h = 0.573684
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(59.6844, abs=0.01)
    assert vertices(obj)[:, 2].max() == pytest.approx(0.573684, rel=1e-5)


@pytest.mark.parametrize("angle", [60.0, 120.0])
def test_cap_by_volume_and_contact_angle_takes_the_base_radius_that_follows(bpy, angle):
    t = float(np.float32(math.radians(angle)))
    obj = create(bpy, size_by="VOLUME_ANGLE", volume=1.0, contact_angle=t, base_radius=5.0, grid=24)
    # V = pi R^3 (1 - cos t)^2 (2 + cos t) / 3, base radius a = R sin t (the 5.0 given is not used)
    R = (3.0 / (math.pi * (1 - math.cos(t)) ** 2 * (2 + math.cos(t)))) ** (1 / 3)
    v = vertices(obj)
    base = v[np.abs(v[:, 2]) < 1e-9]
    # mesh vertices between the data points lie on a 24-point spline circle: 1.2e-5 off the circle
    np.testing.assert_allclose(np.hypot(base[:, 0], base[:, 1]), R * math.sin(t), rtol=3e-5)
    data = np.asarray(json.loads(obj.droplet.state)["points"])[-1]   # the contact-line data points: exact
    np.testing.assert_allclose(np.hypot(data[:, 0], data[:, 1]), R * math.sin(t), rtol=1e-12)
    assert v[:, 2].max() == pytest.approx(R * (1 - math.cos(t)), rel=1e-5)
    assert json.loads(obj.droplet.state)["physics"]["volume"] == pytest.approx(1.0, rel=1e-12)
    assert obj.droplet.contact_angle == pytest.approx(t, abs=1e-3)


def test_quartic_dome_over_its_square(bpy):
    obj = create(bpy, shape="DOME", grid=16, size_by="VOLUME", volume=0.5, base_radius=1.5)
    v = vertices(obj)
    h = 9 * 0.5 / (16 * 1.5 ** 2)                       # V = 16 a^2 h / 9
    assert v[:, 2].max() == pytest.approx(h, rel=1e-6)          # mesh vertices are float32
    assert np.abs(v[:, :2]).max() == pytest.approx(1.5, rel=1e-6)
    x, y = v[:, 0], v[:, 1]
    np.testing.assert_allclose(v[:, 2], h * (1 - (x / 1.5) ** 2) * (1 - (y / 1.5) ** 2), atol=1e-6)
    assert json.loads(obj.droplet.state)["physics"]["volume"] == pytest.approx(0.5, rel=1e-12)
    assert json.loads(obj.droplet.state)["layout"] == "square"


def test_curvature_attributes_of_the_hemisphere(bpy):
    obj = create(bpy)
    H = point_floats(obj.data, "curvature_mean")
    K = point_floats(obj.data, "curvature_gaussian")
    assert len(H) == len(K) == len(obj.data.vertices)
    np.testing.assert_allclose(H, 1.0, atol=3e-3)       # 1/R
    np.testing.assert_allclose(K, 1.0, atol=6e-3)       # 1/R^2


def test_a_128_grid_is_created(bpy):
    obj = create(bpy, grid=128)
    assert np.asarray(json.loads(obj.droplet.state)["points"]).shape == (128, 128, 3)
    np.testing.assert_allclose(np.linalg.norm(vertices(obj), axis=1), 1.0, atol=1e-6)


def test_a_new_resolution_retessellates_at_once(bpy):
    obj = create(bpy, grid=12)
    state = obj.droplet.state
    for res in (2, 5):
        obj.droplet.resolution = res
        # polar tessellation: rows u = (m - 1) res + 1 (the apex row is one vertex), n res azimuths
        assert len(obj.data.vertices) == 1 + (12 - 1) * res * 12 * res
        np.testing.assert_allclose(np.linalg.norm(vertices(obj), axis=1), 1.0, atol=2e-3)  # still the sphere
    assert obj.droplet.state == state                                 # only the display changed
    before = vertices(obj)
    obj.droplet.resolution = 40                                       # past the limit: said, nothing changed
    assert "resolution must lie in [1, 16], got 40" in obj.droplet.message
    np.testing.assert_array_equal(vertices(obj), before)



def _face_weighted_normals(obj) -> np.ndarray:
    """Unit vertex normals from the mesh's own faces (area-weighted), from the positions read back."""
    co = vertices(obj)
    normals = np.zeros_like(co)
    for poly in obj.data.polygons:
        ids = list(poly.vertices)
        p = co[ids] - co[ids].mean(axis=0)
        normals[ids] += 0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0)
    return normals / np.linalg.norm(normals, axis=1, keepdims=True)


def test_blender_derives_its_normals_from_the_moved_vertices(bpy, addon):
    """A modal tick's write (display.show, no operator and no undo step around it) puts the positions
    through the ``position`` attribute; Blender's vertex normals and the evaluated mesh must follow
    them, not keep the previous ones: after a bump, Blender's normals match those of the new faces to
    2e-2 wherever they turned by more than 0.1 from the hemisphere's."""
    display = importlib.import_module(f"{addon.__name__}.droplet_addon.display")
    store = importlib.import_module(f"{addon.__name__}.droplet_addon.store")
    engine = importlib.import_module(f"{addon.__name__}.engine.droplet")
    obj = create(bpy, grid=12)
    before = vertices(obj)
    radial = before / np.linalg.norm(before, axis=1, keepdims=True)
    blender = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
    obj.data.vertex_normals.foreach_get("vector", blender)  # Blender caches them, as a redraw does
    np.testing.assert_allclose(blender.reshape(-1, 3), radial, atol=2e-2)
    display.show(obj, engine.bump_perturbation(store.load(obj), 0.3, 0.3))
    obj.data.vertex_normals.foreach_get("vector", blender)
    blender = blender.reshape(-1, 3)
    faces = _face_weighted_normals(obj)
    turned = np.linalg.norm(faces - radial, axis=1) > 0.1
    assert turned.sum() > 20
    np.testing.assert_allclose(blender[turned], faces[turned], atol=2e-2)
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    np.testing.assert_array_equal(vertices(evaluated), vertices(obj))
