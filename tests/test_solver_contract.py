"""What every solver refuses, warns about and documents, from Python (the CLI has its own tests)."""
import inspect
import math
import warnings

import pytest

from engine.droplet import make_solver, quartic_dome, spherical_cap
from engine.droplet.angle_units import AngleUnitWarning
from engine.droplet.energy import EnergyModel
from engine.droplet.solvers.base import SOLVER_MAX_DEGREE, Stepper, solver_degree_range
from engine.nurbs import NurbsSurface


@pytest.mark.parametrize("method", ["default", "seed"])
def test_degree_one_is_refused_by_every_solver(method):
    drop = spherical_cap(8, 1, contact_line="pinned", base_radius=1.0, volume=1.0)
    with pytest.raises(ValueError, match=r"^degree must be an integer from 2 to 7 for a 8 x 8 grid, got 1: "
                                         r"a degree-1 \(bilinear\) surface has no curvature"):
        make_solver(drop, method)


def test_degree_above_the_quadrature_limit_is_refused_naming_degree():
    drop = spherical_cap(16, 14, contact_line="pinned", base_radius=1.0, volume=1.0)
    with pytest.raises(ValueError, match=r"^degree must be an integer from 2 to 13 for a 16 x 16 grid, got 14"):
        make_solver(drop)
    with pytest.raises(ValueError, match="points_per_span"):  # what the user saw before the check
        EnergyModel(drop, -(-3 * 14 // 2))


def test_the_limit_is_the_energy_rules_own():
    drop = spherical_cap(15, SOLVER_MAX_DEGREE, contact_line="pinned", base_radius=1.0, volume=1.0)
    EnergyModel(drop, -(-3 * SOLVER_MAX_DEGREE // 2))  # the exact volume rule of the largest degree
    assert solver_degree_range((15, 40)) == (2, 13) and solver_degree_range((6, 6)) == (2, 5)
    assert make_solver(drop, max_steps=1).run().steps == 1


def test_pinned_square_dome_says_its_corners_are_singular():
    solver = make_solver(quartic_dome(10, contact_line="pinned", volume=1.0), max_steps=3).run()
    assert len(solver.warnings) == 1 and "corners" in solver.warnings[0]
    assert solver.message.endswith("; warning: " + solver.warnings[0])
    cap = make_solver(spherical_cap(10, contact_line="pinned", base_radius=1.0, volume=1.0)).run()
    assert cap.warnings == [] and "warning" not in cap.message


def test_radian_looking_young_angle_warns_with_the_degrees_it_would_be():
    with pytest.warns(AngleUnitWarning, match=r"young_angle = 1\.0472 degrees.*it is 60 degrees"):
        spherical_cap(8, contact_line="free", volume=1.0, young_angle=math.radians(60))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        spherical_cap(8, contact_line="free", volume=1.0, young_angle=3.5)  # above pi: taken as degrees
        spherical_cap(8, contact_line="free", volume=1.0, young_angle=60.0)


def test_stepper_attributes_and_nurbs_constructor_are_documented():
    doc = inspect.getdoc(Stepper)
    for name in ("state", "history", "done", "message", "converged", "warnings", "steps", "initial"):
        assert f"``{name}``" in doc, name
    assert inspect.getdoc(Stepper.diagnostics) and "immutable" in (inspect.getdoc(NurbsSurface.__init__) or "")


def _blas_threads() -> list[int]:
    from threadpoolctl import threadpool_info
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_solver_construction_steps_and_diagnostics_run_with_one_blas_thread(monkeypatch):
    from threadpoolctl import threadpool_limits

    from engine.droplet.solvers.equilibrium import EquilibriumSolver
    seen = {}
    for name in ("__init__", "_advance"):
        original = getattr(EquilibriumSolver, name)

        def spy(self, *args, _original=original, _name=name, **kwargs):
            seen.setdefault(_name, _blas_threads())
            return _original(self, *args, **kwargs)
        monkeypatch.setattr(EquilibriumSolver, name, spy)
    with threadpool_limits(2, user_api="blas"):  # what a user's default would be on two cores
        solver = make_solver(spherical_cap(8, contact_line="pinned", base_radius=1.0, volume=1.0))
        solver.step()
        assert set(_blas_threads()) == {2}  # restored after each
    assert seen and all(set(v) == {1} for v in seen.values()), seen


def test_without_threadpoolctl_the_engine_runs_unchanged(monkeypatch):
    from engine import blas_threads
    monkeypatch.setattr(blas_threads, "ThreadpoolController", None)
    assert not blas_threads.available()
    solver = make_solver(spherical_cap(8, contact_line="pinned", base_radius=1.0, volume=1.0)).run()
    assert solver.converged
