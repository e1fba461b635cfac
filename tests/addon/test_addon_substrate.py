"""Substrate objects in Blender: presets, JSON files and the colours of their maps, checked against
the engine's own ``Substrate.young_angle`` and against the patterns' closed forms."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from addon_helpers import activate, colors, create, point_floats, state, vertices

pytestmark = pytest.mark.bpy


def substrate_engine(addon):
    import importlib
    return importlib.import_module(addon.__name__ + ".engine.substrate")


def host(addon):
    import importlib
    return importlib.import_module(addon.__name__ + ".engine.host")


def add(bpy, **kwargs):
    assert bpy.ops.droplet.substrate_add(**kwargs) == {"FINISHED"}
    return next(o for o in bpy.data.objects if o.droplet_substrate.is_substrate and o.name.startswith(
        "Substrate " + kwargs.get("preset", "DISK").title()) and o == _newest(bpy))


def _newest(bpy):
    subs = [o for o in bpy.data.objects if o.droplet_substrate.is_substrate]
    return subs[-1] if subs else None


def test_disk_preset_shows_the_patch_angle_inside_and_the_background_outside(bpy, addon):
    sub = add(bpy, preset="DISK", radius=1.0, center=(0.5, -0.25), patch_angle=math.radians(30),
              background_angle=math.radians(100), size=2.0, resolution=101)
    assert len(sub.data.vertices) == 101 * 101
    xy = vertices(sub)[:, :2]
    assert np.allclose(np.abs(xy).max(axis=0), 2.0)
    angle = point_floats(sub.data, "young_angle")
    r = np.hypot(xy[:, 0] - 0.5, xy[:, 1] + 0.25)
    inside, outside = r < 1.0 - 1e-6, r > 1.0 + 1e-6
    assert inside.sum() > 1000 and outside.sum() > 1000
    np.testing.assert_allclose(angle[inside], 30.0, atol=1e-4)      # closed form: the disk
    np.testing.assert_allclose(angle[outside], 100.0, atol=1e-4)
    # colours: the engine's colour map of the engine's angles (violet 30, yellow 100)
    expected = host(addon).angle_rgba(angle, 30.0, 100.0)
    np.testing.assert_allclose(colors(sub.data, "wettability"), expected, atol=1e-6)
    assert not np.allclose(colors(sub.data, "wettability")[inside][0], colors(sub.data, "wettability")[outside][0])
    s = sub.droplet_substrate
    assert math.degrees(s.legend_low) == pytest.approx(30.0) and math.degrees(s.legend_high) == pytest.approx(100.0)
    assert s.source == "PRESET" and json.loads(s.spec)["patches"][0]["shape"] == "disk"


@pytest.mark.parametrize("preset, extra", [
    ("RING", {"inner_radius": 0.6, "outer_radius": 1.2}),
    ("STRIPES", {"width": 0.3, "period": 0.8, "stripe_angle": math.radians(30), "offset": 0.1}),
    ("CHECKERBOARD", {"period": 0.5}),
    ("PILLARS", {"side": 0.1, "pitch": 0.25}),
])
def test_every_preset_shows_the_engines_angles_at_every_vertex(bpy, addon, preset, extra):
    sub = add(bpy, preset=preset, patch_angle=math.radians(40), background_angle=math.radians(110),
              size=1.5, resolution=64, **extra)
    eng = substrate_engine(addon)
    reference = eng.substrate_from_dict(json.loads(sub.droplet_substrate.spec))
    xy = vertices(sub)[:, :2]
    angle = point_floats(sub.data, "young_angle")
    np.testing.assert_allclose(angle, reference.young_angle(xy[:, 0], xy[:, 1]), atol=1e-4)
    assert set(np.round(np.unique(angle), 3)) == {40.0, 110.0}     # both regions are on the plane


def test_ring_preset_against_its_closed_form(bpy):
    sub = add(bpy, preset="RING", inner_radius=0.6, outer_radius=1.2, patch_angle=math.radians(50),
              background_angle=math.radians(90), size=1.5, resolution=80)
    xy = vertices(sub)[:, :2]
    r = np.hypot(xy[:, 0], xy[:, 1])
    angle = point_floats(sub.data, "young_angle")
    ring = (r > 0.6 + 1e-6) & (r < 1.2 - 1e-6)
    off = (r < 0.6 - 1e-6) | (r > 1.2 + 1e-6)
    np.testing.assert_allclose(angle[ring], 50.0, atol=1e-4)
    np.testing.assert_allclose(angle[off], 90.0, atol=1e-4)


def test_polygon_preset_from_a_selected_outline(bpy):
    bpy.ops.mesh.primitive_plane_add(size=1.0, location=(0.2, 0.1, 0.0))  # a square outline
    outline = bpy.context.active_object
    sub = add(bpy, preset="POLYGON", patch_angle=math.radians(35), background_angle=math.radians(95),
              size=1.0, resolution=81)
    verts = json.loads(sub.droplet_substrate.spec)["patches"][0]["vertices"]
    assert len(verts) == 4
    np.testing.assert_allclose(sorted(map(tuple, np.round(verts, 9))),
                               sorted([(-0.3, -0.4), (0.7, -0.4), (0.7, 0.6), (-0.3, 0.6)]), atol=1e-6)
    xy = vertices(sub)[:, :2]
    angle = point_floats(sub.data, "young_angle")
    inside = (xy[:, 0] > -0.3 + 1e-6) & (xy[:, 0] < 0.7 - 1e-6) & (xy[:, 1] > -0.4 + 1e-6) & (xy[:, 1] < 0.6 - 1e-6)
    np.testing.assert_allclose(angle[inside], 35.0, atol=1e-4)
    np.testing.assert_allclose(angle[~inside & (np.abs(xy[:, 0] - 0.2) > 0.5 + 1e-6)], 95.0, atol=1e-4)
    assert outline.name in bpy.data.objects


def test_polygon_without_an_outline_says_what_to_select(bpy):
    with pytest.raises(RuntimeError, match="select exactly one mesh or curve object"):
        bpy.ops.droplet.substrate_add(preset="POLYGON")
    assert not any(o.droplet_substrate.is_substrate for o in bpy.data.objects)


def test_load_sets_the_active_droplets_substrate_and_updates_it(bpy, addon, tmp_path):
    drop = create(bpy, grid=12)
    path = tmp_path / "pattern.json"
    spec = {"young_angle": 100, "advancing_angle": 110, "receding_angle": 80,
            "patches": [{"shape": "disk", "center": [0, 0], "radius": 0.8, "young_angle": 30}]}
    path.write_text(json.dumps(spec))
    assert bpy.ops.droplet.substrate_load(filepath=str(path)) == {"FINISHED"}
    assert bpy.context.active_object == drop
    sub = drop.droplet_wetting.substrate
    assert sub is not None and sub.droplet_substrate.source == "FILE"
    assert json.loads(sub.droplet_substrate.spec) == spec
    assert "advancing_angle" in sub.data.attributes and "receding_angle" in sub.data.attributes
    xy = vertices(sub)[:, :2]
    far = np.hypot(xy[:, 0], xy[:, 1]) > 0.9
    np.testing.assert_allclose(point_floats(sub.data, "advancing_angle")[far], 110.0, atol=1e-4)
    np.testing.assert_allclose(point_floats(sub.data, "receding_angle")[far], 80.0, atol=1e-4)
    # a second file updates the same object
    spec2 = {"young_angle": 90, "patches": [{"shape": "checkerboard", "period": 0.5, "young_angle": 60}]}
    path.write_text(json.dumps(spec2))
    assert bpy.ops.droplet.substrate_load(filepath=str(path)) == {"FINISHED"}
    assert drop.droplet_wetting.substrate == sub
    assert json.loads(sub.droplet_substrate.spec) == spec2
    assert sum(o.droplet_substrate.is_substrate for o in bpy.data.objects) == 1
    # the droplet's physics takes the substrate at the next step, as the state JSON's "substrate"
    assert bpy.ops.droplet.step() == {"FINISHED"}
    stored = state(drop)["substrate"]
    eng = substrate_engine(addon)
    stored.pop("base_dir", None)
    assert eng.substrate_from_dict(stored).to_dict() == eng.substrate_from_dict(spec2).to_dict()


@pytest.mark.parametrize("content, message", [
    ("{not json", "is not a JSON substrate file"),
    ('{"young_angle": 100, "patches": [{"shape": "disk", "center": [0, 0], "radius": -1, "young_angle": 30}]}',
     r"patches\[0\]\.radius must be > 0"),
    ("[1, 2]", "must hold one JSON object"),
])
def test_a_bad_file_is_one_clear_error_and_changes_nothing(bpy, tmp_path, content, message):
    drop = create(bpy, grid=12)
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.droplet.substrate_load(filepath=str(path))
    assert drop.droplet_wetting.substrate is None
    assert not any(o.droplet_substrate.is_substrate for o in bpy.data.objects)


def test_the_picker_accepts_substrate_objects_only(bpy):
    drop = create(bpy, grid=12)
    add(bpy, preset="DISK", size=1.0, resolution=16)
    sub = drop.droplet_wetting.substrate
    assert sub is not None and sub.droplet_substrate.is_substrate     # the preset went to the active droplet
    prop = drop.droplet_wetting.bl_rna.properties["substrate"]
    assert prop.fixed_type.identifier == "Object"
    # the poll function rejects a plain mesh and the droplet itself
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    from bl_ext.user_default.droplet.droplet_addon.substrate.properties import _is_substrate  # noqa: E402
    assert _is_substrate(None, sub) and not _is_substrate(None, cube) and not _is_substrate(None, drop)


def test_save_and_reload_keeps_the_map_and_the_pick(bpy, tmp_path):
    drop = create(bpy, grid=12)
    sub = add(bpy, preset="STRIPES", width=0.3, period=0.8, size=1.0, resolution=32)
    drop.droplet_wetting.use_hysteresis = True
    drop.droplet_wetting.advancing_angle = math.radians(120)
    before = (sub.droplet_substrate.spec, colors(sub.data, "wettability"), sub.name)
    path = tmp_path / "substrate.blend"
    assert bpy.ops.wm.save_as_mainfile(filepath=str(path)) == {"FINISHED"}
    bpy.ops.wm.read_homefile(use_empty=True)
    assert bpy.ops.wm.open_mainfile(filepath=str(path)) == {"FINISHED"}
    drop, sub = bpy.data.objects["Droplet"], bpy.data.objects[before[2]]
    assert drop.droplet_wetting.substrate == sub and sub.droplet_substrate.spec == before[0]
    np.testing.assert_array_equal(colors(sub.data, "wettability"), before[1])
    assert drop.droplet_wetting.use_hysteresis
    assert math.degrees(drop.droplet_wetting.advancing_angle) == pytest.approx(120.0)
