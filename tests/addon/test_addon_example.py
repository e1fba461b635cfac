"""examples/relax_droplet.py end to end in a fresh bpy process with the installed extension: the
four files, numbers that hold up, a picture that really shows the colour map; its help, its
refusals, and its install step into an empty profile."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from addon_helpers import ROOT, extension_zip, reference_solutions

pytestmark = pytest.mark.bpy


@pytest.fixture(scope="module")
def example_run(profile, tmp_path_factory):
    out = tmp_path_factory.mktemp("example")
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(profile))
    command = [sys.executable, str(ROOT / "examples" / "relax_droplet.py"), "--out", str(out),
               "--grid", "20", "--gravity", "3", "--resolution", "320", "240"]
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
    assert (settings["gravity"], settings["base_radius"], settings["contact_line"]) == (3.0, None, "pinned")
    assert d["base_radius"]["mean"] == pytest.approx(1.0, rel=1e-4)  # unset: the unit base (a spline circle)
    ref = reference_solutions().young_laplace_pinned(2 * np.pi / 3, 1.0, 3.0)
    assert d["apex_height"] == pytest.approx(ref["h"], rel=5e-4)
    assert d["contact_angle_deg"]["mean"] == pytest.approx(ref["theta"], abs=0.05)
    # the start's energy counts gravity as the solver's does: the relaxation lowered it (without
    # the gravity term the start would seem lower than the end, 6.4 against 8.5)
    assert summary["start_energy"] >= float(rows[0]["energy"]) - 1e-9 and float(rows[0]["energy"]) > d["energy"]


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


def run_example(profile, *args, timeout=600):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(profile))
    return subprocess.run([sys.executable, str(ROOT / "examples" / "relax_droplet.py"), *map(str, args)],
                          env=env, capture_output=True, text=True, timeout=timeout)


def one_error_line(proc) -> str:
    lines = [line for line in proc.stderr.splitlines() if "relax_droplet.py: error:" in line]
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines[0]


def test_help_shows_the_defaults_and_says_where_they_differ_from_the_cli(profile):
    proc = run_example(profile, "--help")
    assert proc.returncode == 0, proc.stderr
    text = " ".join(proc.stdout.split())
    for default in ("(default: 32)", "(default: 3)", "(default: 90.0)", "(default: 0.0)", "(default: pinned)",
                    "(default: bump)", "(default: default)"):
        assert default in text, default
    assert "unset: 500; seed method 20000" in text and "unset: 1e-7; seed method 1e-4" in text
    assert "the CLI has no default" in text and "the CLI starts unperturbed" in text


def test_the_example_and_the_cli_share_their_defaults(bpy):
    """Where both have an option, the defaults agree (the help names the exceptions)."""
    import argparse
    import importlib.util
    from engine.cli import relax as cli_relax
    sub = argparse.ArgumentParser().add_subparsers()
    cli_relax.add_parser(sub)
    theirs = {a.dest: a.default for a in sub.choices["relax"]._actions}
    spec = importlib.util.spec_from_file_location("relax_example", ROOT / "examples" / "relax_droplet.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    ours = vars(example.arguments([]))
    shared = {"shape", "grid", "degree", "young_angle", "gravity", "seed", "method"}
    assert shared <= set(theirs)
    assert {k: ours[k] for k in shared} == {k: theirs[k] for k in shared}
    assert (ours["max_steps"], ours["tol"]) == (500, 1e-7)          # the CLI's help says the same
    assert "500" in sub.choices["relax"].format_help() and "1e-7" in sub.choices["relax"].format_help()
    assert vars(example.arguments(["--method", "seed"]))["max_steps"] == 20000


@pytest.mark.parametrize("args, message", [
    (("--young-angle", "500"), "young_angle must lie in [1, 179] degrees, got 500 degrees"),
    (("--base-radius", "1", "--volume", "1", "--contact-angle", "60"), "give at most two"),
    (("--shape", "dome", "--contact-angle", "60"), "--contact-angle: a quartic dome is sized by"),
])
def test_bad_arguments_give_one_line_and_exit_2(profile, tmp_path, args, message):
    assert message in one_error_line(run_example(profile, "--out", tmp_path, *args))


def test_a_run_that_stops_before_converging_exits_3_with_its_files(profile, tmp_path):
    proc = run_example(profile, "--out", tmp_path, "--grid", "10", "--max-steps", "2", "--resolution", "32", "24")
    assert proc.returncode == 3, proc.stdout[-2000:] + proc.stderr[-2000:]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert not summary["converged"] and summary["steps"] == 2 and "max_steps" in summary["message"]


def test_an_unwritable_out_folder_gives_one_line(profile, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    line = one_error_line(run_example(profile, "--out", blocker / "out"))
    assert f"--out: cannot write into {blocker / 'out'}" in line


def test_without_the_addon_it_says_the_exact_command_and_install_does_it(tmp_path):
    """An empty profile: the error line names the command with --install and the zip; that command
    (here with --volume 1 --contact-angle 60, honoured together) then runs."""
    empty = tmp_path / "profile"
    empty.mkdir()
    line = one_error_line(run_example(empty, "--out", tmp_path / "out", "--grid", "12"))
    assert "the droplet add-on is not installed" in line and f"BLENDER_USER_RESOURCES={empty}" in line
    command = line.split("run: ", 1)[1].split(" (or point", 1)[0]
    assert command == (f"{sys.executable} {ROOT / 'examples' / 'relax_droplet.py'} --install {extension_zip()} "
                       f"--out {tmp_path / 'out'} --grid 12")
    proc = run_example(empty, "--install", extension_zip(), "--out", tmp_path / "out", "--grid", "12",
                       "--volume", "1", "--contact-angle", "60", "--contact-line", "free", "--young-angle", "60",
                       "--perturb", "none", "--resolution", "64", "48")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    d = summary["diagnostics"]
    # the cap of volume 1 at 60 degrees: a = R sin t with V = pi R^3 (1 - cos t)^2 (2 + cos t) / 3
    t = np.radians(60.0)
    R = (3.0 / (np.pi * (1 - np.cos(t)) ** 2 * (2 + np.cos(t)))) ** (1 / 3)
    assert d["volume"] == pytest.approx(1.0, rel=1e-9) and summary["converged"]
    assert d["base_radius"]["mean"] == pytest.approx(R * np.sin(t), rel=1e-3)
    assert d["contact_angle_deg"]["mean"] == pytest.approx(60.0, abs=0.05)
    assert (empty / "extensions" / "user_default" / "droplet" / "blender_manifest.toml").exists()
