"""The critical sliding tilt of one drop on several grids: how far it is from converged, and why.

    python examples/sliding_grids.py                      # 10 x 24, 16 x 32, 20 x 48, 24 x 24
    python examples/sliding_grids.py --grids 10x24,10x32  # others

A drop of volume 1 (theta_Y = 80, theta_A = 90, theta_R = 70 degrees, G = 1.5) on a tilting plate,
tilted 0, 5, ..., 30 degrees by the tilt protocol (bracket 0.25 degree), once per grid (rows x
columns). For each grid it prints the critical tilt or the message the protocol stopped with, the
verdict of the trial that ended it, the downhill and uphill angles just before, Furmidge's k, the
Furmidge bound (``furmidge_bound_deg``) and the ``line_share`` of every pinned state (Newton's law
along the slope: 1 in a sound state; below 1 a fold of the near-line rows holds the rest).
Takes 10-60 s of CPU per grid.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

YOUNG, ADVANCING, RECEDING, GRAVITY, VOLUME = 80.0, 90.0, 70.0, 1.5, 1.0
TILTS = tuple(range(0, 31, 5))


def grid_list(text: str) -> list[tuple[int, int]]:
    """'10x24,16x32' -> [(10, 24), (16, 32)]."""
    try:
        return [tuple(int(n) for n in g.lower().split("x")) for g in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--grids must look like 10x24,16x32, got {text!r}") from None


def run(rows: int, columns: int):
    from engine.droplet import spherical_cap
    from engine.droplet.protocol import Protocol
    from engine.substrate import uniform_substrate
    from engine.substrate.topography import PlaneTopography
    drop = spherical_cap(volume=VOLUME, contact_angle=YOUNG, contact_line="free", gravity=GRAVITY,
                         rows=rows, columns=columns)
    sub = uniform_substrate(YOUNG, ADVANCING, RECEDING).with_topography(PlaneTopography(0.0, 0.0))
    return Protocol(drop.with_physics(substrate=sub), tilts=list(TILTS), tolerance=0.25).run()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", type=grid_list, default=grid_list("10x24,16x32,20x48,24x24"))
    args = ap.parse_args(argv)
    hysteresis = math.cos(math.radians(RECEDING)) - math.cos(math.radians(ADVANCING))
    for rows, columns in args.grids:
        t0 = time.process_time()
        proto = run(rows, columns)
        cpu = time.process_time() - t0
        shares = ", ".join(f"{st['tilt_deg']:.4g}: {st['line_share']:.3f}" for st in proto.states)
        print(f"{rows} x {columns} ({cpu:.0f} s CPU): {proto.message}")
        s = proto.sliding
        if s is not None:
            before = s["state_before"]
            k = GRAVITY * VOLUME * math.sin(math.radians(s["critical_tilt_deg"])) / (before["width"] * hysteresis)
            print(f"  critical {s['critical_tilt_deg']:.2f} [{s['bracket'][0]:.3f}, {s['bracket'][1]:.3f}], "
                  f"Furmidge bound {s['furmidge_bound_deg']:.2f}, k {k:.3f}, before: downhill "
                  f"{before['downhill_angle_deg']:.2f} uphill {before['uphill_angle_deg']:.2f}")
            last = next((t for t in reversed(s["trials"]) if t["sliding"]), s["trials"][-1])
            print(f"  ended by (at {last['tilt_deg']:.4g}): {last['message']}")
        print(f"  line_share of the pinned states (tilt: share): {shares}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
