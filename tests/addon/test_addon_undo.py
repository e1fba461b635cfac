"""Undo, Esc and save/reload of what the substrate's topography does to a droplet, under the bpy module.

Undo works without a window: ``bpy.ops.ed.undo_push()`` records a step, and an operator called
with ``undo=True`` (``bpy.ops.droplet.substrate_place("EXEC_DEFAULT", True)``) pushes its own step
when it finishes, as a click does (a plain script call pushes none). ``bpy.ops.ed.undo()`` then
reloads the file's data as it was before that step. Each test compares a record of every object
(vertices, attributes, shape keys, matrices and every add-on property, exactly) before a step with
the record after undoing it, and checks that the step itself changed something (so the
comparison can fail). Python references die with an undo: objects are looked up by name again.

A modal run cannot be driven here (in background mode an INVOKE call runs ``execute``), so the
tilt protocol's Esc is tested through what the operator does on Esc (capture at invoke, restore
on cancel); the real-window test presses Esc on a modal tilt protocol.
"""
from __future__ import annotations

import importlib
import json
import math

import numpy as np
import pytest

from addon_helpers import activate, create, state

pytestmark = pytest.mark.bpy

GROUPS = ("droplet", "droplet_wetting", "droplet_protocol", "droplet_substrate")
ATTRIBUTE_FIELDS = {"FLOAT": ("value", 1), "FLOAT_COLOR": ("color", 4), "BYTE_COLOR": ("color", 4),
                    "FLOAT_VECTOR": ("vector", 3)}


def module(addon, name):
    return importlib.import_module(f"{addon.__name__}.droplet_addon.{name}")


def _floats(collection, field: str, width: int) -> bytes:
    out = np.empty(len(collection) * width, dtype=np.float32)
    collection.foreach_get(field, out)
    return out.tobytes()


def _plain(value):
    if hasattr(value, "name_full"):          # an ID pointer: by name (the object itself is reloaded)
        return value.name_full
    if hasattr(value, "bl_rna"):             # a nested group
        return None
    if hasattr(value, "__len__") and not isinstance(value, str):
        return tuple(value)
    return value


def rna_values(group) -> dict:
    """Every property of an add-on property group, as plain values."""
    return {p.identifier: _plain(getattr(group, p.identifier)) for p in group.bl_rna.properties
            if p.identifier != "rna_type" and p.type != "COLLECTION"}


def fcurves(action) -> list:
    """An action's F-curves (Blender 4.4+ layered actions keep them in channelbags)."""
    if len(getattr(action, "fcurves", ())):
        return list(action.fcurves)
    return [fc for layer in getattr(action, "layers", ()) for strip in layer.strips
            for bag in getattr(strip, "channelbags", ()) for fc in bag.fcurves]


def record_object(obj) -> dict:
    out = {"type": obj.type, "matrix": tuple(tuple(row) for row in obj.matrix_world),
           "parent": obj.parent.name_full if obj.parent else None,
           "collections": sorted(c.name for c in obj.users_collection)}
    for group in GROUPS:
        out[group] = rna_values(getattr(obj, group))
    if obj.type == "MESH":
        mesh = obj.data
        out["mesh"] = mesh.name_full
        out["vertices"] = _floats(mesh.vertices, "co", 3)
        for attr in mesh.attributes:
            if attr.data_type in ATTRIBUTE_FIELDS and not attr.name.startswith("."):
                field, width = ATTRIBUTE_FIELDS[attr.data_type]
                out[f"attribute {attr.name}"] = (attr.domain, _floats(attr.data, field, width))
        keys = mesh.shape_keys
        out["shape keys"] = None if keys is None else [
            (b.name, b.frame if hasattr(b, "frame") else None, _floats(b.data, "co", 3)) for b in keys.key_blocks]
        action = None if keys is None or keys.animation_data is None else keys.animation_data.action
        out["key animation"] = None if action is None else (action.name_full, [
            (fc.data_path, [(tuple(p.co), p.interpolation) for p in fc.keyframe_points]) for fc in fcurves(action)])
    return out


def record(bpy) -> dict:
    """Everything the add-on may change in the file."""
    scene = bpy.context.scene
    return {"objects": {o.name_full: record_object(o) for o in bpy.data.objects},
            "meshes": sorted(m.name_full for m in bpy.data.meshes),
            "images": sorted(i.name_full for i in bpy.data.images),
            "actions": sorted(a.name_full for a in bpy.data.actions),
            "frames": (scene.frame_start, scene.frame_end),
            "active": getattr(bpy.context.view_layer.objects.active, "name_full", None)}


def differences(a: dict, b: dict, where: str = "") -> list[str]:
    """Paths at which two records differ (readable failures instead of one huge dict)."""
    out = []
    for key in sorted(set(a) | set(b), key=str):
        here = f"{where}/{key}"
        if key not in a or key not in b:
            out.append(f"{here}: only in {'after' if key not in a else 'before'}")
        elif isinstance(a[key], dict) and isinstance(b[key], dict):
            out.extend(differences(a[key], b[key], here))
        elif a[key] != b[key]:
            out.append(here if isinstance(a[key], (bytes, list, tuple)) else f"{here}: {a[key]!r} != {b[key]!r}")
    return out


def assert_same(before: dict, after: dict) -> None:
    diff = differences(before, after)
    assert not diff, diff[:20]


def undoable(op, **kwargs):
    """``op`` called as a click calls it: it pushes an undo step when it finishes."""
    return op("EXEC_DEFAULT", True, **kwargs)


def undo(bpy) -> None:
    assert bpy.ops.ed.undo() == {"FINISHED"}


def topography_of(obj) -> dict:
    """The "topography" of the droplet's stored substrate ({} when flat or none)."""
    return (state(obj).get("substrate") or {}).get("topography") or {}


def substrates(bpy) -> list:
    return [o for o in bpy.data.objects if o.droplet_substrate.is_substrate]


def flat_droplet_with(bpy, **topography):
    """A droplet on a flat disk substrate whose own fields are then turned into ``topography``
    (the slider reshapes the substrate, not the drop): what Place on Substrate is for."""
    drop = create(bpy, grid=12, base_radius=0.8, size_by="ANGLE", contact_angle=math.radians(70.0))
    assert bpy.ops.droplet.substrate_add(preset="DISK", radius=0.5, size=2.0, resolution=32) == {"FINISHED"}
    sub = drop.droplet_wetting.substrate
    for name, value in topography.items():
        setattr(sub.droplet_substrate, name, value)
    assert not topography_of(drop)  # the drop still stands on the flat plane
    return drop, sub


CURVED = {"sphere": dict(topography="SPHERE", sphere_radius=2.0),
          "bowl": dict(topography="SPHERE", sphere_radius=2.0, bowl=True),
          "incline": dict(topography="INCLINE", tilt=math.radians(20.0), azimuth=math.radians(30.0))}


@pytest.mark.parametrize("kind", ["sphere", "incline"])
def test_undo_of_place_on_substrate_restores_the_droplet_and_redo_places_it_again(bpy, addon, kind):
    store = module(addon, "store")
    drop, sub = flat_droplet_with(bpy, **CURVED[kind])
    flat_points = np.asarray(store.load(drop).points).copy()  # the cache holds the flat drop now
    bpy.ops.ed.undo_push(message="before placing")
    before = record(bpy)
    assert undoable(bpy.ops.droplet.substrate_place) == {"FINISHED"}
    placed = record(bpy)
    drop = bpy.data.objects["Droplet"]
    assert state(drop)["substrate"]["topography"]["kind"] == ("sphere" if kind == "sphere" else "plane")
    assert differences(before, placed)  # the step changed the drop (mesh, state, statistics)
    undo(bpy)
    assert_same(before, record(bpy))
    drop = bpy.data.objects["Droplet"]
    assert not topography_of(drop)
    # what the add-on reads of the object after undo is the restored state, not the cached placed one
    again = store.load(drop)
    assert getattr(again.physics.substrate, "topography", None) is None
    np.testing.assert_array_equal(np.asarray(again.points), flat_points)
    assert bpy.ops.ed.redo() == {"FINISHED"}
    assert_same(placed, record(bpy))


@pytest.mark.parametrize("kind", ["sphere", "bowl", "incline"])
def test_undo_of_loading_a_curved_substrate_removes_it_and_restores_the_droplet(bpy, tmp_path, kind):
    drop = create(bpy, grid=12, base_radius=0.8, size_by="ANGLE", contact_angle=math.radians(70.0))
    topography = {"sphere": {"kind": "sphere", "radius": 2.0}, "bowl": {"kind": "sphere", "radius": -2.0},
                  "incline": {"kind": "plane", "tilt_deg": 20.0, "azimuth_deg": 30.0}}[kind]
    path = tmp_path / f"{kind}.json"
    path.write_text(json.dumps({"young_angle": 70, "topography": topography}))
    bpy.ops.ed.undo_push(message="before loading")
    before = record(bpy)
    assert undoable(bpy.ops.droplet.substrate_load, filepath=str(path)) == {"FINISHED"}
    drop = bpy.data.objects["Droplet"]
    assert state(drop)["substrate"]["topography"] == topography and len(substrates(bpy)) == 1
    undo(bpy)
    assert_same(before, record(bpy))
    assert not substrates(bpy) and bpy.data.objects["Droplet"].droplet_wetting.substrate is None


def test_undo_of_loading_into_the_droplets_substrate_puts_back_its_map_and_the_flat_drop(bpy, tmp_path):
    drop, sub = flat_droplet_with(bpy)
    activate(bpy, drop)
    path = tmp_path / "bead.json"
    path.write_text(json.dumps({"young_angle": 70, "topography": {"kind": "sphere", "radius": 1.5}}))
    bpy.ops.ed.undo_push(message="before loading")
    before = record(bpy)
    assert undoable(bpy.ops.droplet.substrate_load, filepath=str(path)) == {"FINISHED"}
    assert len(substrates(bpy)) == 1  # the droplet's Substrate object was updated, not a new one made
    sub = substrates(bpy)[0]
    assert sub.droplet_substrate.topography == "SPHERE" and sub.droplet_substrate.source == "FILE"
    undo(bpy)
    assert_same(before, record(bpy))
    s = substrates(bpy)[0].droplet_substrate
    assert s.topography == "FLAT" and s.source == "PRESET" and "topography" not in json.loads(s.spec)


@pytest.mark.parametrize("kind", ["sphere", "incline"])
def test_undo_of_adding_a_curved_substrate_removes_it_and_restores_the_droplet(bpy, kind):
    create(bpy, grid=12, base_radius=0.8, size_by="ANGLE", contact_angle=math.radians(70.0))
    bpy.ops.ed.undo_push(message="before adding")
    before = record(bpy)
    assert undoable(bpy.ops.droplet.substrate_add, preset="UNIFORM", size=2.0, resolution=32,
                    **CURVED[kind]) == {"FINISHED"}
    assert "placed on" in bpy.data.objects["Droplet"].droplet.message
    undo(bpy)
    assert_same(before, record(bpy))
    assert not substrates(bpy)


def test_picking_a_curved_substrate_in_the_property_is_undone_and_does_not_move_the_drop(bpy):
    """The Physics panel's picker has no update callback: picking changes the pointer only (a relax
    then starts from the drop's heights above the new substrate). The panel pushes an undo step
    after the change, as ``undo_push`` does here."""
    drop = create(bpy, grid=12)
    assert bpy.ops.droplet.substrate_add(preset="UNIFORM", size=2.0, resolution=32, **CURVED["sphere"]) == {"FINISHED"}
    sub = drop.droplet_wetting.substrate
    drop.droplet_wetting.substrate = None
    assert bpy.ops.droplet.reset() == {"FINISHED"}  # back on the flat plane
    bpy.ops.ed.undo_push(message="before picking")
    before = record(bpy)
    drop.droplet_wetting.substrate = sub
    picked = record(bpy)
    assert differences(before, picked) == ["/objects/Droplet/droplet_wetting/substrate: None != 'Substrate Uniform'"]
    bpy.ops.ed.undo_push(message="picked")
    undo(bpy)
    assert_same(before, record(bpy))
    assert bpy.ops.ed.redo() == {"FINISHED"}
    assert_same(picked, record(bpy))


def test_undo_of_a_topography_slider_restores_the_substrates_shape_and_fields(bpy):
    """The slider's update callback rewrites the specification and lifts the vertices; undo (the
    step the panel pushes after the change) brings back all three together."""
    drop, sub = flat_droplet_with(bpy, **CURVED["incline"])
    bpy.ops.ed.undo_push(message="before the slider")
    before = record(bpy)
    sub.droplet_substrate.tilt = math.radians(35.0)
    moved = record(bpy)
    assert set(differences(before, moved)) >= {"/objects/Substrate Disk/vertices"}
    bpy.ops.ed.undo_push(message="tilt")
    undo(bpy)
    assert_same(before, record(bpy))
    s = bpy.data.objects["Substrate Disk"].droplet_substrate
    assert json.loads(s.spec)["topography"]["tilt_deg"] == pytest.approx(20.0)
    assert math.degrees(s.tilt) == pytest.approx(20.0, abs=1e-5)
    assert bpy.ops.ed.redo() == {"FINISHED"}
    assert_same(moved, record(bpy))


def test_a_refused_place_on_substrate_changes_nothing_and_pushes_no_undo_step(bpy):
    """A bead far too small for the drop: the engine refuses; nothing changes, and the refused call
    leaves no undo step behind (undo then goes back past the step before it)."""
    drop, sub = flat_droplet_with(bpy, topography="SPHERE", sphere_radius=0.2)
    bpy.ops.ed.undo_push(message="start")
    start = record(bpy)
    drop.droplet.max_steps = 77
    bpy.ops.ed.undo_push(message="max steps")
    before = record(bpy)
    with pytest.raises(RuntimeError, match="placing 'Droplet' on 'Substrate Disk'"):
        undoable(bpy.ops.droplet.substrate_place)
    assert_same(before, record(bpy))
    undo(bpy)
    assert_same(start, record(bpy))


def test_a_picked_substrate_the_drop_does_not_fit_on_is_refused_in_one_line_and_changes_nothing(bpy):
    """Picking does not place: a bead of radius 0.2 under a drop of base radius 1.5 leaves the drop
    where it stands, reaching beyond the bead's rim; every run is refused with one line naming the
    drop and the substrate (the solver would fail on non-finite numbers), and nothing changes."""
    drop = create(bpy, grid=12, base_radius=1.5, size_by="ANGLE", contact_angle=math.radians(120.0))
    assert bpy.ops.droplet.substrate_add(preset="DISK", radius=0.5, size=2.0, resolution=32) == {"FINISHED"}
    sub = drop.droplet_wetting.substrate
    drop.droplet_wetting.substrate = None
    sub.droplet_substrate.topography, sub.droplet_substrate.sphere_radius = "SPHERE", 0.2
    drop.droplet_wetting.substrate = sub
    before = record(bpy)
    message = (r"Droplet 'Droplet' does not fit on 'Substrate Disk' where it stands \(the drop reaches r = "
               r"[0-9.]+ from the sphere's axis, beyond its radius 0.2 .*\); Place on Substrate")
    for op, kwargs in ((bpy.ops.droplet.step, {}), (bpy.ops.droplet.relax, {}), (bpy.ops.droplet.bake, {}),
                       (bpy.ops.droplet.protocol, {"volumes": "18,20"})):
        with pytest.raises(RuntimeError, match=message):
            op(**kwargs)
        assert_same(before, record(bpy))
    # a bead it fits on is taken as it stands (the next run starts from its heights above it)
    sub.droplet_substrate.sphere_radius = 5.0
    assert bpy.ops.droplet.step() == {"FINISHED"}
    assert topography_of(drop) == {"kind": "sphere", "radius": 5.0}


def inclined_droplet(bpy):
    drop = create(bpy, grid=12, base_radius=1.0, size_by="ANGLE", contact_angle=math.radians(80.0))
    drop.droplet.gravity, drop.droplet.contact_line = 1.5, "FREE"
    drop.droplet.young_angle = math.radians(80.0)
    w = drop.droplet_wetting
    w.use_hysteresis, w.advancing_angle, w.receding_angle = True, math.radians(88.0), math.radians(74.0)
    assert bpy.ops.droplet.substrate_add(preset="UNIFORM", background_angle=math.radians(80.0), topography="INCLINE",
                                         tilt=0.0, size=2.0, resolution=32) == {"FINISHED"}
    return drop, w.substrate


def test_undo_of_a_tilt_protocol_restores_the_drop_and_the_plate(bpy):
    drop, plate = inclined_droplet(bpy)
    bpy.ops.ed.undo_push(message="before the protocol")
    before = record(bpy)
    assert undoable(bpy.ops.droplet.protocol, tilts="0,6") == {"FINISHED"}
    after = record(bpy)
    changed = set(differences(before, after))
    assert {"/objects/Droplet/shape keys", "/objects/Substrate Uniform/shape keys",
            "/objects/Droplet/droplet_protocol/table"} <= {c.split(":")[0] for c in changed}
    assert bpy.data.objects["Substrate Uniform"].droplet_substrate.tilt == pytest.approx(math.radians(6.0))
    undo(bpy)
    assert_same(before, record(bpy))
    plate = bpy.data.objects["Substrate Uniform"]
    assert plate.data.shape_keys is None and plate.droplet_substrate.tilt == 0.0
    assert bpy.data.objects["Droplet"].data.shape_keys is None


def test_the_tilt_protocols_esc_restore_puts_back_the_drop_and_the_plate_bit_for_bit(bpy, addon):
    """What the modal operator does on Esc: ``capture`` at invoke (before its settings are written),
    the bakes of drop and plate cleared, ticks showing the tilted drop and plate, then ``restore``.
    A previous tilt protocol left keys on both, so the restore has a bake to bring back too."""
    run_mod = module(addon, "protocol.run")
    display, bake = module(addon, "display"), module(addon, "bake")
    drop, plate = inclined_droplet(bpy)
    assert bpy.ops.droplet.protocol(tilts="0,4") == {"FINISHED"}
    before = record(bpy)
    snap = run_mod.capture(drop)
    drop.droplet_protocol.tilts, drop.droplet.max_steps = "2,10,20", 600  # what the call writes (_keep, guarded)
    run = run_mod.ProtocolRun(drop, tilts=[2.0, 10.0, 20.0])
    bake.clear(drop)
    bake.clear(plate)
    for _ in range(30):  # some ticks' worth of steps, shown on both objects as a tick does
        run.step()
    display.show(drop, run.protocol.state)
    run.show_plate(drop)
    drop.droplet.message = "protocol: state 1 of 3"
    assert {"/objects/Droplet/vertices", "/objects/Substrate Uniform/vertices"} <= set(differences(before, record(bpy)))
    run_mod.restore(drop, snap)
    assert_same(before, record(bpy))


def test_a_drop_placed_on_a_sphere_and_its_substrate_survive_save_and_reload(bpy, addon, tmp_path):
    store = module(addon, "store")
    diagnose = importlib.import_module(f"{addon.__name__}.engine.droplet").diagnose
    drop = create(bpy, grid=12, base_radius=0.8, size_by="ANGLE", contact_angle=math.radians(70.0))
    assert bpy.ops.droplet.substrate_add(preset="DISK", radius=0.4, patch_angle=math.radians(50.0),
                                         background_angle=math.radians(70.0), size=2.0, resolution=48,
                                         **CURVED["sphere"]) == {"FINISHED"}
    assert bpy.ops.droplet.relax(contact_line="FREE", max_steps=5) == {"FINISHED"}
    before = record(bpy)
    numbers = diagnose(store.load(drop)).as_dict()
    path = tmp_path / "on_a_bead.blend"
    assert bpy.ops.wm.save_as_mainfile(filepath=str(path)) == {"FINISHED"}
    assert bpy.ops.droplet.step() == {"FINISHED"}  # one more step in this session...
    stepped = json.loads(bpy.data.objects["Droplet"].droplet.state)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert "Droplet" not in bpy.data.objects
    assert bpy.ops.wm.open_mainfile(filepath=str(path)) == {"FINISHED"}
    assert_same(before, record(bpy))
    drop = bpy.data.objects["Droplet"]
    assert drop.droplet_wetting.substrate.name == "Substrate Disk"
    assert state(drop)["substrate"]["topography"] == {"kind": "sphere", "radius": 2.0}
    reread = diagnose(store.load(drop)).as_dict()  # from the stored JSON (exactly the same, above):
    for key in ("volume", "target_volume", "area_sl", "apex_height"):  # the same numbers, up to the
        assert reread[key] == pytest.approx(numbers[key], rel=1e-13)   # order of BLAS sums
    assert reread["contact_angle_deg"]["mean"] == pytest.approx(numbers["contact_angle_deg"]["mean"], rel=1e-13)
    activate(bpy, drop)
    assert bpy.ops.droplet.step() == {"FINISHED"}  # ...and the same step from the reopened file
    np.testing.assert_allclose(state(drop)["points"], stepped["points"], rtol=0, atol=1e-12)
