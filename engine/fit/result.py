"""What a fit gives: the Droplet, its numbers (the CLI's JSON keys), residuals and the frame."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..droplet.diagnostics import Diagnostics
from ..droplet.model import Droplet
from .equilibrium import laplace_regression, relax_and_compare
from .plane import Frame
from .sphere import Sphere


@dataclass
class FitResult:
    """A fitted scan. ``droplet`` lives in the substrate frame (``frame`` maps it to the scan's);
    lengths are in the scan's units, angles in degrees."""
    droplet: Droplet
    diagnostics: Diagnostics
    frame: Frame
    residuals: np.ndarray   # (n_inliers,) signed orthogonal distances (positive outside the drop)
    inliers: np.ndarray     # (N,) bool: the drop points the fit used
    drop_mask: np.ndarray   # (N,) bool: points considered for the drop (inliers and rejected ones)
    distances: np.ndarray   # (N,) signed distance to the surface of the points considered, NaN elsewhere
    noise_sigma: float
    n_outliers: int
    smoothing: float
    sensitivity: dict       # mean contact angle with the smoothing scaled: {"x0.3": deg, "x3": deg}
    sphere: Sphere
    grid: tuple
    degree: int
    wall_s: float
    n_points: int
    params: tuple           # (u, v) of the inliers on the fitted surface
    equilibrium: dict | None = field(default=None)

    @property
    def transform(self) -> Frame:
        return self.frame

    @property
    def contact_angle_error(self) -> float:
        """Degrees: the largest move of the mean angle when the smoothing is scaled by 0.3 and 3."""
        mean = self.diagnostics.contact_angle_deg["mean"]
        moves = [abs(a - mean) for a in self.sensitivity.values() if np.isfinite(a)]
        return float(max(moves)) if moves else float("nan")

    def laplace(self) -> dict:
        """{pressure, gravity_G, bond_number} from 2H = p - G z over the fitted surface."""
        return laplace_regression(self.droplet.surface, self.diagnostics.base_radius["mean"])

    def relax(self, **solver_options) -> dict:
        """Relax the fitted drop pinned at its measured line and compare (see engine.fit.equilibrium)."""
        self.equilibrium = relax_and_compare(self.droplet, self.laplace(),
                                             self.diagnostics.contact_angle_deg["mean"], **solver_options)
        return self.equilibrium

    def summary(self) -> dict:
        """The numbers as plain JSON-able values (the ``python -m engine fit --json`` contract)."""
        d = self.diagnostics
        r = self.residuals
        out = {
            "volume": d.volume, "base_area": d.area_sl, "apex_height": d.apex_height,
            "contact_angle_deg": dict(d.contact_angle_deg), "base_radius": dict(d.base_radius),
            "mean_curvature": dict(d.mean_curvature),
            "residual_rms": float(np.sqrt(np.mean(r * r))) if r.size else float("nan"),
            "residual_max": float(np.abs(r).max()) if r.size else float("nan"),
            "noise_sigma": self.noise_sigma, "n_points": int(self.n_points), "n_inliers": int(self.inliers.sum()),
            "n_outliers": self.n_outliers,
            "substrate": {"normal": self.frame.normal.tolist(), "point": self.frame.origin.tolist()},
            "smoothing": self.smoothing, "contact_angle_error_deg": self.contact_angle_error,
            "contact_angle_sensitivity_deg": dict(self.sensitivity),
            "area_lv": d.area_lv, "young_laplace_fit": self.laplace(),
            "sphere": {"radius": self.sphere.radius, "contact_angle_deg": float(np.degrees(self.sphere.contact_angle))},
            "grid": list(self.grid), "degree": self.degree, "wall_s": self.wall_s,
            "converged": True, "message": "fitted",
        }
        if self.equilibrium is not None:
            e = self.equilibrium
            out["equilibrium"] = {k: e[k] for k in ("distance_rms", "distance_max", "gravity_G", "converged",
                                                    "steps", "message")}
            out["converged"] = e["converged"]
            if not e["converged"]:
                out["message"] = f"fitted; relaxation: {e['message']}"
        return out
