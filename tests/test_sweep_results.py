"""The results file: rows on disk as each case finishes, --resume after an interrupted run, failing
cases recorded while the sweep goes on, Parquet, the progress bar and the plot. The cases run in
this process (``--workers 0``), so these tests need no cluster; the numbers are checked against the
closed-form free spherical cap (tests/reference_solutions.py)."""
import csv
import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest
from reference_solutions import free_cap_minimiser
from sweep_helpers import ROOT, SIX_CASES, engine, write_spec

from engine.sweep import ResultsWriter, parse_spec, plot_results, read_rows, run_sweep
from engine.sweep.progress import ProgressBar


def check_free_caps(rows):
    """Each ok row is the free cap of its volume and Young angle (grid 12: energy within 1e-6)."""
    for row in rows:
        assert row["status"] == "ok", row["status"]
        ref = free_cap_minimiser(float(row["volume"]), float(row["young_angle"]))
        assert abs(float(row["energy"]) / ref["E"] - 1) < 1e-6
        assert abs(float(row["base_radius.mean"]) / ref["a"] - 1) < 1e-4


# enough cases that those left after the first two rows outlast a Ctrl-C's delivery on a loaded
# machine: with six (and once with twelve, at load 3 on two cores) the last ones finished first and
# the run ended with status 0; a case takes about 0.1 s, so 34 left keep two workers busy ~2 s
MANY_CASES = {**SIX_CASES, "vary": {"volume": [0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0],
                                    "young_angle": [60, 80, 100, 115]}}
N_MANY = 36


def _as_at_a_terminal():
    """In the sweep's process before it starts: SIGINT handled and unblocked, as a shell starts a
    command, whatever this test process inherited or set (an ignored or blocked SIGINT is inherited
    across exec, and the sweep would then run to its end with status 0)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])


def data_lines(path):
    return path.read_text().splitlines()[1:] if path.exists() else []


def test_resume_after_an_interrupted_run(tmp_path):
    spec = write_spec(tmp_path, MANY_CASES)
    out = tmp_path / "results.csv"
    pytest.importorskip("dask.distributed")
    proc = subprocess.Popen([sys.executable, "-m", "engine", "sweep", str(spec), "--out", str(out), "--workers", "2"],
                            cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_as_at_a_terminal)
    deadline = time.monotonic() + 180
    while len(data_lines(out)) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C at a terminal: the sweep and its Dask workers get it
    stdout, stderr = proc.communicate(timeout=120)
    written = (f"status {proc.returncode}, {len(data_lines(out))} of {N_MANY} rows written; this process: "
               f"SIGINT {signal.getsignal(signal.SIGINT)}, "
               f"blocked {signal.pthread_sigmask(signal.SIG_BLOCK, [])}")
    assert proc.returncode == 3, (written, stderr)
    before = data_lines(out)
    assert 2 <= len(before) < N_MANY, "the run was to be interrupted part way"
    assert stderr.strip().splitlines()[-1].endswith("run again with --resume to go on")
    assert "Traceback" not in stderr  # the workers leave Ctrl-C to the sweep

    again = engine("sweep", spec, "--out", out, "--workers", "0")
    assert again.returncode == 2 and "exists: pass --resume" in again.stderr  # never overwritten by mistake

    resumed = engine("sweep", spec, "--out", out, "--workers", "0", "--resume", "--json", cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    report = json.loads(resumed.stdout.strip().splitlines()[-1])
    assert (report["skipped"], report["ran"]) == (len(before), N_MANY - len(before))
    after = data_lines(out)
    assert after[:len(before)] == before  # the rows already there are kept as they were
    rows = read_rows(out)
    assert sorted(int(r["case"]) for r in rows) == list(range(N_MANY))
    check_free_caps(rows)
    assert run_sweep(parse_spec(MANY_CASES), out, workers=0, resume=True).ran == 0


def test_a_half_written_last_line_is_run_again(tmp_path):
    spec = parse_spec({**SIX_CASES, "vary": {"volume": [1.0, 2.0], "young_angle": [70]}})
    out = tmp_path / "r.csv"
    run_sweep(spec, out, workers=0)
    lines = out.read_text().splitlines(keepends=True)
    out.write_text(lines[0] + lines[1] + lines[2][:40])  # killed while writing the second row
    report = run_sweep(spec, out, workers=0, resume=True)
    assert (report.skipped, report.ran) == (1, 1)
    rows = read_rows(out)
    assert [r["case"] for r in rows] == ["0", "1"]
    check_free_caps(rows)


def test_failing_cases_are_recorded_and_the_sweep_goes_on(tmp_path):
    # --grid 300 passes the parser (an int) but relax rejects it: the case fails when it runs
    spec = parse_spec({"command": "relax", "fixed": {"contact_line": "free", "volume": 1.0, "young_angle": 80},
                       "vary": {"grid": [300, 12], "max_steps": [2, 500]}})
    out = tmp_path / "r.csv"
    report = run_sweep(spec, out, workers=0)
    assert (report.ran, report.ok, report.not_converged, report.failed) == (4, 1, 1, 2)
    rows = {(r["grid"], r["max_steps"]): r for r in read_rows(out)}
    assert rows["300", "2"]["status"] == "error: --grid must be an integer from 6 to 256, got 300"
    assert rows["300", "2"]["energy"] is None  # the header grew when the first result came in
    assert rows["12", "2"]["status"] == "not converged: stopped after max_steps = 2 steps without converging"
    assert rows["12", "2"]["steps"] == "2" and float(rows["12", "2"]["energy"]) > 0  # its numbers are kept
    check_free_caps([rows["12", "500"]])
    header = out.read_text().splitlines()[0].split(",")
    assert header[:6] == ["case", "contact_line", "volume", "young_angle", "grid", "max_steps"]
    assert header[6:9] == ["status", "result.volume", "volume_rel_error"]
    proc = engine("sweep", write_spec(tmp_path, {"command": "relax", "fixed": {"contact_line": "free", "volume": 1},
                                                 "vary": {"grid": [300]}}), "--out", tmp_path / "e.csv",
                  "--workers", "0")
    assert proc.returncode == 3 and "0 ok" in proc.stdout


def test_parquet_results_resume_by_their_options(tmp_path):
    pa = pytest.importorskip("pyarrow")  # noqa: F841
    spec = parse_spec({**SIX_CASES, "vary": {"volume": [1, 2.5], "young_angle": [70]}})
    out = tmp_path / "r.parquet"
    run_sweep(spec, out, workers=0)
    first = read_rows(out)
    assert [type(r["energy"]) for r in first] == [float, float] and first[0]["converged"] is True
    check_free_caps(first)
    wider = parse_spec({**SIX_CASES, "vary": {"volume": [1.0, 2.5, 3], "young_angle": [70]}})  # 1.0 is 1
    report = run_sweep(wider, out, workers=0, resume=True)
    assert (report.skipped, report.ran) == (2, 1)
    rows = read_rows(out)
    assert rows[:2] == first and [r["volume"] for r in rows] == [1, 2.5, 3]
    check_free_caps(rows)


def test_the_writer_puts_each_row_on_disk_at_once(tmp_path):
    out = tmp_path / "r.csv"
    writer = ResultsWriter(out, ["volume"])
    writer.write({"case": 0, "volume": 1.0, "status": "error: x"})
    assert list(csv.DictReader(out.open())) == [{"case": "0", "volume": "1.0", "status": "error: x"}]
    writer.write({"case": 1, "volume": 0.1 + 0.2, "status": "ok", "energy": 1 / 3})
    rows = list(csv.DictReader(out.open()))  # rewritten with the wider header, nothing lost
    assert rows[0]["energy"] == "" and float(rows[1]["energy"]) == 1 / 3 and float(rows[1]["volume"]) == 0.1 + 0.2
    writer.close()
    with pytest.raises(ValueError, match="must end in .csv or .parquet"):
        ResultsWriter(tmp_path / "r.xlsx", ["volume"])
    with pytest.raises(ValueError, match="the folder of .* does not exist"):
        ResultsWriter(tmp_path / "no" / "r.csv", ["volume"])


def test_progress_bar():
    stream = io.StringIO()
    bar = ProgressBar(4, stream=stream, width=8, enabled=True)
    bar.update(True)
    bar.update(False)
    bar.close()
    last = stream.getvalue().split("\r")[-1]
    assert last.startswith("sweep [####----] 2/4 cases  1 failed") and "left" in last
    quiet = io.StringIO()
    ProgressBar(4, stream=quiet).update(True)  # not a terminal: nothing drawn
    assert quiet.getvalue() == ""


def test_plot_of_a_result_over_two_options(tmp_path):
    pytest.importorskip("matplotlib")
    spec = parse_spec({**SIX_CASES, "vary": {"volume": [1.0, 2.0], "young_angle": [70, 110]}})
    out = tmp_path / "r.csv"
    run_sweep(spec, out, workers=0)
    path = plot_results(spec, out, tmp_path / "p.png", "energy")
    assert (tmp_path / "p.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path == str(tmp_path / "p.png")
    with pytest.raises(ValueError, match=r"--plot-key: the results have no column 'energie' \(numeric ones: "
                                         r"result.volume, volume_rel_error, energy"):
        plot_results(spec, out, tmp_path / "p.png", "energie")
    with pytest.raises(ValueError, match=r"--plot must end in .png, .pdf, .svg"):
        plot_results(spec, out, tmp_path / "p.jpg")


def test_plot_of_a_result_over_one_option(tmp_path):
    pytest.importorskip("matplotlib")
    spec = parse_spec({"command": "relax", "fixed": {"contact_line": "free", "grid": 8, "young_angle": 70},
                       "vary": {"volume": [1.0, 2.0]}})
    run_sweep(spec, tmp_path / "r.csv", workers=0)
    plot_results(spec, tmp_path / "r.csv", tmp_path / "line.svg")
    svg = (tmp_path / "line.svg").read_text()
    assert "<svg" in svg and "base_radius.mean" in svg  # relax's default column, named on the axis
