"""Blender add-on speed: one modal tick on a 64 x 64 grid, and creating a 128 x 128 droplet.

``python -m bench blender_tick [--grid 64] [--ticks 40] [--create-grid 128]`` under the bpy module.
It installs the built extension zip (dist/, `make extension`) into a throw-away profile in a
subprocess, as Blender would, enables it here, and times:

- a tick: one engine step (the solver's ``step()``) plus the mesh and colour write the modal
  operator does after it (``display.show``: the engine's tessellation, then the Blender writes of
  vertices, raw curvature attributes, colour map and control grid), timed in parts: median and
  quartiles over ``--ticks`` ticks of a relaxation from a bumped cap;
- ``bpy.ops.droplet.create(grid=128)``: the first call in the process (engine import included)
  and the median of three more.

Goals: tick median <= 10 ms, creation < 1 s. Prints a Markdown table for docs/benchmarks.md.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _zip() -> Path:
    version = tomllib.loads((ROOT / "blender_manifest.toml").read_text())["version"]
    return ROOT / "dist" / f"droplet-{version}-linux_x64.zip"


def _enable():
    zip_path = _zip()
    if not zip_path.exists():
        raise SystemExit(f"{zip_path} missing: run `make extension` first")
    profile = Path(tempfile.mkdtemp(prefix="droplet_bench_profile_"))
    subprocess.run([sys.executable, "-m", "addon_build.install", str(zip_path), str(profile)], cwd=ROOT,
                   check=True,
                   capture_output=True)
    sys.path.insert(0, str(ROOT))
    from addon_build.install import enable
    return enable(profile)


def _quartiles(values: list[float]) -> tuple[float, float, float]:
    q = statistics.quantiles(values, n=4)
    return q[0], statistics.median(values), q[2]


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="python -m bench blender_tick", description=__doc__.splitlines()[0])
    p.add_argument("--grid", type=int, default=64)
    p.add_argument("--ticks", type=int, default=40)
    p.add_argument("--create-grid", type=int, default=128)
    args = p.parse_args(argv)
    addon = _enable()
    import bpy
    pkg = addon.__name__
    display = sys.modules[f"{pkg}.droplet_addon.display"]
    store = sys.modules[f"{pkg}.droplet_addon.store"]
    settings = sys.modules[f"{pkg}.droplet_addon.settings"]
    mesh_io = sys.modules[f"{pkg}.droplet_addon.mesh_io"]

    bpy.ops.wm.read_homefile(use_empty=True)
    t0 = time.perf_counter()
    bpy.ops.droplet.create(grid=args.create_grid)
    create_first = time.perf_counter() - t0
    create_warm = []
    for _ in range(3):
        bpy.ops.wm.read_homefile(use_empty=True)
        t0 = time.perf_counter()
        bpy.ops.droplet.create(grid=args.create_grid)
        create_warm.append(time.perf_counter() - t0)

    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.droplet.create(grid=args.grid)
    bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.1, width=0.3)
    obj = bpy.context.active_object
    obj.droplet.tolerance, obj.droplet.max_steps = 1e-14, 100000
    solver = settings.make_solver(obj, settings.with_settings(obj, store.load(obj)))
    display.show(obj, solver.state)  # warm the tessellator cache, as the first tick of a run does
    engine = sys.modules[f"{pkg}.engine.droplet"]
    cage = store.cage_of(obj)
    steps, tessellations, writes, ticks = [], [], [], []
    for _ in range(args.ticks):
        if solver.done:
            break
        t0 = time.perf_counter()
        solver.step()
        t1 = time.perf_counter()
        smesh = store.tessellator(obj, solver.state).update(solver.state)  # what display.show does,
        t2 = time.perf_counter()                                           # split in its two halves
        mesh_io.write_surface(obj, smesh)
        mesh_io.write_cage(cage, engine.control_grid_vertices(solver.state))
        t3 = time.perf_counter()
        steps.append(t1 - t0)
        tessellations.append(t2 - t1)
        writes.append(t3 - t2)
        ticks.append(t3 - t0)
    n_vertices = len(obj.data.vertices)
    ms = lambda q: " / ".join(f"{1e3 * x:.2f}" for q_ in [q] for x in q_)  # noqa: E731
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, bpy {bpy.app.version_string}")
    print()
    print("| measurement | q1 / median / q3 (ms) | goal |")
    print("|---|---|---|")
    print(f"| tick, {args.grid} x {args.grid} grid ({n_vertices} mesh vertices): engine step + mesh and "
          "colour write "
          f"({len(ticks)} ticks) | {ms(_quartiles(ticks))} | median <= 10 |")
    print(f"| - engine step alone | {ms(_quartiles(steps))} | |")
    print(f"| - tessellation: points and curvature (engine Tessellator.update; normals only on demand) | "
          f"{ms(_quartiles(tessellations))} | |")
    print(f"| - Blender writes: vertices, curvature attributes, colour map, control grid | "
          f"{ms(_quartiles(writes))} | |")
    print(f"| droplet.create, {args.create_grid} x {args.create_grid}: first call (engine import included) | "
          f"{1e3 * create_first:.0f} | < 1000 |")
    print(f"| droplet.create, {args.create_grid} x {args.create_grid}: median of 3 more | "
          f"{1e3 * statistics.median(create_warm):.0f} | < 1000 |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
