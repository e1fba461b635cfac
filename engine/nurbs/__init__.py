"""The NURBS core: knot spans, basis functions, curves and surfaces (The NURBS Book, Piegl & Tiller).

Public API (a contract other code and the acceptance checks rely on):
``find_span``, ``basis_functions``, ``basis_matrices``, ``NurbsCurve``, ``NurbsSurface``,
and the knot vectors ``clamped_uniform``, ``averaged``, ``periodic``.
"""
from .basis import basis_functions, basis_matrices, find_span
from .curve import NurbsCurve
from .knots import averaged, clamped_uniform, periodic
from .surface import NurbsSurface
from ..geometry.fundamental_forms import SurfaceCurvature, SurfaceGeometry

__all__ = ["find_span", "basis_functions", "basis_matrices", "NurbsCurve", "NurbsSurface",
           "SurfaceCurvature", "SurfaceGeometry", "clamped_uniform", "averaged", "periodic"]
