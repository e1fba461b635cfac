"""Save, reopen, relax further; undo's effect on the cache (here the property rollback an undo
does is applied directly; test_addon_undo.py runs bpy.ops.ed.undo itself, and the Xvfb test
presses Ctrl+Z)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from addon_helpers import activate, create, points, state, vertices

pytestmark = pytest.mark.bpy


def test_save_reopen_and_relax_further_with_two_droplets(bpy, tmp_path):
    a = create(bpy, grid=16)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.06, width=0.3)
    bpy.ops.droplet.relax(max_steps=3)
    b = create(bpy, grid=12, size_by="ANGLE", contact_angle=math.radians(60.0))
    bpy.ops.droplet.relax(gravity=1.0)
    saved = {o.name: (o.droplet.state, vertices(o), o.droplet.history, o.droplet.steps) for o in (a, b)}
    path = tmp_path / "droplets.blend"
    assert bpy.ops.wm.save_as_mainfile(filepath=str(path)) == {"FINISHED"}
    bpy.ops.wm.read_homefile(use_empty=True)
    assert "Droplet" not in bpy.data.objects
    assert bpy.ops.wm.open_mainfile(filepath=str(path)) == {"FINISHED"}
    a, b = bpy.data.objects["Droplet"], bpy.data.objects["Droplet.001"]
    for o in (a, b):
        st, mesh, hist, steps = saved[o.name]
        assert o.droplet.state == st and o.droplet.history == hist and o.droplet.steps == steps
        np.testing.assert_array_equal(vertices(o), mesh)
        assert o.droplet.partner.name in bpy.data.objects and o.droplet.partner.droplet.partner == o
        assert len(o.data.color_attributes["curvature"].data) == len(o.data.vertices)
    activate(bpy, a)
    assert a.droplet.max_steps == 3                      # the settings came back with the file too
    assert bpy.ops.droplet.relax(max_steps=500) == {"FINISHED"}
    assert a.droplet.converged and a.droplet.steps > 3
    assert [r["step"] for r in json.loads(a.droplet.history)] == list(range(1, a.droplet.steps + 1))
    assert a.droplet.apex_height == pytest.approx(1.0, rel=1e-4)
    assert b.droplet.state == saved[b.name][0]                      # b untouched by a's run
    assert state(b)["physics"]["gravity"] == 1.0
    activate(bpy, b)
    assert bpy.ops.droplet.relax() == {"FINISHED"} and b.droplet.steps >= saved[b.name][3]


def test_rolled_back_state_is_used_not_the_cached_one(bpy):
    """What undo does to the object (older state string and token) must win over the cache."""
    obj = create(bpy, grid=12)
    before_state, before_token = obj.droplet.state, obj.droplet.token
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.06, width=0.3)
    perturbed = points(obj)
    obj.droplet.state, obj.droplet.token = before_state, before_token  # the rollback
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.0, width=0.3)     # re-lofts what is stored
    np.testing.assert_allclose(points(obj), np.asarray(json.loads(before_state)["points"]), atol=1e-15)
    assert not np.allclose(points(obj), perturbed)


def test_cache_is_dropped_on_file_load_and_undo_handlers(bpy, addon):
    import sys
    store = sys.modules[f"{addon.__name__}.droplet_addon.store"]
    create(bpy, grid=10)
    assert store._cache
    for handler in bpy.app.handlers.undo_post:
        if getattr(handler, "__module__", "").startswith(addon.__name__):
            handler(bpy.context.scene)
    assert not store._cache
    bpy.ops.droplet.step()
    assert store._cache
    bpy.ops.wm.read_homefile(use_empty=True)
    assert not store._cache


def test_duplicated_droplet_is_independent_of_its_original(bpy):
    a = create(bpy, grid=10)
    bpy.ops.object.select_all(action="DESELECT")
    activate(bpy, a)
    bpy.ops.object.duplicate()
    b = bpy.context.active_object
    assert b is not a and b.droplet.uid == a.droplet.uid  # a copy shares the id, but not the cache entry
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.06, width=0.3)
    assert b.droplet.state != a.droplet.state
    activate(bpy, a)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.0, width=0.3)
    np.testing.assert_allclose(points(a), np.asarray(json.loads(a.droplet.start_state)["points"]), atol=1e-15)


def test_a_file_from_before_the_settings_version_gets_its_contact_angle_in_radians(bpy, tmp_path):
    """Version 0 files stored the statistic contact_angle in degrees: loading converts it once."""
    obj = create(bpy, size_by="ANGLE", contact_angle=math.radians(60.0), grid=12)
    assert obj.droplet.version == 1
    radians = obj.droplet.contact_angle
    assert radians == pytest.approx(math.radians(60.0), abs=1e-3)
    obj.droplet.version, obj.droplet.contact_angle = 0, math.degrees(radians)  # as an old file has it
    path = tmp_path / "old.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    loaded = bpy.data.objects["Droplet"]
    assert loaded.droplet.version == 1 and loaded.droplet.contact_angle == pytest.approx(radians, rel=1e-6)
    bpy.ops.wm.save_as_mainfile(filepath=str(path))                 # converted once, not on every load
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert bpy.data.objects["Droplet"].droplet.contact_angle == pytest.approx(radians, rel=1e-6)


def test_an_old_droplet_not_seen_by_the_load_handler_is_converted_when_an_operator_reads_it(bpy, tmp_path):
    obj = create(bpy, grid=10)
    radians = obj.droplet.contact_angle
    obj.droplet.version, obj.droplet.contact_angle = 0, math.degrees(radians)  # e.g. appended from an old file
    assert bpy.ops.droplet.export_nurbs(filepath=str(tmp_path / "n.json")) == {"FINISHED"}
    assert obj.droplet.version == 1 and obj.droplet.contact_angle == pytest.approx(radians, rel=1e-6)
