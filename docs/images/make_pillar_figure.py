"""Make docs/images/substrate_pillars.png: ``python docs/images/make_pillar_figure.py``.

A drop of volume 1 on square posts of side pitch/2 (area fraction f = 1/4) at 110 deg, gaps at
180 deg (flat Cassie menisci), 16 x 16, relaxed from several start caps (start angle, centre shift)
at each pitch. Each relaxation ends in a quasi-static state pinned on post edges; the lowest
energy of them stands for the global minimum. Plotted: the apparent angle (the cap of the drop's
volume over a disk of its base area) against pitch / R_CB (R_CB the radius of the Cassie-Baxter
cap of the volume), the spread over the starts, and theta_CB; and how far the lowest energy lies
below the Cassie-Baxter cap's energy E_CB. Prints the table of docs/substrates.md.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

from engine.droplet import spherical_cap  # noqa: E402
from engine.droplet.diagnostics import diagnose  # noqa: E402
from engine.droplet.protocol import make_relaxation  # noqa: E402
from engine.substrate import substrate_from_dict  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
VOLUME, YOUNG, GRID = 1.0, 110.0, 16
PITCHES = (0.5, 0.25, 0.1667, 0.125, 0.1)
START_ANGLES = (135.0, 150.0, 165.0)


def cassie_angle(f: float, young: float) -> float:
    return float(np.degrees(np.arccos(f * (np.cos(np.radians(young)) + 1) - 1)))


def apparent_angle(V: float, area: float) -> float:
    """Contact angle of the spherical cap of volume V over a disk of the given area."""
    from scipy.optimize import brentq
    a = np.sqrt(area / np.pi)
    h = brentq(lambda h: h ** 3 + 3 * a * a * h - 6 * V / np.pi, 0.0, 10 * (V + a + 1))
    return float(np.degrees(2 * np.arctan2(h, a)))


def pillar_states(pitch: float, grid: int = GRID, starts=None) -> list[dict]:
    """Relax the drop from each start (angle, shift) on the posts; one dict per converged state."""
    sub = substrate_from_dict({"young_angle": 180, "patches": [
        {"shape": "pillars", "side": pitch / 2, "pitch": pitch, "young_angle": YOUNG}]})
    starts = starts or [(t, s) for t in START_ANGLES for s in (0.0, pitch / 4)]
    out = []
    for angle, shift in starts:
        drop = spherical_cap(grid, volume=VOLUME, contact_angle=angle, contact_line="free")
        pts = drop.points.copy()
        pts[..., 0] += shift
        pts[..., 1] += shift / 2
        solver = make_relaxation(drop.with_points(pts).with_physics(substrate=sub), max_steps=600).run()
        d = diagnose(solver.state)
        out.append({"start": angle, "shift": shift, "converged": solver.converged, "energy": d.energy,
                    "apparent": apparent_angle(VOLUME, d.area_sl), "line_min": d.contact_angle_deg["min"],
                    "line_max": d.contact_angle_deg["max"], "volume_error": d.volume_rel_error})
    return out


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    theta_cb = cassie_angle(0.25, YOUNG)
    t = np.radians(theta_cb)
    R_cb = (3 * VOLUME / (np.pi * (2 + np.cos(t)) * (1 - np.cos(t)) ** 2)) ** (1 / 3)
    c = np.cos(t)
    E_cb = 2 * np.pi * R_cb * R_cb * (1 - c) - c * np.pi * (R_cb * np.sin(t)) ** 2
    rows = []
    print(f"theta_CB = {theta_cb:.3f} deg, R_CB = {R_cb:.4f}, E_CB = {E_cb:.5f}")
    print("| pitch | pitch / R_CB | apparent angle, lowest energy | spread over starts | energy (lowest) | E_CB - energy | converged |")
    print("|---|---|---|---|---|---|---|")
    for p in PITCHES:
        states = pillar_states(p)
        ok = [s for s in states if s["converged"]]
        best = min(ok, key=lambda s: s["energy"])
        lo, hi = min(s["apparent"] for s in ok), max(s["apparent"] for s in ok)
        rows.append((p / R_cb, best["apparent"], lo, hi, E_cb - best["energy"]))
        print(f"| {p} | {p / R_cb:.3f} | {best['apparent']:.2f} | {lo:.2f} - {hi:.2f} | {best['energy']:.5f} |"
              f" {E_cb - best['energy']:.5f} | {len(ok)} / {len(states)} |")
    x, best, lo, hi, gap = map(np.array, zip(*rows))
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
    ax.fill_between(x, lo, hi, color="tab:blue", alpha=0.25, label="spread over start caps")
    ax.plot(x, best, "o-", color="tab:blue", label="lowest-energy state")
    ax.axhline(theta_cb, color="k", ls="--", label=f"Cassie-Baxter {theta_cb:.2f} deg")
    ax.set_xlabel("pitch / R_CB")
    ax.set_ylabel("apparent contact angle (deg)")
    ax.set_xlim(0, x.max() * 1.05)
    ax.legend(fontsize=8)
    ax.set_title("drop on square posts, f = 1/4, theta_Y = 110 deg", fontsize=9)
    pitch = x * R_cb
    ax2.loglog(pitch, gap, "o-", label="E_CB - lowest energy")
    ax2.loglog(pitch, 0.32 * pitch ** 2, "k--", label="0.32 pitch^2")
    ax2.set_xlabel("pitch")
    ax2.set_ylabel("energy below Cassie-Baxter")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "substrate_pillars.png"), dpi=90)


if __name__ == "__main__":
    main()
