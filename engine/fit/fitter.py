"""The fit as a stepper: substrate, segmentation, noise, sphere, then penalised least squares with
foot-point correction, one stage or iteration per ``step()`` (a host shows progress and cancels).

``fit_droplet`` runs a :class:`Fitter` to the end. Everything happens in the substrate frame (the
plane z = 0, +z into the drop, origin under the drop's centroid, x along the drop's longest
horizontal axis, so that a rigid motion of the scan leaves the fit unchanged); the result holds
the frame to map back.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from ..droplet.diagnostics import contact_angles, contact_line_samples, diagnose
from ..droplet.model import Droplet, Physics, YOUNG_ANGLE_RANGE
from ..grids import polar_angles
from ..loft import Lofter
from .errors import FitCancelled, ScanError
from .footpoint import project
from .noise import local_noise
from .parameterisation import ContactLine, RadialShape, initial_parameters, reference_grid
from .penalised import S_RANGE, PenalisedSystem, constraint_maps, design_matrix, second_differences
from .plane import frame_from_plane, orient, parse_substrate, ransac_plane
from .reading import check_points
from .result import FitResult
from .segmentation import largest_cluster
from .sphere import fit_sphere

GRID_RANGE = (6, 64)
DEGREE_RANGE = (2, 5)
ITERATIONS = 6
MAX_FIT_POINTS = 20000  # points the iterations use at most (a random subset of bigger clouds)
HUBER = 2.0  # Huber threshold in noise sigmas
BAND = 4.0  # a drop point lies within BAND sigmas of the surface
TARGET = 1.0  # the discrepancy principle: residual rms = TARGET x noise sigma
FOOT = 2.0  # points whose foot point is lower than FOOT sigmas are left out (the ambiguous corner)
SENSITIVITY = (0.3, 3.0)
RADIAL_GAIN = 1.1  # the radial reference replaces the sphere when it fits the drop this much better
CLUSTERING = 0.0  # rows evenly spaced: clustered rows make the last spans short and their control rows noisy


def _check_options(grid, degree, smoothing, substrate):
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or not GRID_RANGE[0] <= grid <= GRID_RANGE[1]:
        raise ScanError(f"grid must be an integer from {GRID_RANGE[0]} to {GRID_RANGE[1]}, got {grid!r}")
    if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or not DEGREE_RANGE[0] <= degree <= DEGREE_RANGE[1]:
        raise ScanError(f"degree must be an integer from {DEGREE_RANGE[0]} to {DEGREE_RANGE[1]}, got {degree!r}")
    if degree > grid - 2:
        raise ScanError(f"degree must be at most grid - 2 = {grid - 2}, got {degree}")
    if not (isinstance(smoothing, str) and smoothing == "auto"):
        try:
            s = float(smoothing)
        except (TypeError, ValueError):
            s = -1.0
        if not np.isfinite(s) or s < 0 or s > S_RANGE[1]:
            raise ScanError(f"smoothing must be 'auto' or a number from 0 to {S_RANGE[1]:g}, got {smoothing!r}")
    if not (isinstance(substrate, str) and substrate == "auto"):
        parse_substrate(substrate)


def _near_drop(d, z, normals, sigma) -> np.ndarray:
    """Which points near the plane belong to the drop: those whose FOOT POINT on the surface lies
    more than FOOT sigmas above the plane (and, under an overhang, nearer the surface than the
    plane). Selecting on the foot point's height, not the point's own, keeps a drop point whichever
    way the noise moved it: a cut on the measured height (or |d| <= |z|) keeps the outward-moved
    ones only and pushes the line out (-0.5 degree at 45 degrees, sigma = 0.01). Substrate points
    beyond the line have their nearest point on the line (height 0) and never qualify, so the
    surface cannot grow a foot along the substrate to reach them."""
    foot = z - d * normals[:, 2]
    return (foot > FOOT * sigma) & ((normals[:, 2] >= 0) | (np.abs(d) <= np.abs(z)))


def _surrounds(plane_pts: np.ndarray, drop_pts: np.ndarray, sectors: int = 12) -> bool:
    """Whether points of the plane lie around the drop: beyond its footprint's 90th percentile radius
    in at least half of ``sectors`` azimuth sectors about its centre (substrate frame). A plane that
    only cuts or touches a cloud of a drop alone does not."""
    centre = drop_pts[:, :2].mean(axis=0)
    reach = np.quantile(np.linalg.norm(drop_pts[:, :2] - centre, axis=1), 0.9)
    rel = plane_pts[:, :2] - centre
    out = rel[np.linalg.norm(rel, axis=1) > reach]
    covered = np.unique(np.floor(np.mod(np.arctan2(out[:, 1], out[:, 0]), 2 * np.pi) / (2 * np.pi) * sectors))
    return covered.size >= sectors // 2


class Fitter:
    """Stepper of one fit. ``step()`` runs the next stage; ``done``, ``progress`` in [0, 1],
    ``stage`` (what runs next), ``result`` (a FitResult once done)."""

    def __init__(self, points, substrate="auto", grid: int = 20, degree: int = 3, smoothing="auto",
                 iterations: int = ITERATIONS, progress: Callable[[float, str], bool | None] | None = None):
        _check_options(grid, degree, smoothing, substrate)
        self.scan = check_points(points)
        self.options = dict(substrate=substrate, grid=int(grid), degree=int(degree), smoothing=smoothing)
        self.iterations = int(iterations)
        self.callback = progress
        self.result: FitResult | None = None
        self.done = False
        self.progress = 0.0
        self.stage = "substrate plane"
        self._t0 = time.perf_counter()
        self._gen = self._run()

    def step(self) -> None:
        if self.done:
            return
        try:
            self.progress, self.stage = next(self._gen)
        except StopIteration:
            self.done, self.progress, self.stage = True, 1.0, "done"
        if self.callback is not None and self.callback(self.progress, self.stage) is False:
            self.done = True
            raise FitCancelled(f"fit cancelled at {self.stage}")

    def run(self) -> FitResult:
        while not self.done:
            self.step()
        return self.result

    # ------------------------------------------------------------------ stages
    def _run(self):
        pts = self.scan
        N = pts.shape[0]
        # 1. the substrate plane, oriented into the drop
        size = float(np.linalg.norm(np.ptp(pts, axis=0)))
        auto = isinstance(self.options["substrate"], str) and self.options["substrate"] == "auto"
        if auto:
            normal, offset, sigma_s, _ = ransac_plane(pts)
        else:
            normal, offset = parse_substrate(self.options["substrate"])
            r = pts @ normal + offset
            near = np.abs(r) < 0.01 * size
            sigma_s = (1.4826 * float(np.median(np.abs(r[near] - np.median(r[near]))))
                       if near.sum() > 0.05 * N else local_noise(pts))
            sigma_s = max(sigma_s, 1e-9 * size)
        normal, offset = orient(normal, offset, pts, sigma_s)
        yield 0.1, "segmentation"
        # 2. segmentation: the seed cluster, then the frame centred under it
        z_scan = pts @ normal + offset
        foot = pts - z_scan[:, None] * normal
        provisional = frame_from_plane(normal, foot.mean(axis=0))
        no_plane = ScanError("no substrate plane found around the drop (the scan's largest plane does not "
                             "surround it); pass the plane as --substrate NX,NY,NZ,D (substrate=(normal, d))")
        try:
            seed = largest_cluster(provisional.to_substrate(pts), z_scan, sigma_s)
        except ScanError:
            if auto and np.count_nonzero(np.abs(z_scan) < 3 * sigma_s) < 0.5 * N:
                raise no_plane from None
            raise
        centre = foot[seed].mean(axis=0)
        height = float(z_scan[seed].max())
        if not auto and z_scan[seed].min() > 10 * sigma_s + 0.05 * height:
            raise ScanError(f"the drop does not reach the given plane: its lowest points are "
                            f"{z_scan[seed].min():.4g} above it; check --substrate (or pass auto)")
        if auto and not _surrounds(provisional.to_substrate(foot[np.abs(z_scan) < 3 * sigma_s]),
                                   provisional.to_substrate(foot[seed])):
            raise no_plane
        horiz = foot[seed] - centre
        _, _, vt = np.linalg.svd(horiz, full_matrices=False)
        axis = vt[0] * np.sign(np.sum(horiz @ vt[0] ** 3) or 1.0)  # sign fixed by the skew of the drop
        frame = frame_from_plane(normal, centre, axis)
        X = frame.to_substrate(pts)
        z = X[:, 2]
        yield 0.2, "noise"
        sigma = max(local_noise(X[seed]), 1e-9 * size)
        yield 0.3, "sphere"
        sphere = fit_sphere(X[seed])
        line = ContactLine.from_points(X[seed], sphere)
        d0 = sphere.distance(X)
        spread = 1.4826 * np.median(np.abs(d0[seed] - np.median(d0[seed])))
        band = max(BAND * sigma, 3.0 * spread)
        # every point near the sphere is a candidate; each iteration decides which the drop keeps
        candidates = seed | ((np.abs(d0) < band) & (z > -BAND * max(sigma, sigma_s)))
        # 3. the layout: data grid parameters of the droplet, its lofting, the sphere's net
        m = n = self.options["grid"]
        p = self.options["degree"]
        s_rows, phi = polar_angles(m, n, CLUSTERING)
        lofter = Lofter(s_rows, phi / (2 * np.pi), p, p, periodic_v=True)
        # the smoothing's reference shape: the sphere, unless the drop is clearly not one (its points
        # scatter about the sphere more than RADIAL_GAIN times about the smooth radial shape)
        radial = RadialShape.fit(X[seed], sphere, line)
        if spread > RADIAL_GAIN * radial.spread:
            ref = lofter.control_points(radial.grid(s_rows, phi / (2 * np.pi)))
        else:
            ref = lofter.control_points(reference_grid(sphere, line, s_rows, phi / (2 * np.pi)))
        maps, Dmat = constraint_maps(m, n), second_differences(m, n)
        every = np.flatnonzero(candidates)
        lo_v, hi_v = lofter.knots_v[p], lofter.knots_v[n + p]

        def start(points):
            u0, v0 = initial_parameters(points, sphere, line)
            return u0, lo_v + np.mod(v0 - lo_v, hi_v - lo_v)
        # a big cloud iterates on a random subset (its statistics are long converged); every point
        # is projected onto the final surface for the residuals and the inliers
        idx = every if every.size <= MAX_FIT_POINTS else np.sort(
            np.random.default_rng(0).choice(every, MAX_FIT_POINTS, replace=False))
        u, v = start(X[idx])
        weights = seed[idx].astype(float)  # the first solve: the seed only (see _near_drop)
        fixed = None if self.options["smoothing"] == "auto" else float(self.options["smoothing"])
        yield 0.35, "least squares"
        for it in range(self.iterations):
            system = PenalisedSystem(design_matrix(lofter, u, v), weights, X[idx], ref, (m, n), maps, Dmat)
            if fixed is None:
                s, P = system.discrepancy(TARGET * sigma, None if it == 0 else s)
            else:
                s, P = fixed, system.solve(fixed)
            surface = lofter.surface(P)
            u, v, d, normals = project(surface, X[idx], u, v)
            # robust weights and the drop's membership from the new surface
            mad = 1.4826 * np.median(np.abs(d[weights > 0])) if np.any(weights > 0) else sigma
            band = max(BAND * sigma, min(band, BAND * mad))
            keep = (np.abs(d) < band) & (seed[idx] | _near_drop(d, z[idx], normals, sigma))
            weights = np.where(keep, np.minimum(1.0, HUBER * sigma / np.maximum(np.abs(d), 1e-300)), 0.0)
            yield 0.35 + 0.55 * (it + 1) / self.iterations, f"least squares {it + 1}/{self.iterations}"
        # 4. outputs
        if idx.size < every.size:  # every point onto the final surface (the subset's from where it is)
            u_all, v_all = start(X[every])
            at = np.searchsorted(every, idx)
            u_all[at], v_all[at] = u, v
            idx = every
            u, v, d, normals = project(surface, X[idx], u_all, v_all, iterations=4, order=1)
            keep = (np.abs(d) < band) & (seed[idx] | _near_drop(d, z[idx], normals, sigma))
            weights = keep.astype(float)
        inlier_local = weights > 0
        self.result = self._result(pts, frame, normal, lofter, system, s, P, idx, inlier_local, d, u, v,
                                   sigma, sphere, z)
        yield 1.0, "done"

    def _result(self, pts, frame, normal, lofter, system, s, P, idx, inlier_local, d, u, v, sigma, sphere, z):
        m, n = lofter.shape
        p = lofter.degree_u

        def mean_angle(net) -> float:
            """Arc-length mean contact angle (degrees) of a net: the sensitivity's cheap number."""
            probe = Droplet(lofter.surface(net).evaluate_grid(*lofter.sites), "polar", p, Physics(volume=1.0),
                            lofter=lofter, control_points=net)
            su, sv = contact_line_samples(probe)
            ds = np.linalg.norm(probe.surface.derivatives(su, sv, 1)[:, 0, 1], axis=1)
            ang = np.degrees(contact_angles(probe.surface, "polar", sv))
            return float(np.sum(ang * ds) / np.sum(ds))

        def droplet_of(net) -> Droplet:
            surf = lofter.surface(net)
            grid = surf.evaluate_grid(*lofter.sites)
            drop = Droplet(grid, "polar", p, Physics(volume=1.0), lofter=lofter, clustering=CLUSTERING,
                           control_points=net)
            diag = diagnose(drop)
            if not np.isfinite(diag.volume) or diag.volume <= 0:
                raise ScanError("the fitted surface encloses no volume; pass --substrate or a scan of one drop")
            theta = float(np.clip(diag.contact_angle_deg["mean"], *YOUNG_ANGLE_RANGE))
            return drop.with_physics(volume=diag.volume, young_angle=theta), diag

        drop, diag = droplet_of(P)
        sens = []
        for factor in SENSITIVITY:
            sens.append(mean_angle(system.solve(max(s * factor, S_RANGE[0]))))
        inliers = np.zeros(pts.shape[0], dtype=bool)
        inliers[idx[inlier_local]] = True
        substrate_pts = (np.abs(z) < BAND * sigma) & ~inliers
        distances = np.full(pts.shape[0], np.nan)
        distances[idx] = d
        return FitResult(
            droplet=drop, diagnostics=diag, frame=frame, residuals=d[inlier_local], inliers=inliers,
            drop_mask=np.isin(np.arange(pts.shape[0]), idx), distances=distances, noise_sigma=sigma,
            n_outliers=int(pts.shape[0] - inliers.sum() - substrate_pts.sum()), smoothing=s,
            sensitivity=dict(zip(("x0.3", "x3"), sens)), sphere=sphere, grid=(m, n), degree=p,
            wall_s=time.perf_counter() - self._t0, n_points=pts.shape[0],
            params=(u[inlier_local], v[inlier_local]))


def fit_droplet(points, substrate="auto", grid: int = 20, degree: int = 3, smoothing="auto",
                progress: Callable[[float, str], bool | None] | None = None, **options) -> FitResult:
    """Fit a scan (N, 3) into a polar Droplet; see the package docstring for the options."""
    return Fitter(points, substrate, grid, degree, smoothing, progress=progress, **options).run()
