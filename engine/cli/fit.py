"""``python -m engine fit FILE``: reconstruct a scanned drop as a NURBS droplet and report its numbers.

Prints a readable summary, or with ``--json`` one JSON object as the last line of stdout (the keys
of engine.fit.FitResult.summary). Exit status 0 fitted (and, with --relax, relaxed to convergence);
2 bad input (one line on stderr); 3 the relaxation did not converge; 4 non-finite numbers.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

from ..droplet import droplet_to_json
from ..fit import FORMATS, fit_droplet, read_scan
from ..fit.fitter import DEGREE_RANGE, GRID_RANGE


def add_parser(sub) -> None:
    p = sub.add_parser("fit", help="fit a scanned drop (point cloud) into a NURBS droplet",
                       description="Fit a point cloud of a sessile drop and the substrate around it (PLY, "
                                   "XYZ/CSV text, NPY) into the engine's polar NURBS droplet; report volume, "
                                   "contact angles along the whole line, base area, curvature and residuals.")
    p.add_argument("file", help="the scan: .ply (ascii or binary), .xyz/.txt/.csv text, .npy (N, 3)")
    p.add_argument("--format", choices=FORMATS, default=None, help="file format (default: from the suffix)")
    p.add_argument("--substrate", default="auto", metavar="auto|NX,NY,NZ,D",
                   help="the substrate plane NX x + NY y + NZ z + D = 0, or auto (found in the scan)")
    p.add_argument("--grid", type=int, default=20,
                   help=f"rows = columns of the fitted polar grid, {GRID_RANGE[0]} to {GRID_RANGE[1]}")
    p.add_argument("--degree", type=int, default=3, help=f"NURBS degree, {DEGREE_RANGE[0]} to {DEGREE_RANGE[1]}")
    p.add_argument("--smoothing", default="auto", metavar="auto|S",
                   help="smoothing weight (dimensionless, >= 0) or auto (the residual matches the noise)")
    p.add_argument("--relax", action="store_true",
                   help="relax the fitted drop with its line pinned and report its distance to equilibrium")
    p.add_argument("--save-state", metavar="F.json", default=None,
                   help="save the fitted droplet (substrate frame) as a state file for relax --state")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    p.set_defaults(func=run)


def _finite(obj) -> bool:
    if isinstance(obj, dict):
        return all(_finite(v) for v in obj.values())
    if isinstance(obj, (list, tuple)):
        return all(_finite(v) for v in obj)
    if isinstance(obj, float):
        return math.isfinite(obj)
    return True


def run(args: argparse.Namespace) -> int:
    if args.save_state and not os.path.isdir(os.path.dirname(os.path.abspath(args.save_state))):
        raise ValueError(f"--save-state: the folder of {args.save_state!r} does not exist")
    smoothing = args.smoothing
    if smoothing != "auto":
        try:
            smoothing = float(smoothing)
        except ValueError:
            raise ValueError(f"--smoothing must be 'auto' or a number >= 0, got {args.smoothing!r}") from None
    t0 = time.perf_counter()
    points = read_scan(args.file, args.format)
    result = fit_droplet(points, substrate=args.substrate, grid=args.grid, degree=args.degree, smoothing=smoothing)
    if args.relax:
        result.relax()
    summary = result.summary()
    summary["wall_s"] = time.perf_counter() - t0  # reading, fitting and relaxing
    if not _finite({k: v for k, v in summary.items() if k not in ("contact_angle_sensitivity_deg",
                                                                  "contact_angle_error_deg")}):
        print("python -m engine fit: error: the fit produced non-finite numbers; "
              "try a smaller --grid or --substrate", file=sys.stderr)
        if args.json:
            print(json.dumps(summary))
        return 4
    if args.save_state:
        try:
            with open(args.save_state, "w") as fh:
                fh.write(droplet_to_json(result.droplet))
        except OSError as exc:
            raise ValueError(f"--save-state: cannot write {args.save_state!r}: {exc.strerror}") from None
    print(json.dumps(summary) if args.json else format_summary(summary))
    return 0 if summary["converged"] else 3


def format_summary(r: dict) -> str:
    ca, br = r["contact_angle_deg"], r["base_radius"]
    lines = [
        f"{r['message']}: {r['n_inliers']} of {r['n_points']} points on the drop, {r['n_outliers']} outliers "
        f"({r['wall_s']:.2f} s)",
        f"volume          {r['volume']:.8g}",
        f"base area       {r['base_area']:.8g}",
        f"apex height     {r['apex_height']:.8g}",
        f"contact angle   mean {ca['mean']:.3f}  min {ca['min']:.3f}  max {ca['max']:.3f} deg "
        f"(+- {r['contact_angle_error_deg']:.2f} from smoothing x0.3, x3)",
        f"base radius     mean {br['mean']:.6g}  min {br['min']:.6g}  max {br['max']:.6g}",
        f"mean curvature  mean {r['mean_curvature']['mean']:.6g}  cv {r['mean_curvature']['cv']:.2e}",
        f"residual        rms {r['residual_rms']:.3g}  max {r['residual_max']:.3g}  (noise sigma "
        f"{r['noise_sigma']:.3g}, smoothing {r['smoothing']:.3g})",
        f"Young-Laplace   2H = p - G z: p {r['young_laplace_fit']['pressure']:.5g}  G "
        f"{r['young_laplace_fit']['gravity_G']:.4g}  Bond {r['young_laplace_fit']['bond_number']:.4g}",
    ]
    if "equilibrium" in r:
        e = r["equilibrium"]
        lines.append(f"equilibrium     distance rms {e['distance_rms']:.3g}  max {e['distance_max']:.3g} "
                     f"({e['message']}, {e['steps']} steps)")
    return "\n".join(lines)
