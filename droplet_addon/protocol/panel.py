"""The Protocol panel (Droplet tab): volumes, run with progress, the last states, plot and CSV."""
from __future__ import annotations

import bpy

from .. import running, store
from ..panel import ORDER, NeedsDroplet
from . import plot_image
from .run import states_of

SHOWN_ROWS = 6


class DROPLET_PT_protocol(NeedsDroplet, bpy.types.Panel):
    bl_label = "Protocol"
    bl_idname = "DROPLET_PT_protocol"
    bl_order = ORDER["run"] + 5  # between Run and Display
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        obj = store.active_droplet(context)
        p = obj.droplet_protocol
        layout = self.layout
        session = running.session_of(obj)
        col = layout.column(align=True)
        col.use_property_split = True
        col.use_property_decorate = False
        col.enabled = session is None
        col.prop(p, "volumes")
        sub = col.column(align=True)
        sub.enabled = not p.volumes.strip()
        sub.prop(p, "volume_start")
        sub.prop(p, "volume_end")
        sub.prop(p, "count")
        col.prop(p, "frames_per_state")
        row = layout.row()
        row.operator_context = "INVOKE_DEFAULT"
        row.operator("droplet.protocol", icon="PLAY")
        if session is not None and hasattr(session, "volumes"):
            text = f"State {session.steps} of {session.max_steps}"
            if hasattr(layout, "progress"):
                layout.progress(factor=session.progress, type="BAR", text=text)
            else:
                layout.label(text=f"{text} ({100 * session.progress:.0f} %)")
            layout.label(text="Esc cancels", icon="CANCEL")
        try:
            states = states_of(obj)
        except ValueError as exc:
            layout.label(text=str(exc), icon="ERROR")
            return
        if not states:
            return
        box = layout.box()
        grid = box.grid_flow(columns=3, even_columns=True, align=True)
        for head in ("V", "angle", "radius"):
            grid.label(text=head)
        for s in states[-SHOWN_ROWS:]:
            grid.label(text=f"{s['volume']:.4g}")
            grid.label(text=f"{plot_image._stat(s, 'contact_angle_deg'):.2f}")
            grid.label(text=f"{plot_image._stat(s, 'base_radius'):.4g}")
        if len(states) > SHOWN_ROWS:
            box.label(text=f"last {SHOWN_ROWS} of {len(states)} states")
        if p.message:
            box.label(text=p.message, icon="INFO")
        row = layout.row(align=True)
        row.operator("droplet.protocol_plot", icon="GRAPH")
        row.operator("droplet.protocol_export_csv", text="CSV", icon="EXPORT")


CLASSES = (DROPLET_PT_protocol,)
