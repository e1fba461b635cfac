"""Makes docs/images/stripes_stiffness.png: the benchmark's stripes case (width 0.6 at 40 deg in a
110-degree background, period 2; V = 1 from the 90-degree cap on 32 x 32) relaxed with the plain
metric and with the crossing stiffness (docs/substrates.md, "The stiffness of a line along an
edge"): the residual and the energy above the lower final energy against the steps, and the
contact line where it runs along an edge near a corner (its distance from the edge magnified).

    .venv/bin/python docs/images/make_stiffness_plot.py docs/images/stripes_stiffness.png
"""
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from engine.droplet import spherical_cap  # noqa: E402
from engine.droplet.protocol import make_relaxation  # noqa: E402
from engine.droplet.solvers import equilibrium  # noqa: E402
from engine.nurbs.basis import basis_matrices  # noqa: E402
from engine.substrate import substrate_from_dict  # noqa: E402

STRIPES = {"young_angle": 110, "patches": [{"shape": "stripes", "width": 0.6, "period": 2.0, "young_angle": 40}]}


def relax(stiffen: bool):
    drop = spherical_cap(32, volume=1.0, contact_angle=90.0, contact_line="free",
                         young_angle=90.0).with_physics(substrate=substrate_from_dict(STRIPES))
    saved, equilibrium._STIFFEN_CROSSINGS = equilibrium._STIFFEN_CROSSINGS, stiffen
    try:
        return make_relaxation(drop).run()
    finally:
        equilibrium._STIFFEN_CROSSINGS = saved


def contact_curve(solver, samples: int = 4000) -> np.ndarray:
    """The contact line (samples, 2) of the solver's final state."""
    lofter = solver.state.lofter
    v = np.linspace(lofter.knots_v[lofter.degree_v], lofter.knots_v[-lofter.degree_v - 1], samples)
    B = basis_matrices(lofter.degree_v, lofter.knots_v, v, 0, fold=lofter.shape[1])[0]
    return B @ solver.state.control_points[-1, :, :2]


runs = {"plain metric": relax(False), "with the crossing stiffness": relax(True)}
lowest = min(r.history[-1].energy for r in runs.values())
fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(13.5, 4.0))
for (label, r), colour in zip(runs.items(), ("tab:grey", "tab:blue")):
    steps = np.arange(1, len(r.history) + 1)
    ax1.semilogy(steps, [h.residual for h in r.history], color=colour, label=f"{label}: {r.steps} steps")
    ax2.semilogy(steps, [max(h.energy - lowest, 1e-13) for h in r.history], color=colour, label=label)
    C = contact_curve(r)
    corner = (C[:, 0] > 0) & (np.abs(C[:, 1] - 0.3) < 2e-3)
    ax3.plot(C[corner, 0], 1e4 * (C[corner, 1] - 0.3), color=colour, label=label)
ax1.axhline(1e-7, color="k", lw=0.6, ls=":")
ax1.set(xlabel="step", ylabel="residual", title="residual (tolerance 1e-7 dotted)")
ax2.set(xlabel="step", ylabel="E - E_lowest", title="energy above the lower final energy")
ax3.axhline(0.0, color="tab:orange", lw=0.8, label="the stripe's edge y = 0.3")
ax3.set(xlabel="x", ylabel="(y - 0.3) x 1e4", title="the line weaving across the edge at a corner")
for ax in (ax1, ax2, ax3):
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "stripes_stiffness.png", dpi=90)
