"""Normals and curvature of a relaxed droplet: as accurate at the contact line as elsewhere, and no
cone at the apex (the seed report's failures), against the exact cap of the same volume and angle."""
import numpy as np

from engine.cli.relax import random_bumps
from engine.droplet import make_solver, spherical_cap
from reference_solutions import cap_of_volume_angle


def relaxed_free_cap(young=60.0, grid=32, seed=1):
    drop = random_bumps(spherical_cap(grid, volume=1.0, contact_line="free", young_angle=young), 0.04, seed)
    solver = make_solver(drop).run()
    assert solver.converged, solver.message
    return solver.state


def errors_by_band(state, R):
    """Max |H R - 1| and max |n - n_sphere| over bands of the meridian parameter."""
    u = np.linspace(0.0, 1.0, 321)
    v = np.linspace(0.0, 1.0, 128, endpoint=False)
    g = state.surface.geometry_grid(u, v)
    x = g.points
    centre = np.array([*x[-1, :, :2].mean(axis=0), x[0, 0, 2] - R])  # the sphere through apex and line
    h_err = np.abs(g.curvature.mean * R - 1).max(axis=1)
    n_err = np.linalg.norm(g.normals - (x - centre) / R, axis=-1).max(axis=1)
    band = lambda lo, hi: (u >= lo) & (u <= hi)
    return {name: (h_err[band(*b)].max(), n_err[band(*b)].max())
            for name, b in (("middle", (0.1, 0.9)), ("contact", (0.9, 1.0)))}


def test_contact_line_as_accurate_as_the_middle():
    _, _, R = cap_of_volume_angle(1.0, 60.0)
    err = errors_by_band(relaxed_free_cap(), R)
    (h_mid, n_mid), (h_line, n_line) = err["middle"], err["contact"]
    assert h_mid < 3e-3 and n_mid < 1e-3  # the 32 x 32 cubic's own approximation error
    assert h_line < 1.5 * h_mid and n_line < 1.5 * n_mid


def test_apex_keeps_a_tangent_plane_after_a_perturbed_relaxation():
    """The first ring of control points stays in one plane through the apex, so the normal at the apex
    is unique and the mean curvature next to it stays bounded (a cone tip would make it grow like 1/r)."""
    _, _, R = cap_of_volume_angle(1.0, 60.0)
    state = relaxed_free_cap()
    P = state.control_points
    r = P[1] - P[0, 0]
    normal = np.linalg.svd(r)[2][-1]
    assert np.abs(r @ normal).max() < 1e-12 * np.abs(r).max()
    v = np.linspace(0.0, 1.0, 64, endpoint=False)
    normals = state.surface.normal(np.zeros_like(v), v)
    assert np.abs(normals - normals[0]).max() < 1e-9
    H = state.surface.curvature(np.full_like(v, 1e-4), v).mean
    assert np.abs(H * R - 1).max() < 0.15
