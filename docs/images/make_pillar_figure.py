"""Make docs/images/substrate_pillars.png: ``python docs/images/make_pillar_figure.py [--cache F]``.

A drop of volume 1 on square posts of side pitch/2 (area fraction f = 1/4) at 110 deg, gaps at
180 deg (flat Cassie menisci), no gravity, relaxed from many start caps (start angle, centre shift)
at each pitch. Each relaxation ends in a quasi-static state pinned on post edges: together they
are the pinning spread; the lowest energy of them stands for the global minimum. The contact line
gets about two control points per pitch (16 rows, more azimuthal columns as the pitch shrinks:
``regrid.with_columns``).

Apparent angles: ``side`` is the goniometer's (a circle fitted to the side profile above 20 % of
the height, mean over 8 meridians, ``goniometer.side_view_angles``); ``height`` the cap of the
drop's volume and apex height; ``area`` the cap of the volume over a disk of the base area (the
area inside the contact curve). The homogenised energy of a cap at angle theta,
E_hom(theta) = A_lv - cos(theta_CB) pi a^2, has its minimum E_CB at theta_CB (Cassie-Baxter); a
state's pinning gain is E_hom(its side angle) - E. Also one volume protocol (inflate, deflate)
at pitch 0.125: the experimentalist's pinning spread.

Prints the tables of docs/substrates.md. Relaxations are cached in the JSON file ``--cache``
(default: pillar_states.json in the system's temporary directory): a rerun only plots. The full
study took ~50 min on a busy two-core machine.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

from engine.droplet import (cap_from_base_and_volume, cap_from_height_and_volume,  # noqa: E402
                            cap_from_volume_and_angle, spherical_cap)
from engine.droplet.diagnostics import diagnose  # noqa: E402
from engine.droplet.goniometer import side_view_angles  # noqa: E402
from engine.droplet.protocol import make_relaxation, run_protocol  # noqa: E402
from engine.droplet.regrid import with_columns  # noqa: E402
from engine.substrate import substrate_from_dict  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
VOLUME, YOUNG, F, ROWS = 1.0, 110.0, 0.25, 16
# pitch -> azimuthal columns (the contact line, of length ~2.2, gets ~2 control points per pitch)
COLUMNS = {0.5: 16, 0.25: 24, 0.1667: 32, 0.125: 40, 0.1: 48, 0.0625: 64}
START_ANGLES = (135.0, 140.0, 144.0, 147.0, 150.0, 153.0, 157.0, 165.0)
SHIFTS = ((0.0, 0.0), (0.25, 0.125))          # start centre shift, in pitches
# fewer starts at the two smallest pitches (their relaxations cost 20-150 s each): the band's ends
# centred, five angles near theta_CB centred and shifted
_FEW = [(a, SHIFTS[0]) for a in (135.0, 165.0)] + [(a, s) for a in (140.0, 144.0, 147.0, 150.0, 153.0)
                                                    for s in SHIFTS]
SMALL_PITCH_STARTS = {0.1: _FEW, 0.0625: _FEW}
PROTOCOL_PITCH, PROTOCOL_START = 0.125, 147.0
PROTOCOL_VOLUMES = tuple(np.round(np.r_[np.linspace(1.0, 1.8, 9), np.linspace(1.8, 0.5, 14)[1:]], 4))


def cassie_angle(f: float = F, young: float = YOUNG) -> float:
    return float(np.degrees(np.arccos(f * (np.cos(np.radians(young)) + 1) - 1)))


R_CB = cap_from_volume_and_angle(VOLUME, np.radians(cassie_angle())).sphere_radius


def homogenised_energy(theta_deg, volume: float = VOLUME, f: float = F) -> np.ndarray:
    """E_hom(theta) = A_lv - cos(theta_CB) pi a^2 of the cap of ``volume`` at angle theta (deg)."""
    t = np.radians(np.asarray(theta_deg, dtype=float))
    c, c_cb = np.cos(t), np.cos(np.radians(cassie_angle(f)))
    R = np.cbrt(3 * volume / (np.pi * (2 + c) * (1 - c) ** 2))
    return 2 * np.pi * R * R * (1 - c) - c_cb * np.pi * (R * np.sin(t)) ** 2


def pillars(pitch: float):
    return substrate_from_dict({"young_angle": 180, "patches": [
        {"shape": "pillars", "side": pitch / 2, "pitch": pitch, "young_angle": YOUNG}]})


def start_cap(pitch: float, angle: float, shift=(0.0, 0.0), columns: int | None = None, volume: float = VOLUME):
    """The start cap (16 rows, ``columns`` azimuths) at ``angle``, shifted by ``shift`` pitches."""
    drop = spherical_cap(ROWS, volume=volume, contact_angle=angle, contact_line="free")
    drop = with_columns(drop, columns or COLUMNS[pitch])
    pts = drop.points.copy()
    pts[..., 0] += shift[0] * pitch
    pts[..., 1] += shift[1] * pitch
    return drop.with_points(pts).with_physics(substrate=pillars(pitch))


def apparent_angles(state, volume: float, base_area: float, apex_height: float, center) -> dict:
    """The three apparent angles (degrees; see the module) of a relaxed state."""
    side = side_view_angles(state, center)
    return {"side": float(side.mean()), "side_spread": float(np.ptp(side)),
            "height": float(np.degrees(cap_from_height_and_volume(apex_height, volume).contact_angle)),
            "area": float(np.degrees(cap_from_base_and_volume(np.sqrt(base_area / np.pi), volume).contact_angle))}


def relax_state(pitch: float, angle: float, shift, columns: int | None = None, max_steps: int = 2000) -> dict:
    t0 = time.perf_counter()
    solver = make_relaxation(start_cap(pitch, angle, shift, columns), max_steps=max_steps).run()
    d = diagnose(solver.state)
    return {"pitch": pitch, "columns": columns or COLUMNS[pitch], "start": angle, "shift": list(shift),
            "converged": bool(solver.converged), "message": solver.message, "steps": solver.steps,
            "energy": d.energy, "volume_error": d.volume_rel_error,
            "line_min": d.contact_angle_deg["min"], "line_max": d.contact_angle_deg["max"],
            **apparent_angles(solver.state, VOLUME, d.area_sl, d.apex_height, d.base_center),
            "wall_s": time.perf_counter() - t0}


def volume_protocol(pitch: float = PROTOCOL_PITCH, start: float = PROTOCOL_START, volumes=PROTOCOL_VOLUMES) -> dict:
    """Inflate then deflate from the start cap: each state relaxed from the previous one."""
    pr = run_protocol(start_cap(pitch, start, volume=volumes[0]), list(volumes), max_steps=2000)
    rows = []
    for s in pr.states:
        V = s["volume"]
        rows.append({"volume": V, "converged": s["converged"], "energy": s["energy"],
                     "height": float(np.degrees(cap_from_height_and_volume(s["apex_height"], V).contact_angle)),
                     "area": float(np.degrees(cap_from_base_and_volume(np.sqrt(s["base_area"] / np.pi), V)
                                              .contact_angle))})
    return {"pitch": pitch, "start": start, "states": rows, "jumps": [j["volume"] for j in pr.jumps]}


def study(cache: str) -> tuple[list[dict], dict]:
    """The relaxed states of the plan (COLUMNS, the starts) and the protocol, from the cache where
    it has them (keyed by pitch, columns, start, shift; it may hold other runs too)."""
    data = json.load(open(cache)) if os.path.exists(cache) else {"states": {}, "protocol": None}
    plan = []
    for p, cols in COLUMNS.items():
        for angle, shift in SMALL_PITCH_STARTS.get(p, [(a, s) for a in START_ANGLES for s in SHIFTS]):
            key = f"{p}|{cols}|{angle}|{shift[0]}|{shift[1]}"
            plan.append(key)
            if key not in data["states"]:
                data["states"][key] = s = relax_state(p, angle, shift)
                print(f"  p = {p}: start {angle} shift {shift}: side {s['side']:.2f} deg, E {s['energy']:.5f}"
                      f"{'' if s['converged'] else ' NOT converged: ' + s['message']} ({s['wall_s']:.1f} s)",
                      flush=True)
                json.dump(data, open(cache, "w"))
    if data["protocol"] is None:
        data["protocol"] = volume_protocol()
        json.dump(data, open(cache, "w"))
    return [data["states"][k] for k in plan], data["protocol"]


def summary(states: list[dict]) -> list[dict]:
    """Per pitch: the lowest converged state, the spread of the side angle, the pinning energies."""
    from scipy.optimize import brentq
    theta_cb, E_cb = cassie_angle(), float(homogenised_energy(cassie_angle()))

    def window(delta: float) -> tuple[float, float]:
        """The angles where E_hom(theta) <= E_CB + delta (E_hom is convex around theta_CB)."""
        g = lambda t: float(homogenised_energy(t)) - E_cb - delta  # noqa: E731
        return brentq(g, 90.0, theta_cb), brentq(g, theta_cb, 179.9) if g(179.9) > 0 else 180.0

    rows = []
    for p in COLUMNS:
        ok = [s for s in states if s["pitch"] == p and s["converged"]]
        n = sum(s["pitch"] == p for s in states)
        best = min(ok, key=lambda s: s["energy"])
        pin = [s["energy"] - float(homogenised_energy(s["side"])) for s in ok]
        delta = -min(pin)                           # the largest pinning gain below E_hom
        rows.append({"pitch": p, "columns": COLUMNS[p], "x": p / R_CB, "best": best, "ok": len(ok), "n": n,
                     "lo": min(s["side"] for s in ok), "hi": max(s["side"] for s in ok),
                     "gap": E_cb - best["energy"], "delta": delta, "pin_max": max(pin),
                     # E_hom(theta_best) <= E_best + delta <= E_CB + delta bounds theta_best
                     "window": window(max(delta, 1e-12)),
                     "distinct": len({round(s["energy"], 4) for s in ok})})
    return rows



def print_tables(rows: list[dict], protocol: dict) -> None:
    theta_cb, E_cb = cassie_angle(), float(homogenised_energy(cassie_angle()))
    print(f"theta_CB = {theta_cb:.3f} deg, R_CB = {R_CB:.4f}, E_CB = {E_cb:.5f}")
    print("| pitch | pitch / R_CB | columns | converged | distinct states | side angle of the lowest (deg) |"
          " height / area angle of the lowest | spread of the side angle (deg) | E_CB - lowest E |"
          " largest pinning gain E_hom - E | window for the global minimum (deg) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        b = r["best"]
        print(f"| {r['pitch']} | {r['x']:.3f} | {r['columns']} | {r['ok']} / {r['n']} | {r['distinct']} |"
              f" {b['side']:.2f} | {b['height']:.2f} / {b['area']:.2f} | {r['lo']:.1f} - {r['hi']:.1f} |"
              f" {r['gap']:.5f} | {r['delta']:.5f} | {r['window'][0]:.1f} - {r['window'][1]:.1f} |")
    print(f"\nprotocol at pitch {protocol['pitch']} from {protocol['start']} deg (jumps at V = {protocol['jumps']}):")
    print("| V | apparent angle (cap of V and apex height, deg) | converged |\n|---|---|---|")
    for s in protocol["states"]:
        print(f"| {s['volume']:g} | {s['height']:.2f} | {'yes' if s['converged'] else 'no'} |")


def plot(rows: list[dict], states: list[dict], protocol: dict, out: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    theta_cb, E_cb = cassie_angle(), float(homogenised_energy(cassie_angle()))
    fig, ((ax, bx), (dx, cx)) = plt.subplots(2, 2, figsize=(10, 7.2))
    x = np.array([r["x"] for r in rows])
    for r in rows:
        ok = [s["side"] for s in states if s["pitch"] == r["pitch"] and s["converged"]]
        ax.plot(np.full(len(ok), r["x"]), ok, "_", color="0.45", ms=9)
    ax.fill_between(x, [r["window"][0] for r in rows], [r["window"][1] for r in rows], color="tab:orange", alpha=0.2,
                    label="where the global minimum can lie")
    ax.plot(x, [r["best"]["side"] for r in rows], "o-", color="tab:blue", label="lowest-energy state")
    ax.plot([], [], "_", color="0.45", ms=9, label="pinned states (all starts)")
    ax.axhline(theta_cb, color="k", ls="--", label=f"Cassie-Baxter {theta_cb:.2f} deg")
    ax.set_xlabel("pitch / R_CB")
    ax.set_ylabel("apparent angle, side view (deg)")
    ax.set_xlim(0, x.max() * 1.05)
    ax.set_ylim(118, 182)
    ax.legend(fontsize=7, loc="lower center", ncol=2)
    ax.set_title("square posts, f = 1/4, theta_Y = 110 deg, V = 1", fontsize=9)
    th = np.linspace(133, 175, 200)
    bx.plot(th, homogenised_energy(th) - E_cb, "k-", lw=1, label="homogenised cap E_hom - E_CB")
    for i, r in enumerate(rows):
        ok = [s for s in states if s["pitch"] == r["pitch"] and s["converged"]]
        bx.plot([s["side"] for s in ok], [s["energy"] - E_cb for s in ok], "o", ms=3.5, color=f"C{i}",
                label=f"pitch {r['pitch']}")
    bx.axvline(theta_cb, color="k", ls="--", lw=0.8)
    bx.set_xlabel("apparent angle, side view (deg)")
    bx.set_ylabel("E - E_CB")
    bx.set_ylim(-0.03, 0.03)
    bx.legend(fontsize=6.5, ncol=2, loc="lower left")
    bx.set_title("energies of the pinned states", fontsize=9)
    pitch = np.array([r["pitch"] for r in rows])
    for r in rows:
        ok = [s for s in states if s["pitch"] == r["pitch"] and s["converged"]]
        dx.plot(np.full(len(ok), r["pitch"]), [float(homogenised_energy(s["side"])) - s["energy"] for s in ok],
                "_", color="0.45", ms=9)
    dx.plot(pitch, [r["delta"] for r in rows], "o-", color="tab:red", label="largest pinning gain")
    dx.plot([], [], "_", color="0.45", ms=9, label="E_hom(apparent angle) - E, every state")
    dx.plot(pitch, 0.08 * pitch, "k--", lw=0.8, label="0.08 pitch")
    dx.set_xscale("log")
    dx.set_yscale("log")
    dx.set_xticks(pitch, [f"{p:g}" for p in pitch])
    dx.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    dx.set_xlabel("pitch")
    dx.set_ylabel("pinning gain below the homogenised energy")
    dx.legend(fontsize=7)
    dx.set_title("what converges: the energy against Cassie-Baxter's", fontsize=9)
    V = [s["volume"] for s in protocol["states"]]
    n_up = int(np.argmax(V)) + 1
    cx.plot(V[:n_up], [s["height"] for s in protocol["states"][:n_up]], "^-", ms=4, label="inflate")
    cx.plot(V[n_up - 1:], [s["height"] for s in protocol["states"][n_up - 1:]], "v-", ms=4, label="deflate")
    cx.axhline(theta_cb, color="k", ls="--", lw=0.8, label="Cassie-Baxter")
    cx.set_xlabel("volume")
    cx.set_ylabel("apparent angle (cap of V and apex height, deg)")
    cx.legend(fontsize=7)
    cx.set_title(f"volume protocol, pitch {protocol['pitch']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=80)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "pillar_states.json"))
    args = ap.parse_args(argv)
    states, protocol = study(args.cache)
    rows = summary(states)
    print_tables(rows, protocol)
    plot(rows, states, protocol, os.path.join(HERE, "substrate_pillars.png"))


if __name__ == "__main__":
    main()
