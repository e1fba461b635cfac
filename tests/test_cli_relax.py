"""``python -m engine relax``: the command-line contract (arguments, summary, JSON, history)."""
import csv
import json
import math
import subprocess
import sys

import pytest

from reference_solutions import cap_angle_deg, cap_height, free_cap_minimiser, young_laplace_free

REQUIRED = ("volume", "volume_rel_error", "energy", "apex_height", "base_radius", "contact_angle_deg",
            "mean_curvature", "steps", "converged", "wall_s")


def relax(*args, check=True):
    proc = subprocess.run([sys.executable, "-m", "engine", "relax", *args], capture_output=True, text=True,
                          timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_json_summary_of_a_pinned_cap(tmp_path):
    history = tmp_path / "history.csv"
    proc = relax("--contact-line", "pinned", "--base-radius", "1", "--volume", "1", "--perturb", "0.05",
                 "--seed", "2", "--history", str(history), "--json")
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    for key in REQUIRED:
        assert key in result
    assert set(result["base_radius"]) >= {"mean", "min", "max"}
    assert set(result["contact_angle_deg"]) >= {"mean", "min", "max"}
    assert set(result["mean_curvature"]) >= {"mean", "cv"}
    assert result["converged"] is True
    h = cap_height(1.0, 1.0)
    assert abs(result["apex_height"] - h) < 1e-4 * h
    assert abs(result["contact_angle_deg"]["mean"] - cap_angle_deg(1.0, h)) < 0.05
    assert abs(result["volume_rel_error"]) < 1e-9
    rows = list(csv.DictReader(history.open()))
    assert len(rows) == result["steps"]
    energies = [float(r["energy"]) for r in rows]
    assert energies[-1] <= energies[0]


def test_free_line_without_base_radius_starts_from_the_hemisphere_of_the_volume():
    proc = relax("--contact-line", "free", "--volume", "1", "--young-angle", "60", "--json")
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    ref = free_cap_minimiser(1.0, 60.0)
    assert abs(result["base_radius"]["mean"] / ref["a"] - 1) < 1e-4
    assert abs(result["apex_height"] / ref["h"] - 1) < 1e-4
    assert abs(result["energy"] - ref["E"]) < 1e-5
    assert abs(result["contact_angle_deg"]["mean"] - 60.0) < 0.05


def test_readable_summary_without_json():
    proc = relax("--contact-line", "pinned", "--volume", repr(2 * math.pi / 3), "--grid", "16")
    lines = {line.split()[0]: line.split() for line in proc.stdout.splitlines() if line.strip()}
    assert lines["converged:"]
    assert abs(float(lines["apex"][2]) - 1.0) < 1e-4  # "apex height  h": the hemisphere of radius 1
    angle = lines["contact"]  # "contact angle   mean X  min Y  max Z deg"
    assert all(abs(float(angle[i]) - 90.0) < 0.05 for i in (3, 5, 7))


def test_gravity_and_dome_from_the_command_line():
    ref = young_laplace_free(4.18879, 90.0, 1.0)
    result = json.loads(relax("--contact-line", "free", "--volume", "4.18879", "--gravity", "1", "--perturb",
                              "0.03", "--json").stdout.strip().splitlines()[-1])
    assert result["converged"] and abs(result["apex_height"] / ref["h"] - 1) < 5e-4
    assert abs(result["base_radius"]["mean"] / ref["a"] - 1) < 5e-4
    dome = json.loads(relax("--shape", "dome", "--grid", "12", "--contact-line", "pinned", "--volume", "1.5",
                            "--json").stdout.strip().splitlines()[-1])
    assert dome["converged"] and abs(dome["volume_rel_error"]) < 1e-9
    assert abs(dome["base_radius"]["max"] / dome["base_radius"]["min"] - math.sqrt(2)) < 0.05  # the square


def test_seed_method_runs_from_the_command_line():
    proc = relax("--contact-line", "pinned", "--base-radius", "1", "--volume", "1", "--grid", "12",
                 "--method", "seed", "--max-steps", "300", "--json", check=False)
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert result["method"] == "seed" and result["steps"] <= 300
    assert proc.returncode == (0 if result["converged"] else 3)  # 300 steps are too few for it: 3
    assert all(math.isfinite(v) for v in (result["energy"], result["volume"]))
    assert abs(result["volume_rel_error"]) < 1e-9


@pytest.mark.parametrize("args, word", [
    (["--contact-line", "pinned", "--volume", "-1"], "volume"),
    (["--contact-line", "sideways", "--volume", "1"], "contact-line"),
    (["--volume", "1"], "contact-line"),
    (["--contact-line", "free", "--volume", "1", "--young-angle", "200"], "young_angle"),
    (["--contact-line", "free", "--volume", "1", "--gravity", "1e6"], "gravity"),
    (["--contact-line", "free", "--volume", "1", "--grid", "3"], "grid"),
    (["--contact-line", "free", "--volume", "1", "--degree", "0"], "degree"),
    (["--contact-line", "free", "--volume", "1", "--method", "seed"], "pinned"),
    (["--contact-line", "free", "--volume", "1", "--tol", "2"], "tol"),
    (["--contact-line", "free", "--volume", "abc"], "volume"),
    (["--contact-line", "free", "--volume", "1", "--tol", "0"], "tol"),  # 0 is not "the default"
    (["--contact-line", "free", "--volume", "1", "--max-steps", "0"], "max_steps"),
    (["--contact-line", "free", "--volume", "1", "--perturb", "0.05", "--seed", "-3"], "seed"),
    (["--shape", "dome", "--contact-line", "pinned", "--volume", "1", "--base-radius", "0"], "base-radius"),
    (["--contact-line", "pinned", "--volume", "1", "--history", "/nonexistent/folder/h.csv"], "--history"),
    (["--contact-line", "pinned", "--volume", "1", "--perturb", "10"], "--perturb"),
])
def test_invalid_arguments_exit_non_zero_with_one_clear_line(args, word):
    proc = relax(*args, check=False)
    assert proc.returncode != 0
    lines = [l for l in proc.stderr.strip().splitlines() if l.strip()]
    assert len(lines) == 1, proc.stderr
    assert word in lines[0]
    assert "Traceback" not in proc.stderr
