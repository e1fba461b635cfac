"""Helpers for host applications (the Blender add-on): pure numpy, no bpy.

- ``colormap``: a diverging colour map for curvature, centred on the mean, with its legend;
- ``session``: a cancellable relaxation run in time slices (the modal operator's logic);
- ``history``: the per-step records as CSV text.
"""
from .colormap import (COLOR_KINDS, ColorLegend, curvature_colors, diverging_rgba, legend_for,
                       principal_curvatures)
from .history import HISTORY_FIELDS, history_csv
from .session import RelaxSession, TickBudget, TickReport, status_text, tolerance_progress

__all__ = ["COLOR_KINDS", "ColorLegend", "curvature_colors", "diverging_rgba", "legend_for",
           "principal_curvatures",
           "HISTORY_FIELDS", "history_csv", "RelaxSession", "TickBudget", "TickReport", "status_text",
           "tolerance_progress"]
