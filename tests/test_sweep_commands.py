"""Sweeps of the other commands: ``fit`` (a positional file varied), ``protocol`` (a list option) and
relax on a substrate whose own parameter is varied (``substrate.patches[0].radius``). Each row is
compared exactly with a serial run of the command, and with an independent reference: the synthetic
scans' contact angle, the closed-form free cap, and the disk-patch cap of the substrate notes
(a cap inside the patch at its angle, or pinned on its edge with theta from V = a^3 g(theta)).
The protocol and substrate tests run once those commands exist in the engine."""
import json
import math

import numpy as np
import pytest
from reference_solutions import free_cap_minimiser
from scipy.optimize import brentq
from sweep_helpers import assert_row_is_the_run, engine, serial_results, write_spec

from engine.cli import command_parsers
from engine.sweep import expand_cases, parse_spec, read_rows
from engine.sweep.options import CommandOptions

COMMANDS = command_parsers()


def sweep_rows(spec_dict, tmp_path, name="r.csv"):
    """The sweep run by the command line in its own interpreter (one BLAS thread, like the serial
    runs it is compared with), cases one by one (``--workers 0``): its spec, report and sorted rows."""
    spec = parse_spec(spec_dict, base_dir=tmp_path)
    proc = engine("sweep", write_spec(tmp_path, spec_dict), "--out", tmp_path / name, "--workers", "0", "--json",
                  cwd=tmp_path)
    assert proc.returncode in (0, 3), proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    rows = sorted(read_rows(tmp_path / name), key=lambda r: int(r["case"]))
    return spec, report, rows


@pytest.mark.skipif("fit" not in COMMANDS, reason="this engine has no fit command")
def test_a_sweep_of_fit_over_scan_files(tmp_path):
    from engine.fit.synthetic import spherical_cap_scan
    angles = (60.0, 110.0)
    for angle in angles:
        np.save(tmp_path / f"cap{angle:g}.npy", spherical_cap_scan(angle, n_drop=1500, seed=1))
    spec, report, rows = sweep_rows({"command": "fit", "fixed": {"grid": 12},
                                     "vary": {"file": [f"cap{a:g}.npy" for a in angles]}}, tmp_path)
    assert (report["ran"], report["ok"]) == (2, 2)
    cases = expand_cases(spec)
    assert cases[0].argv[:2] == ("fit", str(tmp_path / "cap60.npy"))  # positional first, made absolute
    serial = serial_results([list(c.argv) for c in cases])
    for row, result, angle in zip(rows, serial, angles):
        assert row["file"] == f"cap{angle:g}.npy" and row["status"] == "ok"
        assert_row_is_the_run(row, result, spec.option_names)
        assert abs(float(row["contact_angle_deg.mean"]) - angle) < 0.5


def _has(command, option):
    return command in COMMANDS and option in CommandOptions(command).names


@pytest.mark.skipif(not _has("protocol", "volumes"), reason="this engine has no protocol command")
def test_a_sweep_of_protocol_with_a_list_option(tmp_path):
    volumes = [0.5, 1.0, 2.0]
    fixed = {"contact_line": "free", "grid": 12, "volumes": volumes}
    if _has("protocol", "volume"):
        fixed["volume"] = volumes[0]
    spec, report, rows = sweep_rows({"command": "protocol", "fixed": fixed, "vary": {"young_angle": [60, 100]}},
                                    tmp_path)
    assert report["ok"] == 2
    assert "--volumes=0.5,1.0,2.0" in expand_cases(spec)[0].argv
    serial = serial_results([list(c.argv) for c in expand_cases(spec)])
    for row, result, angle in zip(rows, serial, (60, 100)):
        assert_row_is_the_run(row, result, spec.option_names)
        states = json.loads(row["states"])
        assert len(states) == 3
        for state, volume in zip(states, volumes):
            assert abs(state["energy"] / free_cap_minimiser(volume, angle)["E"] - 1) < 1e-5


def _g(theta_deg):
    """Cap volume over base radius cubed (the substrate notes' g(theta))."""
    t = math.radians(theta_deg)
    return math.pi * (1 - math.cos(t)) ** 2 * (2 + math.cos(t)) / (3 * math.sin(t) ** 3)


@pytest.mark.skipif(not _has("relax", "substrate"), reason="this engine's relax has no --substrate")
def test_a_substrate_parameter_varied_inside_its_file(tmp_path):
    substrate = {"young_angle": 120, "patches": [{"shape": "disk", "center": [0, 0], "radius": 1.0,
                                                   "young_angle": 60}]}
    original = json.dumps(substrate)
    (tmp_path / "disk.json").write_text(original)
    volume, radii = 0.5, [1.0, 0.6]
    spec, report, rows = sweep_rows({"command": "relax", "fixed": {"contact_line": "free", "volume": volume,
                                                                  "grid": 16, "substrate": "disk.json"},
                                     "vary": {"substrate.patches[0].radius": radii}}, tmp_path)
    assert report["ok"] == 2, [r["status"] for r in rows]
    assert (tmp_path / "disk.json").read_text() == original
    assert sorted(p.name for p in tmp_path.iterdir()) == ["disk.json", "r.csv", "spec.json"]  # copies gone
    # inside the patch (V < g(60) R^3): a free 60-degree cap; else pinned on the edge, V = R^3 g(theta)
    inside = volume < _g(60) * radii[0] ** 3
    assert inside and not volume < _g(60) * radii[1] ** 3 < _g(120) * radii[1] ** 3
    a_free = (volume / _g(60)) ** (1 / 3)
    theta_pinned = brentq(lambda t: radii[1] ** 3 * _g(t) - volume, 61, 119)
    assert abs(float(rows[0]["base_radius.mean"]) / a_free - 1) < 1e-3
    assert abs(float(rows[0]["contact_angle_deg.mean"]) - 60) < 0.2
    assert abs(float(rows[1]["base_radius.mean"]) / radii[1] - 1) < 1e-3
    assert abs(float(rows[1]["contact_angle_deg.mean"]) - theta_pinned) < 0.5
    for row, radius in zip(rows, radii):  # each case is relax on a file holding its radius
        (tmp_path / f"own{radius}.json").write_text(json.dumps(
            {**substrate, "patches": [{**substrate["patches"][0], "radius": radius}]}))
        argv = ["relax", "--contact-line=free", f"--volume={volume}", "--grid=16",
                f"--substrate={tmp_path / f'own{radius}.json'}"]
        assert_row_is_the_run(row, serial_results([argv])[0], spec.option_names)
    with pytest.raises(ValueError, match=r"vary.substrate.patches\[0\].radius\[1\] = -1: .*radius must be > 0"):
        expand_cases(parse_spec({"command": "relax", "fixed": spec.fixed,
                                 "vary": {"substrate.patches[0].radius": [1, -1]}}, base_dir=tmp_path))
