"""Differential geometry of parametric surfaces: normals, fundamental forms, curvature."""
from .fundamental_forms import (SurfaceCurvature, SurfaceGeometry, curvature_from_derivatives,
                                curvature_from_forms, curvature_from_normal_sections, raw_normal, unit)

__all__ = ["SurfaceCurvature", "SurfaceGeometry", "curvature_from_derivatives", "curvature_from_forms",
           "curvature_from_normal_sections", "raw_normal", "unit"]
