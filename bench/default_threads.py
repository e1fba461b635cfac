"""The solver with the BLAS threads a user gets by default: limited by the engine, and not.

Every other benchmark pins BLAS to one thread before numpy loads (``bench.solver_common``). Users,
and Blender, which loads numpy before any add-on, run with OpenBLAS's default (one thread per
core). The engine limits BLAS to one thread around each solver step and the diagnostics
(``engine.blas_threads``, with threadpoolctl). This module loads numpy first, with whatever
threads the environment gives (run it without ``OPENBLAS_NUM_THREADS``), and times in the same
process:

- *engine default*: the engine as shipped (its own one-thread limit around each step);
- *unlimited*: the same with the engine's limit switched off (what the engine did before);
- *one thread*: the whole run inside ``threadpool_limits(1)``, as with ``OPENBLAS_NUM_THREADS=1``.

for the four whole 32 x 32 relaxations of ``bench.solver_step`` and the median step on 64 x 64.
Ratios are against *engine default*. Run ``python -m bench.default_threads [--help]``.
"""
from __future__ import annotations

import os
import sys

_THREADS_ENV = {v: os.environ.get(v) for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
import numpy as np  # noqa: E402  first: BLAS starts with the environment's default threads

import argparse  # noqa: E402
import contextlib  # noqa: E402

from threadpoolctl import threadpool_info, threadpool_limits  # noqa: E402

from .solver_common import machine_lines, ms, table  # noqa: E402  (its thread pin comes too late: by design)
from .solver_step import CASES, relax_case, step_times  # noqa: E402

MODES = ("engine default", "unlimited", "one thread")


@contextlib.contextmanager
def mode(name: str):
    """Run the block in one of MODES."""
    from engine.droplet.solvers import base
    shipped = base.single_blas_thread
    try:
        if name == "unlimited":
            base.single_blas_thread = contextlib.nullcontext
        with threadpool_limits(1) if name == "one thread" else contextlib.nullcontext():
            yield
    finally:
        base.single_blas_thread = shipped


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.default_threads", description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="runs per relaxation (the median is kept)")
    ap.add_argument("--seeds", type=int, default=2, help="perturbed starts per case for the 64 x 64 steps")
    args = ap.parse_args(argv)
    pinned = {k: v for k, v in _THREADS_ENV.items() if v is not None}
    blas = [f"{i['internal_api']} {i['version']} ({i['num_threads']} threads)" for i in threadpool_info()
            if i["user_api"] == "blas"]
    print("\n".join(machine_lines()[:-1]))
    print(f"- BLAS at start: {', '.join(blas)}; thread variables set: {pinned or 'none'}\n")
    if pinned:
        print("warning: thread variables are set, so this is not the default-thread case", file=sys.stderr)
    relax_rows, step_rows = [], []
    for name in MODES:
        with mode(name):
            results = [relax_case(case, cap, h, 32, args.repeats) for case, cap, h in CASES]
            step = step_times(64, args.seeds, 0.05)
        relax_rows.append([name] + [ms(r["total_s"]) for r in results])
        step_rows.append([name, ms(step["plain_median"]), ms(step["median"])])
    base_relax = [float(x) for x in relax_rows[0][1:]]
    for row in relax_rows:
        row.append(f"{np.mean([float(x) / b for x, b in zip(row[1:], base_relax)]):.2f}")
    print("### whole relaxation on 32 x 32, ms (median of %d; ratio: mean over the cases)\n" % args.repeats)
    print(table(["BLAS threads"] + [c[0] for c in CASES] + ["ratio"], relax_rows) + "\n")
    print("### one step on 64 x 64, ms (median over the steps of relaxations in progress)\n")
    print(table(["BLAS threads", "plain steps", "all steps"], step_rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
