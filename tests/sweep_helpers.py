"""Shared by the sweep tests: small specs and the serial reference (the command run by itself)."""
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The key whose value differs between two runs of the same case: the run's own wall time.
TIMING_KEYS = ("wall_s",)

SIX_CASES = {"command": "relax", "fixed": {"contact_line": "free", "grid": 12},
             "vary": {"volume": [0.5, 1.5, 3.0], "young_angle": [60, 115]}}


def write_spec(folder: Path, spec: dict, name: str = "spec.json") -> Path:
    path = folder / name
    path.write_text(json.dumps(spec))
    return path


def engine(*args, cwd=ROOT, timeout=300, **kwargs) -> subprocess.CompletedProcess:
    """``python -m engine ARGS`` in a fresh interpreter (one BLAS thread, as the sweep's workers)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), **ONE_BLAS_THREAD}
    return subprocess.run([sys.executable, "-m", "engine", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=timeout, **kwargs)


# The sweep's workers run one BLAS thread; so do the serial runs they are compared with (a
# least-squares fit on two BLAS threads rounds differently in the last digits).
ONE_BLAS_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def serial_results(argvs: list[list[str]]) -> list[dict]:
    """Each command line run on its own as ``python -m engine ARGV --json`` (two at a time, one BLAS
    thread each), its JSON."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), **ONE_BLAS_THREAD}
    out = []
    for start in range(0, len(argvs), 2):
        procs = [subprocess.Popen([sys.executable, "-m", "engine", *argv, "--json"], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)
                 for argv in argvs[start:start + 2]]
        for proc in procs:
            stdout, stderr = proc.communicate(timeout=300)
            assert proc.returncode == 0, stderr
            out.append(json.loads(stdout.strip().splitlines()[-1]))
    return out


def flat(result: dict, prefix: str = "") -> dict:
    """Nested JSON flattened by dots (written here, not taken from engine.sweep)."""
    out = {}
    for key, value in result.items():
        if isinstance(value, dict):
            out.update(flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def assert_row_is_the_run(row: dict, result: dict, options) -> None:
    """Every value of the command's JSON is in the row exactly (floats compared with ==), by its dotted
    name (``result.KEY`` where KEY is also an option's name), lists as JSON text; timings left out."""
    for key, value in flat(result).items():
        if key in TIMING_KEYS:
            continue
        cell = row[f"result.{key}" if key in options else key]
        if isinstance(value, bool):
            assert str(cell).lower() == str(value).lower(), (key, cell, value)
        elif isinstance(value, (int, float)):
            assert float(cell) == value, (key, cell, value)  # exact: CSV keeps floats by repr
        elif isinstance(value, list):  # e.g. a protocol's states, each with its own wall_s
            assert untimed(json.loads(cell)) == untimed(value), key
        else:
            assert str(cell) == str(value), key


def untimed(value):
    """``value`` without the timing keys of the dicts it holds, at any depth."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value
