"""What every droplet operator shares: finding the droplet, greying out, reporting errors, adopting
a new state.

Errors a user can cause (bad values, a damaged stored state, no scipy) become one clear ERROR
report and a cancelled operator; from a script, bpy.ops raises RuntimeError with that message.
"""
from __future__ import annotations

from types import SimpleNamespace

from .. import bake, display, engine_link, records, running, settings, store
from ..engine_link import EngineUnavailable
from ..limits import InputError
from ..properties import solver_properties

USER_ERRORS = (InputError, EngineUnavailable, ValueError)


def set_poll_message(cls, message: str) -> None:
    """Explain why an operator is greyed out (Blender 4.0+; silently skipped on older versions)."""
    setter = getattr(cls, "poll_message_set", None)
    if setter is not None:
        setter(message)


def poll_droplet(cls, context, *, idle: bool = True) -> bool:
    """True if the active object is a droplet (or its control grid) and, if ``idle``, not being relaxed."""
    obj = store.active_droplet(context)
    if obj is None:
        set_poll_message(cls, store.not_a_droplet_message(context))
        return False
    if idle and running.session_of(obj) is not None:
        set_poll_message(cls, f"Droplet {obj.name!r} is being relaxed: wait, or press Esc to cancel")
        return False
    if getattr(context, "mode", "OBJECT") not in {"OBJECT", "EDIT_MESH"}:
        set_poll_message(cls, "Droplet operators work in Object Mode (or Edit Mode on the control grid)")
        return False
    return True


def poll_droplet_where(cls, context, condition, message: str, *, idle: bool = True) -> bool:
    """poll_droplet, and then ``condition(droplet_object)``, else greyed out with ``message``."""
    if not poll_droplet(cls, context, idle=idle):
        return False
    if not condition(store.active_droplet(context)):
        set_poll_message(cls, message)
        return False
    return True


def fail(op, exc: BaseException) -> set[str]:
    op.report({"ERROR"}, str(exc))
    return {"CANCELLED"}


def adopt(obj, drop, message: str) -> None:
    """Make ``drop`` the droplet's state (create, perturb, reset): remove a stale bake, store and show
    it, and record its statistics as not converged with ``message``."""
    bake.clear(obj)
    store.save(obj, drop)
    display.show(obj, drop)
    records.record_stats(obj, engine_link.droplet().diagnose(drop), converged=False, message=message)


class SolverProperties:
    """Mixin of the operators that run the solver (relax, step, bake): their poll, and operator
    properties synced with the droplet's settings.

    A property the caller set (a script argument, the redo panel) is written to the object; any
    other takes the object's value, so the redo panel shows what was used. The values are checked
    before anything is written, and ``guarded`` puts the settings back if the run is refused later:
    a refused call leaves the droplet exactly as it was.
    """
    SOLVER_FIELDS = tuple(solver_properties())

    @classmethod
    def poll(cls, context):
        return poll_droplet(cls, context)

    def chosen_settings(self, obj) -> dict:
        """The solver values this call uses: those the caller set, else the droplet's."""
        current = obj.droplet
        return {name: getattr(self, name) if self.properties.is_property_set(name) else getattr(current, name)
                for name in self.SOLVER_FIELDS}

    def sync_settings(self, obj) -> None:
        """Check the values this call uses (InputError naming the first bad one), then write them."""
        chosen = self.chosen_settings(obj)
        settings.check(SimpleNamespace(**chosen))
        for name, value in chosen.items():
            if self.properties.is_property_set(name):
                setattr(obj.droplet, name, value)
            else:
                setattr(self, name, value)

    def guarded(self, obj, action):
        """``action()`` after sync_settings; if either raises a user error, the droplet's solver
        settings are put back as they were before the error propagates."""
        before = {name: getattr(obj.droplet, name) for name in self.SOLVER_FIELDS}
        try:
            self.sync_settings(obj)
            return action()
        except USER_ERRORS:
            for name, value in before.items():
                setattr(obj.droplet, name, value)
            raise


class ModalRun:
    """The timer, progress bar and status-bar text of a modal droplet run (relax, protocol).

    The operator sets ``self._timer`` (``event_timer_add``) and ``self._uid`` (the droplet's uid,
    registered with ``running.start``) when its run starts; ``_finish`` undoes all of it.
    """

    def _status(self, context, text) -> None:
        workspace = getattr(context, "workspace", None)
        if workspace is not None:
            workspace.status_text_set(text)

    def _finish(self, context) -> None:
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        running.stop(self._uid)
        self._status(context, None)
        display.redraw(context)
