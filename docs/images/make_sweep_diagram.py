"""Makes docs/images/sweep_apex_height.png: a sweep's own --plot, the apex height of free drops under
gravity (G = 1) over volume and Young angle (36 relax cases on a local Dask cluster).

    .venv/bin/python docs/images/make_sweep_diagram.py [OUT.png] [--workers N]

The spec is docs/sweep_example.toml; the results go to a temporary folder.
"""
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv and not argv[0].startswith("-") else ROOT / "docs" / "images" / "sweep_apex_height.png"
    workers = argv[argv.index("--workers") + 1] if "--workers" in argv else "2"
    with tempfile.TemporaryDirectory() as tmp:
        return subprocess.call([sys.executable, "-m", "engine", "sweep", str(ROOT / "docs" / "sweep_example.toml"),
                                "--out", str(Path(tmp) / "results.csv"), "--workers", workers,
                                "--plot", str(out), "--plot-key", "apex_height"], cwd=ROOT)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
