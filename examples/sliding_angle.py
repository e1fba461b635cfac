"""The critical sliding angle against drop size, beside Furmidge's relation, and the drop just before it slides.

    python examples/sliding_angle.py                 # writes docs/images/sliding_angle.png, sliding_shape.png
    python examples/sliding_angle.py --quick         # two volumes only

Drops of volume V on a uniform plate (theta_Y = 80, theta_A = 90, theta_R = 70 degrees, G = 1.5)
are tilted 0, 5, 10, ... degrees by the tilt protocol (``engine.droplet.protocol.Protocol(drop,
tilts=...)``) until they slide; the critical tilt is bracketed to 0.5 degrees. The figure plots it
against the Bond number Bo = G V^(2/3) with Furmidge's relation sin(alpha_c) = k w (cos theta_R -
cos theta_A) / (G V) for published shape factors k (w: the base width of the level drop, which the
pinned line keeps), and prints the engine's own k from the width of its last pinned state, the
share of the weight that state's angles carry (``line_share``: 1 by Newton's law in a sound state)
and the tilt above which its line could not hold the drop with every angle at its limit
(``furmidge_bound_deg``).
Needs matplotlib.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

YOUNG, ADVANCING, RECEDING, GRAVITY = 80.0, 90.0, 70.0, 1.5
GRID = {"rows": 10, "columns": 24}
PUBLISHED_K = ((24 / math.pi ** 3, "24/pi^3 (ElSherbini & Jacobi 2006)"),
               (math.pi / 4, "pi/4 (De Coninck, Dunlop & Huillet 2017)"),
               (1.0, "1 (Furmidge 1962)"))


def cap_width(volume: float, theta_deg: float) -> float:
    """Base diameter of the spherical cap of ``volume`` at ``theta_deg``."""
    c = math.cos(math.radians(theta_deg))
    R = (3 * volume / (math.pi * (1 - c) ** 2 * (2 + c))) ** (1 / 3)
    return 2 * R * math.sin(math.radians(theta_deg))


def tilt_until_sliding(volume: float, tilts=tuple(range(0, 61, 5))):
    from engine.droplet import spherical_cap
    from engine.droplet.protocol import Protocol
    from engine.substrate import uniform_substrate
    from engine.substrate.topography import PlaneTopography
    drop = spherical_cap(volume=volume, contact_angle=YOUNG, contact_line="free", gravity=GRAVITY, **GRID)
    sub = uniform_substrate(YOUNG, ADVANCING, RECEDING).with_topography(PlaneTopography(0.0, 0.0))
    return Protocol(drop.with_physics(substrate=sub), tilts=list(tilts), tolerance=0.5).run()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="two volumes only")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "images")
    args = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    volumes = (0.5, 2.0) if args.quick else (0.35, 0.5, 1.0, 2.0, 4.0)
    hysteresis = math.cos(math.radians(RECEDING)) - math.cos(math.radians(ADVANCING))
    rows, runs = [], {}
    print(f"{'V':>5} {'Bo':>6} {'alpha_c':>8} {'bracket':>17} {'downhill':>9} {'uphill':>7} {'w':>7} {'k':>6} "
          f"{'share':>6} {'bound':>6} {'wall s':>7}")
    for V in volumes:
        t0 = time.perf_counter()
        proto = tilt_until_sliding(V)
        wall = time.perf_counter() - t0
        if proto.sliding is None:
            print(f"{V:5.2f}: did not slide up to 60 degrees ({proto.message})")
            continue
        s, before = proto.sliding, proto.sliding["state_before"]
        k = GRAVITY * V * math.sin(math.radians(s["critical_tilt_deg"])) / (before["width"] * hysteresis)
        bo = GRAVITY * V ** (2 / 3)
        rows.append((V, bo, s["critical_tilt_deg"], k))
        runs[V] = proto
        print(f"{V:5.2f} {bo:6.3f} {s['critical_tilt_deg']:8.3f} [{s['bracket'][0]:7.3f}, {s['bracket'][1]:7.3f}] "
              f"{before['downhill_angle_deg']:9.2f} {before['uphill_angle_deg']:7.2f} {before['width']:7.4f} {k:6.3f} "
              f"{before['line_share']:6.3f} {s['furmidge_bound_deg']:6.2f} {wall:7.1f}")
    fig, ax = plt.subplots(figsize=(6.2, 4.2))
    V = np.geomspace(0.2, 6.0, 200)
    for (k, label), ls in zip(PUBLISHED_K, (":", "--", "-")):
        s = k * np.array([cap_width(v, YOUNG) for v in V]) * hysteresis / (GRAVITY * V)
        ok = s < 1
        ax.plot(GRAVITY * V[ok] ** (2 / 3), np.degrees(np.arcsin(s[ok])), "k", ls=ls, lw=1, label=f"Furmidge, k = {label}")
    if rows:
        r = np.array(rows)
        ax.plot(r[:, 1], r[:, 2], "o", color="C3", label="engine (tilt protocol, bracket 0.5 deg)")
    ax.set(xlabel=r"Bond number $Bo = G\,V^{2/3}$", ylabel="critical tilt (deg)", ylim=(0, 90),
           title=rf"$\theta_A$ = {ADVANCING:g}, $\theta_R$ = {RECEDING:g}, $\theta_Y$ = {YOUNG:g} deg, G = {GRAVITY:g}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out / "sliding_angle.png", dpi=100)
    plt.close(fig)
    if 1.0 in runs or runs:
        proto = runs.get(1.0, next(iter(runs.values())))
        shape_figure(proto, args.out / "sliding_shape.png", plt)
    return 0


def shape_figure(proto, path: Path, plt) -> None:
    """The last pinned state: its profile along the slope on the tilted plate, and the line's angle."""
    from engine.droplet.frame import to_world
    from engine.droplet.incline import line_angles
    state = proto.droplets[[st["tilt_deg"] for st in proto.states].index(proto.sliding["state_before"]["tilt_deg"])]
    plane = state.physics.substrate.topography
    level = proto.droplets[0]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    for drop, colour, label in ((level, "0.6", "level plate (0 deg)"), (state, "C0", f"{plane.tilt_deg:.2f} deg")):
        s = drop.surface
        u = np.linspace(*s.domain_u, 60)
        topo = drop.physics.substrate.topography
        for v0 in (s.domain_v[0], 0.5 * (s.domain_v[0] + s.domain_v[1])):  # the meridians through y = 0
            w = to_world(s.evaluate(u, np.full_like(u, v0)), topo)
            ax1.plot(w[:, 0], w[:, 2], color=colour, label=label if v0 == s.domain_v[0] else None)
    x = np.linspace(-1.2, 1.2, 2)
    ax1.plot(x, np.tan(np.radians(plane.tilt_deg)) * x, "k", lw=1.5)
    ax1.set(aspect="equal", xlabel="x (world)", ylabel="z (world)", title="profile along the slope (y = 0)")
    ax1.legend(fontsize=8)
    xy, theta = line_angles(state, 256)
    phi = np.degrees(np.arctan2(xy[:, 1], -xy[:, 0] + xy[:, 0].mean()))
    order = np.argsort(phi)
    ax2.plot(phi[order], theta[order], color="C0")
    ax2.axhline(ADVANCING, color="C3", ls="--", lw=0.8, label=r"$\theta_A$")
    ax2.axhline(RECEDING, color="C2", ls="--", lw=0.8, label=r"$\theta_R$")
    ax2.set(xlabel="azimuth from the downhill point (deg)", ylabel="contact angle (deg)",
            title="contact angle along the line, just before sliding")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
