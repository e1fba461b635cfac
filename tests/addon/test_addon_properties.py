"""Every solver option is a Blender property with a tooltip, a unit where it is physical, and the
range the README documents, on the droplet's settings and on each operator that takes it."""
from __future__ import annotations

import math

import pytest

pytestmark = pytest.mark.bpy

# name: (type, expected soft range in the property's own units, how its unit shows)
SOLVER_OPTIONS = {
    "method": ("ENUM", None, None),
    "contact_line": ("ENUM", None, None),
    "young_angle": ("FLOAT", (math.radians(1.0), math.radians(179.0)), ("ANGLE", "ROTATION")),
    "gravity": ("FLOAT", (-100.0, 100.0), "1/length^2"),   # Blender has no unit of inverse area
    "tolerance": ("FLOAT", (1e-14, 0.1), "relative"),      # dimensionless: the tooltip says of what
    "max_steps": ("INT", (1, 100000), None),               # a count
}
OWNERS = ("Object.droplet", "droplet.relax", "droplet.step", "droplet.bake")


def rna_of(bpy, owner):
    if owner == "Object.droplet":
        return bpy.types.Object.bl_rna.properties["droplet"].fixed_type  # the DropletSettings group
    return getattr(bpy.ops.droplet, owner.split(".")[1]).get_rna_type()


@pytest.mark.parametrize("owner", OWNERS)
@pytest.mark.parametrize("name", sorted(SOLVER_OPTIONS))
def test_solver_option_has_tooltip_unit_and_range(bpy, owner, name):
    kind, bounds, unit = SOLVER_OPTIONS[name]
    prop = rna_of(bpy, owner).properties[name]
    assert prop.type == kind
    assert len(prop.description.split()) >= 4, f"{owner}.{name}: tooltip {prop.description!r}"
    if kind == "ENUM":
        items = prop.enum_items
        assert len(items) >= 2 and all(len(item.description.split()) >= 4 for item in items)
        return
    hard = (prop.hard_min, prop.hard_max)
    soft = (prop.soft_min, prop.soft_max)
    limited = soft if soft != hard else hard  # soft limits are the sliders' (operators report the rest)
    assert limited == (pytest.approx(bounds[0], rel=1e-6), pytest.approx(bounds[1], rel=1e-6)), (owner, name)
    if isinstance(unit, tuple):
        assert (prop.subtype, prop.unit) == unit
    elif unit is not None:
        assert unit in prop.description


def test_the_panels_tolerance_field_is_the_tolerance_as_a_power_of_ten(bpy):
    """A float field shows at most 6 decimals (1e-7 read "0.00"): the panel edits log10(tolerance)."""
    assert bpy.ops.droplet.create(grid=8) == {"FINISHED"}
    s = bpy.context.active_object.droplet
    assert s.tolerance == pytest.approx(1e-7, rel=1e-6) and s.tolerance_log10 == pytest.approx(-7.0, abs=1e-6)
    s.tolerance_log10 = -9.5
    assert s.tolerance == pytest.approx(10 ** -9.5, rel=1e-6)
    prop = s.bl_rna.properties["tolerance_log10"]
    assert (prop.soft_min, prop.soft_max) == (pytest.approx(-14.0), pytest.approx(-1.0))
    assert bpy.ops.droplet.relax() == {"FINISHED"} and "tol 3e-10" in s.message


def test_every_angle_on_the_blender_side_is_an_angle_property(bpy):
    """Radians with subtype ANGLE (the UI shows degrees), statistics included."""
    settings = rna_of(bpy, "Object.droplet")
    tool = bpy.types.Scene.bl_rna.properties["droplet_tool"].fixed_type
    create = bpy.ops.droplet.create.get_rna_type()
    for rna in (settings, tool, create, *(rna_of(bpy, o) for o in OWNERS[1:])):
        for prop in rna.properties:
            if "angle" in prop.identifier:
                assert (prop.type, prop.subtype, prop.unit) == ("FLOAT", "ANGLE", "ROTATION"), prop.identifier
