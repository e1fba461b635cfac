"""Every operator through bpy.ops, with numbers checked against closed forms."""
from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from addon_helpers import activate, cage, cap_height, create, points, reference_solutions, state, vertices

pytestmark = pytest.mark.bpy


def cap_of_volume(volume: float, angle_deg: float) -> tuple[float, float]:
    """(base radius, height) of the spherical cap of given volume and contact angle (closed form)."""
    t = math.radians(angle_deg)
    # V = pi R^3 (1 - cos t)^2 (2 + cos t) / 3 and a = R sin t
    R = (3 * volume / (math.pi * (1 - math.cos(t)) ** 2 * (2 + math.cos(t)))) ** (1 / 3)
    return R * math.sin(t), R * (1 - math.cos(t))


def test_bump_moves_interior_points_only_along_the_normal(bpy):
    obj = create(bpy, grid=16)
    before = points(obj)
    assert bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3) == {"FINISHED"}
    after = points(obj)
    np.testing.assert_array_equal(after[-1], before[-1])            # pinned contact line untouched
    moved = np.linalg.norm(after - before, axis=-1)
    assert moved.max() == pytest.approx(0.05, rel=0.05)
    # on the unit sphere the normal is radial: moved points keep their direction from the origin
    k = np.unravel_index(np.argmax(moved), moved.shape)
    np.testing.assert_allclose(after[k] / np.linalg.norm(after[k]), before[k], atol=1e-3)
    assert obj.droplet.message.startswith("perturbed")


def test_random_perturbation_is_reproducible_by_seed_and_count(bpy):
    obj = create(bpy, grid=12)
    start = points(obj)
    bpy.ops.droplet.perturb(kind="RANDOM", amplitude=0.02, count=5, seed=7)
    first = points(obj)
    assert np.count_nonzero(np.linalg.norm(first - start, axis=-1) > 1e-12) == 5
    bpy.ops.droplet.reset()
    bpy.ops.droplet.perturb(kind="RANDOM", amplitude=0.02, count=5, seed=7)
    np.testing.assert_array_equal(points(obj), first)
    bpy.ops.droplet.reset()
    bpy.ops.droplet.perturb(kind="RANDOM", amplitude=0.02, count=5, seed=8)
    assert not np.array_equal(points(obj), first)


def test_selected_control_points_move_by_the_amplitude(bpy):
    obj = create(bpy, grid=12)
    grid = cage(obj)
    before = points(obj)
    chosen = [1 + 3 * 12 + 2, 1 + 6 * 12 + 7]  # control-grid vertices of grid points (4, 2) and (7, 7)
    for v in grid.data.vertices:
        v.select = v.index in chosen
    activate(bpy, grid)  # operators on the control grid act on its droplet
    assert bpy.ops.droplet.perturb(kind="SELECTED", amplitude=0.03) == {"FINISHED"}
    after = points(obj)
    moved = np.linalg.norm(after - before, axis=-1)
    assert set(zip(*np.nonzero(moved > 1e-12))) == {(4, 2), (7, 7)}
    np.testing.assert_allclose(np.linalg.norm(after[4, 2]), 1.03, atol=1e-9)   # radially out on the sphere
    np.testing.assert_allclose(np.linalg.norm(after[7, 7]), 1.03, atol=1e-9)


def test_selected_apex_moves_the_whole_collapsed_row(bpy):
    obj = create(bpy, grid=10)
    grid = cage(obj)
    for v in grid.data.vertices:
        v.select = v.index == 0
    bpy.ops.droplet.perturb(kind="SELECTED", amplitude=0.05)
    np.testing.assert_allclose(points(obj)[0], np.broadcast_to([0, 0, 1.05], (10, 3)), atol=1e-9)


def test_hand_moved_control_points_are_relofted_through(bpy, tmp_path):
    obj = create(bpy, grid=10)
    grid = cage(obj)
    target = np.array(grid.data.vertices[25].co) * 1.1       # grid point (3, 4), moved out by hand
    grid.data.vertices[25].co = target
    assert bpy.ops.droplet.perturb(kind="MOVED") == {"FINISHED"}
    np.testing.assert_allclose(points(obj)[3, 4], target, atol=1e-6)
    np.testing.assert_allclose(vertices(grid)[25], target, atol=1e-6)
    from addon_nurbs_reference import evaluate
    bpy.ops.droplet.export_nurbs(filepath=str(tmp_path / "s.json"))
    doc = json.loads((tmp_path / "s.json").read_text())["surface"]
    st = state(obj)
    np.testing.assert_allclose(evaluate(doc, st["params_u"][3], st["params_v"][4]), target, atol=1e-6)


def test_relax_from_a_bump_returns_to_the_hemisphere(bpy):
    obj = create(bpy)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    assert bpy.ops.droplet.relax() == {"FINISHED"}
    s = obj.droplet
    assert s.converged and s.steps > 0
    assert math.degrees(s.contact_angle) == pytest.approx(90.0, abs=0.05)
    assert s.apex_height == pytest.approx(1.0, rel=1e-4)
    assert abs(s.volume_rel_error) < 1e-9
    np.testing.assert_allclose(np.linalg.norm(vertices(obj), axis=1), 1.0, atol=2e-4)


def test_relax_free_line_settles_at_the_young_angle(bpy):
    obj = create(bpy, size_by="VOLUME", volume=1.0, base_radius=1.0, grid=24)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.03, width=0.3)
    assert bpy.ops.droplet.relax(contact_line="FREE", young_angle=math.radians(60.0)) == {"FINISHED"}
    s = obj.droplet
    assert (s.contact_line, s.young_angle) == ("FREE", pytest.approx(math.radians(60.0)))  # written back
    theta = math.degrees(float(np.float32(math.radians(60.0))))
    a, h = cap_of_volume(1.0, theta)   # the free cap: a = 0.997458, h = 0.575882
    assert math.degrees(s.contact_angle) == pytest.approx(theta, abs=0.05)
    v = vertices(obj)
    assert v[:, 2].max() == pytest.approx(h, rel=1e-4)
    base = v[np.abs(v[:, 2]) < 1e-9][:, :2]
    # a free line may drift sideways: fit the base circle (x^2 + y^2 = 2 c.x + r^2 - |c|^2, least squares)
    A = np.column_stack([2 * base, np.ones(len(base))])
    (cx, cy, k), *_ = np.linalg.lstsq(A, (base ** 2).sum(axis=1), rcond=None)
    assert math.sqrt(k + cx ** 2 + cy ** 2) == pytest.approx(a, rel=2e-4)
    np.testing.assert_allclose(np.hypot(base[:, 0] - cx, base[:, 1] - cy), a, rtol=5e-4)
    assert state(obj)["physics"]["contact_line"] == "free"


def test_relax_with_gravity_matches_the_pinned_young_laplace_drop(bpy):
    obj = create(bpy, grid=20)
    assert bpy.ops.droplet.relax(gravity=5.0) == {"FINISHED"}
    assert state(obj)["physics"]["gravity"] == 5.0 and obj.droplet.gravity == 5.0
    assert obj.droplet.converged and abs(obj.droplet.volume_rel_error) < 1e-9
    # the unit base stays pinned, the hemisphere's volume is kept: h = 0.78699, theta = 130.625 degrees
    ref = reference_solutions().young_laplace_pinned(2 * math.pi / 3, 1.0, 5.0)
    assert obj.droplet.apex_height == pytest.approx(ref["h"], rel=5e-4)
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(ref["theta"], abs=0.05)


def test_relax_invoke_default_runs_to_the_end_without_a_window(bpy):
    obj = create(bpy, grid=12)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    assert bpy.ops.droplet.relax("INVOKE_DEFAULT") == {"FINISHED"}
    assert obj.droplet.converged


def test_max_steps_stops_early_and_relax_continues_from_there(bpy):
    obj = create(bpy, grid=16)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    bpy.ops.droplet.relax(max_steps=3)
    s = obj.droplet
    assert s.steps == 3 and not s.converged and "max_steps" in s.message
    bpy.ops.droplet.relax(max_steps=500)
    assert s.converged and s.steps > 3
    rows = json.loads(s.history)
    assert [r["step"] for r in rows] == list(range(1, s.steps + 1))


def test_single_step_advances_one_step_and_lowers_the_energy(bpy):
    obj = create(bpy, grid=16)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    e0 = obj.droplet.energy
    assert bpy.ops.droplet.step() == {"FINISHED"}
    assert obj.droplet.steps == 1 and obj.droplet.energy <= e0 + 1e-7
    bpy.ops.droplet.step()
    assert obj.droplet.steps == 2 and len(json.loads(obj.droplet.history)) == 2


def test_reset_returns_to_the_unperturbed_start(bpy):
    obj = create(bpy, grid=16)
    start = points(obj)
    mesh_start = vertices(obj)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    bpy.ops.droplet.relax(max_steps=4)
    assert bpy.ops.droplet.reset() == {"FINISHED"}
    np.testing.assert_array_equal(points(obj), start)
    np.testing.assert_array_equal(vertices(obj), mesh_start)
    assert obj.droplet.steps == 0 and obj.droplet.history == ""
    assert not bpy.ops.droplet.export_history.poll()  # nothing to export any more


def test_bake_records_the_evolution_as_shape_keys(bpy):
    obj = create(bpy, grid=16)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    before_state, before_mesh = obj.droplet.state, vertices(obj)
    assert bpy.ops.droplet.bake(max_keys=8, frames_per_key=3) == {"FINISHED"}
    keys = obj.data.shape_keys
    assert keys is not None and not keys.use_relative
    blocks = keys.key_blocks
    assert 2 <= len(blocks) <= 8
    first = np.array([b.co[:] for b in blocks[0].data])
    last = np.array([b.co[:] for b in blocks[-1].data])
    np.testing.assert_allclose(first, before_mesh, atol=1e-7)                 # key 0: the current shape
    assert obj.droplet.state == before_state                                   # the droplet keeps its state
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start)
    assert keys.eval_time == pytest.approx(0.0)
    scene.frame_set(scene.frame_start + 3 * (len(blocks) - 1))
    assert keys.eval_time == pytest.approx(10.0 * (len(blocks) - 1))
    # the last key is the relaxed droplet: what relax gives from the same start
    bpy.ops.droplet.relax()
    np.testing.assert_allclose(last, vertices(obj), atol=1e-6)
    assert obj.data.shape_keys is None                                         # relax removed the stale bake


def test_bake_clear(bpy):
    obj = create(bpy, grid=10)
    assert not bpy.ops.droplet.bake_clear.poll()
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    bpy.ops.droplet.bake()
    assert bpy.ops.droplet.bake_clear() == {"FINISHED"}
    assert obj.data.shape_keys is None


def test_export_history_csv(bpy, tmp_path):
    obj = create(bpy, grid=16)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    bpy.ops.droplet.relax()
    path = tmp_path / "history.csv"
    assert bpy.ops.droplet.export_history(filepath=str(path)) == {"FINISHED"}
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == obj.droplet.steps
    energy = np.array([float(r["energy"]) for r in rows])
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])               # the solver never raises the energy
    assert max(abs(float(r["volume_rel_error"])) for r in rows) < 1e-9
    assert set(rows[0]) == {"step", "energy", "volume", "volume_rel_error", "contact_angle_deg", "residual",
                            "wall_s"}


@pytest.mark.parametrize("degree", [3, 4, 5])
def test_export_nurbs_json_describes_the_surface(bpy, tmp_path, degree):
    create(bpy, grid=12, degree=degree)
    path = tmp_path / "nurbs.json"
    assert bpy.ops.droplet.export_nurbs(filepath=str(path)) == {"FINISHED"}
    doc = json.loads(path.read_text())
    surf = doc["surface"]
    assert doc["grid"] == [12, 12] and surf["degree_u"] == surf["degree_v"] == degree
    cp = np.asarray(surf["control_points"])
    assert len(surf["knots_u"]) == cp.shape[0] + degree + 1
    assert len(surf["knots_v"]) == cp.shape[1] + degree + 1
    assert surf["periodic_v"] and doc["physics"]["volume"] == pytest.approx(2 * math.pi / 3)


def test_two_droplets_stay_independent(bpy):
    a = create(bpy, grid=12)
    b = create(bpy, grid=16, size_by="ANGLE", contact_angle=math.radians(70.0))
    assert a.name != b.name and a.droplet.uid != b.droplet.uid
    b_state, b_mesh = b.droplet.state, vertices(b)
    activate(bpy, a)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.05, width=0.3)
    bpy.ops.droplet.relax(gravity=2.0)
    assert b.droplet.state == b_state and b.droplet.gravity == 0.0
    np.testing.assert_array_equal(vertices(b), b_mesh)
    activate(bpy, b)
    bpy.ops.droplet.relax()
    assert a.droplet.gravity == 2.0 and state(a)["physics"]["gravity"] == 2.0
    assert state(b)["physics"]["gravity"] == 0.0
    assert np.asarray(state(a)["points"]).shape == (12, 12, 3)
    assert np.asarray(state(b)["points"]).shape == (16, 16, 3)


def test_cap_above_90_degrees_relaxes_and_keeps_its_overhang(bpy):
    obj = create(bpy, size_by="ANGLE", contact_angle=math.radians(120.0), grid=20)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.03, width=0.3)
    bpy.ops.droplet.relax()
    theta = math.degrees(float(np.float32(math.radians(120.0))))
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(theta, abs=0.05)
    assert obj.droplet.apex_height == pytest.approx(cap_height(1.0, theta), rel=1e-4)


def test_statistics_hold_the_current_states_values_with_the_angle_in_radians(bpy, addon):
    """After every operator, Object.droplet's contact_angle (radians), volume and apex height are
    the engine's diagnostics of the stored state."""
    import sys
    eng = sys.modules[f"{addon.__name__}.engine.droplet"]
    obj = create(bpy, grid=12, size_by="ANGLE", contact_angle=math.radians(70.0))

    def check(what):
        d = eng.diagnose(eng.droplet_from_json(obj.droplet.state))
        s = obj.droplet
        assert s.contact_angle == pytest.approx(math.radians(d.contact_angle_deg["mean"]), rel=1e-6), what
        assert s.volume == pytest.approx(d.volume, rel=1e-6) and s.energy == pytest.approx(d.energy, rel=1e-6)
        assert s.apex_height == pytest.approx(d.apex_height, rel=1e-6), what

    check("create")
    assert math.degrees(obj.droplet.contact_angle) == pytest.approx(70.0, abs=0.05)
    for name, kwargs in (("perturb", {"kind": "BUMP", "amplitude": 0.05, "width": 0.3}), ("step", {}),
                         ("relax", {"max_steps": 5}), ("relax", {}), ("reset", {})):
        assert getattr(bpy.ops.droplet, name)(**kwargs) == {"FINISHED"}
        check(name)
    prop = obj.droplet.bl_rna.properties["contact_angle"]
    assert (prop.subtype, prop.unit) == ("ANGLE", "ROTATION")
