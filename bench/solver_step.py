"""Cost of one step of the default solver, and of whole relaxations.

1. Per step (re-loft, geometry, update) on 64 x 64 and 32 x 32 grids: every step of relaxations
   in progress from perturbed caps (pinned and free lines, several seeds), the converging last
   step left out; median and spread, split into plain steps (one quasi-Newton update: the
   direction, volume restoration and energy of the trial, the gradient of the accepted point, the
   data points re-lofted from the control points) and special
   steps that also re-base the directions or resample the grid. Goal: <= 5 ms at 64 x 64.
2. Whole relaxations on 32 x 32 from the tests' perturbed starts for the four reference cases
   (closed-form caps and the Young-Laplace ODE), solver construction included, with the apex height against its reference.
3. ``--profile``: cProfile of the first grid's steps, ms per step by function, plain and special
   steps apart; ``--lines`` adds
   line_profiler on the hottest engine functions when it is installed.

Run ``python -m bench.solver_step [--help]``.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import math
import pstats
import sys
import time

from .solver_common import machine_lines, ms, sci, table  # before numpy: pins BLAS threads

import numpy as np  # noqa: E402

AMPLITUDE, SEED = 0.04, 1  # the perturbation of tests/test_droplet_equilibria.py


def _cap_height(a: float, volume: float) -> float:
    """Positive root of h^3 + 3 a^2 h - 6 V / pi = 0 (closed-form cap)."""
    roots = np.roots([1.0, 0.0, 3.0 * a * a, -6.0 * volume / math.pi])
    return float(max(r.real for r in roots if abs(r.imag) < 1e-12))


# name, spherical_cap keyword arguments, reference apex height (closed form, or six digits of the Young-Laplace ODE)
CASES = [
    ("pinned a=1 V=2pi/3", dict(base_radius=1.0, volume=2 * math.pi / 3), 1.0),
    ("pinned a=1 V=1", dict(base_radius=1.0, volume=1.0), _cap_height(1.0, 1.0)),
    ("free V=1 thetaY=60", dict(volume=1.0, contact_line="free", young_angle=60.0), 0.575882),
    ("free thetaY=90 G=1 V=4.18879", dict(volume=4.18879, contact_line="free", young_angle=90.0, gravity=1.0),
     1.04291),
]


def perturbed(grid: int, seed: int = SEED, amplitude: float = AMPLITUDE, **cap):
    """The tests' start: a cap with random smooth bumps (``python -m engine relax --perturb``)."""
    from engine.cli.relax import random_bumps
    from engine.droplet import spherical_cap
    return random_bumps(spherical_cap(grid, **cap), amplitude, seed)


def step_times(grid: int, seeds: int, amplitude: float, profile: bool = False) -> dict:
    """Times of all steps but the converging one, pooled over cases and seeds.

    A step is "plain" when it neither re-based nor resampled: that is the re-loft, geometry and
    update; the others also rebuild directions, metric or grid. With ``profile`` each
    step runs under its own cProfile and the stats are summed separately for the two kinds.
    """
    from engine.droplet import make_solver
    plain, special, stats = [], [], {"plain": None, "special": None}
    starts = [dict(base_radius=1.0, volume=1.0), dict(volume=1.0, contact_line="free", young_angle=60.0)]
    for cap in starts:
        for seed in range(seeds):
            solver = make_solver(perturbed(grid, seed, amplitude, **cap), max_steps=200, tol=1e-9)
            counters = lambda: (getattr(solver, "rebases", 0), getattr(solver, "resamples", 0))
            while True:
                before = counters()
                profiler = cProfile.Profile() if profile else None
                if profiler is not None:
                    profiler.enable()
                t0 = time.perf_counter()
                solver.step()
                dt = time.perf_counter() - t0
                if profiler is not None:
                    profiler.disable()
                if solver.done:
                    break
                kind = "special" if before != counters() else "plain"
                (special if kind == "special" else plain).append(dt)
                if profiler is not None:
                    if stats[kind] is None:
                        stats[kind] = pstats.Stats(profiler, stream=io.StringIO())
                    else:
                        stats[kind].add(profiler)
    every = np.array(plain + special)
    pick = lambda t, f: float(f(np.array(t))) if t else None
    return {"grid": grid, "steps": every.size, "median": float(np.median(every)), "mean": float(every.mean()),
            "p90": float(np.percentile(every, 90)), "max": float(every.max()),
            "plain": len(plain), "plain_median": pick(plain, np.median),
            "plain_p10": pick(plain, lambda t: np.percentile(t, 10)),
            "special": len(special), "special_median": pick(special, np.median), "stats": stats}


def relax_case(name: str, cap: dict, h_ref: float, grid: int, repeats: int) -> dict:
    """Median whole relaxation (solver construction + run, defaults) of ``repeats`` runs."""
    from engine.droplet import make_solver
    runs = []
    for _ in range(repeats):
        drop = perturbed(grid, **cap)
        t0 = time.perf_counter()
        solver = make_solver(drop)
        t1 = time.perf_counter()
        solver.run()
        t2 = time.perf_counter()
        runs.append((t2 - t0, t1 - t0, solver))
    total, setup, solver = sorted(runs, key=lambda r: r[0])[len(runs) // 2]
    d = solver.diagnostics
    return {"case": name, "total_s": total, "setup_s": setup, "steps": solver.steps,
            "converged": solver.converged,
            "per_step_s": (total - setup) / max(solver.steps, 1), "apex": d.apex_height,
            "apex_err": abs(d.apex_height - h_ref) / h_ref, "angle": d.contact_angle_deg["mean"],
            "volume_err": abs(d.volume_rel_error), "message": solver.message}


def profile_report(stats: pstats.Stats, steps: int, top: int = 16) -> str:
    """Time per step (ms) by function: own time, then cumulative time of the engine's functions."""
    rows = []
    for (path, line, func), (cc, nc, tt, ct, _) in stats.stats.items():
        short = path.split("site-packages/")[-1]
        if "/engine/" in path:
            short = "engine/" + path.split("/engine/", 1)[1]
        rows.append((short, line, func, nc, tt, ct))
    total = sum(r[4] for r in rows)
    own = sorted(rows, key=lambda r: -r[4])[:top]
    cum = sorted((r for r in rows if r[0].startswith("engine/")), key=lambda r: -r[5])[:top]
    fmt = lambda rs, i: [[f"{r[0]}:{r[1]}({r[2]})", f"{r[3] / steps:.1f}", f"{r[i] / steps * 1e3:.2f}",
                          f"{100 * r[i] / total:.0f}%"] for r in rs]
    return "\n\n".join([
        f"{steps} steps, {total / steps * 1e3:.2f} ms per step under cProfile",
        table(["function (own time)", "calls/step", "ms/step", "share"], fmt(own, 4)),
        table(["engine function (cumulative)", "calls/step", "ms/step", "share"], fmt(cum, 5)),
    ])


def line_report(grid: int, amplitude: float) -> str:
    """line_profiler on the energy evaluation and the solver iteration (if installed)."""
    try:
        from line_profiler import LineProfiler
    except ImportError:
        return "line_profiler is not installed: skipped"
    from engine.droplet import make_solver
    from engine.droplet import energy, nodal, volume_polynomial
    from engine.droplet.solvers import equilibrium, lbfgs
    lp = LineProfiler()
    targets = [energy.EnergyModel.evaluate, energy.EnergyModel.add_gradient, nodal.QuadratureGrid.values,
               nodal.QuadratureGrid.pull_back, volume_polynomial.VolumeCubic.restore, lbfgs.MetricLBFGS.apply]
    solver_class = equilibrium.EquilibriumSolver
    iterate = getattr(solver_class, "_iterate", None) or solver_class._advance
    for fn in targets + [iterate]:
        lp.add_function(fn)
    solver = make_solver(perturbed(grid, 0, amplitude, base_radius=1.0, volume=1.0), max_steps=200, tol=1e-9)
    lp.enable()
    for _ in range(20):
        if solver.done:
            break
        solver.step()
    lp.disable()
    out = io.StringIO()
    lp.print_stats(stream=out, output_unit=1e-3, stripzeros=True)
    return out.getvalue()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.solver_step", description=__doc__.split("\n\n")[0])
    ap.add_argument("--grids", default="64,32", help="grids of the per-step timing")
    ap.add_argument("--seeds", type=int, default=3, help="perturbed starts per case for the per-step timing")
    ap.add_argument("--amplitude", type=float, default=0.05, help="bump amplitude of the per-step starts")
    ap.add_argument("--relax-grid", type=int, default=32)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--profile", action="store_true", help="cProfile the steps of the first grid")
    ap.add_argument("--lines", action="store_true", help="line_profiler on the hottest functions")
    args = ap.parse_args(argv)
    print("\n".join(machine_lines()) + "\n")

    grids = [int(g) for g in args.grids.split(",")]
    rows, timed = [], {}
    for grid in grids:
        st = timed[grid] = step_times(grid, args.seeds, args.amplitude, args.profile and grid == grids[0])
        rows.append([f"{grid} x {grid}", st["steps"], ms(st["median"]), ms(st["mean"]), ms(st["p90"]),
                     ms(st["max"]), st["plain"], ms(st["plain_median"]), ms(st["plain_p10"]), st["special"],
                     ms(st["special_median"])])
    print("### one step of the default solver (relaxations in progress; goal <= 5 ms at 64 x 64)\n")
    print(table(["grid", "steps", "median ms", "mean ms", "p90 ms", "max ms", "plain steps",
                 "plain median ms", "plain p10 ms", "special steps", "special median ms"], rows) + "\n")

    results = [relax_case(name, cap, h, args.relax_grid, args.repeats) for name, cap, h in CASES]
    print(f"### whole relaxation on {args.relax_grid} x {args.relax_grid} from the tests' perturbed start "
          f"(random bumps {AMPLITUDE}, seed {SEED}; median of {args.repeats}; goal well under 1 s)\n")
    print(table(["case", "total ms", "construction ms", "steps", "ms/step", "converged", "apex h",
                 "h rel err", "angle deg", "volume err"],
                [[r["case"], ms(r["total_s"]), ms(r["setup_s"]), r["steps"], ms(r["per_step_s"]),
                  r["converged"], f"{r['apex']:.6f}", sci(r["apex_err"]), f"{r['angle']:.4f}",
                  sci(r["volume_err"])] for r in results]) + "\n")
    for r in results:
        if not r["converged"]:
            print(f"{r['case']}: {r['message']}")

    if args.profile:
        st = timed[grids[0]]
        for kind in ("plain", "special"):
            if st["stats"][kind] is not None:
                print(f"### where the time of a {grids[0]} x {grids[0]} {kind} step goes\n")
                print(profile_report(st["stats"][kind], st[kind]) + "\n")
    if args.lines:
        print(line_report(grids[0], args.amplitude))
    return 0


if __name__ == "__main__":
    sys.exit(main())
