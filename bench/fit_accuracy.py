"""The reconstruction's accuracy table: synthetic scans with exact answers (docs/reconstruction.md).

Spherical caps of 30 to 150 degrees (3 000 drop points plus substrate points around, noise
sigma = 0.002 and sigma = 0.01 with 2 % outliers, in base radii), the ellipsoidal cap and two
Young-Laplace gravity drops of tests/fit_shapes.py. Errors against the closed forms; the same
scans as tests/test_fit_caps.py and tests/test_fit_shapes.py use (same seeds).
"""
from __future__ import annotations

import os
import sys
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
from fit_shapes import ellipsoid_cap_scan, gravity_drop_scan  # noqa: E402

from engine.droplet.cap import cap_from_base_and_angle  # noqa: E402
from engine.fit import fit_droplet  # noqa: E402
from engine.fit.synthetic import spherical_cap_scan  # noqa: E402


def row(name, pts, theta_mean, theta_min, theta_max, volume, area, height, sigma):
    t0 = time.perf_counter()
    s = fit_droplet(pts).summary()
    wall = time.perf_counter() - t0
    ca = s["contact_angle_deg"]
    return (f"| {name} | {ca['mean'] - theta_mean:+.2f} | {ca['min'] - theta_min:+.2f} / {ca['max'] - theta_max:+.2f} "
            f"| {s['contact_angle_error_deg']:.2f} | {100 * (s['volume'] / volume - 1):+.3f} | "
            f"{100 * (s['base_area'] / area - 1):+.3f} | {100 * (s['apex_height'] / height - 1):+.3f} | "
            f"{s['residual_rms'] / sigma:.3f} | {s['noise_sigma'] / sigma:.3f} | {s['smoothing']:.3g} | "
            f"{s['n_outliers']} | {wall:.1f} |")


def main(argv=None) -> int:
    print("| scan | mean angle error (deg) | min / max error (deg) | error bar (deg) | volume error % | "
          "base area error % | apex height error % | residual rms / sigma | noise estimate / sigma | "
          "smoothing | outliers found | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for sigma, outliers in ((0.002, 0.0), (0.01, 0.02)):
        for theta in (30, 60, 90, 120, 150):
            seed = theta if outliers == 0 else 7
            cap = cap_from_base_and_angle(1.0, np.radians(theta))
            pts = spherical_cap_scan(theta, 3000, sigma, outliers=outliers, seed=seed)
            name = f"cap {theta}, sigma {sigma}" + (", 2 % outliers" if outliers else "")
            print(row(name, pts, theta, theta, theta, cap.volume, np.pi, cap.height, sigma))
    pts, ex = ellipsoid_cap_scan(1.3, 0.9, 1.0, 0.4, n_drop=3000, seed=1)
    t = np.linspace(0, 2 * np.pi, 200001)[:-1]
    k = np.sqrt(1 - 0.16)
    x, y = 1.3 * k * np.cos(t), 0.9 * k * np.sin(t)
    th = np.degrees(np.arctan2(np.hypot(x / 1.69, y / 0.81), 0.4))
    ds = np.hypot(1.3 * k * np.sin(t), 0.9 * k * np.cos(t))
    print(row("ellipsoidal cap 1.3 x 0.9 x 1, z0 0.4", pts, np.sum(th * ds) / ds.sum(), ex["theta_min"],
              ex["theta_max"], ex["volume"], ex["base_area"], ex["apex_height"], 0.002))
    for theta in (60, 120):
        pts, ex = gravity_drop_scan(4.0, 0.8, theta, n_drop=3000, seed=2)
        print(row(f"Young-Laplace G = 4, b = 0.8, {theta} deg", pts, theta, theta, theta, ex["volume"],
                  ex["base_area"], ex["apex_height"], 0.002))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
