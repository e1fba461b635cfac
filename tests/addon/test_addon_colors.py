"""The "curvature" colour attribute, its legend, the raw curvature attributes and the viewport."""
from __future__ import annotations

import numpy as np
import pytest

from addon_helpers import colors, create, point_floats

pytestmark = pytest.mark.bpy


def perturbed(bpy):
    obj = create(bpy, grid=20)
    assert bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.1, width=0.3) == {"FINISHED"}
    return obj


def field(obj, kind):
    H = point_floats(obj.data, "curvature_mean").astype(float)
    K = point_floats(obj.data, "curvature_gaussian").astype(float)
    disc = np.sqrt(np.maximum(H * H - K, 0))  # k^2 - 2Hk + K = 0
    return {"MEAN": H, "GAUSSIAN": K, "K1": H + disc, "K2": H - disc}[kind]


def auto_range(values):
    """The automatic range: 2nd to 98th percentile, at least +-0.1 % of the mean."""
    lo, hi = np.percentile(values, [2, 98])
    floor = 1e-3 * abs(values.mean())
    return min(lo, values.mean() - floor), max(hi, values.mean() + floor)


def test_curvature_is_a_float_color_point_attribute_one_rgba_per_vertex(bpy):
    obj = perturbed(bpy)
    mesh = obj.data
    attr = mesh.color_attributes["curvature"]
    assert attr.data_type == "FLOAT_COLOR" and attr.domain == "POINT"
    c = colors(mesh)
    assert c.shape == (len(mesh.vertices), 4)
    assert np.all((c >= 0) & (c <= 1)) and np.all(c[:, 3] == 1)
    assert mesh.color_attributes.active_color.name == "curvature"
    for name in ("curvature_mean", "curvature_gaussian"):
        raw = mesh.attributes[name]
        assert raw.data_type == "FLOAT" and raw.domain == "POINT" and len(raw.data) == len(mesh.vertices)


@pytest.mark.parametrize("kind", ["MEAN", "GAUSSIAN", "K1", "K2"])
def test_automatic_legend_is_the_range_of_the_shown_curvature(bpy, kind):
    obj = perturbed(bpy)
    obj.droplet.curvature_kind = kind  # recolours through the property's update
    values = field(obj, kind)
    s = obj.droplet
    assert s.legend_kind == kind.lower()
    lo, hi = auto_range(values)
    assert s.legend_low == pytest.approx(lo, rel=1e-5, abs=1e-6)
    assert s.legend_high == pytest.approx(hi, rel=1e-5, abs=1e-6)
    assert s.legend_center == pytest.approx(values.mean(), rel=1e-5, abs=1e-6)
    assert s.legend_low < s.legend_center < s.legend_high
    c = colors(obj.data)
    np.testing.assert_allclose(c[values <= lo], np.broadcast_to(s.color_low, c[values <= lo].shape),
                               atol=2e-3)
    np.testing.assert_allclose(c[values >= hi], np.broadcast_to(s.color_high, c[values >= hi].shape),
                               atol=2e-3)
    assert abs(np.mean((values > lo) & (values < hi)) - 0.96) < 0.01
    assert s.color_low[2] > s.color_low[0] and s.color_high[0] > s.color_high[2]
    # ordering: a vertex with a larger value is never bluer in the warm half
    warm = values > s.legend_center
    order = np.argsort(values[warm])
    assert np.all(np.diff(c[warm][order][:, 2]) <= 1e-3)


@pytest.mark.parametrize("kind", ["K1", "K2"])
def test_a_step_colours_the_principal_curvature_of_its_new_shape(bpy, kind):
    obj = perturbed(bpy)
    obj.droplet.curvature_kind = kind
    before = obj.droplet.legend_high
    assert bpy.ops.droplet.step() == {"FINISHED"}  # colours written with the tessellation's k1, k2
    values = field(obj, kind)                      # ... and recomputed here from the stored H and K
    s = obj.droplet
    assert s.legend_kind == kind.lower() and s.legend_high != before
    lo, hi = auto_range(values)
    assert (s.legend_low, s.legend_high) == (pytest.approx(lo, rel=1e-5), pytest.approx(hi, rel=1e-5))
    assert s.legend_center == pytest.approx(values.mean(), rel=1e-5)


def test_fixed_range_is_shown_and_saturates(bpy):
    obj = perturbed(bpy)
    s = obj.droplet
    s.range_low, s.range_high = 0.9, 1.1
    s.range_mode = "FIXED"
    assert (s.legend_low, s.legend_high) == (pytest.approx(0.9), pytest.approx(1.1))
    H = field(obj, "MEAN")
    c = colors(obj.data)
    assert H.max() > 1.1 and H.min() < 0.9  # the bump goes past both ends
    np.testing.assert_allclose(c[H >= 1.1], np.broadcast_to(s.color_high, c[H >= 1.1].shape), atol=1e-6)
    np.testing.assert_allclose(c[H <= 0.9], np.broadcast_to(s.color_low, c[H <= 0.9].shape), atol=1e-6)
    s.range_mode = "AUTO"
    assert s.legend_high == pytest.approx(auto_range(H)[1], rel=1e-5)


def test_colours_follow_the_relaxation(bpy):
    obj = perturbed(bpy)
    spread_before = obj.droplet.legend_high - obj.droplet.legend_low
    assert bpy.ops.droplet.relax() == {"FINISHED"}
    H = field(obj, "MEAN")
    assert obj.droplet.legend_high - obj.droplet.legend_low < 0.05 * spread_before
    assert obj.droplet.legend_high == pytest.approx(auto_range(H)[1], rel=1e-5)
    np.testing.assert_allclose(H, 1.0, atol=1e-2)  # back to the unit hemisphere (20 x 20 grid)


def test_viewport_switched_to_attribute_colours(bpy):
    bpy.ops.wm.read_homefile(use_empty=False)  # the default screen layout with a 3D view
    create(bpy)
    spaces = [sp for sc in bpy.data.screens for a in sc.areas if a.type == "VIEW_3D"
              for sp in a.spaces if sp.type == "VIEW_3D"]
    assert spaces and all(sp.shading.color_type == "VERTEX" for sp in spaces)
    assert bpy.context.scene.display.shading.color_type == "VERTEX"
