"""Make the pictures of docs/substrates.md: ``python docs/images/make_substrate_figures.py``.

substrate_hysteresis.png: inflating and deflating a drop on a uniform substrate with
theta_A = 100, theta_R = 50 (the hysteresis loop and the contact lines); substrate_disk.png: a
drop inflated over a wettable disk (60 deg in 120 deg): free inside, pinned on the edge, free outside.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

from engine.cli.protocol import plot  # noqa: E402
from engine.droplet import spherical_cap  # noqa: E402
from engine.droplet.protocol import run_protocol  # noqa: E402
from engine.substrate import substrate_from_dict, uniform_substrate  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def _check(proto) -> None:
    if not proto.converged:  # a picture of a protocol cut short would mislead
        raise SystemExit(f"make_substrate_figures: {proto.message}")


def main() -> None:
    start = spherical_cap(16, base_radius=1.0, contact_angle=75.0, contact_line="free")
    V0 = start.physics.volume
    volumes = V0 * np.concatenate([np.linspace(1, 4, 7), np.linspace(3.5, 0.4, 8)])
    proto = run_protocol(start.with_physics(substrate=uniform_substrate(75, 100, 50)), volumes)
    _check(proto)
    plot(os.path.join(HERE, "substrate_hysteresis.png"), proto)
    disk = substrate_from_dict({"young_angle": 120, "patches": [
        {"shape": "disk", "center": [0, 0], "radius": 1, "young_angle": 60}]})
    start = spherical_cap(16, volume=0.4, contact_angle=60.0, contact_line="free")
    proto = run_protocol(start.with_physics(substrate=disk), np.linspace(0.4, 8.0, 12))
    _check(proto)
    plot(os.path.join(HERE, "substrate_disk.png"), proto)


if __name__ == "__main__":
    main()
