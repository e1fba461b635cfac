"""The report's seed method against the default solver on the same start (docs/solver.md).

Start: a half-spheroid of volume 1 pinned on the unit circle (its edge meets the substrate at
90 degrees, its top is flatter than a sphere), perturbed by three smooth bumps. The equilibrium is
the spherical cap of base radius 1 and volume 1 (contact angle 59.6844 deg): relaxing it shows the
report's trend - a spherical cap with a smaller contact angle. Both methods run on a 16 x 16 grid;
the plots show energy above the cap's, volume error and contact angle against steps.

Run: ``python -m bench.solver_comparison [--out docs/images]``.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from . import solver_common  # noqa: F401  (before numpy: one BLAS thread, as in the other benchmarks)

import numpy as np  # noqa: E402

from engine.cli.relax import random_bumps  # noqa: E402
from engine.droplet import make_solver, spherical_cap  # noqa: E402
from engine.droplet.cap import cap_from_base_and_volume  # noqa: E402

GRID = 16


def start_shape():
    drop = spherical_cap(GRID, base_radius=1.0)
    flat = drop.with_points(drop.points * np.array([1.0, 1.0, 1.0 / (2.0 * np.pi / 3.0)]))
    return random_bumps(flat.with_physics(volume=1.0), 0.01, seed=4)


def run(method: str, **options):
    solver = make_solver(start_shape(), method, **options)
    t0 = time.perf_counter()
    solver.run()
    return solver, time.perf_counter() - t0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/images", help="folder for the PNG plots")
    args = parser.parse_args(argv)
    cap = cap_from_base_and_volume(1.0, 1.0)
    e_ref = cap.energy(np.radians(start_shape().physics.young_angle))
    theta_ref = np.degrees(cap.contact_angle)
    runs = {"default": run("default"), "seed": run("seed", max_steps=20000, patience=1500)}
    print(f"start: half-spheroid of volume 1 on a = 1, {GRID} x {GRID} grid; "
          f"equilibrium: cap with theta = {theta_ref:.4f} deg, E = {e_ref:.6f}")
    print(f"{'method':8s} {'steps':>6s} {'time s':>7s} {'E - E_cap':>10s} {'theta mean':>10s} "
          f"{'theta min..max':>18s} {'cv(H)':>8s} {'max |dV/V|':>10s}  message")
    for name, (solver, wall) in runs.items():
        d = solver.diagnostics
        vol = max(abs(r.volume_rel_error) for r in solver.history)
        ca = d.contact_angle_deg
        print(f"{name:8s} {solver.steps:6d} {wall:7.2f} {d.energy - e_ref:10.2e} {ca['mean']:10.4f} "
              f"{ca['min']:8.3f}..{ca['max']:<8.3f} {d.mean_curvature['cv']:8.1e} {vol:10.1e}  {solver.message}")
    plot(runs, e_ref, theta_ref, Path(args.out))
    return 0


def plot(runs: dict, e_ref: float, theta_ref: float, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    # the discrete optimum (the default method's end) lies ~1e-4 below the exact cap on this grid
    floor = min(min(r.energy for r in solver.history) for solver, _ in runs.values())
    for name, (solver, _) in runs.items():
        steps = np.array([r.step for r in solver.history])
        energy = np.array([r.energy for r in solver.history]) - floor
        axes[0].semilogy(steps, np.maximum(energy, 1e-13), label=name)
        axes[1].semilogy(steps, np.maximum(np.abs([r.volume_rel_error for r in solver.history]), 1e-17), label=name)
        axes[2].plot(steps, [r.contact_angle_deg for r in solver.history], label=name)
    axes[0].set(title="energy above the discrete minimum", xlabel="step", ylabel="E - E_min")
    axes[1].set(title="volume error", xlabel="step", ylabel="|V - V0| / V0")
    axes[2].axhline(theta_ref, color="k", lw=0.8, ls="--", label="cap 59.68 deg")
    axes[2].set(title="mean contact angle", xlabel="step", ylabel="degrees")
    for ax in axes:
        ax.set_xscale("log")
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / "solver_comparison.png", dpi=90)
    print(f"wrote {out / 'solver_comparison.png'}")


if __name__ == "__main__":
    raise SystemExit(main())
