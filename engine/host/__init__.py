"""Helpers for host applications (the Blender add-on): pure numpy, no bpy.

- ``colormap``: a diverging colour map for curvature, centred on the mean, with its legend;
- ``session``: a cancellable relaxation run in time slices (the modal operator's logic);
- ``history``: the per-step records as CSV text;
- ``angle_colors``: a sequential colour map of contact angles (a substrate's wettability map);
- ``raster_plot``: line plots drawn with numpy (a protocol's angle and radius against volume);
- ``state_table``: a protocol's recorded states as CSV text.
"""
from .angle_colors import angle_legend, angle_range, angle_rgba
from .colormap import (COLOR_KINDS, ColorLegend, curvature_colors, diverging_rgba, legend_for,
                       principal_curvatures)
from .history import HISTORY_FIELDS, history_csv
from .raster_plot import protocol_plot
from .session import RelaxSession, TickBudget, TickReport, status_text, tolerance_progress
from .state_table import jump_volumes, states_csv

__all__ = ["angle_legend", "angle_range", "angle_rgba", "protocol_plot", "jump_volumes", "states_csv",
           "COLOR_KINDS", "ColorLegend", "curvature_colors", "diverging_rgba", "legend_for",
           "principal_curvatures",
           "HISTORY_FIELDS", "history_csv", "RelaxSession", "TickBudget", "TickReport", "status_text",
           "tolerance_progress"]
