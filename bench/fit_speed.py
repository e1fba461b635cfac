"""Reconstruction speed: scattered evaluation against scipy's NdBSpline, and whole fits of 10 000
and 100 000 points.

(a) Points and all derivatives to order 2 (S, S_u, S_v, S_uu, S_uv, S_vv) at 40 000 random (u, v)
    of a 24 x 24 cubic polar droplet surface (periodic in v): engine.nurbs.scattered, scipy's
    compiled NdBSpline (one call per derivative, as it takes one ``nu`` a call, on the same knots
    and control net), and the engine's general NurbsSurface.derivatives (its older scattered
    path). Best of ``repeats``; the largest difference to NdBSpline is printed.
(b) fit_droplet on synthetic 60 degree caps (sigma = 0.002, substrate points around) of 10 000
    and 100 000 points, with the time of each stage from the progress callback.
Not a test: nothing here asserts a time. One BLAS thread (see bench/__main__.py).
"""
from __future__ import annotations

import argparse
import os
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
from scipy.interpolate import NdBSpline  # noqa: E402

from engine.droplet import spherical_cap  # noqa: E402
from engine.fit import fit_droplet  # noqa: E402
from engine.fit.synthetic import spherical_cap_scan  # noqa: E402
from engine.nurbs.scattered import PAIRS, ScatteredEvaluator  # noqa: E402


def best(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def scattered(points: int, repeats: int) -> None:
    s = spherical_cap(24, 3, contact_angle=120).surface
    rng = np.random.default_rng(0)
    u, v = rng.uniform(*s.domain_u, points), rng.uniform(*s.domain_v, points)
    x = np.stack([u, v], axis=1)
    nd = NdBSpline((s.knots_u, s.knots_v), s.control_points, (3, 3))
    ev = ScatteredEvaluator(s)
    t_nd, ref = best(lambda: [nd(x, nu=kl) for kl in PAIRS], repeats)
    t_en, out = best(lambda: ev.evaluate(u, v, 2), repeats)
    t_old, _ = best(lambda: s.derivatives(u, v, 2), repeats)
    err = max(float(np.abs(out[kl] - r).max() / np.abs(r).max()) for kl, r in zip(PAIRS, ref))
    print(f"(a) {points} scattered points, S and derivatives to order 2, 24 x 24 cubic net (best of {repeats})")
    print(f"    engine.nurbs.scattered     {1e3 * t_en:8.1f} ms   ratio to NdBSpline {t_en / t_nd:.2f}")
    print(f"    scipy NdBSpline (6 calls)  {1e3 * t_nd:8.1f} ms")
    print(f"    NurbsSurface.derivatives   {1e3 * t_old:8.1f} ms   ratio to NdBSpline {t_old / t_nd:.2f}")
    print(f"    largest relative difference to NdBSpline {err:.1e}")


def fit(n_drop: int, repeats: int) -> None:
    pts = spherical_cap_scan(60, n_drop, 0.002, seed=1)
    n_sub = int(0.2 * n_drop)  # about a fifth more on the substrate: trim to the drop's count
    pts = np.vstack([pts[:n_drop], pts[n_drop:n_drop + n_sub]])
    stages = []

    def progress(fraction, stage):
        stages.append((time.perf_counter(), stage))
    walls = []
    for _ in range(repeats):
        stages.clear()
        t0 = time.perf_counter()
        res = fit_droplet(pts, progress=progress)
        walls.append(time.perf_counter() - t0)
    s = res.summary()
    print(f"(b) fit of {len(pts)} points ({n_drop} on a 60 degree cap): {min(walls):.2f} s "
          f"(best of {repeats}); angle {s['contact_angle_deg']['mean']:.3f} deg, residual/sigma "
          f"{s['residual_rms'] / 0.002:.3f}")
    prev = t0
    parts = []
    for t, stage in stages:
        parts.append(f"{stage.split(' ')[0]} {t - prev:.2f}")
        prev = t
    print("    stages (s, each ending at the named next stage): " + ", ".join(parts))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench fit_speed", description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=40000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--skip-fit", action="store_true")
    args = ap.parse_args(argv)
    scattered(args.points, args.repeats)
    if not args.skip_fit:
        fit(10000, 3)
        fit(100000, 1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
