"""droplet.export_history (CSV, one row per solver step) and droplet.export_nurbs (the surface as JSON)."""
from __future__ import annotations

import json
from pathlib import Path

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper

from .. import engine_link, records, store
from ..limits import InputError
from .common import USER_ERRORS, fail, poll_droplet, poll_droplet_where


def _write(path: str, text: str) -> Path:
    target = Path(bpy.path.abspath(path))
    if not target.parent.is_dir():
        raise InputError(f"filepath: folder {str(target.parent)!r} does not exist")
    target.write_text(text, encoding="utf-8")
    return target


class _DropletExport(ExportHelper):
    """Mixin: write ``contents(obj)`` of the active droplet to the chosen file and say what was written."""
    bl_options = {"REGISTER"}

    def contents(self, obj) -> tuple[str, str]:
        """(file text, what it is for the report)."""
        raise NotImplementedError

    def execute(self, context):
        obj = store.active_droplet(context)
        try:
            text, what = self.contents(obj)
            path = _write(self.filepath, text)
        except (*USER_ERRORS, OSError) as exc:
            return fail(self, exc)
        self.report({"INFO"}, f"Wrote {what} to {path}")
        return {"FINISHED"}


class DROPLET_OT_export_history(_DropletExport, bpy.types.Operator):
    """Export the relaxation history (one CSV row per solver step: energy, volume, contact angle, ...)"""
    bl_idname = "droplet.export_history"
    bl_label = "Export History (CSV)"
    filename_ext = ".csv"
    filter_glob: StringProperty(default="*.csv", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        return poll_droplet_where(cls, context, lambda obj: obj.droplet.steps > 0,
                                  "No history yet: relax or step the droplet first", idle=False)

    def contents(self, obj):
        rows = records.history(obj)
        return engine_link.host().history_csv(rows), f"{len(rows)} steps"


def nurbs_document(obj, drop) -> dict:
    """The exported JSON: the lofted NURBS surface plus what it is (grid, layout, physics)."""
    eng = engine_link.droplet()
    ph = drop.physics
    return {
        "format": "droplet-nurbs", "version": 1, "object": obj.name,
        "layout": drop.layout, "grid": list(drop.shape), "degree": drop.degree,
        "physics": {"volume": ph.volume, "contact_line": ph.contact_line, "young_angle_deg": ph.young_angle,
                    "gravity": ph.gravity},
        "steps": obj.droplet.steps,
        "surface": eng.surface_to_dict(drop.surface),
    }


class DROPLET_OT_export_nurbs(_DropletExport, bpy.types.Operator):
    """Export the droplet's NURBS surface (control points, weights, knots, degrees) as JSON"""
    bl_idname = "droplet.export_nurbs"
    bl_label = "Export NURBS (JSON)"
    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        return poll_droplet(cls, context, idle=False)

    def contents(self, obj):
        return json.dumps(nurbs_document(obj, store.load(obj))), f"the NURBS surface of {obj.name!r}"
