"""droplet.relax (to equilibrium: modal from the panel, synchronous from scripts) and droplet.step.

From the panel (invoke) the solver runs on a window timer: each tick does as many engine steps
as fit in about 30 ms (``engine.host.RelaxSession``), then updates the mesh and colours, the
status bar and the progress indicator. Esc or right-click restores exactly what was there before
the run (the stored state is only written when the run finishes); Ctrl+Z is swallowed while it
runs (undoing under a running solver would pull the object from under it). Called from a script
(execute) it runs to the end in one go, as does a modal run in background mode.
"""
from __future__ import annotations

import math

import bpy
from bpy.props import FloatProperty

from .. import bake, display, engine_link, records, running, settings, snapshot, store
from ..properties import add_properties, solver_properties
from .common import USER_ERRORS, ModalRun, SolverProperties, fail

TIMER_INTERVAL_S = 1.0 / 60.0


def commit(obj, solver) -> None:
    """Store the solver's final state, its step records and the statistics on the object."""
    store.save(obj, solver.state)
    records.append_history(obj, solver.history)
    records.record_stats(obj, solver.diagnostics, converged=solver.converged, message=solver.message)


def report_outcome(op, obj, solver) -> None:
    """INFO if the run converged, else WARNING: the solver's message and its step count."""
    op.report({"INFO"} if solver.converged else {"WARNING"},
              f"{obj.name}: {solver.message} after {solver.steps} steps")


def solver_for(obj):
    return settings.make_solver(obj, settings.with_settings(obj, store.load(obj)))


def advance_synchronously(op, context, advance):
    """Run ``advance(solver)`` on the active droplet's solver and store the outcome.

    Returns (object, solver), or the operator's CANCELLED result after reporting a user error.
    """
    obj = store.active_droplet(context)

    def run():
        solver = solver_for(obj)
        advance(solver)
        return solver

    try:
        solver = op.guarded(obj, run)  # nothing on the object changes before this succeeds
        bake.clear(obj)
        commit(obj, solver)
        display.show(obj, solver.state)
    except USER_ERRORS as exc:
        return None, fail(op, exc)
    return obj, solver


class DROPLET_OT_relax(ModalRun, SolverProperties, bpy.types.Operator):
    """Relax the droplet to its capillary equilibrium (Esc or right-click cancels and restores)"""
    bl_idname = "droplet.relax"
    bl_label = "Relax Droplet"
    bl_options = {"REGISTER", "UNDO"}

    budget_ms: FloatProperty(name="Tick Budget", default=30.0, min=1.0, max=1000.0, subtype="TIME",
                             options={"SKIP_SAVE"},
                             description="Milliseconds of solver work per timer tick in an interactive run")

    # --------------------------------------------------------------- synchronous (scripts)
    def execute(self, context):
        obj, solver = advance_synchronously(self, context, lambda s: s.run())
        if obj is None:
            return solver
        report_outcome(self, obj, solver)
        return {"FINISHED"}

    # --------------------------------------------------------------- modal (the panel)
    def invoke(self, context, event):
        if context.window is None:  # no window to put a timer on: run it through
            return self.execute(context)
        obj = store.active_droplet(context)
        before = snapshot.capture(obj)  # before the call's settings are written: Esc puts them back too
        try:
            solver = self.guarded(obj, lambda: solver_for(obj))
        except USER_ERRORS as exc:
            return fail(self, exc)
        self._name = obj.name_full
        self._uid = obj.droplet.uid
        self._session = engine_link.host().RelaxSession(
            solver, show=self._show, capture=lambda: before,
            restore=self._restore, budget_s=self.budget_ms / 1000.0)
        bake.clear(obj)  # the snapshot holds it; Esc brings it back
        wm = context.window_manager
        self._timer = wm.event_timer_add(TIMER_INTERVAL_S, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        running.start(self._uid, self._session)
        self._status(context, self._session.status())
        return {"RUNNING_MODAL"}

    def _object(self):
        obj = bpy.data.objects.get(self._name)
        return obj if store.is_droplet(obj) and obj.droplet.uid == self._uid else None

    def _show(self, drop) -> None:
        obj = self._object()
        if obj is not None and obj.mode == "OBJECT":
            obj.droplet.apex_height = display.show(obj, drop)

    def _restore(self, snap) -> None:
        obj = self._object()
        if obj is not None:
            snapshot.restore(obj, snap)

    def modal(self, context, event):
        if event.type in {"ESC", "RIGHTMOUSE"} and event.value == "PRESS":
            self._abort(context)
            self.report({"INFO"}, "Relaxation cancelled: the droplet is as it was before")
            return {"CANCELLED"}
        if event.type == "Z" and (event.ctrl or event.oskey):
            return {"RUNNING_MODAL"}  # no undo under a running solver
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        obj = self._object()
        if obj is None:
            self._finish(context)
            self.report({"WARNING"}, "Relaxation stopped: the droplet object is gone")
            return {"CANCELLED"}
        try:
            tick = self._session.tick()
        except USER_ERRORS as exc:
            self._abort(context)
            return fail(self, exc)
        if tick.records:
            rec = tick.records[-1]
            s = obj.droplet
            s.energy, s.volume, s.volume_rel_error = rec.energy, rec.volume, rec.volume_rel_error
            s.contact_angle = math.radians(rec.contact_angle_deg)
            s.message = f"relaxing: step {self._session.stepper.steps}"
        context.window_manager.progress_update(int(100 * self._session.progress))
        self._status(context, self._session.status())
        display.redraw(context)
        if not self._session.done:
            return {"RUNNING_MODAL"}
        solver = self._session.stepper
        try:
            commit(obj, solver)
        except USER_ERRORS as exc:
            self._abort(context)
            return fail(self, exc)
        self._finish(context)
        report_outcome(self, obj, solver)
        return {"FINISHED"}

    def _abort(self, context) -> None:
        """End the run and put back what was there before it."""
        self._session.cancel()
        self._finish(context)

    def cancel(self, context):  # Blender ends the modal run (window closed, file loaded)
        self._abort(context)


class DROPLET_OT_step(SolverProperties, bpy.types.Operator):
    """Take a single solver step (to watch the relaxation one step at a time)"""
    bl_idname = "droplet.step"
    bl_label = "Single Step"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj, solver = advance_synchronously(self, context, lambda s: s.step())
        if obj is None:
            return solver
        rec = solver.history[-1]
        self.report({"INFO"}, f"{obj.name}: step {obj.droplet.steps}, energy {rec.energy:.8g}, "
                              f"volume error {rec.volume_rel_error:.1e}")
        return {"FINISHED"}


add_properties(DROPLET_OT_relax, solver_properties)
add_properties(DROPLET_OT_step, solver_properties)
