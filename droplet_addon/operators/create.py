"""droplet.create: a new droplet object (tessellated NURBS surface) and its control-grid object."""
from __future__ import annotations

import math
import uuid

import bpy

from .. import display, engine_link, limits, material, settings, versioning
from ..limits import InputError
from ..properties import add_properties, create_properties, draw_create_options
from .common import USER_ERRORS, adopt, fail, set_poll_message


def build_droplet(op):
    """The engine Droplet the operator's properties ask for (checked; errors name the property)."""
    eng = engine_link.droplet()
    grid = int(limits.check_range("grid", op.grid, limits.GRID))
    degree = int(limits.check_range("degree", op.degree, limits.DEGREE))
    if degree > grid - 1:
        raise InputError(f"degree must be at most grid - 1 = {grid - 1} for a {grid} x {grid} grid, "
                         f"got {degree}")
    by_volume = op.size_by in {"VOLUME", "VOLUME_ANGLE"}
    by_angle = op.size_by in {"ANGLE", "VOLUME_ANGLE"}
    radius = (None if op.size_by == "VOLUME_ANGLE"
              else limits.check_range("base_radius", op.base_radius, limits.LENGTH, "(length)"))
    volume = limits.check_range("volume", op.volume, limits.VOLUME, "(length^3)") if by_volume else None
    if op.shape == "DOME":
        if by_angle:
            raise InputError("size_by: a quartic dome is sized by its half width and volume (or height), "
                             "not by a contact angle")
        return eng.quartic_dome(grid=grid, degree=degree, half_width=radius, volume=volume)
    angle = (limits.check_angle("contact_angle", op.contact_angle, limits.CONTACT_ANGLE_DEG) if by_angle
             else None if by_volume else 90.0)
    return eng.spherical_cap(grid=grid, degree=degree, base_radius=radius, volume=volume, contact_angle=angle)


def new_droplet_objects(context, drop, name: str = "Droplet"):
    """Link a surface object and its control grid (a child) into the active collection; return the surface."""
    collection = context.collection or context.scene.collection
    obj = bpy.data.objects.new(name, bpy.data.meshes.new(name))
    cage = bpy.data.objects.new(f"{name} Grid", bpy.data.meshes.new(f"{name} Grid"))
    collection.objects.link(obj)
    collection.objects.link(cage)
    obj.location = context.scene.cursor.location
    cage.parent = obj
    cage.display_type = "WIRE"
    cage.show_in_front = True
    cage.hide_render = True
    obj.data.materials.append(material.curvature_material())
    s = obj.droplet
    s.role, s.uid, s.partner = "SURFACE", uuid.uuid4().hex, cage
    s.version = versioning.SETTINGS_VERSION
    cage.droplet.role, cage.droplet.uid, cage.droplet.partner = "CAGE", s.uid, obj
    settings.adopt_physics(obj, drop)
    adopt(obj, drop, "created")  # display.show builds both meshes: they have no vertices yet
    s.start_state = s.state
    return obj


class DROPLET_OT_create(bpy.types.Operator):
    """Create a droplet: a NURBS surface lofted through a grid of data points, with its control grid"""
    bl_idname = "droplet.create"
    bl_label = "Create Droplet"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            set_poll_message(cls, "Create a droplet in Object Mode")
            return False
        return True

    def execute(self, context):
        try:
            drop = build_droplet(self)
            for obj in context.selected_objects:
                obj.select_set(False)
            obj = new_droplet_objects(context, drop)
        except USER_ERRORS as exc:
            return fail(self, exc)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        display.use_attribute_colors(context)
        m, n = drop.shape
        self.report({"INFO"}, f"Created {obj.name!r}: {drop.layout} {m} x {n} grid, degree {drop.degree}, "
                              f"volume {drop.physics.volume:.6g}, "
                              f"contact angle {math.degrees(obj.droplet.contact_angle):.2f} deg")
        return {"FINISHED"}

    def draw(self, context):
        draw_create_options(self.layout, self)


add_properties(DROPLET_OT_create, create_properties)
