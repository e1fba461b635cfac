"""Plot droplet profiles written by ``python -m engine relax --profile FILE.csv`` (matplotlib).

    python -m engine relax --contact-line free --volume 1 --young-angle 60 --gravity 2 --profile p.csv
    python examples/plot_profile.py p.csv --out profile.png

Each CSV (columns s, x, y, z, r, mean_curvature; lengths in the grid's unit) becomes one curve
z(r) on the left, drawn mirrored about the axis, and its mean curvature along the arc length s on
the right (uniform at a zero-gravity equilibrium; 2H + G z is uniform with gravity). Needs only
numpy and matplotlib, not the engine.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def read_profile(path: Path) -> dict:
    import numpy as np
    data = np.genfromtxt(path, delimiter=",", names=True)
    missing = {"s", "r", "z", "mean_curvature"} - set(data.dtype.names or ())
    if missing:
        raise ValueError(f"{path}: not a profile CSV of python -m engine relax --profile "
                         f"(missing columns {', '.join(sorted(missing))})")
    return {name: data[name] for name in data.dtype.names}


def plot(profiles: dict[str, dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (shape, curvature) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for label, p in profiles.items():
        line, = shape.plot(p["r"], p["z"], label=label)
        shape.plot(-p["r"], p["z"], color=line.get_color())
        curvature.plot(p["s"], p["mean_curvature"], color=line.get_color(), label=label)
    shape.axhline(0.0, color="0.5", lw=0.8)
    shape.set(xlabel="r (distance from the apex's axis)", ylabel="z", aspect="equal", title="profile")
    curvature.set(xlabel="s (arc length from the apex)", ylabel="mean curvature H (1/length)",
                  title="mean curvature along the profile")
    for ax in (shape, curvature):
        ax.legend(fontsize="small")
    fig.savefig(out, dpi=120)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("profiles", nargs="+", type=Path, help="CSV files of relax --profile")
    ap.add_argument("--out", type=Path, default=Path("profile.png"), help="the picture to write (.png, .pdf, .svg)")
    args = ap.parse_args(argv)
    try:
        plot({p.stem: read_profile(p) for p in args.profiles}, args.out)
    except (OSError, ValueError) as exc:
        print(f"plot_profile.py: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
