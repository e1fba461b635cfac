"""The sidebar tab "Droplet" in the 3D view: Create, Perturb, Physics, Run, Display, Export.

Buttons pass the panel's settings to the operators explicitly, so the redo panel shows and can
change them; the operators' poll() greys out what does not apply (no droplet, a run in progress).
"""
from __future__ import annotations

import textwrap

import bpy

from . import bake, engine_link, running, store
from .substrate import panel as substrate_panel
from .properties import create_properties, draw_create_options, draw_perturb_options, perturb_properties


class _DropletPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Droplet"


class _NeedsDroplet(_DropletPanel):
    @classmethod
    def poll(cls, context):
        return store.active_droplet(context) is not None

    def settings_layout(self, context):
        """The active droplet, its settings and this panel's layout with property-split columns."""
        obj = store.active_droplet(context)
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        return obj, obj.droplet, layout


class DROPLET_PT_create(_DropletPanel, bpy.types.Panel):
    bl_label = "Create"
    bl_idname = "DROPLET_PT_create"

    def draw(self, context):
        layout = self.layout
        problem = engine_link.problem()
        if problem:
            box = layout.box()
            box.alert = True
            for line in textwrap.wrap(problem, 40):
                box.label(text=line)
        tool = context.scene.droplet_tool
        draw_create_options(layout, tool)
        op = layout.operator("droplet.create", icon="MESH_UVSPHERE")
        for name in create_properties():
            setattr(op, name, getattr(tool, name))


class DROPLET_PT_perturb(_NeedsDroplet, bpy.types.Panel):
    bl_label = "Perturb"
    bl_idname = "DROPLET_PT_perturb"

    def draw(self, context):
        layout = self.layout
        tool = context.scene.droplet_tool
        draw_perturb_options(layout, tool, prefix="perturb_")
        op = layout.operator("droplet.perturb", icon="MOD_NOISE")
        for name in perturb_properties():
            setattr(op, name, getattr(tool, "perturb_" + name))


class DROPLET_PT_physics(_NeedsDroplet, bpy.types.Panel):
    bl_label = "Physics"
    bl_idname = "DROPLET_PT_physics"

    def draw(self, context):
        obj, s, layout = self.settings_layout(context)
        layout.enabled = running.session_of(obj) is None
        for name in ("method", "contact_line", "young_angle", "gravity"):
            layout.prop(s, name)
        substrate_panel.draw_wetting(layout, obj)  # the substrate picker and hysteresis angles
        row = layout.row(align=True)
        row.prop(s, "tolerance")
        row.label(text=f"{s.tolerance:.1e}")  # the field shows at most 6 decimals
        layout.prop(s, "max_steps")
        row = layout.row()
        row.label(text="Target Volume")
        row.label(text=f"{s.target_volume:.6g}")


class DROPLET_PT_run(_NeedsDroplet, bpy.types.Panel):
    bl_label = "Run"
    bl_idname = "DROPLET_PT_run"

    def draw(self, context):
        obj = store.active_droplet(context)
        s = obj.droplet
        layout = self.layout
        session = running.session_of(obj)
        col = layout.column(align=True)
        col.operator_context = "INVOKE_DEFAULT"
        col.operator("droplet.relax", icon="PLAY")
        row = col.row(align=True)
        row.operator("droplet.step", icon="FRAME_NEXT")
        row.operator("droplet.reset", icon="LOOP_BACK")
        row = col.row(align=True)
        row.operator("droplet.bake", icon="SHAPEKEY_DATA")
        row.operator("droplet.bake_clear", text="", icon="X")
        if session is not None:
            where = f"Step {session.stepper.steps} of at most {session.stepper.max_steps}"
            if hasattr(layout, "progress"):  # Blender 4.0+
                layout.progress(factor=session.progress, type="BAR", text=where)
            else:
                layout.label(text=f"{where} ({100 * session.progress:.0f} %)")
            layout.label(text="Esc or right-click cancels", icon="CANCEL")
        box = layout.box()
        grid = box.grid_flow(columns=2, even_columns=True)
        rows = [("Steps", f"{s.steps + (session.stepper.steps if session else 0)}"),
                ("Energy", f"{s.energy:.8g}"), ("Volume", f"{s.volume:.8g}"),
                ("Volume error", f"{s.volume_rel_error:.1e}"),
                ("Contact angle", f"{s.contact_angle:.3f} deg"), ("Apex height", f"{s.apex_height:.6g}")]
        for label, value in rows:
            grid.label(text=label)
            grid.label(text=value)
        if s.message:
            box.label(text=s.message, icon="CHECKMARK" if s.converged else "INFO")
        if bake.has_bake(obj):
            layout.label(text="Baked: play the timeline", icon="SHAPEKEY_DATA")


class DROPLET_PT_display(_NeedsDroplet, bpy.types.Panel):
    bl_label = "Display"
    bl_idname = "DROPLET_PT_display"

    def draw(self, context):
        obj, s, layout = self.settings_layout(context)
        layout.prop(s, "curvature_kind")
        layout.prop(s, "range_mode")
        if s.range_mode == "FIXED":
            col = layout.column(align=True)
            col.prop(s, "range_low")
            col.prop(s, "range_high")
        row = layout.row()
        row.enabled = running.session_of(obj) is None  # a cancelled run restores the mesh it had
        row.prop(s, "resolution")
        cage = store.cage_of(obj)
        if cage is not None:
            layout.prop(cage, "hide_viewport", text="Hide Control Grid")
        box = layout.box()
        box.label(text=f"Legend: {s.legend_kind or 'curvature'} curvature")
        row = box.row(align=True)
        for value, color in ((s.legend_low, "color_low"), (s.legend_center, "color_center"),
                             (s.legend_high, "color_high")):
            col = row.column(align=True)
            col.enabled = False
            col.prop(s, color, text="")
            col.label(text=f"{value:.5g}")


class DROPLET_PT_export(_NeedsDroplet, bpy.types.Panel):
    bl_label = "Export"
    bl_idname = "DROPLET_PT_export"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        col = self.layout.column(align=True)
        col.operator("droplet.export_history", icon="EXPORT")
        col.operator("droplet.export_nurbs", icon="EXPORT")


CLASSES = (DROPLET_PT_create, DROPLET_PT_perturb, DROPLET_PT_physics, DROPLET_PT_run, DROPLET_PT_display,
           DROPLET_PT_export)
