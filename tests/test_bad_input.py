"""Bad input to every public function fails up front with a ValueError naming the parameter.

Each case is (call, parameter name): the call must raise ValueError (not ZeroDivisionError,
IndexError or TypeError from deep inside an algorithm) and the message must name the parameter.
"""
import re

import numpy as np
import pytest

from engine import grids
from engine.geometry import (curvature_from_derivatives, curvature_from_forms, curvature_from_normal_sections,
                             raw_normal, unit)
from engine.loft import Lofter, interpolate_curve, interpolate_surface, row_parameters
from engine.nurbs import (NurbsCurve, NurbsSurface, averaged, basis_functions, basis_matrices, clamped_uniform,
                          find_span, periodic)
from engine.nurbs.primitives import circle, revolve, sphere, torus

U = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]
KNOTS2 = [0, 0, 0, 1, 1, 1]
P3 = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]
NAN = float("nan")


def curve():
    return NurbsCurve(P3, KNOTS2, 2)


def surface():
    return sphere(1.0)


def net():
    return np.random.default_rng(0).normal(size=(3, 3, 3))


def hemi(m=9, n=8):
    return grids.hemisphere_polar_grid(m, n)


def lofter():
    return Lofter([0, 0.5, 1], [0, 0.4, 1], 1, 1)


CASES = [
    # find_span / basis_functions / basis_matrices
    (lambda: find_span(-1, U, 1.0), "degree"),
    (lambda: find_span(2.5, U, 1.0), "degree"),
    (lambda: find_span(2, U[::-1], 1.0), "knots"),
    (lambda: find_span(2, [0, 0, 1, 1], 0.5), "knots"),
    (lambda: find_span(2, [0, 0, 0, 0, 0, 0, 1], 0.0), "knots"),
    (lambda: find_span(2, [0, 0, 0, NAN, 1, 1, 1], 0.5), "knots"),
    (lambda: find_span(2, [[0, 0, 0, 1, 1, 1]], 0.5), "knots"),
    (lambda: find_span(2, U, 6.0), "u"),
    (lambda: find_span(2, U, NAN), "u"),
    (lambda: basis_functions(2, U, 1.0, order=-1), "order"),
    (lambda: basis_functions(2, U, 1.0, order=1.5), "order"),
    (lambda: basis_functions(2, U, "a"), "u"),
    (lambda: basis_functions(0.5, U, 1.0), "degree"),
    (lambda: basis_functions(2, [1, 0, 0, 0, 1, 1], 0.5), "knots"),
    (lambda: basis_matrices(2, U, [1.0], fold=0), "fold"),
    (lambda: basis_matrices(2, U, [1.0], fold=100), "fold"),
    (lambda: basis_matrices(2, U, [7.0]), "u"),
    (lambda: basis_matrices(2, U, [1.0], order=-2), "order"),
    (lambda: basis_matrices(2, U[:-1] + [4], [1.0]), "knots"),
    # knot vectors
    (lambda: clamped_uniform(2, 2), "n_ctrl"),
    (lambda: clamped_uniform(3.0, 2), "n_ctrl"),
    (lambda: clamped_uniform(4, 0), "degree"),
    (lambda: averaged([0, 0.5, 0.4, 1], 2), "params"),
    (lambda: averaged([0, 1], 2), "params"),
    (lambda: averaged([0, NAN, 1], 1), "params"),
    (lambda: averaged([0, 0.5, 1], True), "degree"),
    (lambda: periodic([0, 0.5, 0.9], 1, period=0.5), "params"),
    (lambda: periodic([0, 0.5], 2), "params"),
    (lambda: periodic([0, 0.5, 0.7], -1), "degree"),
    # NurbsCurve
    (lambda: NurbsCurve(P3, KNOTS2, 0), "degree"),
    (lambda: NurbsCurve(P3, [0, 0, 1, 1], 2), "knots"),
    (lambda: NurbsCurve(P3, [0, 0, 1, 0.5, 1, 1], 2), "knots"),
    (lambda: NurbsCurve(P3, [0, 0, 0, 0, 0, 0], 2), "knots"),
    (lambda: NurbsCurve(np.zeros((5, 2)), [0, 0, 0, 0.5, 0.5, 0.5, 1, 1], 1), "knots"),
    (lambda: NurbsCurve(P3, KNOTS2, 2, [1, -1, 1]), "weights"),
    (lambda: NurbsCurve(P3, KNOTS2, 2, [1, 1]), "weights"),
    (lambda: NurbsCurve(P3, KNOTS2, 2, [1, NAN, 1]), "weights"),
    (lambda: NurbsCurve([0, 1, 2], KNOTS2, 2), "control_points"),
    (lambda: NurbsCurve([[0, 0], [NAN, 1], [2, 0]], KNOTS2, 2), "control_points"),
    (lambda: NurbsCurve(np.zeros((3, 0)), KNOTS2, 2), "control_points"),
    (lambda: NurbsCurve(P3[:2], [0, 0, 0, 1, 1], 2), "control_points"),
    (lambda: curve().evaluate(2.0), "u"),
    (lambda: curve().evaluate([0.5, NAN]), "u"),
    (lambda: curve().derivatives(0.5, -1), "order"),
    (lambda: curve().curvature(-0.5), "u"),
    # NurbsSurface
    (lambda: NurbsSurface(np.zeros((3, 3)), KNOTS2, KNOTS2, 2, 2), "control_points"),
    (lambda: NurbsSurface(np.zeros((3, 3, 2)), KNOTS2, KNOTS2, 2, 2), "control_points"),
    (lambda: NurbsSurface(np.zeros((2, 3, 3)), [0, 0, 0, 1, 1], KNOTS2, 2, 2), "control_points"),
    (lambda: NurbsSurface(net(), [0, 0, 0, 1, 1], KNOTS2, 2, 2), "knots_u"),
    (lambda: NurbsSurface(net(), KNOTS2, [0, 0, 1, 1, 1], 2, 2), "knots_v"),
    (lambda: NurbsSurface(net(), KNOTS2, [0, 0, 0.5, 0.2, 1, 1], 2, 2), "knots_v"),
    (lambda: NurbsSurface(net(), KNOTS2, KNOTS2, 0, 2), "degree_u"),
    (lambda: NurbsSurface(net(), KNOTS2, KNOTS2, 2, "2"), "degree_v"),
    (lambda: NurbsSurface(net(), KNOTS2, KNOTS2, 2, 2, np.ones(3)), "weights"),
    (lambda: NurbsSurface(net(), KNOTS2, KNOTS2, 2, 2, np.zeros((3, 3))), "weights"),
    (lambda: NurbsSurface(net() * NAN, KNOTS2, KNOTS2, 2, 2), "control_points"),
    (lambda: surface().evaluate(1.5, 0.5), "u"),
    (lambda: surface().evaluate(0.5, NAN), "v"),
    (lambda: surface().evaluate(np.zeros(3), np.zeros(4)), "u and v"),
    (lambda: surface().derivatives(0.5, 0.5, -1), "order"),
    (lambda: surface().derivatives(0.5, "x", 1), "v"),
    (lambda: surface().derivatives_grid(np.zeros((2, 2)), [0.5]), "u and v"),
    (lambda: surface().derivatives_grid([0.5], [2.0]), "v"),
    (lambda: surface().evaluate_grid([-0.5], [0.5]), "u"),
    (lambda: surface().normal(2.0, 0.5), "u"),
    (lambda: surface().normal_grid([0.5], [NAN]), "v"),
    (lambda: surface().curvature(0.5, -1.0), "v"),
    (lambda: surface().curvature_grid([1.1], [0.5]), "u"),
    (lambda: surface().geometry(0.5, [0.2, NAN]), "v"),
    (lambda: surface().geometry_grid([[0.5]], [0.5]), "u and v"),
    # primitives
    (lambda: circle(-1.0), "radius"),
    (lambda: circle(NAN), "radius"),
    (lambda: circle("1"), "radius"),
    (lambda: circle(1.0, (0, 0, 0)), "center"),
    (lambda: revolve(NurbsCurve(np.zeros((3, 3)), KNOTS2, 2)), "profile"),
    (lambda: revolve(NurbsCurve([[-1, 0], [1, 1], [2, 0]], KNOTS2, 2)), "profile"),
    (lambda: revolve("a curve"), "profile"),
    (lambda: sphere(0.0), "radius"),
    (lambda: sphere("a"), "radius"),
    (lambda: torus(1.0, 2.0), "major"),
    (lambda: torus(NAN, 1.0), "major"),
    (lambda: torus(3.0, [1.0]), "minor"),
    # lofting
    (lambda: interpolate_curve(np.random.rand(5, 3), 3, "foo"), "parameterization"),
    (lambda: interpolate_curve(np.random.rand(5, 3), 5), "degree"),
    (lambda: interpolate_curve(np.random.rand(5, 3), 0), "degree"),
    (lambda: interpolate_curve(np.zeros((5, 3)), 3), "points"),
    (lambda: interpolate_curve(np.array([[0, 0], [1, 0], [1, 0], [2, 0]]), 2), "points"),
    (lambda: interpolate_curve(np.zeros(5), 3), "points"),
    (lambda: interpolate_curve([[0, 0], [1, NAN], [2, 0]], 1), "points"),
    (lambda: interpolate_curve(np.random.rand(5, 3), 3, weights=np.ones(4)), "weights"),
    (lambda: interpolate_curve(np.random.rand(5, 3), 3, weights=-np.ones(5)), "weights"),
    (lambda: interpolate_curve(np.random.rand(3, 3), 3, periodic=True), "degree"),
    (lambda: interpolate_surface(np.zeros((5, 5)), 3, 3), "points"),
    (lambda: interpolate_surface(np.zeros((5, 5, 2)), 3, 3), "points"),
    (lambda: interpolate_surface(hemi(), 9, 3), "degree_u"),
    (lambda: interpolate_surface(hemi(), 3, 0), "degree_v"),
    (lambda: interpolate_surface(hemi(), 3, 3, "x"), "parameterization"),
    (lambda: interpolate_surface(hemi(), 3, 3, weights=np.ones((2, 2))), "weights"),
    (lambda: interpolate_surface(hemi() * NAN, 3, 3), "points"),
    (lambda: interpolate_surface(np.zeros((4, 4, 3)), 1, 1), "points"),
    (lambda: Lofter([0, 0.5, 0.4, 1], [0, 0.5, 1], 1, 1), "params_u"),
    (lambda: Lofter([[0, 1]], [0, 0.5, 1], 1, 1), "params_u"),
    (lambda: Lofter([0, 0.5, 1], [0, 0.5, 1], 3, 1), "degree_u"),
    (lambda: Lofter([0, 0.5, 1], [0, 0.5, 1], 1, 1.0), "degree_v"),
    (lambda: Lofter([0, 0.5, 1], [0, 0.5, 1], 1, 1, periodic_v=True), "params_v"),
    (lambda: Lofter([0, 0.5, 1], [0, NAN, 1], 1, 1), "params_v"),
    (lambda: Lofter.from_points(hemi(), 3, 3, "x"), "parameterization"),
    (lambda: Lofter.from_points(hemi()[..., :2], 3, 3), "points"),
    (lambda: Lofter.from_points(hemi(), 3, 8, periodic_v=True), "degree_v"),
    (lambda: lofter().loft(np.zeros((2, 3, 3))), "points"),
    (lambda: lofter().loft(np.ones((3, 3, 3)), weights=np.ones((3, 2))), "weights"),
    (lambda: lofter().control_points(np.zeros((2, 3, 3))), "points"),
    (lambda: lofter().control_points([[1.0]]), "points"),
    (lambda: row_parameters(np.random.rand(5, 3), "x"), "kind"),
    (lambda: row_parameters(np.zeros(5), "chord"), "points"),
    (lambda: row_parameters(np.zeros((5, 3)), "chord"), "points"),
    # grids
    (lambda: grids.point_cloud(lambda u, v: u + v, [0, 1], [0, 1]), "surface(u, v)"),
    (lambda: grids.point_cloud(None, [0, 1], [0, 1]), "surface"),
    (lambda: grids.point_cloud(lambda u, v: np.zeros((1, 2, 3)), [[0, 1]], [0, 1]), "u"),
    (lambda: grids.separable_point_cloud(lambda u: np.zeros((len(u), 3)), lambda v: np.zeros((len(v), 4)),
                                         [0, 1], [0, 1]), "f(u)"),
    (lambda: grids.separable_point_cloud(lambda u: np.zeros((len(u), 4)), "g", [0, 1], [0, 1]), "g"),
    (lambda: grids.as_points(np.zeros((5, 3, 3))), "cloud"),
    (lambda: grids.as_points(np.concatenate([np.zeros((3, 3, 3)), -np.ones((1, 3, 3))])), "cloud"),
    (lambda: grids.as_points(np.zeros((4, 3))), "cloud"),
    (lambda: grids.polar_angles(2, 8), "rows"),
    (lambda: grids.polar_angles(8, 3.5), "columns"),
    (lambda: grids.polar_angles(8, 8, 1.0), "clustering"),
    (lambda: grids.polar_angles(8, 8, "strong"), "clustering"),
    (lambda: grids.hemisphere_polar_grid(8, 8, -1.0), "radius"),
    (lambda: grids.hemisphere_polar_grid(8, 8, NAN), "radius"),
    (lambda: grids.hemisphere_polar_grid(1, 8), "rows"),
    (lambda: grids.spherical_cap_polar_grid(8, 8, 1.0, 4.0), "contact_angle"),
    (lambda: grids.spherical_cap_polar_grid(8, 8, 0.0, 1.0), "sphere_radius"),
    (lambda: grids.spherical_cap_polar_grid(8, 8, 1.0, 1.0, s=[0, 1], phi=np.zeros(8)), "s"),
    (lambda: grids.spherical_cap_polar_grid(8, 8, 1.0, 1.0, s=np.linspace(0, 1, 8), phi=[0, 1]), "phi"),
    (lambda: grids.quartic_dome_grid(8, 8, 0.0), "half_width"),
    (lambda: grids.quartic_dome_grid(8, 8, 1.0, NAN), "height"),
    (lambda: grids.quartic_dome_grid(3, 8), "rows"),
    # differential geometry helpers
    (lambda: curvature_from_derivatives(np.zeros((2, 2, 3)), np.zeros(3)), "d"),
    (lambda: curvature_from_derivatives(np.zeros((3, 3, 3)), np.zeros(2)), "normal"),
    (lambda: curvature_from_forms(*[np.zeros((3, 4))] * 4, np.zeros((4, 3)), np.zeros((3, 4))), "svv"),
    (lambda: curvature_from_forms(*[np.zeros((3, 4))] * 5, [1.0, 0, 0]), "normal"),
    (lambda: raw_normal(np.zeros((1, 1, 3))), "d"),
    (lambda: unit("x"), "vectors"),
    (lambda: curvature_from_normal_sections(np.zeros(3), np.zeros((2, 3)), np.zeros((2, 3))), "tangents"),
    (lambda: curvature_from_normal_sections(np.zeros(2), np.zeros((4, 3)), np.zeros((4, 3))), "normal"),
]


@pytest.mark.parametrize("call, name", CASES, ids=[f"{i:03d}-{name}" for i, (_, name) in enumerate(CASES)])
def test_bad_input_raises_value_error_naming_the_parameter(call, name):
    with pytest.raises(ValueError) as info:
        call()
    assert re.search(r"(?<![\w])" + re.escape(name) + r"(?![\w])", str(info.value)), str(info.value)


def test_every_public_function_has_a_case():
    """Guard against new public API without a bad-input case (names appear in the call sources)."""
    import inspect
    import engine.geometry
    import engine.grids
    import engine.loft
    import engine.nurbs
    import engine.nurbs.primitives
    sources = "\n".join(inspect.getsource(call) for call, _ in CASES)  # the case lambdas only
    public = set(engine.nurbs.__all__) | set(engine.loft.__all__) | set(engine.geometry.__all__)
    public |= {n for n, f in vars(engine.grids).items() if inspect.isfunction(f) and not n.startswith("_")
               and f.__module__ == "engine.grids"}
    public |= {"circle", "revolve", "sphere", "torus"}
    # not callables taking input
    public -= {"SurfaceCurvature", "SurfaceGeometry", "IllConditionedWarning", "PARAMETERIZATIONS"}
    methods = {"evaluate", "derivatives", "derivatives_grid", "evaluate_grid", "normal", "normal_grid",
               "curvature", "curvature_grid", "geometry", "geometry_grid", "from_points", "loft",
               "control_points"}
    missing = [n for n in sorted(public | methods) if not re.search(r"\b" + n + r"\(", sources)]
    assert not missing, missing
