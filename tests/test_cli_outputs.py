"""``python -m engine relax`` outputs beside the summary: the mesh, the profile, progress, memory."""
import csv
import io
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from engine.cli import relax as relax_cli
from reference_solutions import cap_height

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(*args):
    proc = subprocess.run([sys.executable, "-m", "engine", "relax", *args], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def read_ply(path):
    lines = path.read_text().splitlines()
    end = lines.index("end_header")
    counts = {l.split()[1]: int(l.split()[2]) for l in lines[:end] if l.startswith("element")}
    vertices = np.array([l.split() for l in lines[end + 1:end + 1 + counts["vertex"]]], dtype=float)
    faces = [list(map(int, l.split()[1:])) for l in lines[end + 1 + counts["vertex"]:]]
    assert len(faces) == counts["face"]
    return vertices, faces


def test_profile_and_mesh_of_a_relaxed_pinned_cap(tmp_path):
    """Against the closed-form cap of base radius 1 and volume 1: its sphere's radius and height."""
    ply, obj, prof = tmp_path / "drop.ply", tmp_path / "drop.obj", tmp_path / "profile.csv"
    result = run("--contact-line", "pinned", "--base-radius", "1", "--volume", "1", "--grid", "16",
                 "--perturb", "0.03", "--export-mesh", str(ply), "--profile", str(prof), "--profile-azimuth",
                 "30", "--json")
    assert result["converged"]
    h = cap_height(1.0, 1.0)
    R = (1.0 + h * h) / (2 * h)  # the sphere through the base circle and the apex
    rows = list(csv.DictReader(prof.open()))
    assert list(rows[0]) == ["s", "x", "y", "z", "r", "mean_curvature"] and len(rows) == 201
    r = np.array([float(row["r"]) for row in rows])
    z = np.array([float(row["z"]) for row in rows])
    # the pinned line is a spline through 16 points of the circle: 4e-4 off it between them (here);
    # the first point is the apex to rounding (the v basis sums to one only to rounding), the last on z = 0
    assert r[0] < 1e-15 and abs(z[0] - h) < 1e-4 * h and abs(r[-1] - 1) < 1e-3 and z[-1] == 0
    assert np.abs(np.hypot(r, z - (h - R)) - R).max() < 1e-3 * R  # on the sphere
    x, y = (float(rows[-1][c]) - float(rows[0][c]) for c in "xy")  # the azimuth about the apex
    assert abs(math.degrees(math.atan2(y, x)) - 30) < 1e-6
    H = np.array([float(row["mean_curvature"]) for row in rows])
    assert np.abs(H * R - 1).max() < 5e-3  # a 16-point spline's curvature: 0.2 % off the sphere's
    s = np.array([float(row["s"]) for row in rows])
    assert abs(s[-1] - R * math.asin(1 / R)) < 1e-3  # the meridian's arc (h < R: less than a quarter circle)
    vertices, faces = read_ply(ply)
    assert abs(vertices[:, 2].max() - h) < 1e-4 * h and abs(np.hypot(vertices[:, 0], vertices[:, 1]).max() - 1) < 1e-6
    assert np.abs(vertices[:, 3] * R - 1).max() < 2e-2  # mean curvature per vertex (contact ring included)
    run("--contact-line", "pinned", "--base-radius", "1", "--volume", "1", "--grid", "12", "--export-mesh", str(obj), "--json")
    text = obj.read_text().splitlines()
    v = np.array([l.split()[1:] for l in text if l.startswith("v ")], dtype=float)
    f = [l for l in text if l.startswith("f ")]
    rings, columns = 11 * 4, 12 * 4  # a 12 x 12 polar grid sampled 4 times finer: a fan, then quads
    assert len(f) == columns + (rings - 1) * columns and len(v) == 1 + rings * columns
    assert abs(np.hypot(v[:, 0], v[:, 1]).max() - 1) < 1e-6
    assert len([l for l in text if l.startswith("vn ")]) == len(v)


def test_outward_faces(tmp_path):
    """Su x Sv points out of the liquid: the mesh's signed volume (divergence theorem) is positive."""
    ply = tmp_path / "drop.ply"
    run("--contact-line", "pinned", "--base-radius", "1", "--volume", "1", "--grid", "12", "--export-mesh", str(ply),
        "--json")
    vertices, faces = read_ply(ply)
    p = vertices[:, :3]
    volume = 0.0
    for face in faces:
        for k in range(1, len(face) - 1):
            a, b, c = p[face[0]], p[face[k]], p[face[k + 1]]
            volume += np.dot(a, np.cross(b, c)) / 6
    assert abs(volume - 1) < 1e-2  # facets: 0.3 % under the surface; the base at z = 0 adds nothing


@pytest.mark.parametrize("args, word", [
    (["--export-mesh", "drop.stl"], "--export-mesh must end in .obj or .ply"),
    (["--export-mesh", "/nonexistent/folder/d.obj"], "--export-mesh"),
    (["--profile", "/nonexistent/folder/p.csv"], "--profile"),
    (["--profile", "p.csv", "--profile-azimuth", "nan"], "--profile-azimuth"),
])
def test_bad_output_arguments_exit_2_before_running(args, word, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "engine", "relax", "--contact-line", "pinned", "--volume", "1",
                           *args], capture_output=True, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": ROOT})
    assert proc.returncode == 2 and word in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


class _Terminal(io.StringIO):
    def isatty(self):
        return True


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def _solver(grid):
    from engine.droplet import make_solver, spherical_cap
    return make_solver(spherical_cap(grid, contact_line="pinned", base_radius=1.0, volume=1.0), max_steps=5)


def test_progress_on_a_terminal_only_and_only_for_long_runs():
    solver, clock = _solver(8), _Clock()
    quiet = io.StringIO()  # not a terminal (a pipe, a file, --json captured by a script)
    with relax_cli.Progress(solver, quiet, clock) as progress:
        for _ in range(3):
            clock.t += 2.0
            solver.step()
            progress.update(solver)
    assert quiet.getvalue() == ""
    solver, clock, term = _solver(8), _Clock(), _Terminal()
    with relax_cli.Progress(solver, term, clock) as progress:
        clock.t += 0.5
        solver.step()
        progress.update(solver)
        assert term.getvalue() == ""  # a short run says nothing
        clock.t += 1.0
        solver.step()
        progress.update(solver)
        assert term.getvalue().startswith("\r\033[Kstep 2/5  residual ")  # the line rewritten in place
    assert term.getvalue().endswith("\r\033[K")  # the line is cleared for the summary


def test_memory_estimate_for_big_grids():
    """The estimate against peaks measured with /usr/bin/time (default method, perturbed pinned caps):
    64 x 64: 156 MB, 128 x 128: 441 MB, 256 x 256: about 1.9 GB."""
    for grid, measured in ((64, 156), (128, 441), (256, 1900)):
        assert abs(relax_cli.estimated_memory_mb(grid, grid) / measured - 1) < 0.15
    term = _Terminal()
    big = type("S", (), {"state": type("D", (), {"shape": (256, 256)})()})()
    with relax_cli.Progress(big, term):
        pass
    assert "256 x 256 grid needs about 1.9 GB" in term.getvalue() or "about 2.0 GB" in term.getvalue()
    small = _Terminal()
    with relax_cli.Progress(_solver(8), small):
        pass
    assert small.getvalue() == ""


def test_plotting_example_draws_a_relaxed_profile(tmp_path):
    prof, png = tmp_path / "p.csv", tmp_path / "p.png"
    run("--contact-line", "free", "--volume", "1", "--young-angle", "60", "--grid", "12", "--profile", str(prof),
        "--json")
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "plot_profile.py"), str(prof), "--out",
                           str(png)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
    bad = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "plot_profile.py"), str(tmp_path / "none.csv")],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr.startswith("plot_profile.py: error:")
