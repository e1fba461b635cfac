"""``python -m engine relax`` exit status: 0 only when converged, 3 stopped, 4 non-finite, 2 bad input.

Scripts and sweeps tell the outcomes apart by the status alone; the JSON is printed in every case
but bad input, and says the same ("converged", "message").
"""
import io
import json
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout

import pytest

from engine.cli import main
from engine.cli import relax as relax_cli


def run(*args):
    proc = subprocess.run([sys.executable, "-m", "engine", "relax", *args], capture_output=True, text=True,
                          timeout=300)
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else ""
    return proc, (json.loads(last) if last.startswith("{") else None)


def test_converged_exits_0():
    proc, result = run("--contact-line", "pinned", "--volume", "1", "--grid", "12", "--json")
    assert proc.returncode == 0 and result["converged"] is True and result["warnings"] == []


def test_step_limit_exits_3_with_the_json_still_printed():
    proc, result = run("--contact-line", "pinned", "--volume", "1", "--grid", "12", "--perturb", "0.05",
                       "--max-steps", "2", "--json")
    assert proc.returncode == 3, proc.stderr
    assert result["converged"] is False and result["steps"] == 2 and "max_steps" in result["message"]


def test_not_converged_readable_summary_exits_3_too():
    proc, _ = run("--contact-line", "pinned", "--volume", "1", "--grid", "12", "--perturb", "0.05",
                  "--max-steps", "2")
    assert proc.returncode == 3 and proc.stdout.startswith("stopped after max_steps")


def test_non_finite_numbers_exit_4_with_nulls_in_the_json(monkeypatch):
    real = relax_cli.summary_dict

    def broken(solver, wall_s):
        out = real(solver, wall_s)
        out["energy"] = float("nan")
        return out

    monkeypatch.setattr(relax_cli, "summary_dict", broken)
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main(["relax", "--contact-line", "pinned", "--volume", "1", "--grid", "8", "--json"])
    assert status == 4
    result = json.loads(out.getvalue().splitlines()[-1])  # strict JSON: no NaN token
    assert result["energy"] is None and result["volume"] > 0
    assert "non-finite" in err.getvalue()


def test_status_table_is_what_help_and_the_code_say():
    assert relax_cli.EXIT_STATUS == {"converged": 0, "bad input": 2, "not converged": 3, "non-finite": 4}
    assert relax_cli.exit_status({"converged": True, "energy": 1.0}) == 0
    assert relax_cli.exit_status({"converged": False, "energy": 1.0}) == 3
    assert relax_cli.exit_status({"converged": True, "x": {"mean": float("inf")}}) == 4
    help_text = subprocess.run([sys.executable, "-m", "engine", "relax", "--help"], capture_output=True,
                               text=True).stdout
    flat = " ".join(help_text.split())
    for phrase in ("0 converged", "2 bad input", "3 stopped without converging", "4 the numbers came out"):
        assert phrase in flat


@pytest.mark.parametrize("args, expected", [
    (["--grid", "32", "--degree", "31"], "--degree must be an integer from 2 to 13 for a 32 x 32 grid, got 31"),
    (["--grid", "16", "--degree", "14"], "--degree must be an integer from 2 to 13 for a 16 x 16 grid, got 14"),
    (["--grid", "8", "--degree", "8"], "--degree must be an integer from 2 to 7 for a 8 x 8 grid, got 8"),
    (["--grid", "16", "--degree", "1"], "got 1: a degree-1 (bilinear) surface has no curvature"),
])
def test_degree_limits_are_checked_up_front_naming_degree(args, expected):
    proc, result = run("--contact-line", "pinned", "--volume", "1", *args)
    assert proc.returncode == 2 and result is None
    assert expected in proc.stderr and "points_per_span" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_the_largest_allowed_degree_runs():
    proc, result = run("--contact-line", "pinned", "--volume", "1", "--grid", "14", "--degree", "13", "--json")
    assert proc.returncode == 0, proc.stderr


def test_pinned_square_dome_warns_about_its_corners():
    proc, result = run("--shape", "dome", "--grid", "12", "--contact-line", "pinned", "--volume", "1.5",
                       "--json")
    assert proc.returncode == 0
    (warning,) = result["warnings"]
    assert "corners" in warning and "corners" in result["message"]
    assert "warning: the square grid's four corners" in proc.stderr


def test_a_radian_looking_angle_is_warned_about():
    proc, result = run("--contact-line", "free", "--volume", "1", "--grid", "8", "--young-angle", "1.0472",
                       "--max-steps", "2", "--json")
    assert proc.returncode == 3
    assert any("60 degrees" in w for w in result["warnings"]), result["warnings"]
    assert "meant in radians" in proc.stderr
