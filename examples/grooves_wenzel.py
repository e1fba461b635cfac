"""A drop on sinusoidal grooves against Wenzel's state as the wavelength shrinks.

    python examples/grooves_wenzel.py --out docs/images/grooves_wenzel.png [--cache rows.jsonl]

Grooves s = A cos(2 pi x / L) of fixed steepness (max slope 2 pi A / L = 1, 45 degrees; Wenzel's
roughness r = 1.216), Young angle 60 deg, V = 1 (a flat 60 deg cap of base radius 1), free line,
no gravity. Wenzel's state is the homogenised global minimum: the cap at cos(theta_W) = r cos(theta_Y)
of energy E_W = A_lv - r cos(theta_Y) A_base (mean plane z = 0, same volume). A relaxed drop is a
local minimum (its line pins across the grooves), so each wavelength is relaxed from six starts
(flat caps at theta_W - 10, theta_W, theta_Y + 10, centred in a trough and on a crest) and the
lowest-energy converged state stands for the global minimum; the spread over the starts is the
pinning band. For each state:

- energy - E_W;
- theta_cap: the angle of the spherical cap of the drop's volume above the mean plane over a disk of
  its plan base area (the area inside the contact line);
- aspect ratio: length along the grooves over width across them, from the contact line (plan view);
- apparent angles seen from the side, as a goniometer's circle fit reads them: a circle fitted
  (least squares, Kasa) to the world profile of the meridian along the grooves (theta_par: looking
  across them) and across them (theta_perp), above 20 % of the apex height, cut by the grooves'
  mean plane z = 0. On a flat substrate this returns the Young angle to 1e-4 degrees.

Prints the rows and a markdown table (docs/substrates.md) and draws the figure. Needs the engine
(run from the repository) and matplotlib.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

YOUNG, SLOPE, VOLUME = 60.0, 1.0, 1.0
# (wavelength, grid): the contact line needs ~3 control points per wavelength, the shortest a finer grid
CASES = ((1.0, 96), (0.7, 96), (0.5, 96), (0.35, 96), (0.25, 96), (0.18, 128))


def roughness(slope: float) -> float:
    """Wenzel's r of s = A cos(k x) with max slope A k: mean arc length per period (quadrature)."""
    t = np.linspace(0.0, 2 * np.pi, 4096, endpoint=False)     # periodic: the trapezoid is spectral
    return float(np.mean(np.sqrt(1 + (slope * np.sin(t)) ** 2)))


def wenzel_angle(young: float = YOUNG, slope: float = SLOPE) -> float:
    return float(np.degrees(np.arccos(np.clip(roughness(slope) * np.cos(np.radians(young)), -1, 1))))


def cap_energy(theta: float, volume: float = VOLUME, young: float = YOUNG, r: float = 1.0) -> float:
    """A_lv - r cos(theta_Y) A_base of the spherical cap of `volume` at angle `theta` (degrees) on a
    plane: the homogenised energy of a cap on a substrate of roughness r (lowest at theta_W)."""
    c = np.cos(np.radians(theta))
    R = (3 * volume / (np.pi * (2 - 3 * c + c ** 3))) ** (1 / 3)
    return float(2 * np.pi * R * R * (1 - c) - r * np.cos(np.radians(young)) * np.pi * (R * R * (1 - c * c)))


def wenzel_energy(young: float = YOUNG, slope: float = SLOPE, volume: float = VOLUME) -> float:
    """E_W: the Wenzel cap's energy, the homogenised global minimum at `volume` (mean plane z = 0)."""
    return cap_energy(wenzel_angle(young, slope), volume, young, roughness(slope))


def cap_angle(volume: float, area: float) -> float:
    """Angle (degrees) of the spherical cap of `volume` over a disk of `area`: h (3 a^2 + h^2) pi / 6 = V."""
    a = np.sqrt(area / np.pi)
    # the cubic h^3 + 3 a^2 h - 6 V / pi = 0 has one real root (Cardano)
    q = 3 * volume / np.pi
    d = np.sqrt(q * q + a ** 6)
    h = np.cbrt(q + d) + np.cbrt(q - d)
    return float(np.degrees(2 * np.arctan2(h, a)))


def relax_on_grooves(wavelength: float, grid: int = 48, young: float = YOUNG, slope: float = SLOPE,
                     volume: float = VOLUME, max_steps: int = 800, start_angle: float | None = None,
                     center_x: float | None = None):
    """The relaxed solver and the substrate of a drop started as the flat cap at `start_angle`
    (default the Young angle) centred at (center_x, 0) (default the trough at x = L / 2)."""
    from engine.droplet import make_solver
    from engine.droplet.placement import cap_on_substrate
    from engine.substrate import substrate_from_dict
    topo = {"kind": "sinusoid", "amplitude": slope * wavelength / (2 * np.pi), "wavelength": wavelength}
    sub = substrate_from_dict({"young_angle": young, "topography": topo})
    start = cap_on_substrate(sub, grid, 3, volume, young if start_angle is None else start_angle,
                             (wavelength / 2 if center_x is None else center_x, 0.0))
    solver = make_solver(start, max_steps=max_steps)
    solver.run()
    return solver, sub


def base_measures(droplet, topography, points: int = 4000) -> dict:
    """The plan-view base area (inside the contact line) and the volume above the grooves' mean plane
    z = 0, V + integral over the base of s dx dy. For one-way grooves s = A cos(k x) the integral is
    the line integral of S(x) dy around the contact line (Green), S = A sin(k x) / k; the line is
    sampled at `points` points (midpoint rule on a smooth closed curve)."""
    surf = droplet.surface
    v = np.linspace(*surf.domain_v, points + 1)[:-1]
    line = surf.evaluate(np.full_like(v, surf.domain_u[1]), v)
    x, y = line[:, 0], line[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    area = float(0.5 * np.sum(x * y1 - x1 * y))
    k = 2 * np.pi / topography.wavelength
    S = topography.amplitude * np.sin(k * 0.5 * (x + x1)) / k
    return {"base_area": area, "mean_volume": float(droplet.physics.volume + np.sum(S * (y1 - y)))}


def apparent_angles(droplet, topography, center_x: float) -> dict:
    """theta_par, theta_perp (circle fits, see the module), aspect (along / across), apex height."""
    from engine.droplet.frame import to_world
    from engine.droplet.goniometer import circle_fit_angle
    surf = droplet.surface
    (u0, u1), (v0, v1) = surf.domain_u, surf.domain_v
    v = np.linspace(v0, v1, 721)[:-1]
    line = surf.evaluate(np.full_like(v, u1), v)
    out = {"aspect": float(np.ptp(line[:, 1]) / np.ptp(line[:, 0]))}
    u = np.linspace(u0, u1, 801)
    # the polar grid's azimuth 0 points along +x (across the grooves), a quarter period along +y
    meridians = (("theta_par", v0 + 0.25 * (v1 - v0), 1, 0.0), ("theta_perp", v0, 0, center_x))
    for name, vq, axis, origin in meridians:
        P = to_world(surf.evaluate(u, np.full_like(u, vq)), topography)
        r, z = np.abs(P[:, axis] - origin), P[:, 2]
        keep = (z > 0.2 * z.max()) & (u > u[np.argmax(z)])
        out[name] = circle_fit_angle(r[keep], z[keep])
    out["apex_height"] = float(to_world(surf.evaluate(u, np.full_like(u, v0)), topography)[:, 2].max())
    return out


def start_set(young: float = YOUNG, slope: float = SLOPE) -> list[tuple[float, str]]:
    """The starts of the multi-start study: flat caps at theta_W - 10, theta_W and theta_Y + 10 degrees,
    centred in a trough and on a crest."""
    tw = wenzel_angle(young, slope)
    return [(angle, where) for angle in (tw - 10.0, tw, young + 10.0) for where in ("trough", "crest")]


def relax_start(wavelength: float, angle: float, where: str, grid: int) -> dict:
    """One relaxation of the multi-start study and its measures (see the module)."""
    center = 0.5 * wavelength if where == "trough" else 0.0
    solver, sub = relax_on_grooves(wavelength, grid, start_angle=angle, center_x=center, max_steps=1500)
    m = apparent_angles(solver.state, sub.topography, center)
    b = base_measures(solver.state, sub.topography)
    d = solver.diagnostics
    return {"wavelength": wavelength, "start_angle": angle, "start": where, "grid": grid,
            "converged": bool(solver.converged), "message": solver.message, "steps": solver.steps,
            "energy": d.energy, "energy_gap": d.energy - wenzel_energy(), **m, **b,
            "theta_cap": cap_angle(b["mean_volume"], b["base_area"]),
            "local_min": d.contact_angle_deg["min"], "local_max": d.contact_angle_deg["max"]}


def study(cases=CASES, cache: Path | None = None) -> list[dict]:
    """Every start at every (wavelength, grid) case; rows already in `cache` (JSON lines) are read,
    not redone."""
    import json
    done = {}
    if cache is not None and cache.exists():
        for line in cache.read_text().splitlines():
            row = json.loads(line)
            done[(row["wavelength"], row["start_angle"], row["start"], row["grid"])] = row
    rows = []
    for L, grid in cases:
        for angle, where in start_set():
            key = (L, angle, where, grid)
            if key not in done:
                done[key] = relax_start(L, angle, where, grid)
                if cache is not None:
                    with cache.open("a") as f:
                        f.write(json.dumps(done[key]) + "\n")
            r = done[key]
            rows.append(r)
            print(f"L = {L:5.3f} ({grid} x {grid}) start {angle:5.2f} {where:6}: "
                  f"E - E_W {r['energy_gap']:+.5f}"
                  f"  theta_cap {r['theta_cap']:6.2f}  theta_par {r['theta_par']:6.2f}  theta_perp "
                  f"{r['theta_perp']:6.2f}  aspect {r['aspect']:.3f}  steps {r['steps']}"
                  f"{'' if r['converged'] else '  NOT converged'}", flush=True)
    return rows


def summary(rows: list[dict]) -> list[dict]:
    """Per wavelength: the lowest-energy converged state and the spread over the converged starts."""
    out = []
    for L in sorted({r["wavelength"] for r in rows}, reverse=True):
        mine = [r for r in rows if r["wavelength"] == L]
        conv = [r for r in mine if r["converged"]]
        case = {"wavelength": L, "grid": mine[0]["grid"], "converged": len(conv), "starts": len(mine)}
        if conv:
            angles = [r["theta_cap"] for r in conv]
            case["lowest"] = min(conv, key=lambda r: r["energy"])
            case["theta_cap_range"] = (min(angles), max(angles))
        out.append(case)
    return out


def markdown_table(summ: list[dict]) -> str:
    lines = ["| L | grid | E_min - E_W | (E_min - E_W) / L | theta_cap of the lowest (deg) "
             "| theta_cap over starts (deg) | theta_par / theta_perp of the lowest (deg) | aspect "
             "| converged |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summ:
        if "lowest" not in s:
            lines.append(f"| {s['wavelength']:g} | {s['grid']} | - | - | - | - | - | - | 0 / {s['starts']} |")
            continue
        low, (a0, a1) = s["lowest"], s["theta_cap_range"]
        gap = low["energy_gap"]
        lines.append(f"| {s['wavelength']:g} | {s['grid']} | {gap:+.4f} | {gap / s['wavelength']:+.3f} "
                     f"| {low['theta_cap']:.2f} | {a0:.2f} - {a1:.2f} | {low['theta_par']:.1f} / "
                     f"{low['theta_perp']:.1f} | {low['aspect']:.2f} | {s['converged']} / {s['starts']} |")
    return "\n".join(lines)


def plot(rows: list[dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summ = [s for s in summary(rows) if "lowest" in s]
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(11.5, 3.5), dpi=90)
    for r in rows:
        style = dict(color="0.55", ms=4, mfc="0.55" if r["converged"] else "none")
        ax.plot(r["wavelength"], r["energy_gap"], "o", **style)
        bx.plot(r["wavelength"], r["theta_cap"], "o", **style)
        cx.plot(r["wavelength"], r["aspect"], "o", **style)
    L = np.array([s["wavelength"] for s in summ])
    gap = np.array([s["lowest"]["energy_gap"] for s in summ])
    slope = float(L @ gap / (L @ L))
    t = np.linspace(0, L.max() * 1.05, 2)
    ax.plot(L, gap, "o", color="C0", label="lowest state")
    ax.plot(t, slope * t, "--", color="C0", lw=0.8, label=f"{slope:+.3f} L")
    ax.axhline(0.0, color="C3", ls="--", label=r"Wenzel cap $E_W$")
    ax.axhline(cap_energy(YOUNG, r=roughness(SLOPE)) - wenzel_energy(), color="k", ls=":",
               label=r"$\theta_Y$ cap, homogenised")
    ax.set_ylabel(r"energy $-\ E_W$")
    low = [s["lowest"] for s in summ]
    bx.plot(L, [r["theta_cap"] for r in low], "o", color="C0", label=r"$\theta_{cap}$ of the lowest")
    bx.plot(L, [r["theta_par"] for r in low], "^", color="C2", label=r"$\theta_\parallel$ of the lowest")
    bx.axhline(YOUNG, ls=":", color="k", label=r"$\theta_Y$")
    bx.axhline(wenzel_angle(), ls="--", color="C3", label=r"Wenzel $\theta_W$")
    bx.set_ylabel("apparent angle (deg)")
    cx.plot(L, [s["lowest"]["aspect"] for s in summ], "o", color="C0")
    cx.axhline(1.0, ls=":", color="k")
    cx.set_yscale("log")
    cx.set_yticks([0.8, 1.0, 1.5, 2.0, 3.0], ["0.8", "1", "1.5", "2", "3"])
    cx.minorticks_off()
    cx.set_ylabel("length along / width across")
    for a in (ax, bx, cx):
        a.set_xlabel("groove wavelength L (flat base radius 1)")
        a.set_xlim(0, L.max() * 1.08)
        a.invert_xaxis()
    ax.legend(fontsize=7)
    bx.legend(fontsize=7)
    fig.suptitle(f"{YOUNG:g} deg drop on grooves of max slope 45 deg (r = {roughness(SLOPE):.3f}), "
                 "six starts per wavelength (grey; open: not converged), blue: the lowest energy; grids "
                 + ", ".join(f"{s['grid']}" for s in summ), fontsize=9)
    fig.tight_layout()
    fig.savefig(out)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("grooves_wenzel.png"))
    ap.add_argument("--cases", default=",".join(f"{L:g}:{g}" for L, g in CASES),
                    help="wavelength:grid pairs, comma separated (default %(default)s)")
    ap.add_argument("--cache", type=Path, default=None,
                    help="JSON lines of finished relaxations (read, appended)")
    args = ap.parse_args(argv)
    print(f"Wenzel: r = {roughness(SLOPE):.5f}, theta_W = {wenzel_angle():.2f} deg (theta_Y = {YOUNG:g}), "
          f"E_W = {wenzel_energy():.5f}")
    try:
        cases = [(float(c.split(":")[0]), int(c.split(":")[1])) for c in args.cases.split(",")]
    except (ValueError, IndexError):
        ap.error(f"--cases must be wavelength:grid pairs like 0.5:96,0.35:96, got {args.cases!r}")
    rows = study(cases, cache=args.cache)
    print(markdown_table(summary(rows)))
    plot(rows, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
