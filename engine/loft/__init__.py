"""Lofting: global interpolation of curves and surfaces through data points (A9.1, A9.4)."""
from .collocation import IllConditionedWarning
from .interpolate import Lofter, interpolate_curve, interpolate_surface
from .parameters import PARAMETERIZATIONS, row_parameters

__all__ = ["interpolate_curve", "interpolate_surface", "Lofter", "IllConditionedWarning",
           "PARAMETERIZATIONS", "row_parameters"]
