"""droplet.bake: relax from the current state and record the evolution as shape keys (timeline playback)."""
from __future__ import annotations

import bpy
import numpy as np
from bpy.props import IntProperty

from .. import bake, store
from .common import USER_ERRORS, SolverProperties, fail, poll_droplet_where
from ..properties import add_properties, solver_properties
from .relax import solver_for


def pick(count: int, keys: int) -> list[int]:
    """At most ``keys`` indices out of ``count`` states, evenly spread, first and last always in."""
    if count <= keys:
        return list(range(count))
    return sorted(set(np.linspace(0, count - 1, keys).round().astype(int).tolist()))


class DROPLET_OT_bake(SolverProperties, bpy.types.Operator):
    """Relax from the current state and bake the evolution to shape keys, to play on the timeline or render.
    The droplet itself keeps its current state"""
    bl_idname = "droplet.bake"
    bl_label = "Bake to Shape Keys"
    bl_options = {"REGISTER", "UNDO"}

    max_keys: IntProperty(name="Max Keys", default=60, min=2, max=1000,
                          description="At most this many shape keys (recorded states, evenly spread)")
    frames_per_key: IntProperty(name="Frames per Key", default=4, min=1, max=1000,
                                description="Timeline frames between two recorded states")

    def relax_and_bake(self, obj, scene):
        """Relax a solver from the droplet's state, write the chosen states as shape keys; return
        (solver, vertex arrays written)."""
        solver = solver_for(obj)
        states = [store.load(obj)]  # key 0: what the user sees now (the solver first restores the volume)
        solver.run(callback=lambda s: states.append(s.state))
        chosen = pick(len(states), self.max_keys)
        frames = [store.tessellator(obj, states[i]).update(states[i]).vertices for i in chosen]
        names = [f"{bake.KEY_PREFIX}step {i}" for i in chosen]
        bake.write(obj, frames, names, scene.frame_start, self.frames_per_key)
        return solver, frames

    def execute(self, context):
        obj = store.active_droplet(context)
        scene = context.scene
        try:
            solver, frames = self.guarded(obj, lambda: self.relax_and_bake(obj, scene))
        except USER_ERRORS as exc:
            return fail(self, exc)
        first = scene.frame_start
        last = first + self.frames_per_key * (len(frames) - 1)
        scene.frame_end = max(scene.frame_end, last)  # the timeline plays the whole bake
        self.report({"INFO"}, f"Baked {len(frames)} shape keys of {solver.steps} steps on frames "
                              f"{first}-{last} ({solver.message})")
        return {"FINISHED"}


class DROPLET_OT_bake_clear(bpy.types.Operator):
    """Remove the baked shape keys and their animation"""
    bl_idname = "droplet.bake_clear"
    bl_label = "Clear Bake"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return poll_droplet_where(cls, context, bake.has_bake, "Nothing baked on this droplet")

    def execute(self, context):
        bake.clear(store.active_droplet(context))
        return {"FINISHED"}


add_properties(DROPLET_OT_bake, solver_properties)
