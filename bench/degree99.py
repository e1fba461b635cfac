"""What degree 99 really does: the measurements behind docs/degree99.md.

The seed report lofted its hemisphere through 100 x 100 points at degree 99. This script lofts the
polar hemisphere grid (engine.grids.hemisphere_polar_grid(100, 100), periodic azimuth) at degrees
3 .. 99 and measures, in float64 with the engine (engine.loft.report.hemisphere_row):
condition of both collocation matrices, residual at the data points, deviation from the sphere
between them, max |H - 1| and the volume error. With mpmath (optional, not an engine
dependency) it also measures at 60 digits:
- the true 1-norm condition numbers of the degree-99 collocation matrices (float64 cannot:
  its own estimate is itself rounding noise above 1e16);
- the exact-arithmetic degree-99 interpolant of one meridian, to separate what float64 destroys
  from what the interpolation problem itself does (Runge oscillation between the nodes).
Run: ``python -m bench degree99`` (about a minute with mpmath).
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from engine.grids import hemisphere_polar_grid
from engine.loft import Lofter
from engine.loft.report import format_table, hemisphere_row

DEGREES = (3, 4, 5, 7, 11, 15, 21, 31, 51, 75, 99)


def float64_rows(degrees=DEGREES, samples=(129, 128)):
    return [hemisphere_row(100, 100, p, samples) for p in degrees]


# ---------------------------------------------------------------- high precision (mpmath)
def _mp_basis_row(mp, p: int, knots: list, span: int, t) -> list:
    """A2.2 in mpmath: the p + 1 non-zero basis functions at t in knot span ``span``."""
    N = [mp.mpf(1)] + [mp.mpf(0)] * p
    left, right = [mp.mpf(0)] * (p + 1), [mp.mpf(0)] * (p + 1)
    for j in range(1, p + 1):
        left[j] = t - knots[span + 1 - j]
        right[j] = knots[span + j] - t
        saved = mp.mpf(0)
        for r in range(j):
            temp = N[r] / (right[r + 1] + left[j - r])
            N[r] = saved + right[r + 1] * temp
            saved = left[j - r] * temp
        N[j] = saved
    return N


def mp_collocation(mp, p: int, knots: np.ndarray, params: np.ndarray, periodic: bool):
    """The collocation matrix of the engine's lofter, entries recomputed in mpmath from the same
    float64 knots and parameters (so only the arithmetic differs)."""
    n = params.size
    U = [mp.mpf(float(k)) for k in knots]
    A = mp.zeros(n, n)
    lo, hi = knots[p], knots[p + n] if periodic else knots[-p - 1]
    for row, t in enumerate(params):
        x = float(lo + np.mod(t - lo, hi - lo)) if periodic else float(t)
        span = int(np.clip(np.searchsorted(knots, x, side="right") - 1, p, len(knots) - p - 2))
        values = _mp_basis_row(mp, p, U, span, mp.mpf(x))
        for a, value in enumerate(values):
            col = (span - p + a) % n if periodic else span - p + a
            A[row, col] += value
    return A


def mp_condition(mp, A) -> float:
    """1-norm condition number ||A||_1 ||A^-1||_1 in the working precision."""
    def norm1(M):
        return max(sum(abs(M[i, j]) for i in range(M.rows)) for j in range(M.cols))
    return float(norm1(A) * norm1(mp.inverse(A)))


def mp_meridian(mp, lofter: Lofter, fine: int = 2001) -> dict:
    """Interpolate one meridian (x, z of column 0) at degree 99 in exact (60-digit) arithmetic and
    measure its distance from the unit circle between the nodes."""
    p, knots, t = lofter.degree_u, lofter.knots_u, lofter.params_u
    pts = hemisphere_polar_grid(lofter.shape[0], lofter.shape[1])[:, 0]
    A = mp_collocation(mp, p, knots, t, periodic=False)
    control = [mp.lu_solve(A, mp.matrix([mp.mpf(float(x)) for x in pts[:, k]])) for k in (0, 2)]
    U = [mp.mpf(float(k)) for k in knots]
    worst, residual = 0.0, 0.0
    for s in np.linspace(0, 1, fine):
        span = int(np.clip(np.searchsorted(knots, s, side="right") - 1, p, len(knots) - p - 2))
        N = _mp_basis_row(mp, p, U, span, mp.mpf(float(s)))
        x = sum(N[a] * control[0][span - p + a] for a in range(p + 1))
        z = sum(N[a] * control[1][span - p + a] for a in range(p + 1))
        worst = max(worst, abs(float(mp.sqrt(x * x + z * z)) - 1.0))
    for i, s in enumerate(t):
        span = int(np.clip(np.searchsorted(knots, s, side="right") - 1, p, len(knots) - p - 2))
        N = _mp_basis_row(mp, p, U, span, mp.mpf(float(s)))
        x = sum(N[a] * control[0][span - p + a] for a in range(p + 1))
        residual = max(residual, abs(float(x) - pts[i, 0]))
    size = max(abs(float(c)) for vec in control for c in vec)
    return {"radius_error": worst, "residual": residual, "largest_control_point": size}


def high_precision(digits: int = 60) -> dict | None:
    try:
        import mpmath
    except ImportError:
        return None
    mp = mpmath.mp
    mp.dps = digits
    pts = hemisphere_polar_grid(100, 100)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lofter = Lofter.from_points(pts, 99, 99, periodic_v=True)
    start = time.perf_counter()
    cond_u = mp_condition(mp, mp_collocation(mp, 99, lofter.knots_u, lofter.params_u, periodic=False))
    cond_v = mp_condition(mp, mp_collocation(mp, 99, lofter.knots_v, lofter.params_v, periodic=True))
    meridian = mp_meridian(mp, lofter)
    return {"digits": digits, "cond_u": cond_u, "cond_v": cond_v,
            "float64_cond_u": lofter.collocation_u.condition, "float64_cond_v": lofter.collocation_v.condition,
            "meridian": meridian, "seconds": time.perf_counter() - start}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.degree99", description=__doc__.splitlines()[0])
    parser.add_argument("--no-mpmath", action="store_true", help="skip the 60-digit measurements")
    args = parser.parse_args(argv)
    print("Polar hemisphere 100 x 100 (periodic azimuth) lofted at degree p in both directions, float64:")
    print(format_table(float64_rows()))
    hp = None if args.no_mpmath else high_precision()
    if hp is None:
        print("\n(mpmath not installed or skipped: no high-precision measurements)")
        return 0
    m = hp["meridian"]
    print(f"\nDegree 99 at {hp['digits']} digits (mpmath, {hp['seconds']:.0f} s):")
    print(f"  true 1-norm condition: u {hp['cond_u']:.2e}, v {hp['cond_v']:.2e} "
          f"(float64 estimates: u {hp['float64_cond_u']:.2e}, v {hp['float64_cond_v']:.2e})")
    print(f"  exact-arithmetic meridian (x, z of one column): max ||C(s)| - 1| between nodes {m['radius_error']:.2e}, "
          f"residual at nodes {m['residual']:.1e}, largest control value {m['largest_control_point']:.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
