"""examples/relax_droplet.py end to end in a fresh bpy process with the installed extension: the
four files, numbers that hold up, and a picture that really shows the colour map."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from addon_helpers import ROOT, reference_solutions

pytestmark = pytest.mark.bpy


@pytest.fixture(scope="module")
def example_run(profile, tmp_path_factory):
    out = tmp_path_factory.mktemp("example")
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(profile))
    command = [sys.executable, str(ROOT / "examples" / "relax_droplet.py"), "--out", str(out),
               "--grid", "20", "--resolution", "320", "240"]
    proc = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600, cwd=str(out))
    return proc, out


def test_writes_the_four_files_and_prints_where(example_run):
    proc, out = example_run
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in ("droplet.blend", "droplet.png", "summary.json", "history.csv"):
        assert (out / name).stat().st_size > 0
        assert str(out / name) in proc.stdout
    assert "Traceback" not in proc.stderr


def test_summary_and_history_agree(example_run, bpy):
    _, out = example_run
    summary = json.loads((out / "summary.json").read_text())
    rows = list(csv.DictReader((out / "history.csv").open()))
    assert summary["converged"] and summary["steps"] == len(rows) > 0
    d = summary["diagnostics"]
    assert abs(d["volume_rel_error"]) < 1e-9 and d["volume"] == pytest.approx(2 * np.pi / 3, rel=1e-9)
    # the history has the solver's energy (area and gravity on p points per span), the summary the
    # diagnostics' (the finer volume rule): the same state, two quadratures of it
    assert float(rows[-1]["energy"]) == pytest.approx(d["energy"], rel=1e-7)
    assert summary["addon"] == "bl_ext.user_default.droplet"  # the installed extension, not the sources
    # the hemisphere's volume pinned on its unit base under gravity G = 3: h = 0.85470, theta = 115.362
    settings = summary["settings"]
    assert (settings["gravity"], settings["base_radius"], settings["contact_line"]) == (3.0, 1.0, "pinned")
    ref = reference_solutions().young_laplace_pinned(2 * np.pi / 3, 1.0, 3.0)
    assert d["apex_height"] == pytest.approx(ref["h"], rel=5e-4)
    assert d["contact_angle_deg"]["mean"] == pytest.approx(ref["theta"], abs=0.05)


def test_the_picture_shows_blue_and_red(example_run, bpy):
    _, out = example_run
    image = bpy.data.images.load(str(out / "droplet.png"))
    w, h = image.size
    px = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    rgb = px.reshape(-1, 4)[:, :3]
    blue = np.mean(rgb[:, 2] > rgb[:, 0] + 0.15)
    red = np.mean(rgb[:, 0] > rgb[:, 2] + 0.15)
    assert (w, h) == (320, 240)
    assert blue > 0.02 and red > 0.02, (blue, red)


def test_the_saved_scene_reopens_and_relaxes_further(example_run, bpy):
    _, out = example_run
    bpy.ops.wm.open_mainfile(filepath=str(out / "droplet.blend"))
    obj = bpy.data.objects["Droplet"]
    steps = obj.droplet.steps
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.02, width=0.3) == {"FINISHED"}
    assert bpy.ops.droplet.relax() == {"FINISHED"}
    assert obj.droplet.converged and obj.droplet.steps > steps


def test_bad_arguments_give_one_line_and_exit_2(profile, tmp_path):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(profile))
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "relax_droplet.py"), "--out",
                           str(tmp_path),
                           "--young-angle", "500"], env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    assert "relax_droplet.py: error: young_angle must lie in [1, 179] degrees, got 500 degrees" in proc.stderr
