"""droplet.reset: back to the unperturbed start the droplet was created with (history cleared)."""
from __future__ import annotations

import bpy

from .. import store
from .common import USER_ERRORS, adopt, fail, poll_droplet_where


class DROPLET_OT_reset(bpy.types.Operator):
    """Reset the droplet to the unperturbed shape it was created with (clears the history)"""
    bl_idname = "droplet.reset"
    bl_label = "Reset Droplet"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return poll_droplet_where(cls, context, lambda obj: bool(obj.droplet.start_state),
                                  "This droplet has no stored start to reset to")

    def execute(self, context):
        obj = store.active_droplet(context)
        try:
            drop = store.load_start(obj)
            obj.droplet.history = ""
            obj.droplet.steps = 0
            adopt(obj, drop, "reset to start")
        except USER_ERRORS as exc:
            return fail(self, exc)
        return {"FINISHED"}
