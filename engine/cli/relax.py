"""``python -m engine relax``: relax a droplet to equilibrium and report its numbers.

Prints a readable summary, or with ``--json`` one JSON object as the last line of stdout (its
``warnings`` list says what the convergence test cannot see). Exit status (``EXIT_STATUS``): 0
converged; 2 bad input (one line on stderr); 3 ran but did not converge or stopped early (the
summary or JSON is still printed, ``"converged": false`` and the message say why); 4 the numbers
came out non-finite (the JSON is still printed, non-finite numbers as null). On a terminal a run
longer than a second shows its progress on stderr, and big grids their estimated memory first.
``--export-mesh`` and ``--profile`` write the relaxed surface as OBJ/PLY and a section as CSV.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
import time

import warnings

import numpy as np

from ..blas_threads import single_blas_thread
from ..droplet import (METHODS, SHAPES, bump_perturbation, make_solver, quartic_dome, spherical_cap)
from ..droplet.export import MESH_FORMATS, write_mesh, write_profile
from ..droplet.model import GRAVITY_RANGE, YOUNG_ANGLE_RANGE
from ..droplet.solvers.base import check_solver_degree

EXIT_STATUS = {"converged": 0, "bad input": 2, "not converged": 3, "non-finite": 4}
EPILOG = ("exit status: 0 converged; 2 bad input (one line on stderr); 3 stopped without converging "
          "(max steps, a stall, a detached drop: the summary/JSON is still printed with \"converged\": "
          "false); 4 the numbers came out non-finite. Units: surface tension 1, lengths in any unit L, "
          "energy in gamma L^2, G in 1/L^2, angles in degrees.")


def add_parser(sub) -> None:
    p = sub.add_parser("relax", help="relax a droplet to its equilibrium shape", epilog=EPILOG,
                       description="Relax a droplet (surface tension 1) to the minimum of "
                                   "E = A_lv - cos(theta_Y) A_sl + G * integral(z dV) at fixed volume.")
    p.add_argument("--shape", choices=SHAPES, default="cap",
                   help="starting shape: spherical cap on a polar grid, or the report's quartic dome")
    p.add_argument("--grid", type=int, default=32, help="grid size N (N x N data points), 6 to 256")
    p.add_argument("--degree", type=int, default=3,
                   help="NURBS degree in both directions, 2 to min(13, grid - 1) (3 to 5 advised)")
    p.add_argument("--contact-line", choices=("pinned", "free"), required=True)
    p.add_argument("--base-radius", type=float, default=None,
                   help="base radius of the cap (half width of the dome); default: the hemisphere of the volume")
    p.add_argument("--volume", type=float, required=True, help="droplet volume (> 0)")
    p.add_argument("--young-angle", type=float, default=90.0,
                   help=f"Young contact angle in degrees, {YOUNG_ANGLE_RANGE[0]:g} to {YOUNG_ANGLE_RANGE[1]:g}")
    p.add_argument("--gravity", type=float, default=0.0,
                   help=f"G = rho g / gamma in 1/length^2, {GRAVITY_RANGE[0]:g} to {GRAVITY_RANGE[1]:g}")
    p.add_argument("--perturb", type=float, default=0.0, metavar="AMP",
                   help="perturb the start by three random smooth bumps of this amplitude along the normals")
    p.add_argument("--seed", type=int, default=0, help="random seed of --perturb")
    p.add_argument("--method", choices=METHODS, default="default")
    p.add_argument("--max-steps", type=int, default=None, help="step limit (default 500; seed method 20000)")
    p.add_argument("--tol", type=float, default=None, help="convergence tolerance (default 1e-7; seed 1e-4)")
    p.add_argument("--history", metavar="FILE.csv", default=None, help="write one CSV row per step")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    add_output_arguments(p)
    p.set_defaults(func=run)


def add_output_arguments(p) -> None:
    """The files a relaxed droplet can be written to, beside the summary."""
    p.add_argument("--export-mesh", metavar="FILE.obj|FILE.ply", default=None,
                   help="write the relaxed surface as a mesh (PLY with mean and Gaussian curvature per vertex)")
    p.add_argument("--profile", metavar="FILE.csv", default=None,
                   help="write a section of the relaxed surface (a meridian of the cap: s, x, y, z, r, "
                        "mean_curvature)")
    p.add_argument("--profile-azimuth", type=float, default=0.0, metavar="DEG",
                   help="azimuth of the cap's meridian for --profile, degrees from +x (default 0)")


def check_output_arguments(args: argparse.Namespace) -> None:
    """Bad output paths and the degree are refused before anything runs (exit 2)."""
    for flag, path in (("--history", args.history), ("--export-mesh", args.export_mesh),
                       ("--profile", args.profile)):
        if path and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
            raise ValueError(f"{flag}: the folder of {path!r} does not exist")
    if args.export_mesh and os.path.splitext(args.export_mesh)[1].lower() not in MESH_FORMATS:
        raise ValueError(f"--export-mesh must end in {' or '.join(MESH_FORMATS)}, got {args.export_mesh!r}")
    if not math.isfinite(args.profile_azimuth):
        raise ValueError(f"--profile-azimuth must be a finite angle in degrees, got {args.profile_azimuth}")
    try:
        check_solver_degree(args.degree, (args.grid, args.grid))
    except ValueError as exc:
        raise ValueError(f"--{exc}") from None


def build_droplet(args: argparse.Namespace):
    """The starting droplet the arguments describe (perturbed if asked)."""
    if args.shape == "cap":
        drop = spherical_cap(args.grid, args.degree, base_radius=args.base_radius, volume=args.volume,
                             contact_line=args.contact_line, young_angle=args.young_angle,
                             gravity=args.gravity)
    else:
        drop = quartic_dome(args.grid, args.degree, half_width=1.0 if args.base_radius is None else args.base_radius, volume=args.volume,
                            contact_line=args.contact_line, young_angle=args.young_angle, gravity=args.gravity)
    if args.perturb:
        try:
            drop = random_bumps(drop, args.perturb, args.seed)
        except ValueError as exc:
            raise ValueError(f"--perturb: {exc}") from None
    return drop


def random_bumps(drop, amplitude: float, seed: int, count: int = 3):
    """``count`` smooth Gaussian bumps of random sign at random data points, width 0.3 x droplet size."""
    rng = np.random.default_rng(seed)
    m, n = drop.shape
    size = float(np.ptp(drop.points.reshape(-1, 3), axis=0).max())
    for _ in range(count):
        center = drop.points[rng.integers(1, m - 1), rng.integers(0, n)]
        drop = bump_perturbation(drop, amplitude * rng.choice([-1.0, 1.0]), 0.3 * size, center)
    return drop


def summary_dict(solver, wall_s: float) -> dict:
    d = solver.diagnostics.as_dict()
    out = {k: d[k] for k in ("volume", "volume_rel_error", "energy", "apex_height", "base_radius",
                             "contact_angle_deg", "mean_curvature")}
    out.update(steps=solver.steps, converged=solver.converged, wall_s=wall_s, method=solver.method,
               message=solver.message, target_volume=d["target_volume"], area_lv=d["area_lv"],
               area_sl=d["area_sl"], young_laplace=d["young_laplace"])
    return out


def _finite(obj) -> bool:
    if isinstance(obj, dict):
        return all(_finite(v) for v in obj.values())
    if isinstance(obj, float):
        return math.isfinite(obj)
    return True


def write_history(path: str, solver) -> None:
    with open(path, "w", newline="") as fh:
        rows = [r.as_dict() for r in solver.history]
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["step"])
        writer.writeheader()
        writer.writerows(rows)


def run(args: argparse.Namespace) -> int:
    if args.grid is not None and not 6 <= args.grid <= 256:
        raise ValueError(f"--grid must be an integer from 6 to 256, got {args.grid}")
    if args.seed < 0:
        raise ValueError(f"--seed must be an integer >= 0, got {args.seed}")
    check_output_arguments(args)
    if args.base_radius is not None and not (math.isfinite(args.base_radius) and args.base_radius > 0):
        raise ValueError(f"--base-radius must be a finite number > 0 (the cap's base radius, the dome's half "
                         f"width), got {args.base_radius}")
    seed_method = args.method == "seed"
    # `is None`, not `or`: an explicit 0 is checked by the solver, not replaced by the default
    options = {"max_steps": (20000 if seed_method else 500) if args.max_steps is None else args.max_steps,
               "tol": (1e-4 if seed_method else 1e-7) if args.tol is None else args.tol}
    with warnings.catch_warnings(record=True) as caught, single_blas_thread():
        warnings.simplefilter("always", UserWarning)
        drop = build_droplet(args)
        t0 = time.perf_counter()
        solver = make_solver(drop, args.method, **options)
        with Progress(solver, sys.stderr) as progress:
            solver.run(progress.update)
        wall = time.perf_counter() - t0
        result = summary_dict(solver, wall)
    result["warnings"] = list(dict.fromkeys([*solver.warnings, *(str(w.message) for w in caught)]))
    status = exit_status(result)
    for text in result["warnings"]:
        print(f"{_prog()}: warning: {text}", file=sys.stderr)
    if status == EXIT_STATUS["non-finite"]:
        print(f"{_prog()}: error: the solver produced non-finite numbers; try a finer grid or a smaller "
              "perturbation", file=sys.stderr)
    else:
        write_outputs(args, solver)
    if args.json:
        print(json.dumps(_json_safe(result), allow_nan=False))
    else:
        print(format_summary(result))
    return status


def _prog() -> str:
    from . import PROG
    return f"{PROG} relax"


def exit_status(result: dict) -> int:
    """4 if any number is non-finite, else 0 if converged, else 3 (see EXIT_STATUS)."""
    if not _finite(result):
        return EXIT_STATUS["non-finite"]
    return EXIT_STATUS["converged"] if result["converged"] else EXIT_STATUS["not converged"]


def _json_safe(obj):
    """``obj`` with non-finite floats as None (JSON has no NaN)."""
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def write_outputs(args: argparse.Namespace, solver) -> None:
    """--history, --export-mesh and --profile of the finished run (unwritable files: exit 2)."""
    writers = (("--history", args.history, lambda path: write_history(path, solver)),
               ("--export-mesh", args.export_mesh, lambda path: write_mesh(solver.state, path)),
               ("--profile", args.profile, lambda path: write_profile(solver.state, path,
                                                                       phi=args.profile_azimuth)))
    for flag, path, write in writers:
        if path:
            try:
                write(path)
            except OSError as exc:
                raise ValueError(f"{flag}: cannot write {path!r}: {exc.strerror}") from None


# Peak memory of a relax, fitted to runs of 32 to 128 square grids (perturbed pinned caps, default
# method): about 80 MB of interpreter and libraries, plus terms in the number of points P and P^1.5.
_MEMORY_FIT_MB = (80.0, 0.0151, 5.44e-5)
_MEMORY_LINE_MB = 400.0    # grids estimated above this print the estimate first (grid 128 and up)
_PROGRESS_AFTER_S = 1.0    # a run shows progress once it has lasted this long ...
_PROGRESS_EVERY_S = 0.5    # ... and updates it this often


def estimated_memory_mb(m: int, n: int) -> float:
    """Estimated peak memory (MB) of relaxing an m x n grid (``_MEMORY_FIT_MB``; 256 x 256: ~2 GB)."""
    base, per_point, per_point15 = _MEMORY_FIT_MB
    points = m * n
    return base + per_point * points + per_point15 * points ** 1.5


class Progress:
    """Progress of a run on ``stream`` (stderr), only when it is a terminal: one line rewritten in
    place (step, residual, energy, elapsed time) once the run has lasted ``_PROGRESS_AFTER_S``,
    cleared at the end; and, before a big grid starts, its estimated memory."""

    def __init__(self, solver, stream, clock=time.monotonic):
        self.solver, self.stream, self.clock = solver, stream, clock
        self.enabled = bool(getattr(stream, "isatty", lambda: False)())
        self.start = clock()
        self.shown = False
        self.last = -math.inf

    def __enter__(self) -> "Progress":
        m, n = self.solver.state.shape
        if self.enabled and (mb := estimated_memory_mb(m, n)) >= _MEMORY_LINE_MB:
            self.stream.write(f"{_prog()}: a {m} x {n} grid needs about {mb / 1024:.1f} GB of memory "
                              f"(estimate)\n")
            self.stream.flush()
        return self

    def update(self, solver) -> None:
        now = self.clock()
        if not self.enabled or now - self.start < _PROGRESS_AFTER_S or now - self.last < _PROGRESS_EVERY_S:
            return
        self.last = now
        record = solver.history[-1]
        self.stream.write(f"\r\033[Kstep {solver.steps}/{solver.max_steps}  residual {record.residual:.2e}  "
                          f"energy {record.energy:.10g}  {now - self.start:.0f} s ")
        self.stream.flush()
        self.shown = True

    def __exit__(self, *exc) -> None:
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()


def format_summary(r: dict) -> str:
    br, ca, mc = r["base_radius"], r["contact_angle_deg"], r["mean_curvature"]
    return "\n".join([
        f"{r['message']} ({r['steps']} steps, {r['wall_s']:.3f} s, method {r['method']})",
        f"volume          {r['volume']:.10g}  (relative error {r['volume_rel_error']:.1e})",
        f"energy          {r['energy']:.10g}",
        f"apex height     {r['apex_height']:.8g}",
        f"base radius     mean {br['mean']:.8g}  min {br['min']:.8g}  max {br['max']:.8g}",
        f"contact angle   mean {ca['mean']:.5f}  min {ca['min']:.5f}  max {ca['max']:.5f} deg",
        f"mean curvature  mean {mc['mean']:.8g}  cv {mc['cv']:.2e}",
        *(f"warning         {w}" for w in r.get("warnings", ())),
    ])
