"""Lofting accuracy of the report's hemisphere: the table behind ``python -m engine loft-table``.

The seed report lofts a hemisphere of radius 1 through a 100 x 100 grid at degree 99. Each row of
the table lofts the polar hemisphere grid (engine.grids.hemisphere_polar_grid: apex row collapsed,
azimuth periodic) at one grid size and degree and measures it against the exact hemisphere:

- volume error: V / (2 pi / 3) - 1 (relative);
- curvature error: max |H - 1| on a tensor grid of samples including u = 0 and u = 1;
- apex normal error: max |n(0, v) - (0, 0, 1)| over the sampled v;
- radius error: max ||S(u, v)| - 1| on the samples (the shape between the data points);
- residual: max |S(t_i, s_j) - P_ij| at the data points (what interpolation promises);
- the collocation conditions of both directions (1-norm), whether the IllConditionedWarning
  fired (it is caught and shown as a flag), and the times of the loft and of the evaluation.

Degree 99 is the report's setting: its numbers are garbage and are printed as they come.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np

from ..grids import hemisphere_polar_grid
from ..nurbs.validation import check_degree
from .collocation import IllConditionedWarning
from .interpolate import Lofter

HEMISPHERE_VOLUME = 2.0 * np.pi / 3.0
REPORT_CASE = (100, 100, 99)  # rows, columns, degree of the seed report
DEFAULT_CASES = tuple((m, n, p) for m, n in ((17, 16), (33, 32), (65, 64), (100, 100)) for p in (3, 4, 5)) \
    + (REPORT_CASE,)
DEFAULT_SAMPLES = (257, 256)  # u (both ends included) x v (one period)


@dataclass(frozen=True)
class LoftRow:
    """One lofted hemisphere measured against the exact one (errors are dimensionless: R = 1)."""
    rows: int
    columns: int
    degree: int
    volume_error: float
    curvature_error: float
    apex_normal_error: float
    radius_error: float
    residual: float
    condition_u: float
    condition_v: float
    ill_conditioned: bool
    loft_seconds: float
    eval_seconds: float


def hemisphere_row(rows: int, columns: int, degree: int,
                   samples: tuple[int, int] = DEFAULT_SAMPLES) -> LoftRow:
    """Loft the rows x columns polar hemisphere at ``degree`` in both directions and measure it."""
    rows = check_degree(rows, "rows", minimum=4)
    columns = check_degree(columns, "columns", minimum=4)
    degree = check_degree(degree, "degree")
    if degree > min(rows, columns) - 1:
        raise ValueError(f"degree must be at most min(rows, columns) - 1 = {min(rows, columns) - 1}, "
                         f"got {degree}")
    su, sv = (check_degree(s, "samples", minimum=2) for s in samples)
    pts = hemisphere_polar_grid(rows, columns)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", IllConditionedWarning)
        start = time.perf_counter()
        lofter = Lofter.from_points(pts, degree, degree, periodic_v=True)
        surface = lofter.loft(pts)
        loft_seconds = time.perf_counter() - start
    ill = any(issubclass(w.category, IllConditionedWarning) for w in caught)
    for w in caught:  # anything else is not ours to swallow
        if not issubclass(w.category, IllConditionedWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)

    start = time.perf_counter()
    u, v = np.linspace(0.0, 1.0, su), np.linspace(0.0, 1.0, sv, endpoint=False)
    with np.errstate(all="ignore"):  # degree 99 overflows: its garbage is reported, not raised
        volume = surface.volume()
        H = surface.curvature_grid(u, v).mean
        x = surface.evaluate_grid(u, v)
        apex = surface.normal(np.zeros_like(v), v)
        at_data = surface.evaluate_grid(lofter.params_u, lofter.params_v)
        row = LoftRow(
            rows=rows, columns=columns, degree=degree,
            volume_error=float(volume / HEMISPHERE_VOLUME - 1.0),
            curvature_error=_max(np.abs(H - 1.0)),
            apex_normal_error=_max(np.linalg.norm(apex - [0.0, 0.0, 1.0], axis=-1)),
            radius_error=_max(np.abs(np.linalg.norm(x, axis=-1) - 1.0)),
            residual=_max(np.abs(at_data - pts)),
            condition_u=lofter.collocation_u.condition, condition_v=lofter.collocation_v.condition,
            ill_conditioned=ill, loft_seconds=loft_seconds, eval_seconds=time.perf_counter() - start)
    return row


def _max(values: np.ndarray) -> float:
    """Maximum that reports NaN (not a smaller finite value) when any entry is NaN."""
    return float(np.max(values)) if values.size else float("nan")


def loft_table(cases=DEFAULT_CASES, samples: tuple[int, int] = DEFAULT_SAMPLES) -> list[LoftRow]:
    """One :class:`LoftRow` per (rows, columns, degree) case."""
    return [hemisphere_row(m, n, p, samples) for m, n, p in cases]


_COLUMNS = (("grid", 8), ("degree", 6), ("vol err", 9), ("max|H-1|", 9), ("apex n", 9), ("radius", 9),
            ("residual", 9), ("cond u", 8), ("cond v", 8), ("warn", 4), ("loft ms", 8), ("eval ms", 8))


def format_table(rows: list[LoftRow]) -> str:
    """The rows as a fixed-width text table (one line per case, a legend below)."""
    def cells(r: LoftRow) -> list[str]:
        return [f"{r.rows}x{r.columns}", str(r.degree), f"{r.volume_error:+.1e}", f"{r.curvature_error:.1e}",
                f"{r.apex_normal_error:.1e}", f"{r.radius_error:.1e}", f"{r.residual:.1e}",
                f"{r.condition_u:.1e}", f"{r.condition_v:.1e}", "yes" if r.ill_conditioned else "-",
                f"{1e3 * r.loft_seconds:.1f}", f"{1e3 * r.eval_seconds:.1f}"]
    lines = ["  ".join(name.rjust(width) for name, width in _COLUMNS)]
    lines.append("  ".join("-" * width for _, width in _COLUMNS))
    for r in rows:
        lines.append("  ".join(c.rjust(width) for c, (_, width) in zip(cells(r), _COLUMNS)))
    lines.append("")
    lines.append("vol err = V/(2 pi/3) - 1; max|H-1|, radius = max ||S| - 1| and apex n = |n - (0,0,1)| on a "
                 "tensor grid of samples including u = 0 and u = 1;")
    lines.append("residual = max |S - P| at the data points; cond = 1-norm condition of each direction's "
                 "collocation matrix; warn = IllConditionedWarning (estimate > 1e10).")
    return "\n".join(lines)
