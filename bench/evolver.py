"""Surface Evolver against the engine on Evolver's own mound.fe.

The case: a drop of volume 1 on the plane z = 0, contact angle 90 degrees, no gravity, as shipped
in evolver-doc's mound.fe. Its equilibrium is the hemisphere R = (3 / (2 pi))^(1/3): apex height R
and energy 2 pi R^2 (mound.fe's energy is the facet area plus the contact-line integral
-WALLT * y dx = -cos(angle) A_sl, zero at 90 degrees; ``check_energy_definition`` verifies it).

Evolver runs its recipe of ``g``, ``r`` and ``hessian`` in one process per recipe, printing
total_energy, max(vertex, z), the volume and its ``clock`` (process time since start-up,
datafile included) after every stage. The engine starts from a 45-degree cap of volume 1 with a
free contact line, Young angle 90 degrees and a smooth bump, and is stepped here; ``solver
.diagnostics`` is evaluated after each step outside the timed region. Both curves are relative
errors against the closed form; the time to the target is the first time after which both
errors stay below it. Run ``python -m bench.evolver [--help]``.
"""
from __future__ import annotations

import argparse
import gzip
import json
import math
import os
import pty
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from .solver_common import machine_lines, ms, sci, table

TARGET = 3e-5
R_HEMI = (3.0 / (2.0 * math.pi)) ** (1.0 / 3.0)
E_HEMI = 2.0 * math.pi * R_HEMI ** 2
EVOLVER = "evolver-nox-d"
EXAMPLES = "/usr/share/doc/evolver/examples"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Stage lists per refinement level. "mound": the stage of mound.fe's gogo (g 5, hessian, hessian)
# at every level; "lean": the quickest recipe found here, g 5 once on the coarse cube, then one
# hessian per refinement (Evolver needs level 7, 49k vertices, for 3e-5 in both numbers).
RECIPES = {
    "mound": lambda level: ["g 5", "hessian", "hessian"],
    "lean": lambda level: ["g 5", "hessian"] if level == 1 else ["hessian"],
}
_STAGE = re.compile(r"STAGE (\S+) (\d+) (\S+) (\S+) (\S+) (\S+) (\S+)")


# ---------------------------------------------------------------------------- Evolver
def ensure_evolver(install: bool = True) -> str:
    """Path of mound.fe, installing evolver-nox and evolver-doc with apt-get when missing."""
    def found():
        paths = (f"{EXAMPLES}/mound.fe", f"{EXAMPLES}/mound.fe.gz")
        mound = next((p for p in paths if os.path.exists(p)), None)
        return mound if shutil.which(EVOLVER) and mound else None
    if found() is None and install:
        if os.geteuid() != 0:
            raise RuntimeError("Evolver missing; as root run: apt-get install -y evolver-nox evolver-doc")
        print("installing evolver-nox and evolver-doc with apt-get ...", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update"], check=True, env=env, stdout=subprocess.DEVNULL)
        subprocess.run(["apt-get", "install", "-y", "evolver-nox", "evolver-doc"], check=True, env=env,
                       stdout=subprocess.DEVNULL)
    mound = found()
    if mound is None:
        raise RuntimeError(f"{EVOLVER} or {EXAMPLES}/mound.fe not found (Debian: evolver-nox, evolver-doc)")
    return mound


def evolver_version() -> str:
    out = subprocess.run([EVOLVER, "-V"], capture_output=True, text=True).stdout
    line = next((ln for ln in out.splitlines() if "Version" in ln), "unknown")
    return line.replace("Surface Evolver ", "").strip().rstrip(".")


def mound_copy(workdir: str, mound: str) -> str:
    """mound.fe as shipped, uncompressed into ``workdir``."""
    target = os.path.join(workdir, "mound.fe")
    opener = gzip.open if mound.endswith(".gz") else open
    with opener(mound, "rb") as src, open(target, "wb") as dst:
        dst.write(src.read())
    return target


def _mark(label: str) -> str:
    return (f'printf "STAGE {label} %d %.15g %.15g %.15g %.15g %.6f\\n", vertex_count, total_energy, '
            f'max(vertex, z), body[1].volume, sum(facet where not fixed, area), clock')


def evolver_script(recipe: str, levels: int, prelude: tuple[str, ...] = ()) -> str:
    """The command file: ``re`` then levels - 1 times ``r``, the recipe's stages after each."""
    lines = list(prelude) + [_mark("L0:start"), "re"]
    for level in range(1, levels + 1):
        if level > 1:
            lines.append("r")
        for stage in RECIPES[recipe](level):
            lines += [stage, _mark(f"L{level}:{stage.replace(' ', '')}")]
    return "\n".join(lines + ["q", ""])


def run_evolver(datafile: str, script: str) -> dict:
    """One Evolver process: the stages it printed, each with its wall time and CPU time.

    Evolver's ``clock`` is its process CPU time; the wall time of a stage is when its line
    arrives here, read through a pseudo-terminal so that Evolver's stdio flushes every line.
    Both count from the process start (datafile parsing included).
    """
    cmd = os.path.join(os.path.dirname(datafile), "bench.cmd")
    with open(cmd, "w") as fh:
        fh.write(script)
    master, slave = pty.openpty()
    t0 = time.perf_counter()
    proc = subprocess.Popen([EVOLVER, "-x", "-f", cmd, datafile], stdin=subprocess.DEVNULL, stdout=slave,
                            stderr=slave, cwd=os.path.dirname(datafile))
    os.close(slave)
    lines, pending = [], b""
    while True:
        try:
            chunk = os.read(master, 1 << 16)
        except OSError:  # EIO: the child closed the terminal
            chunk = b""
        if not chunk:
            break
        now = time.perf_counter() - t0
        pending += chunk
        *done, pending = pending.split(b"\n")
        lines += [(now, ln.decode(errors="replace").rstrip("\r")) for ln in done]
    os.close(master)
    status = proc.wait()
    wall = time.perf_counter() - t0
    stages = []
    for stamp, line in lines:
        m = _STAGE.search(line)
        if m:
            label, nv, energy, zmax, volume, area, clock = m.groups()
            stages.append({"stage": label, "vertices": int(nv), "energy": float(energy), "apex": float(zmax),
                           "volume": float(volume), "facet_area": float(area), "cpu_s": float(clock),
                           "wall_s": stamp})
    if status != 0 or not stages:
        tail = "\n".join(ln for _, ln in lines[-6:])
        raise RuntimeError(f"Evolver failed (status {status}): {tail}")
    return {"stages": stages, "wall_s": wall}


def evolver_curve(datafile: str, recipe: str, levels: int, repeats: int) -> dict:
    """Median wall and CPU time per stage over ``repeats`` processes, errors against the hemisphere."""
    runs = [run_evolver(datafile, evolver_script(recipe, levels)) for _ in range(repeats)]
    stages = runs[0]["stages"]
    for i, st in enumerate(stages):
        st["time_s"] = statistics.median(r["stages"][i]["wall_s"] for r in runs)
        st["cpu_s"] = statistics.median(r["stages"][i]["cpu_s"] for r in runs)
        st.update(errors(st["energy"], st["apex"]))
    return {"recipe": recipe, "stages": stages, "wall_s": statistics.median(r["wall_s"] for r in runs),
            "time_to_target": time_to_target(stages)}


def check_energy_definition(datafile: str) -> dict:
    """How mound.fe's total_energy is made, checked numerically.

    At 90 degrees it equals the free facets' area (the wall term is zero), and Richardson
    extrapolation of the last levels of ``lean`` (error ~ h^2, 4x per level) meets 2 pi R^2. At
    60 degrees total_energy = A_lv - cos(60) A_sl, the engine's E: the free cap of volume 1 has
    E = 2.604699 (closed form), which level 5 approaches.
    """
    at90 = run_evolver(datafile, evolver_script("lean", 5))["stages"][-1]
    at60 = run_evolver(datafile, evolver_script("lean", 5, prelude=("angle := 60",)))["stages"][-1]
    return {"wall_term_at_90": at90["energy"] - at90["facet_area"],
            "energy_at_60": at60["energy"], "apex_at_60": at60["apex"],
            "wall_term_at_60": at60["energy"] - at60["facet_area"]}


def richardson(stages: list[dict]) -> float:
    """E_inf from the last two levels' final energies with error ratio 4 (second order)."""
    last = {}
    for st in stages:
        last[st["stage"].split(":")[0]] = st["energy"]
    e = list(last.values())
    return e[-1] + (e[-1] - e[-2]) / 3.0


# ---------------------------------------------------------------------------- engine
def engine_start(grid: int, degree: int, start_angle: float, amplitude: float, width: float):
    """A cap of volume 1 at ``start_angle`` degrees, free line, Young angle 90, plus a bump."""
    from engine.droplet import bump_perturbation, spherical_cap
    drop = spherical_cap(grid, degree, volume=1.0, contact_angle=start_angle, contact_line="free",
                         young_angle=90.0)
    return bump_perturbation(drop, amplitude, width)


def engine_curve(grid: int, degree: int, start_angle: float, amplitude: float, width: float,
                 tol: float | None, max_steps: int) -> dict:
    """Step the default solver to the end; time = solver construction + steps (diagnostics excluded)."""
    from engine.droplet import make_solver
    t0 = time.perf_counter()
    drop = engine_start(grid, degree, start_angle, amplitude, width)
    build = time.perf_counter() - t0
    options = {"max_steps": max_steps} | ({} if tol is None else {"tol": tol})
    t0, c0 = time.perf_counter(), time.process_time()
    solver = make_solver(drop, **options)
    setup, setup_cpu = time.perf_counter() - t0, time.process_time() - c0
    clock, cpu, diag_time, rows = setup, setup_cpu, 0.0, []

    def sample():
        nonlocal diag_time
        t = time.perf_counter()
        d = solver.diagnostics
        diag_time += time.perf_counter() - t
        rows.append({"step": solver.steps, "time_s": clock, "cpu_s": cpu, "energy": d.energy,
                     "apex": d.apex_height, **errors(d.energy, d.apex_height)})
    sample()
    while not solver.done:
        t, c = time.perf_counter(), time.process_time()
        solver.step()
        clock += time.perf_counter() - t
        cpu += time.process_time() - c
        sample()
    return {"grid": grid, "degree": degree, "rows": rows, "build_s": build, "setup_s": setup,
            "solve_s": clock, "solve_cpu_s": cpu, "diagnostics_s": diag_time, "steps": solver.steps,
            "converged": solver.converged,
            "message": solver.message, "time_to_target": time_to_target(rows)}


def engine_best_of(repeats: int, **kw) -> dict:
    """The run with the median time to the target (or median solve time) of ``repeats`` runs."""
    runs = [engine_curve(**kw) for _ in range(repeats)]
    key = lambda r: ((r["time_to_target"] or {}).get("time_s", math.inf), r["solve_s"])
    return sorted(runs, key=key)[len(runs) // 2]


def errors(energy: float, apex: float) -> dict:
    """Relative errors of energy and apex height against the hemisphere."""
    return {"energy_err": abs(energy - E_HEMI) / E_HEMI, "apex_err": abs(apex - R_HEMI) / R_HEMI}


def time_to_target(rows: list[dict], target: float = TARGET) -> dict | None:
    """The first row after which energy and apex errors both stay below ``target``."""
    hit = None
    for row in rows:
        ok = row["energy_err"] < target and row["apex_err"] < target
        hit = (hit or row) if ok else None
    return hit


# ---------------------------------------------------------------------------- whole process
def engine_process(grid: int, degree: int, start_angle: float, perturb: float) -> dict:
    """``python -m engine relax`` as a subprocess from the same start cap, wall clock included."""
    from engine.droplet import cap_from_volume_and_angle
    base = cap_from_volume_and_angle(1.0, math.radians(start_angle)).base_radius
    cmd = [sys.executable, "-m", "engine", "relax", "--grid", str(grid), "--degree", str(degree),
           "--contact-line", "free", "--base-radius", repr(base), "--volume", "1", "--young-angle", "90",
           "--perturb", repr(perturb), "--seed", "0", "--json"]
    t0, c0 = time.perf_counter(), child_cpu()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    wall, cpu = time.perf_counter() - t0, child_cpu() - c0
    if proc.returncode != 0:
        raise RuntimeError(f"engine relax failed: {proc.stderr.strip()}")
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"wall_s": wall, "cpu_s": cpu, "solver_s": out["wall_s"], "steps": out["steps"],
            "converged": out["converged"],
            **errors(out["energy"], out["apex_height"]), "command": " ".join(cmd[1:])}


def python_startup() -> float:
    """Wall time of ``python -c 'import engine.droplet'``: the engine's share of start-up."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import engine.droplet"], check=True, cwd=REPO)
    return time.perf_counter() - t0


# ---------------------------------------------------------------------------- report
def plot(path: str, evolver: list[dict], engine: list[dict]) -> str | None:
    """Both error curves against time, log-log (skipped without matplotlib)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.4), dpi=100, sharey=True)
    for ax, key, title in zip(axes, ("energy_err", "apex_err"), ("energy", "apex height")):
        for ev, style in zip(evolver, ("s-", "D--")):
            pts = [(s["time_s"], s[key]) for s in ev["stages"] if s["stage"] != "L0:start"]
            ax.plot(*zip(*pts), style, color="black", ms=3, lw=1, label=f"Evolver ({ev['recipe']})")
        for run in engine:
            pts = [(r["time_s"], max(r[key], 1e-12)) for r in run["rows"]]
            ax.plot(*zip(*pts), "-", lw=1.2, label=f"engine {run['grid']}x{run['grid']}, p={run['degree']}")
        for run in evolver + engine:  # where both errors have dropped below the target for good
            if run["time_to_target"]:
                ax.plot(run["time_to_target"]["time_s"], run["time_to_target"][key], "o", mfc="none",
                        mec="red", ms=7)
        ax.axhline(TARGET, color="grey", ls=":", lw=1)
        ax.text(2.2e-3, TARGET * 1.4, f"target {TARGET:g}", fontsize=7, color="grey")
        ax.set(xscale="log", yscale="log", xlabel="wall time (s)", title=f"relative error of the {title}")
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylim(1e-10, 1)
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def evolver_table(ev: dict) -> str:
    rows = [[s["stage"], s["vertices"], ms(s["time_s"]), ms(s["cpu_s"]), f"{s['energy']:.10f}",
             sci(s["energy_err"]), f"{s['apex']:.8f}", sci(s["apex_err"]), f"{s['volume']:.8f}"]
            for s in ev["stages"]]
    headers = ["stage", "vertices", "wall ms", "cpu ms", "total_energy", "E rel err", "max z", "h rel err",
               "volume"]
    return table(headers, rows)


def engine_table(run: dict, every: int = 1) -> str:
    rows = [[r["step"], ms(r["time_s"]), ms(r["cpu_s"]), f"{r['energy']:.10f}", sci(r["energy_err"]),
             f"{r['apex']:.8f}", sci(r["apex_err"])] for i, r in enumerate(run["rows"])
            if i % every == 0 or i == len(run["rows"]) - 1]
    return table(["step", "wall ms", "cpu ms", "energy", "E rel err", "apex", "h rel err"], rows)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="python -m bench.evolver", description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", type=int, default=7, help="Evolver refinement levels (7 reaches 3e-5)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per case; the median is reported")
    ap.add_argument("--grids", default="10,12,16,24,32", help="engine grid sizes, comma separated")
    ap.add_argument("--degree", type=int, default=3)
    ap.add_argument("--start-angle", type=float, default=45.0, help="contact angle of the engine's start cap")
    ap.add_argument("--probe-angle", type=float, default=60.0,
                    help="also try this start angle once on 16x16 and report the outcome (0: skip)")
    ap.add_argument("--bump", type=float, default=0.05, help="amplitude of the bump on the start cap")
    ap.add_argument("--tol", type=float, default=None, help="engine tolerance (default: the solver's)")
    ap.add_argument("--max-steps", type=int, default=500)
    ap.add_argument("--plot", default=os.path.join(REPO, "docs", "images", "evolver_vs_engine.png"))
    ap.add_argument("--json", default=None, help="also write all numbers to this JSON file")
    ap.add_argument("--no-install", action="store_true", help="do not apt-get install Evolver when missing")
    return ap.parse_args(argv)


def evolver_side(mound: str, args) -> dict:
    """Both recipes, the energy check, and whole-process and start-up wall times."""
    with tempfile.TemporaryDirectory(prefix="bench-evolver-") as work:
        datafile = mound_copy(work, mound)
        check = check_energy_definition(datafile)
        curves = [evolver_curve(datafile, recipe, args.levels, args.repeats) for recipe in RECIPES]
        startup = [run_evolver(datafile, _mark("L0:start") + "\nq\n")["wall_s"] for _ in range(args.repeats)]
    for ev in curves:
        print(f"### Evolver, recipe '{ev['recipe']}' (process wall {ms(ev['wall_s'])} ms)\n")
        print(evolver_table(ev) + "\n")
    lean = next(ev for ev in curves if ev["recipe"] == "lean")
    e_inf = richardson(lean["stages"])
    print(f"mound.fe's energy: total_energy - free facet area = {check['wall_term_at_90']:.1e} at 90 deg; "
          f"Richardson on the last two levels: E = {e_inf:.10f} "
          f"(rel. err {abs(e_inf - E_HEMI) / E_HEMI:.1e}).")
    print(f"At angle := 60, level 5: E = {check['energy_at_60']:.6f} (free cap: 2.604699), max z = "
          f"{check['apex_at_60']:.6f} (0.575882), wall term {check['wall_term_at_60']:.4f} = -cos(60) A_sl\n")
    return {"curves": curves, "lean": lean, "check": check, "startup_s": statistics.median(startup),
            "mound": mound}


def engine_side(args) -> list[dict]:
    """The stepped engine runs, one table each, and the optional probe of another start angle."""
    runs = []
    for grid in (int(g) for g in args.grids.split(",")):
        run = engine_best_of(args.repeats, grid=grid, degree=args.degree, start_angle=args.start_angle,
                             amplitude=args.bump, width=0.3, tol=args.tol, max_steps=args.max_steps)
        runs.append(run)
        print(f"### engine {grid}x{grid}, degree {args.degree}, from a {args.start_angle:g}-degree cap: "
              f"{run['steps']} steps, {run['message']}; cap + bump {ms(run['build_s'])} ms (not counted), "
              f"solver construction {ms(run['setup_s'])} ms (counted), total solver {ms(run['solve_s'])} ms, "
              f"diagnostics (excluded) {ms(run['diagnostics_s'])} ms\n")
        print(engine_table(run, every=max(1, len(run["rows"]) // 25)) + "\n")
    if args.probe_angle:
        probe = engine_curve(16, args.degree, args.probe_angle, args.bump, 0.3, args.tol, args.max_steps)
        last = probe["rows"][-1]
        print(f"probe: 16x16 from a {args.probe_angle:g}-degree cap: {probe['steps']} steps, "
              f"{probe['message']}; "
              f"final E err {sci(last['energy_err'])}, h err {sci(last['apex_err'])}, time to target "
              f"{ms((probe['time_to_target'] or {}).get('time_s'))} ms\n")
    return runs


def _hit(x: dict, key: str = "time_s") -> float | None:
    return x["time_to_target"][key] if x["time_to_target"] else None


def ratio_report(evolver: list[dict], engine: list[dict], repeats: int) -> dict:
    """The time-to-target table and the ratios of the best of each side, in wall and CPU time."""
    rows = [[f"Evolver {ev['recipe']}", (ev["time_to_target"] or {}).get("stage", "-"), ms(_hit(ev)),
             ms(_hit(ev, "cpu_s")), sci(ev["stages"][-1]["energy_err"]), sci(ev["stages"][-1]["apex_err"])]
            for ev in evolver]
    rows += [[f"engine {r['grid']}x{r['grid']} p{r['degree']}",
              f"step {r['time_to_target']['step']}" if r["time_to_target"] else "-", ms(_hit(r)),
              ms(_hit(r, "cpu_s")), sci(r["rows"][-1]["energy_err"]), sci(r["rows"][-1]["apex_err"])]
             for r in engine]
    print(f"### time to {TARGET:g} in both energy and apex height (median of {repeats})\n")
    print(table(["solver", "reached at", "wall ms", "cpu ms", "final E err", "final h err"], rows) + "\n")
    out = {}
    for key, name in (("time_s", "wall"), ("cpu_s", "CPU")):
        ev_best = min((_hit(ev, key) for ev in evolver if ev["time_to_target"]), default=None)
        best = min((r for r in engine if r["time_to_target"]), key=lambda r: _hit(r, key), default=None)
        ratio = ev_best / _hit(best, key) if ev_best and best else None
        out[name] = {"evolver_s": ev_best, "engine_s": best and _hit(best, key), "ratio": ratio,
                     "grid": best and best["grid"]}
        print(f"{name} time: best Evolver {ms(ev_best)} ms, best engine {ms(best and _hit(best, key))} ms "
              f"({best and best['grid']}x{best and best['grid']}): engine faster by "
              f"{'-' if ratio is None else f'{ratio:.1f}x'} (goal >= 50x)")
    print()
    return out


def child_cpu() -> float:
    """User + system CPU seconds of all waited-for child processes so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def process_report(ev: dict, engine: list[dict], args) -> list[dict]:
    """Whole processes: Evolver's lean recipe against ``python -m engine relax`` on the fastest grid
    whose command-line run (its own perturbation, default tolerance) also meets the target."""
    candidates = sorted((r for r in engine if r["time_to_target"]), key=_hit) or engine
    for run in candidates:
        grid = run["grid"]
        proc = [engine_process(grid, args.degree, args.start_angle, args.bump) for _ in range(args.repeats)]
        p = sorted(proc, key=lambda r: r["wall_s"])[len(proc) // 2]
        if p["energy_err"] < TARGET and p["apex_err"] < TARGET:
            break
        print(f"python -m engine relax --grid {grid}: errors {sci(p['energy_err'])}, {sci(p['apex_err'])} "
              f"miss the target" + ("; trying the next grid" if run is not candidates[-1] else ""))
    startup = statistics.median(python_startup() for _ in range(args.repeats))
    with tempfile.TemporaryDirectory(prefix="bench-evolver-") as work:
        datafile = mound_copy(work, ev["mound"])
        runs = []
        for _ in range(args.repeats):
            c0 = child_cpu()
            wall = run_evolver(datafile, evolver_script("lean", args.levels))["wall_s"]
            runs.append((wall, child_cpu() - c0))
    ev_wall, ev_cpu = sorted(runs)[len(runs) // 2]
    lean = ev["lean"]
    print("### whole process, wall clock including start-up (median)\n")
    print(table(["process", "wall ms", "cpu ms", "solving ms (wall)", "E rel err", "h rel err"], [
        [f"evolver-nox-d, recipe 'lean' to level {args.levels}", ms(ev_wall), ms(ev_cpu), ms(_hit(lean)),
         sci(lean["stages"][-1]["energy_err"]), sci(lean["stages"][-1]["apex_err"])],
        ["evolver-nox-d start-up only (load mound.fe, q)", ms(ev["startup_s"]), "-", "-", "-", "-"],
        [f"python -m engine relax --grid {grid} (3 random bumps)", ms(p["wall_s"]), ms(p["cpu_s"]),
         ms(p["solver_s"]), sci(p["energy_err"]), sci(p["apex_err"])],
        ["python -c 'import engine.droplet'", ms(startup), "-", "-", "-", "-"],
    ]) + "\n")
    print(f"engine command: python {p['command']} ({p['steps']} steps, converged {p['converged']}); "
          f"whole process Evolver / engine = {ev_wall / p['wall_s']:.2f}x wall, "
          f"{ev_cpu / p['cpu_s']:.2f}x CPU\n")
    return proc


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    mound = ensure_evolver(install=not args.no_install)
    print("\n".join(machine_lines({"evolver": evolver_version()})))
    print(f"\nreference: hemisphere of volume 1, R = {R_HEMI:.12f}, E = 2 pi R^2 = {E_HEMI:.12f}; "
          f"target {TARGET:g} relative in energy and apex height\n")
    ev = evolver_side(mound, args)
    engine = engine_side(args)
    ratio = ratio_report(ev["curves"], engine, args.repeats)
    proc = process_report(ev, engine, args)
    png = plot(args.plot, ev["curves"], engine)
    print(f"plot: {png or 'skipped (matplotlib missing)'}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"evolver": ev, "engine": engine, "process": proc, "ratio": ratio}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
