"""``python -m engine sweep``: run one engine command over a grid of its options, on Dask.

SPEC (JSON or TOML) names the command, the options it keeps fixed and the lists of values it varies;
the cases are the Cartesian product of the lists. Each finished case is one row of RESULTS (CSV or
Parquet), written at once; ``--resume`` skips the cases RESULTS already holds. Exit status: 0 when
every case ended ok, 3 when some did not (their status says why) or the sweep was interrupted,
2 for a bad spec or bad arguments.
"""
from __future__ import annotations

import argparse
import json
import sys


def add_parser(sub) -> None:
    p = sub.add_parser("sweep", help="run a command over a grid of its options (Dask)",
                       description=__doc__.splitlines()[0])
    p.add_argument("spec", metavar="SPEC.json|SPEC.toml",
                   help='{"command": "relax", "fixed": {option: value}, "vary": {option: [values]}}')
    p.add_argument("--out", required=True, metavar="RESULTS.csv|.parquet",
                   help="one row per case: its options, status and the command's JSON (nested keys dotted)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the local Dask cluster (default: one per core); "
                        "0 runs the cases one by one in this process, without Dask")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a running Dask scheduler (e.g. tcp://10.0.0.5:8786) instead of a "
                        "local cluster")
    p.add_argument("--resume", action="store_true", help="go on with RESULTS: skip the cases it already holds")
    p.add_argument("--plot", metavar="F.png", default=None,
                   help="plot a result over the first two varied options (matplotlib)")
    p.add_argument("--plot-key", metavar="COLUMN", default=None,
                   help="the result column --plot shows (default: the command's main result, e.g. relax's "
                        "base_radius.mean)")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..sweep import load_spec, plot_results, run_sweep
    from ..sweep.plot import check_plot_path

    spec = load_spec(args.spec)
    if args.plot:
        check_plot_path(args.plot)
    report = run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume)
    result = report.as_dict()
    if args.plot and not report.interrupted:
        result["plot"] = plot_results(spec, args.out, args.plot, args.plot_key)
    if args.json:
        print(json.dumps(result))
    else:
        print(format_summary(result))
    if report.interrupted:
        print(f"python -m engine sweep: interrupted after {report.ran} of {report.cases - report.skipped} "
              f"cases; run again with --resume to go on", file=sys.stderr)
    return 0 if report.ok == report.cases - report.skipped and not report.interrupted else 3


def format_summary(r: dict) -> str:
    lines = [f"{r['cases']} cases: {r['ran']} ran ({r['ok']} ok, {r['not_converged']} not converged, "
             f"{r['failed']} failed), {r['skipped']} already in {r['out']}; {r['wall_s']:.1f} s"]
    if r.get("plot"):
        lines.append(f"plot: {r['plot']}")
    return "\n".join(lines)
