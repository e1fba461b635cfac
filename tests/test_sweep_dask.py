"""Sweeps on Dask: a LocalCluster of 2 workers gives exactly the numbers of serial runs of the command,
a worker that dies has its case run again, and a case that kills every worker is recorded and the
sweep goes on. Reference: each case run on its own as ``python -m engine relax ... --json``."""
import functools
import json
import os
from pathlib import Path

import pytest
from sweep_helpers import SIX_CASES, assert_row_is_the_run, engine, serial_results, write_spec

from engine.sweep import expand_cases, parse_spec, read_rows, run_case, run_sweep
from engine.sweep.driver import LOCAL_SCHEDULER

dask = pytest.importorskip("dask")
OPTIONS = [*SIX_CASES["fixed"], *SIX_CASES["vary"]]
distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def serial():
    """The six cases as serial runs of the command, each in its own interpreter, by case number."""
    cases = expand_cases(parse_spec(SIX_CASES))
    return dict(zip((c.index for c in cases), serial_results([list(c.argv) for c in cases])))


@pytest.fixture(scope="module")
def local_cluster():
    """A LocalCluster of 2 single-threaded workers that tests reach by its scheduler address."""
    with dask.config.set(LOCAL_SCHEDULER):  # as the sweep's own: no case queued beside a running one
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=":0", silence_logs=50)
    yield cluster
    cluster.close()


def test_six_cases_on_two_workers_equal_serial_runs(tmp_path, serial):
    spec = write_spec(tmp_path, SIX_CASES)
    out = tmp_path / "results.csv"
    proc = engine("sweep", spec, "--out", out, "--workers", "2", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert (report["cases"], report["ran"], report["ok"], report["failed"]) == (6, 6, 6, 0)
    rows = read_rows(out)
    assert sorted(int(r["case"]) for r in rows) == list(range(6))
    for row in rows:
        assert row["status"] == "ok"
        assert_row_is_the_run(row, serial[int(row["case"])], OPTIONS)
        assert (float(row["volume"]), int(row["young_angle"])) == (
            SIX_CASES["vary"]["volume"][int(row["case"]) // 2], SIX_CASES["vary"]["young_angle"][int(row["case"]) % 2])


def die_once(case, marker: str):
    """Kill this worker process the first time case 2 runs here (the marker file says it happened)."""
    if case.index == 2 and not os.path.exists(marker):
        Path(marker).write_text(str(os.getpid()))
        os._exit(1)
    return run_case(case)


def always_die(case):
    if case.index == 4:
        os._exit(1)
    return run_case(case)


def test_a_worker_killed_mid_sweep_has_its_case_run_again(tmp_path, serial, local_cluster):
    marker = tmp_path / "killed"
    out = tmp_path / "results.parquet"
    report = run_sweep(parse_spec(SIX_CASES), out, scheduler=local_cluster.scheduler_address,
                       execute=functools.partial(die_once, marker=str(marker)))
    assert marker.exists() and int(marker.read_text()) != os.getpid()  # a worker process died in case 2
    assert (report.ran, report.ok, report.failed) == (6, 6, 0)
    rows = {r["case"]: r for r in read_rows(out)}
    assert sorted(rows) == list(range(6))
    for index, row in rows.items():
        assert row["status"] == "ok"
        assert_row_is_the_run(row, serial[index], OPTIONS)


def test_a_case_that_kills_every_worker_is_recorded_and_the_sweep_goes_on(tmp_path, local_cluster):
    spec = parse_spec({**SIX_CASES, "fixed": {**SIX_CASES["fixed"], "grid": 8}})
    out = tmp_path / "results.csv"
    scheduler = local_cluster.scheduler  # in this process: Dask's allowed-failures (default 3) set to 1
    default, scheduler.allowed_failures = scheduler.allowed_failures, 1
    try:
        report = run_sweep(spec, out, scheduler=local_cluster.scheduler_address, execute=always_die)
    finally:
        scheduler.allowed_failures = default
    rows = {int(r["case"]): r for r in read_rows(out)}
    assert sorted(rows) == list(range(6))
    assert rows[4]["status"] == "worker died: each of the 2 workers that ran the case died (Dask's KilledWorker)"
    assert rows[4]["energy"] is None
    assert all(rows[i]["status"] == "ok" and float(rows[i]["energy"]) > 0 for i in (0, 1, 2, 3, 5)), rows
    assert (report.ok, report.failed) == (5, 1)
