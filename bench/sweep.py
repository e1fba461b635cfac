"""A sweep of 16 relax cases on a local Dask cluster of 2 workers against the same cases run serially.

1. Serial, in this process: the 16 cases one after another through ``run_case`` (what a worker
   does; ``python -m engine sweep --workers 0``), after one warm-up case.
2. Serial, one interpreter per case: ``python -m engine relax ... --json`` 16 times, what a shell
   loop over the command does.
3. Dask, end to end: ``run_sweep(workers=2)``, starting the LocalCluster and writing the CSV.
4. Dask, warm cluster: the same sweep sent to an already running 2-worker cluster (``--scheduler``).
5. Per-task overhead: (2 workers x warm wall time - serial in-process time) / 16, the worker time a
   case costs beyond its own run; and the round trip of 200 no-op tasks on the warm cluster.

Run ``python -m bench sweep [--grid N] [--cases-subprocess]``. The speed-up of 4 against 1 is at
most 2 on 2 cores; the machine's other load (printed) takes from it.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .solver_common import machine_lines, table  # before numpy: pins BLAS threads

SPEC = {"command": "relax", "fixed": {"contact_line": "free"},
        "vary": {"volume": [0.5, 1.0, 1.5, 2.0], "young_angle": [50, 80, 110, 140]}}


def _noop(x):
    return x


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench sweep", description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=16, help="relax --grid of every case (default 16)")
    parser.add_argument("--no-subprocess", action="store_true", help="skip the one-interpreter-per-case runs")
    args = parser.parse_args(argv)

    import dask
    from dask.distributed import Client, LocalCluster

    from engine.sweep import expand_cases, parse_spec, read_rows, run_case, run_sweep
    from engine.sweep.driver import LOCAL_SCHEDULER

    spec = parse_spec({**SPEC, "fixed": {**SPEC["fixed"], "grid": args.grid}})
    cases = expand_cases(spec)
    n = len(cases)
    print("\n".join(machine_lines({"dask": dask.__version__, "cases": f"{n} x relax --grid {args.grid}"})))

    run_case(cases[0])  # imports and first-call costs out of the serial time
    t0 = time.perf_counter()
    serial_rows = [run_case(c) for c in cases]
    serial = time.perf_counter() - t0
    solver = sum(float(r["wall_s"]) for r in serial_rows)

    per_process = None
    if not args.no_subprocess:
        t0 = time.perf_counter()
        for case in cases:
            subprocess.run([sys.executable, "-m", "engine", *case.argv, "--json"], check=True, capture_output=True)
        per_process = time.perf_counter() - t0

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        report = run_sweep(spec, Path(tmp) / "cold.csv", workers=2)
        cold = time.perf_counter() - t0
        assert report.ok == n, report

        with dask.config.set(LOCAL_SCHEDULER):
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0", silence_logs=50)
        client = Client(cluster)
        try:
            client.gather(client.map(run_case, cases[:2], pure=False))  # workers import the engine
            t0 = time.perf_counter()
            report = run_sweep(spec, Path(tmp) / "warm.csv", scheduler=cluster.scheduler_address)
            warm = time.perf_counter() - t0
            assert report.ok == n, report
            worker_solver = sum(float(r["wall_s"]) for r in read_rows(Path(tmp) / "warm.csv"))
            t0 = time.perf_counter()
            client.gather(client.map(_noop, range(200), pure=False))
            noop = (time.perf_counter() - t0) / 200
        finally:
            client.close()
            cluster.close()

    rows = [["serial, in this process (run_case)", f"{serial:.2f}", f"{serial / n * 1e3:.0f}", "1.00"],
            ["serial, one interpreter per case", "-" if per_process is None else f"{per_process:.2f}",
             "-" if per_process is None else f"{per_process / n * 1e3:.0f}",
             "-" if per_process is None else f"{serial / per_process:.2f}"],
            ["Dask 2 workers, cluster start included", f"{cold:.2f}", f"{cold / n * 1e3:.0f}", f"{serial / cold:.2f}"],
            ["Dask 2 workers, warm cluster", f"{warm:.2f}", f"{warm / n * 1e3:.0f}", f"{serial / warm:.2f}"]]
    print()
    print(table(["run", "wall s", "ms per case", "speed-up vs serial in-process"], rows))
    print()
    print(f"solver time inside the cases (relax's wall_s, summed): {solver:.2f} s serially, {worker_solver:.2f} s "
          f"on the warm cluster's workers (more: the workers shared the cores with other work); the rest of "
          f"the serial in-process time (parsing, building the droplet, JSON): {(serial - solver) / n * 1e3:.0f} ms a case")
    print(f"per-task overhead on the warm cluster: (2 x {warm:.2f} s - {serial:.2f} s) / {n} = "
          f"{(2 * warm - serial) / n * 1e3:.0f} ms of worker time a case; "
          f"200 no-op tasks: {noop * 1e3:.2f} ms a task")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
