"""``python -m engine loft-table``: lofting accuracy of the report's hemisphere (engine.loft.report).

Lofts the polar hemisphere grid at several grid sizes and degrees, including the seed report's
100 x 100 at degree 99, and prints one row per case: volume error, curvature error, apex normal,
shape error, residual at the data points, condition estimates, an ill-conditioning flag, times.
"""
from __future__ import annotations

import argparse

from ..loft.report import DEFAULT_CASES, DEFAULT_SAMPLES, format_table, loft_table

MAX_SIDE = 1000  # a 1000 x 1000 grid already takes seconds and ~100 MB per array
MAX_SAMPLES = 4096


def _grid(text: str) -> tuple[int, int]:
    try:
        rows, columns = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--grid must look like ROWSxCOLUMNS (e.g. 33x32), got {text!r}") from None
    if not (4 <= rows <= MAX_SIDE and 4 <= columns <= MAX_SIDE):
        raise argparse.ArgumentTypeError(f"--grid needs 4 to {MAX_SIDE} rows and columns, got {text!r}")
    return rows, columns


def _degree(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"--degree must be an integer >= 1, got {text!r}")
    return value


def add_parser(sub):
    p = sub.add_parser("loft-table", help="loft the report's hemisphere at several grids and degrees",
                       description=__doc__.splitlines()[0])
    p.add_argument("--grid", type=_grid, action="append", metavar="ROWSxCOLUMNS",
                   help="polar grid size (repeatable); default: 17x16, 33x32, 65x64, 100x100 and "
                        "the report's case")
    p.add_argument("--degree", type=_degree, action="append",
                   help="degree in both directions (repeatable); default 3, 4, 5 (and 99 on 100x100)")
    p.add_argument("--samples", type=int, nargs=2, default=DEFAULT_SAMPLES, metavar=("NU", "NV"),
                   help="sample grid for the curvature and shape errors (default %(default)s)")
    p.set_defaults(func=run)


def cases_from(args) -> tuple:
    """The (rows, columns, degree) cases the arguments ask for."""
    if args.grid is None and args.degree is None:
        return DEFAULT_CASES
    grids = args.grid or sorted({(m, n) for m, n, _ in DEFAULT_CASES})
    degrees = args.degree or [3, 4, 5]
    return tuple((m, n, p) for m, n in grids for p in degrees if p <= min(m, n) - 1)


def run(args) -> int:
    cases = cases_from(args)
    if not cases:
        raise ValueError("--degree must be at most min(rows, columns) - 1 for at least one --grid")
    if min(args.samples) < 2 or max(args.samples) > MAX_SAMPLES:
        raise ValueError(f"--samples must be two integers from 2 to {MAX_SAMPLES}, got {args.samples}")
    print("Hemisphere of radius 1 lofted through the polar grid (apex row collapsed, azimuth periodic)")
    print(format_table(loft_table(cases, tuple(args.samples))))
    return 0
