"""droplet.protocol from a script: the same states as the engine's own run on the same inputs, one
shape key per state on the timeline, the state table (CSV), the plot image, the statistics, and a
save and reload; the restore that Esc performs."""
from __future__ import annotations

import csv
import importlib
import io
import json
import math

import numpy as np
import pytest

from addon_helpers import create, state, vertices

pytestmark = pytest.mark.bpy

VOLUMES = [2.0944, 2.6, 3.2, 2.6]


def engine(addon, name):
    return importlib.import_module(f"{addon.__name__}.engine.{name}")


def angle_deg(obj) -> float:
    """ob.droplet.contact_angle in degrees, whatever unit the property declares (radians when ANGLE)."""
    prop = obj.droplet.bl_rna.properties["contact_angle"]
    return math.degrees(obj.droplet.contact_angle) if prop.subtype == "ANGLE" else obj.droplet.contact_angle


def free_droplet(bpy, young_deg=70.0):
    obj = create(bpy, grid=10)
    obj.droplet.contact_line = "FREE"
    obj.droplet.young_angle = math.radians(young_deg)
    obj.droplet.max_steps = 300
    return obj


def engine_run(addon, obj, volumes):
    """The engine's own protocol on the droplet's stored start and settings."""
    drop_mod = engine(addon, "droplet")
    start = drop_mod.droplet_from_json(obj.droplet.state).with_physics(
        contact_line="free", young_angle=math.degrees(obj.droplet.young_angle), gravity=0.0)
    return engine(addon, "droplet.protocol").run_protocol(start, volumes, tol=obj.droplet.tolerance,
                                                         max_steps=obj.droplet.max_steps)


def test_protocol_equals_the_engines_run_and_bakes_each_state(bpy, addon):
    obj = free_droplet(bpy)
    reference = engine_run(addon, obj, VOLUMES)
    text = ",".join(map(str, VOLUMES))
    assert bpy.ops.droplet.protocol(volumes=text) == {"FINISHED"}
    states = json.loads(obj.droplet_protocol.table)
    assert len(states) == len(VOLUMES) == len(reference.states)
    for mine, ref in zip(states, reference.states):
        assert mine["volume"] == pytest.approx(ref["volume"], rel=1e-12)
        assert mine["contact_angle_deg"]["mean"] == pytest.approx(ref["contact_angle_deg"]["mean"], abs=1e-9)
        assert mine["base_radius"]["mean"] == pytest.approx(ref["base_radius"]["mean"], rel=1e-9)
        assert mine["apex_height"] == pytest.approx(ref["apex_height"], rel=1e-9)
    for mine, v in zip(states, VOLUMES):                              # every state at its volume
        assert mine["volume"] == pytest.approx(v, rel=1e-9)
    # a free line at 70 degrees: every converged state is the cap of that angle (closed form)
    assert all(abs(s["contact_angle_deg"]["mean"] - 70.0) < 0.5 for s in states)
    # statistics of the current (last) state
    last = states[-1]
    assert obj.droplet.volume == pytest.approx(last["volume"], rel=1e-6)
    assert obj.droplet.apex_height == pytest.approx(last["apex_height"], rel=1e-6)
    assert angle_deg(obj) == pytest.approx(last["contact_angle_deg"]["mean"], abs=1e-4)
    assert state(obj)["physics"]["volume"] == pytest.approx(VOLUMES[-1])
    # one absolute shape key per state, played on the timeline; key k's apex is state k's apex height
    keys = obj.data.shape_keys
    assert keys is not None and not keys.use_relative and len(keys.key_blocks) == len(VOLUMES)
    for block, s in zip(keys.key_blocks, states):
        co = np.empty(len(block.data) * 3, dtype=np.float32)
        block.data.foreach_get("co", co)
        assert co.reshape(-1, 3)[:, 2].max() == pytest.approx(s["apex_height"], rel=1e-5)
        assert block.name.endswith(f"V {s['volume']:.6g}")
    assert bpy.context.scene.frame_end >= bpy.context.scene.frame_start + 10 * (len(VOLUMES) - 1)


def test_start_end_count_from_the_panel_settings(bpy):
    obj = free_droplet(bpy, young_deg=90.0)
    p = obj.droplet_protocol
    p.volume_start, p.volume_end, p.count = 2.0944, 3.0, 3
    assert bpy.ops.droplet.protocol() == {"FINISHED"}
    volumes = [s["volume"] for s in json.loads(p.table)]
    np.testing.assert_allclose(volumes, [2.0944, 2.5472, 3.0], rtol=1e-6)  # single-precision fields


def test_csv_export_and_the_plot_image(bpy, tmp_path):
    obj = free_droplet(bpy)
    assert bpy.ops.droplet.protocol(volumes="2.0944,2.8") == {"FINISHED"}
    path = tmp_path / "states.csv"
    assert bpy.ops.droplet.protocol_export_csv(filepath=str(path)) == {"FINISHED"}
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    states = json.loads(obj.droplet_protocol.table)
    assert len(rows) == 2
    for row, s in zip(rows, states):
        assert float(row["volume"]) == s["volume"]                      # full precision
        assert float(row["contact_angle_deg_mean"]) == s["contact_angle_deg"]["mean"]
        assert float(row["base_radius_mean"]) == s["base_radius"]["mean"]
        assert row["jump"] in {"0", "1"}
    image = bpy.data.images[f"{obj.name} Protocol"]
    assert tuple(image.size) == (900, 1000) and image.packed_file is not None
    px = np.empty(900 * 1000 * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(1000, 900, 4)
    dark = px[..., :3].max(axis=2) < 0.3
    assert 0.01 < dark.mean() < 0.2                    # axes, labels and lines on a white ground
    assert bpy.ops.droplet.protocol_plot() == {"FINISHED"}   # background: says where the image is


@pytest.mark.parametrize("volumes, message", [
    ("", "volumes must list at least one volume"), ("1,abc", "volumes must be comma-separated numbers"),
    ("1,-2", "volumes must be finite numbers > 0"), ("1,nan", "volumes must be finite numbers > 0"),
])
def test_bad_volumes_are_one_line_naming_the_parameter_and_change_nothing(bpy, volumes, message):
    obj = free_droplet(bpy)
    before = (obj.droplet.state, obj.droplet.gravity, obj.droplet_protocol.volumes)
    if volumes == "":
        obj.droplet_protocol.count = 0
        message = "count must be an integer from 1 to 1000"
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.droplet.protocol(volumes=volumes, gravity=2.0)
    # a refused call changes nothing: not the state, not the settings it was given
    assert (obj.droplet.state, obj.droplet.gravity, obj.droplet_protocol.volumes) == before
    assert obj.droplet_protocol.table == ""


def test_the_esc_restore_puts_back_everything_a_run_changes(bpy, addon):
    """What the modal operator does on Esc (capture at invoke, restore on cancel), on a run stopped
    half way, after a previous protocol left a bake and a table."""
    obj = free_droplet(bpy)
    assert bpy.ops.droplet.protocol(volumes="2.0944,2.5") == {"FINISHED"}
    run_mod = importlib.import_module(f"{addon.__name__}.droplet_addon.protocol.run")
    display = importlib.import_module(f"{addon.__name__}.droplet_addon.display")
    before = {"co": vertices(obj), "state": obj.droplet.state, "table": obj.droplet_protocol.table,
              "keys": len(obj.data.shape_keys.key_blocks), "angle": obj.droplet.contact_angle}
    snap = run_mod.capture(obj)
    run = run_mod.ProtocolRun(obj, [2.0944, 3.0, 3.5])
    obj.shape_key_clear()                                  # what invoke does (the bake is in the snapshot)
    for _ in range(25):                                    # some ticks' worth of steps, shown on the mesh
        run.step()
    display.show(obj, run.protocol.state)
    obj.droplet.message = "protocol: state 1 of 3"
    assert not np.array_equal(vertices(obj), before["co"])
    run_mod.restore(obj, snap)
    np.testing.assert_array_equal(vertices(obj), before["co"])
    assert obj.droplet.state == before["state"] and obj.droplet_protocol.table == before["table"]
    assert len(obj.data.shape_keys.key_blocks) == before["keys"] and obj.droplet.contact_angle == before["angle"]


def test_protocol_on_a_preset_substrate_and_save_reload(bpy, addon, tmp_path):
    obj = free_droplet(bpy, young_deg=90.0)
    assert bpy.ops.droplet.substrate_add(preset="DISK", radius=1.2, patch_angle=math.radians(40),
                                         background_angle=math.radians(110), size=2.0, resolution=64) == {"FINISHED"}
    assert bpy.ops.droplet.protocol(volumes="2.0944,3.0") == {"FINISHED"}
    assert state(obj)["substrate"]["patches"][0]["shape"] == "disk"
    saved = (obj.droplet_protocol.table, obj.droplet.state, len(obj.data.shape_keys.key_blocks))
    path = tmp_path / "protocol.blend"
    assert bpy.ops.wm.save_as_mainfile(filepath=str(path)) == {"FINISHED"}
    bpy.ops.wm.read_homefile(use_empty=True)
    assert bpy.ops.wm.open_mainfile(filepath=str(path)) == {"FINISHED"}
    obj = bpy.data.objects["Droplet"]
    assert (obj.droplet_protocol.table, obj.droplet.state, len(obj.data.shape_keys.key_blocks)) == saved
    image = bpy.data.images[f"{obj.name} Protocol"]
    assert image.packed_file is not None and tuple(image.size) == (900, 1000)


def test_a_hysteresis_loop_from_the_physics_panel_equals_the_engines(bpy, addon):
    """Advancing 110, receding 70 degrees on a uniform substrate (the Physics panel's hysteresis):
    inflating pins the line until the angle reaches 110, then it advances at 110; deflating pins it
    again until 70 (the cap formulas: the angle of a pinned cap rises with its volume)."""
    obj = free_droplet(bpy, young_deg=90.0)
    w = obj.droplet_wetting
    w.use_hysteresis, w.advancing_angle, w.receding_angle = True, math.radians(110), math.radians(70)
    volumes = [2.0944, 3.5, 5.0, 3.5, 2.0944, 1.2]
    assert bpy.ops.droplet.protocol(volumes=",".join(map(str, volumes))) == {"FINISHED"}
    states = json.loads(obj.droplet_protocol.table)
    # the same substrate as the engine's own: the angles as Blender's single-precision radians give them
    adv, rec, young = (math.degrees(x) for x in (w.advancing_angle, w.receding_angle, obj.droplet.young_angle))
    sub = engine(addon, "substrate").uniform_substrate(young, adv, rec)
    start = engine(addon, "droplet").droplet_from_json(obj.droplet.start_state).with_physics(
        contact_line="free", young_angle=young, substrate=sub)
    reference = engine(addon, "droplet.protocol").run_protocol(start, volumes, tol=obj.droplet.tolerance,
                                                              max_steps=obj.droplet.max_steps)
    for mine, ref in zip(states, reference.states, strict=True):
        assert mine["contact_angle_deg"]["mean"] == pytest.approx(ref["contact_angle_deg"]["mean"], abs=1e-9)
        assert mine["base_radius"]["mean"] == pytest.approx(ref["base_radius"]["mean"], rel=1e-9)
    angle = [s["contact_angle_deg"]["mean"] for s in states]
    radius = [s["base_radius"]["mean"] for s in states]
    assert all(69.5 < a < 110.5 for a in angle)
    assert angle[2] == pytest.approx(110.0, abs=0.5) and radius[2] > radius[0] + 0.05   # advanced at theta_A
    assert radius[3] == pytest.approx(radius[2], rel=5e-3) and angle[3] < 105.0          # pinned on the way down
    assert state(obj)["substrate"]["advancing_angle"] == pytest.approx(110.0)
