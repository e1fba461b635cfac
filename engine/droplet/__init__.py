"""Liquid droplets as NURBS surfaces and their capillary equilibria.

Typical use::

    from engine.droplet import spherical_cap, bump_perturbation, relax
    drop = bump_perturbation(spherical_cap(32, base_radius=1.0, volume=1.0), 0.05, 0.3)
    solver = relax(drop)                       # or make_solver(drop) and step() yourself
    print(solver.diagnostics.contact_angle_deg)
"""
from .cap import (Cap, cap_from_base_and_angle, cap_from_base_and_volume, cap_from_height_and_volume,
                  cap_from_volume_and_angle)
from .diagnostics import Diagnostics, diagnose
from .frame import from_world, to_world
from .mesh import (ControlGrid, SurfaceMesh, Tessellator, control_grid, control_grid_vertices, grid_indices,
                   points_from_control_grid, tessellate)
from .model import CONTACT_LINES, GRAVITY_RANGE, LAYOUTS, YOUNG_ANGLE_RANGE, Droplet, Physics
from .placement import cap_on_substrate, place_on_substrate
from .perturb import bump_perturbation, move_points, move_selected, random_perturbation
from .resample import grid_quality, resample
from .serialize import (droplet_from_dict, droplet_from_json, droplet_to_dict, droplet_to_json,
                        surface_from_dict, surface_to_dict)
from .shapes import GRID_RANGE, SHAPES, choose_cap, quartic_dome, spherical_cap
from .solvers import METHODS, Stepper, StepRecord, make_solver, relax
from .solvers.base import SOLVER_MAX_DEGREE, SOLVER_MIN_DEGREE, solver_degree_range

__all__ = [name for name in dir() if not name.startswith("_")]
