"""Patterned substrates and protocols against their speed goals.

1. Whole relaxations on 32 x 32 (solver construction included): a drop on a wettable disk
   (60 deg in 120 deg) in each regime (inside, pinned on the edge, outside), a drop on stripes,
   and the uniform free line of the same volume as the peer. Goal: under 1 s. The stripes once
   more with the plain metric throughout (no crossing stiffness, ``_STIFFEN_CROSSINGS``).
2. A 20-volume hysteresis protocol (theta_A = 100, theta_R = 50, inflate then deflate) on 16 x 16
   and 32 x 32. Goal: under 10 s.
3. One solver step on 64 x 64 with the line crossing a disk's edge against the same step on a
   uniform substrate (median over steps of a relaxation in progress). Goal: within 1.5x.

Run ``python -m bench substrate [--quick]``.
"""
from __future__ import annotations

import argparse
import time

from .solver_common import machine_lines, step_times, table  # before numpy: pins BLAS threads

import numpy as np  # noqa: E402


def _disk():
    from engine.substrate import substrate_from_dict
    return substrate_from_dict({"young_angle": 120, "patches": [
        {"shape": "disk", "center": [0, 0], "radius": 1, "young_angle": 60}]})


def _stripes():
    from engine.substrate import substrate_from_dict
    return substrate_from_dict({"young_angle": 110, "patches": [
        {"shape": "stripes", "width": 0.6, "period": 2.0, "young_angle": 40}]})


def relaxations(grid: int = 32) -> list[list]:
    from engine.droplet import spherical_cap
    from engine.droplet.protocol import make_relaxation
    from engine.droplet.solvers import equilibrium
    rows = []
    for name, substrate, V in (("uniform 90 deg (peer)", None, 3.0), ("disk, inside", _disk(), 0.5),
                               ("disk, on the edge", _disk(), 3.0), ("disk, outside", _disk(), 8.0),
                               ("stripes", _stripes(), 1.0), ("stripes, plain metric", _stripes(), 1.0)):
        drop = spherical_cap(grid, volume=V, contact_angle=90.0, contact_line="free", young_angle=90.0)
        if substrate is not None:
            drop = drop.with_physics(substrate=substrate)
        stiffen, equilibrium._STIFFEN_CROSSINGS = equilibrium._STIFFEN_CROSSINGS, "plain" not in name
        try:
            t = time.perf_counter()
            solver = make_relaxation(drop).run()
            wall = time.perf_counter() - t
        finally:
            equilibrium._STIFFEN_CROSSINGS = stiffen
        d = solver.diagnostics
        rows.append([name, f"{V:g}", solver.steps, f"{wall * 1e3:.0f}", "yes" if solver.converged else "no",
                     f"{d.contact_angle_deg['mean']:.3f}", f"{d.base_radius['mean']:.5f}"])
    return rows


def protocol(grid: int) -> list:
    from engine.droplet import spherical_cap
    from engine.droplet.protocol import run_protocol
    from engine.substrate import uniform_substrate
    start = spherical_cap(grid, base_radius=1.0, contact_angle=75.0, contact_line="free")
    V0 = start.physics.volume
    volumes = V0 * np.concatenate([np.linspace(1, 4, 10), np.linspace(3.6, 0.4, 10)])
    t = time.perf_counter()
    proto = run_protocol(start.with_physics(substrate=uniform_substrate(75, 100, 50)), volumes)
    wall = time.perf_counter() - t
    steps = sum(st["steps"] for st in proto.states)
    return [f"{grid} x {grid}", len(volumes), steps, f"{wall:.2f}", "yes" if proto.converged else "no"]


def step_ratio(grid: int = 64, steps: int = 12) -> list[list]:
    from engine.droplet import bump_perturbation, spherical_cap
    from engine.droplet.solvers.equilibrium import EquilibriumSolver
    rows, medians = [], {}
    for name, substrate in (("uniform", None), ("disk edge under the line", _disk())):
        drop = bump_perturbation(spherical_cap(grid, volume=3.0, contact_angle=100.0, contact_line="free",
                                               young_angle=100.0), 0.03, 0.5)
        if substrate is not None:
            drop = drop.with_physics(substrate=substrate)
        times = step_times(EquilibriumSolver(drop), steps)
        medians[name] = float(np.median(times[1:]))
        rows.append([name, len(times), f"{medians[name] * 1e3:.2f}"])
    rows[1].append(f"{medians['disk edge under the line'] / medians['uniform']:.2f}x")
    rows[0].append("1")
    return rows


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench substrate", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the 32 x 32 protocol")
    args = ap.parse_args(argv)
    print("\n".join(machine_lines()))
    print("\n1. relaxations on 32 x 32 (goal: < 1 s)\n")
    print(table(["case", "V", "steps", "ms", "converged", "angle (deg)", "base radius"], relaxations()))
    print("\n2. 20-volume hysteresis protocol (goal: < 10 s)\n")
    rows = [protocol(16)] + ([] if args.quick else [protocol(32)])
    print(table(["grid", "volumes", "solver steps", "s", "converged"], rows))
    print("\n3. one step on 64 x 64 (goal: patterned within 1.5x of uniform)\n")
    print(table(["substrate", "steps", "median ms", "ratio"], step_ratio()))
    return 0
