"""NURBS core against its peers: the engine, splipy and geomdl in one process.

Same inputs for all three:
(a) loft the report's 100 x 100 quartic dome (engine.grids.quartic_dome_grid) at degree 3 with
    chord-length parameters: engine.loft.interpolate_surface; splipy with the same chord-length
    parameters and averaged knots (computed here with plain numpy, inside its timing: splipy has
    no chord-length option for surfaces) and surface_factory.interpolate; geomdl's
    fitting.interpolate_surface;
(b) points, unit normals, Gaussian and mean curvature of that surface on a 200 x 200 parameter
    grid: the engine's geometry_grid (one evaluation for all four; the three separate calls
    evaluate_grid, normal_grid, curvature_grid are timed too); splipy's derivatives (it has
    no curvature) with K and H from the fundamental forms in numpy; geomdl's derivatives API per
    point (pure Python) on a 50 x 50 sub-grid, its time scaled by 16 to the 40 000 points.

Times are the best of ``repeats`` runs (geomdl: one run), with one BLAS thread for everyone.
Results are cross-checked (the largest difference of each output between the engine and each
peer is printed) so that the timed work is the same work. Not a test: nothing here asserts a time.
"""
from __future__ import annotations

import argparse
import os
import platform
import time
from dataclasses import dataclass

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):  # see bench/__main__.py
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402  (after the BLAS thread setting)

from engine import grids  # noqa: E402
from engine.loft import interpolate_surface  # noqa: E402

GRID = 100
SAMPLES = 200
GEOMDL_SAMPLES = 50
DEGREE = 3


@dataclass
class Timing:
    engine: float
    splipy: float
    geomdl: float
    geomdl_note: str = ""


def best_of(fn, repeats: int) -> float:
    fn()  # warm-up (imports, caches of the BLAS)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


# ---------------------------------------------------------------- peers' pipelines
def chord_params(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Chord-length parameters of a grid (Eq. 9.5), averaged over rows and columns: plain numpy."""
    def along(p):  # p: (rows, n, 3), parameters along axis 1
        d = np.sqrt(((p[:, 1:] - p[:, :-1]) ** 2).sum(-1))
        t = np.concatenate([np.zeros((p.shape[0], 1)), np.cumsum(d, axis=1)], axis=1)
        return (t / t[:, -1:]).mean(axis=0)
    return along(np.swapaxes(points, 0, 1)), along(points)


def averaged_knots(t: np.ndarray, p: int) -> np.ndarray:
    """Eq. 9.8."""
    window = np.convolve(t[1:-1], np.ones(p) / p, mode="valid")
    return np.concatenate([np.zeros(p + 1), window, np.ones(p + 1)])


def splipy_loft(points: np.ndarray, p: int = DEGREE):
    import splipy
    from splipy import surface_factory
    tu, tv = chord_params(points)
    bases = [splipy.BSplineBasis(p + 1, averaged_knots(t, p)) for t in (tu, tv)]
    return surface_factory.interpolate(points, bases, [tu, tv])


def geomdl_loft(points: np.ndarray, p: int = DEGREE):
    from geomdl import fitting
    m, n = points.shape[:2]
    return fitting.interpolate_surface(points.reshape(-1, 3).tolist(), m, n, p, p)


def forms(S, Su, Sv, Suu, Suv, Svv):
    """Unit normals, K and H from derivatives (..., 3), numpy (what a splipy/geomdl user writes)."""
    n = np.cross(Su, Sv)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    dot = lambda a, b: np.einsum("...i,...i", a, b)  # noqa: E731
    E, F, G = dot(Su, Su), dot(Su, Sv), dot(Sv, Sv)
    L, M, N = dot(Suu, n), dot(Suv, n), dot(Svv, n)
    det = E * G - F * F
    return S, n, (L * N - M * M) / det, -(E * N - 2 * F * M + G * L) / (2 * det)


def engine_geometry(surface, u, v):
    g = surface.geometry_grid(u, v)
    return g.points, g.normals, g.curvature.gaussian, g.curvature.mean


def engine_three_calls(surface, u, v):
    curvature = surface.curvature_grid(u, v)
    return surface.evaluate_grid(u, v), surface.normal_grid(u, v), curvature.gaussian, curvature.mean


def splipy_geometry(surface, u, v):
    d = {kl: surface.derivative(u, v, d=kl) for kl in ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))}
    return forms(surface(u, v), d[1, 0], d[0, 1], d[2, 0], d[1, 1], d[0, 2])


def geomdl_geometry(surface, u, v):
    skl = np.array([surface.derivatives(a, b, order=2) for a in u.tolist() for b in v.tolist()])
    skl = skl.reshape(u.size, v.size, 3, 3, 3)
    return forms(skl[..., 0, 0, :], skl[..., 1, 0, :], skl[..., 0, 1, :], skl[..., 2, 0, :], skl[..., 1, 1, :],
                 skl[..., 0, 2, :])


# ---------------------------------------------------------------- the benchmark
def run(repeats: int = 15, grid: int = GRID, samples: int = SAMPLES, geomdl_samples: int = GEOMDL_SAMPLES) -> dict:
    """Run both benchmarks; returns timings, cross-check differences and versions."""
    points = grids.quartic_dome_grid(grid, grid)

    ours = interpolate_surface(points, DEGREE, DEGREE, "chord")
    theirs = splipy_loft(points)
    start = time.perf_counter()
    geo = geomdl_loft(points)
    geomdl_loft_time = time.perf_counter() - start
    loft = Timing(engine=best_of(lambda: interpolate_surface(points, DEGREE, DEGREE, "chord"), repeats),
                  splipy=best_of(lambda: splipy_loft(points), repeats), geomdl=geomdl_loft_time)
    loft_diff = {"splipy": float(np.abs(ours.control_points - theirs.controlpoints).max()),
                 "geomdl": float(np.abs(ours.control_points
                                        - np.reshape(geo.ctrlpts, ours.control_points.shape)).max())}

    u = v = np.linspace(0.0, 1.0, samples)
    reference = engine_geometry(ours, u, v)
    peers = splipy_geometry(theirs, u, v)
    ug = vg = np.linspace(0.0, 1.0, geomdl_samples)
    start = time.perf_counter()
    geo_result = geomdl_geometry(geo, ug, vg)
    geomdl_eval = (time.perf_counter() - start) * (samples / geomdl_samples) ** 2
    sub = engine_geometry(ours, ug, vg)
    evaluation = Timing(engine=best_of(lambda: engine_geometry(ours, u, v), repeats),
                        splipy=best_of(lambda: splipy_geometry(theirs, u, v), repeats), geomdl=geomdl_eval,
                        geomdl_note=f"{geomdl_samples} x {geomdl_samples} points, "
                                    f"time x {(samples / geomdl_samples) ** 2:g}")
    separate = best_of(lambda: engine_three_calls(ours, u, v), repeats)
    names = ("points", "normals", "K", "H")
    eval_diff = {"splipy": {n: float(np.abs(a - b).max()) for n, a, b in zip(names, reference, peers)},
                 "geomdl": {n: float(np.abs(a - b).max()) for n, a, b in zip(names, sub, geo_result)}}
    return {"loft": loft, "eval": evaluation, "separate": separate, "loft_diff": loft_diff, "eval_diff": eval_diff,
            "grid": grid, "samples": samples, "repeats": repeats, "versions": versions(), "machine": machine(),
            "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "default")}


def versions() -> dict:
    import geomdl
    import scipy
    import splipy
    try:
        from importlib.metadata import version
        splipy_version = version("splipy")
    except Exception:  # pragma: no cover - metadata missing
        splipy_version = getattr(splipy, "__version__", "?")
    return {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
            "splipy": splipy_version, "geomdl": geomdl.__version__}


def machine() -> dict:
    import os
    model = "?"
    try:
        with open("/proc/cpuinfo") as f:
            model = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), "?")
    except OSError:
        pass
    return {"cpu": model, "nproc": os.cpu_count(), "platform": platform.platform()}


def format_report(r: dict) -> str:
    def row(name: str, t: Timing, note: str) -> str:
        return (f"| {name} | {1e3 * t.engine:.2f} | {1e3 * t.splipy:.2f} | {1e3 * t.geomdl:.0f} | "
                f"{t.engine / t.splipy:.2f} | {t.geomdl / t.engine:.0f} | {note} |")
    g, s = r["grid"], r["samples"]
    lines = [
        "| benchmark | engine [ms] | splipy [ms] | geomdl [ms] | engine/splipy | geomdl/engine | notes |",
        "|---|---|---|---|---|---|---|",
        row(f"(a) loft {g} x {g}, degree 3, chord", r["loft"], "splipy includes its chord parameters and knots"),
        row(f"(b) points, normals, K, H on {s} x {s}", r["eval"], "geomdl: " + r["eval"].geomdl_note),
        "",
        f"(b) with the engine's three separate calls (evaluate_grid, normal_grid, curvature_grid): "
        f"{1e3 * r['separate']:.2f} ms, engine/splipy {r['separate'] / r['eval'].splipy:.2f}, "
        f"geomdl/engine {r['eval'].geomdl / r['separate']:.0f}.",
        f"Times: best of {r['repeats']} runs (geomdl: one run), BLAS threads: {r['blas_threads']}. "
        "Goal: engine/splipy <= 1, geomdl/engine >= 1000.",
        "Cross-check, largest difference from the engine: loft control points "
        + ", ".join(f"{k} {v:.1e}" for k, v in r["loft_diff"].items()) + "; geometry "
        + "; ".join(f"{k} " + ", ".join(f"{n} {d:.1e}" for n, d in v.items())
                    for k, v in r["eval_diff"].items()) + ".",
        "Versions: " + ", ".join(f"{k} {v}" for k, v in r["versions"].items()) + ".",
        f"Machine: {r['machine']['cpu']}, nproc {r['machine']['nproc']}, {r['machine']['platform']}.",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.nurbs_peers", description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="runs per engine/splipy timing (best is kept)")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    print(__doc__.splitlines()[0])
    print(format_report(run(args.repeats)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
