"""Reading scans (PLY ascii / binary both endians, XYZ, CSV, NPY) and every bad file: one line saying
what is wrong; the CLI ``python -m engine fit``: its JSON contract and exit codes."""
import json
import subprocess
import sys

import numpy as np
import pytest

from engine.fit import ScanError, fit_droplet, read_scan
from engine.fit.synthetic import spherical_cap_scan

PTS = np.random.default_rng(0).normal(size=(150, 3))


def write_ply(path, pts, fmt="ascii", faces=True):
    """A PLY as scanners and Blender write it: extra vertex properties, a face element after."""
    n = len(pts)
    head = [f"ply", f"format {fmt} 1.0", "comment made by the test", f"element vertex {n}",
            "property double x", "property double y", "property double z", "property uchar red",
            "property float nx"]
    if faces:
        head += ["element face 1", "property list uchar int vertex_indices"]
    head.append("end_header")
    data = "\n".join(head).encode() + b"\n"
    if fmt == "ascii":
        body = "\n".join(f"{x!r} {y!r} {z!r} 7 0.5" for x, y, z in pts) + "\n" + ("3 0 1 2\n" if faces else "")
        return path.write_bytes(data + body.encode())
    order = "<" if fmt == "binary_little_endian" else ">"
    rec = np.zeros(n, dtype=[("x", order + "f8"), ("y", order + "f8"), ("z", order + "f8"), ("red", "u1"),
                             ("nx", order + "f4")])
    rec["x"], rec["y"], rec["z"] = pts.T
    tail = (np.array([3], "u1").tobytes() + np.array([0, 1, 2], order + "i4").tobytes()) if faces else b""
    path.write_bytes(data + rec.tobytes() + tail)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_ply(tmp_path, fmt):
    f = tmp_path / "s.ply"
    write_ply(f, PTS, fmt)
    assert np.array_equal(read_scan(f), PTS)


def test_text_and_npy(tmp_path):
    (tmp_path / "a.xyz").write_text("\n".join(" ".join(map(repr, p)) for p in PTS))
    (tmp_path / "b.csv").write_text("z,x,y\n" + "\n".join(f"{z!r},{x!r},{y!r}" for x, y, z in PTS))
    (tmp_path / "c.txt").write_text("# a comment\nX;Y;Z\n" + "\n".join(";".join(map(repr, p)) for p in PTS))
    np.save(tmp_path / "d.npy", PTS)
    for name in ("a.xyz", "b.csv", "c.txt", "d.npy"):
        assert np.array_equal(read_scan(tmp_path / name), PTS), name
    assert np.array_equal(read_scan(tmp_path / "a.xyz", format="csv"), PTS)


def _error(path, **kw):
    with pytest.raises(ScanError) as info:
        read_scan(path, **kw)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


def test_bad_files(tmp_path):
    (tmp_path / "empty.xyz").write_text("")
    assert "empty" in _error(tmp_path / "empty.xyz")
    (tmp_path / "garbled.csv").write_text("1,2,3\n4,five,6\n")
    assert "garbled" in _error(tmp_path / "garbled.csv")
    few = tmp_path / "few.npy"
    np.save(few, PTS[:20])
    assert "at least 100" in _error(few)
    nan = PTS.copy()
    nan[5, 1] = np.nan
    np.save(tmp_path / "nan.npy", nan)
    assert "NaN or infinite" in _error(tmp_path / "nan.npy")
    np.save(tmp_path / "flat.npy", PTS[:, :2])
    assert "(N, 3)" in _error(tmp_path / "flat.npy")
    f = tmp_path / "t.ply"
    write_ply(f, PTS, "binary_little_endian", faces=False)
    f.write_bytes(f.read_bytes()[:-100])
    assert "truncated" in _error(f)
    write_ply(f, PTS, "ascii", faces=False)
    f.write_bytes(f.read_bytes()[:-2000])
    assert "truncated" in _error(f)
    (tmp_path / "x.ply").write_bytes(b"ply\nformat ascii 1.0\nelement face 2\nproperty float q\nend_header\n1\n2\n")
    assert "no vertex" in _error(tmp_path / "x.ply")
    (tmp_path / "y.ply").write_bytes(b"not a ply at all")
    assert "not a PLY" in _error(tmp_path / "y.ply")
    assert "cannot tell the format" in _error(tmp_path / "scan.obj")
    assert "cannot read" in _error(tmp_path / "missing.ply")
    assert "format must be" in _error(few, format="stl")


def test_scans_that_cannot_be_fitted():
    cap = spherical_cap_scan(60, 1500, 0.002, seed=1)
    with pytest.raises(ScanError, match="no substrate plane.*--substrate"):
        fit_droplet(cap[:1500])  # the drop alone, no plane given
    plane = np.column_stack([np.random.default_rng(1).uniform(-1, 1, (2000, 2)), np.zeros(2000)])
    with pytest.raises(ScanError, match="no drop above the substrate"):
        fit_droplet(plane + np.random.default_rng(2).normal(0, 0.002, plane.shape))
    for kw, what in ((dict(grid=3), "grid"), (dict(degree=9), "degree"), (dict(smoothing=-1), "smoothing"),
                     (dict(substrate="1,2"), "substrate")):
        with pytest.raises(ScanError, match=what):
            fit_droplet(cap, **kw)


def fit_cli(*args):
    return subprocess.run([sys.executable, "-m", "engine", "fit", *map(str, args)], capture_output=True,
                          text=True, timeout=300)


KEYS = ("volume", "base_area", "apex_height", "contact_angle_deg", "base_radius", "mean_curvature",
        "residual_rms", "residual_max", "noise_sigma", "n_points", "n_outliers", "substrate", "wall_s")


def test_cli_json_contract(tmp_path):
    pts = spherical_cap_scan(75, 2000, 0.002, seed=9)
    f = tmp_path / "drop.ply"
    write_ply(f, pts, "binary_little_endian")
    state = tmp_path / "state.json"
    proc = fit_cli(f, "--json", "--save-state", state, "--grid", "16")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    for key in KEYS:
        assert key in out, key
    assert set(out["contact_angle_deg"]) >= {"mean", "min", "max"}
    assert set(out["base_radius"]) >= {"mean", "min", "max"}
    assert set(out["mean_curvature"]) >= {"mean", "cv"}
    assert set(out["substrate"]) == {"normal", "point"}
    assert abs(out["contact_angle_deg"]["mean"] - 75) < 0.5
    assert out["n_points"] == len(pts)
    relaxed = subprocess.run([sys.executable, "-m", "engine", "relax", "--help"], capture_output=True, text=True)
    assert relaxed.returncode == 0
    from engine.droplet import droplet_from_json
    drop = droplet_from_json(state.read_text())
    assert drop.shape == (16, 16)
    proc = fit_cli(f, "--substrate", "0,0,1,0", "--smoothing", "1", "--grid", "12")
    assert proc.returncode == 0 and "contact angle" in proc.stdout


@pytest.mark.parametrize("args, word", [(("--grid", "200"), "grid"), (("--smoothing", "lots"), "smoothing"),
                                        (("--substrate", "0,0,0,1"), "substrate"), (("--format", "stl"), "format")])
def test_cli_bad_input(tmp_path, args, word):
    f = tmp_path / "d.npy"
    np.save(f, spherical_cap_scan(60, 300, 0.002))
    proc = fit_cli(f, *args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "error" in lines[0]
    assert "Traceback" not in proc.stderr


def test_cli_empty_file(tmp_path):
    f = tmp_path / "e.ply"
    f.write_text("")
    proc = fit_cli(f)
    assert proc.returncode == 2 and proc.stderr.startswith("python -m engine fit: error:") and "empty" in proc.stderr
