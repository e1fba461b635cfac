"""A drop on sinusoidal grooves: elongation along them and the apparent angles against Wenzel's.

    python examples/grooves_wenzel.py --out docs/images/grooves_wenzel.png

Grooves s = A cos(2 pi x / L) of fixed steepness (max slope 2 pi A / L = 1, 45 degrees; Wenzel's
roughness r = 1.216), Young angle 60 deg, V = 1 (a flat 60 deg cap of base radius 1), free line,
no gravity, the drop started as the flat 60 deg cap centred in a trough. For each wavelength L the
relaxed drop's

- aspect ratio: length along the grooves over width across them, from the contact line (plan view);
- apparent angles seen from the side, as a goniometer's circle fit reads them: a circle fitted
  (least squares, Kasa) to the world profile of the meridian along the grooves (theta_par: looking
  across them) and across them (theta_perp), above 20 % of the apex height, cut by the grooves'
  mean plane z = 0. On a flat substrate this returns the Young angle to 1e-4 degrees.

Wenzel's cos(theta_W) = r cos(theta_Y) is the global minimum's angle as L / drop size -> 0; the
relaxed drop is a local minimum: pinned across the grooves (theta_perp stays above theta_Y), free
along them (theta_par moves towards theta_W). Needs the engine (run from the repository) and
matplotlib.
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
WAVELENGTHS = (1.0, 0.7, 0.5, 0.35, 0.25)


def roughness(slope: float) -> float:
    """Wenzel's r of s = A cos(k x) with max slope A k: mean arc length per period (quadrature)."""
    t = np.linspace(0.0, 2 * np.pi, 4096, endpoint=False)     # periodic: the trapezoid is spectral
    return float(np.mean(np.sqrt(1 + (slope * np.sin(t)) ** 2)))


def wenzel_angle(young: float = YOUNG, slope: float = SLOPE) -> float:
    return float(np.degrees(np.arccos(np.clip(roughness(slope) * np.cos(np.radians(young)), -1, 1))))


def relax_on_grooves(wavelength: float, grid: int = 48, young: float = YOUNG, slope: float = SLOPE,
                     volume: float = VOLUME, max_steps: int = 800):
    """The relaxed solver and the substrate of a drop started in the trough at x = L / 2."""
    from engine.droplet import make_solver
    from engine.droplet.placement import cap_on_substrate
    from engine.substrate import substrate_from_dict
    topo = {"kind": "sinusoid", "amplitude": slope * wavelength / (2 * np.pi), "wavelength": wavelength}
    sub = substrate_from_dict({"young_angle": young, "topography": topo})
    start = cap_on_substrate(sub, grid, 3, volume, young, (wavelength / 2, 0.0))
    solver = make_solver(start, max_steps=max_steps)
    solver.run()
    return solver, sub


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


def study(wavelengths=WAVELENGTHS, grid: int = 48) -> list[dict]:
    rows = []
    for L in wavelengths:
        solver, sub = relax_on_grooves(L, grid)
        m = apparent_angles(solver.state, sub.topography, L / 2)
        ca = solver.diagnostics.contact_angle_deg
        rows.append({"wavelength": L, **m, "converged": solver.converged, "steps": solver.steps,
                     "local_min": ca["min"], "local_max": ca["max"]})
        print(f"L = {L:5.3f}: aspect {m['aspect']:.3f}  theta_par {m['theta_par']:6.2f}  theta_perp "
              f"{m['theta_perp']:6.2f}  local angle {ca['min']:.1f}..{ca['max']:.1f}  steps {solver.steps}"
              f"{'' if solver.converged else '  NOT converged: ' + solver.message}", flush=True)
    return rows


def plot(rows: list[dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    L = np.array([r["wavelength"] for r in rows])
    conv = np.array([r["converged"] for r in rows])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.4, 3.4), dpi=90)
    for key, label, mark in (("theta_par", r"$\theta_\parallel$ (along the grooves)", "o"),
                             ("theta_perp", r"$\theta_\perp$ (across)", "s")):
        y = np.array([r[key] for r in rows])
        ax.plot(L, y, "-", color="0.6", lw=0.8)
        ax.plot(L[conv], y[conv], mark, label=label)
        ax.plot(L[~conv], y[~conv], mark, mfc="none", color="k")
    ax.axhline(YOUNG, ls=":", color="k", label=r"$\theta_Y$")
    ax.axhline(wenzel_angle(), ls="--", color="C3", label=r"Wenzel $\theta_W$")
    ax.set_xlabel("groove wavelength L (flat base radius 1)")
    ax.set_ylabel("apparent angle (deg)")
    ax.invert_xaxis()
    ax.legend(fontsize=7)
    aspect = np.array([r["aspect"] for r in rows])
    bx.plot(L, aspect, "-", color="0.6", lw=0.8)
    bx.plot(L[conv], aspect[conv], "o")
    bx.plot(L[~conv], aspect[~conv], "o", mfc="none", color="k")
    bx.axhline(1.0, ls=":", color="k")
    bx.set_xlabel("groove wavelength L")
    bx.set_ylabel("length along / width across")
    bx.invert_xaxis()
    fig.suptitle(f"60 deg drop on grooves of max slope 45 deg (r = {roughness(SLOPE):.3f}); "
                 "open: not converged", fontsize=9)
    fig.tight_layout()
    fig.savefig(out)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("grooves_wenzel.png"))
    ap.add_argument("--grid", type=int, default=48)
    args = ap.parse_args(argv)
    print(f"Wenzel: r = {roughness(SLOPE):.5f}, theta_W = {wenzel_angle():.2f} deg (theta_Y = {YOUNG:g})")
    plot(study(grid=args.grid), args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
