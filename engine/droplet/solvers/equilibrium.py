"""The default solver: minimise E at exactly constant volume by preconditioned quasi-Newton steps.

Unknowns: one scalar per control point along a frozen direction (``dofs.NormalDofs``). Each step

1. takes the exact gradients g = dE/dw and a = dV/dw;
2. builds the L-BFGS direction with the Sobolev metric K as its initial Hessian
   (``preconditioner.sobolev_metric``, factorised once and reused; on a sharp pattern plus the
   wetting term's stiffness where the contact line runs along an edge, ``_StiffenedMetric``, until
   the plain metric decides convergence), projected so that it is tangent to the volume
   constraint: p = -H (g - lambda a), lambda = a.Hg / a.Ha (the pressure);
3. moves along p and restores the volume exactly along a fixed transversal direction: V is a
   cubic polynomial of the control points, so the restoring offset is the root of a cubic whose
   part from that direction alone is computed once per re-base;
4. accepts the step only if the energy decreased (Armijo on the constrained path), halving it
   otherwise: the energy never increases and the volume is the target to rounding at every step.

The metric makes steps independent of the grid spacing (no dt ~ h^2 limit). After large motions
the directions are re-based at the current shape; when points have drifted from their target
spacing they are resampled on the current surface (``resample``), the report's open problem.
"""
from __future__ import annotations

import numpy as np

from ...nurbs.validation import check_integer
from ..dofs import NormalDofs, flatten_apex_ring
from ..energy import EnergyModel, Evaluation
from ..lofting_bases import lofting_bases
from ..model import Droplet
from ..frame import world_metric_view
from ..preconditioner import Metric, MetricAssembler
from ..resample import grid_quality, resample
from ..resample_shift import PointShift
from .base import Stepper
from .lbfgs import MetricLBFGS

_ARMIJO = 1e-4
_MAX_HALVINGS = 30
_STEP_FRACTION = 0.6     # a step moves no control point by more than this fraction of the spacing
_REBASE_FRACTION = 1.0   # re-base once some point moved this fraction of the spacing since the last
_RESAMPLE_QUALITY = 0.25  # resample once a point is this fraction of a spacing off its target
_FINAL_QUALITY = 0.03    # at convergence points must be this close to their targets, else resample
_FINAL_RESAMPLES = 4
_ROUNDING = 4e-15         # relative energy change the line search can still resolve (~20 eps)
_BELOW_FRACTION = 0.01   # the surface may dip this fraction of the spacing below z = 0 (spline wiggle)
_DIP_RATE = 0.1          # a dip already beyond that may deepen by this fraction of the largest motion
_YOUNG_MISMATCH_DEG = 10.0  # a free line converged this far off the Young angle is no equilibrium
_COLLAPSED_LINE = 1e-3   # a free line whose radius is this fraction of the drop's height has detached
_RESAMPLE_TRIAL = 10     # iterations a resampled grid gets to beat the energy of the old one
_CARRY_RESIDUAL = 1e-2   # above this residual a resampling on a patterned substrate carries the quasi-Newton
                         # memory to its new points (a travelling line: 23 restarts in 100 steps on stripes);
                         # closer to convergence it restarts (a drop free to slide inside a patch, carried on,
                         # ran onto the edge). A uniform substrate always restarts: a bumpy start's free cap
                         # then converged on a grid further off target (quality 0.011 instead of 0.003) with
                         # the contact line's curvature 6x less accurate than the middle's
_STIFFEN_CROSSINGS = True  # the metric takes the wetting term's stiffness where the line runs along a sharp
                           # edge (``_StiffenedMetric``) until converged; False: the plain metric throughout
_METRIC_AGE = 3          # resamples a factorised metric may serve before it is rebuilt
_QUALITY_MOTION = 0.01    # the grid quality is measured again once a control point moved this many spacings
_AREA_GRADIENT_POINTS = 1024  # control points from which the area rule's volume gradient is used ...
_AREA_GRADIENT_MARGIN = 10.0  # ... while the residual is this many times the floor its error sets ...
_AREA_GRADIENT_STALL = 5      # ... and has halved within this many steps
_AREA_GRADIENT_CHECK = 1e-3   # the floor is measured (once per grid) when the residual first falls below this


class EquilibriumSolver(Stepper):
    """Constrained quasi-Newton relaxation to the capillary equilibrium (the default method).

    ``tol`` bounds the constrained gradient in the metric norm relative to the energy,
    sqrt(g_L . H g_L / E): the predicted relative energy decrease of a Newton step is tol^2 / 2.
    ``points_per_span``: Gauss-Legendre points per knot span of the area and gravity terms (default:
    the degree); the volume always gets its exact rule. On grids of ``_AREA_GRADIENT_POINTS`` control
    points and more, the volume's gradient (not the volume, which the constraint holds exactly)
    comes from the area rule while the residual is well above the floor its error sets (3e-9 of
    the gradient on a smooth 64 x 64 cap, up to 1e-3 next to a rough start's contact line; measured
    once per grid when the residual first falls below ``_AREA_GRADIENT_CHECK``): it saves the volume
    rule's adjoint pass, 0.9 ms of a 64 x 64 step. Below that floor, or should the residual stop
    falling, the exact gradient takes over; convergence is always decided with it.
    ``pinned_points``: see :meth:`_pin_points`. ``caches_from``: an earlier solver on the same
    lofting (a wrapping stepper's previous active set) whose energy model and metric assembler are
    reused: they depend on the lofting only, and building them costs about two steps.
    """

    method = "default"

    def __init__(self, droplet: Droplet, max_steps: int = 500, tol: float = 1e-7, memory: int = 10,
                 points_per_span: int | None = None, pinned_points: np.ndarray | None = None,
                 caches_from: "EquilibriumSolver | None" = None):
        if droplet.layout == "square" and not droplet.physics.pinned:
            raise ValueError("contact_line: a free contact line needs the polar grid (shape 'cap'); the square "
                             "grid's four corners would stay on the line as singular points")
        super().__init__(droplet, max_steps, tol)
        self.memory = check_integer(memory, "memory", 1, 100)  # L-BFGS pairs kept
        self.points_per_span = points_per_span
        self.rebases = 0
        self.resamples = 0
        self.rejected_resamples = 0
        self.stalled = False
        self._resample_quality = _RESAMPLE_QUALITY
        self._final_resamples = 0
        self._metric_age = 0
        self.metric: Metric | None = None
        self._plain: Metric | None = None  # the factorised metric without the crossing terms
        self._stiffen = _STIFFEN_CROSSINGS
        self._stiffened = False  # whether self.metric holds crossing terms (``_crossing_stiffness``)
        self._assembler: MetricAssembler | None = None
        self.model: EnergyModel | None = None
        if (caches_from is not None and caches_from.state.lofter is droplet.lofter
                and caches_from.points_per_span == points_per_span):
            # a wrapping stepper's next solve on the same lofting: its energy model and metric assembler
            # (quadrature grids, basis products, the wetting integral's spans) serve as they are
            self.model, self._assembler = caches_from.model, caches_from._assembler
        self._evaluated: np.ndarray | None = None
        self._area_gradient = droplet.shape[0] * droplet.shape[1] >= _AREA_GRADIENT_POINTS
        self._recent: list[float] = []  # residuals of the latest steps taken with the area rule's gradient
        self._floor: float | None = None  # the residual the area rule's gradient error alone would leave
        self._pair: tuple | None = None  # (s, g_old, a_old, lam) of an accepted step whose gradient is deferred
        self._line = droplet.points[droplet.contact_mask] if droplet.physics.pinned else None
        self._free = None  # per unknown 1 (moves) or 0 (a pinned contact-line control point), or None
        if pinned_points is not None:
            self._pin_points(droplet, pinned_points)
        self._adopt(droplet)
        self._restore_volume()
        self._start_dips = self.eval.lowest_z < -_BELOW_FRACTION * self.spacing  # below the substrate already
        self.start = self._record(float("nan"))

    def _pin_points(self, droplet: Droplet, pinned_points) -> None:
        """Hold the contact-line control points ``pinned_points`` (bool, one per azimuth column of a
        polar grid's free line) where they are: their unknowns are masked out of the gradients and
        the metric (``_MaskedMetric``), so the iteration runs in the subspace of the others. The
        grid is then not resampled (that would move the pinned points along the line)."""
        from ..dofs import unknown_numbers
        m, n = droplet.shape
        pinned = np.asarray(pinned_points, dtype=bool)
        if droplet.layout != "polar" or droplet.physics.pinned or pinned.shape != (n,):
            raise ValueError(f"pinned_points: one flag per azimuth ({n}) of a polar grid with a free line")
        numbers = unknown_numbers(m, n, True, False)
        free = np.ones(int(numbers.max()) + 1)
        free[numbers[-1, pinned, 0]] = 0.0
        self._free = free
        self._resample_quality = np.inf
        self._final_resamples = _FINAL_RESAMPLES

    # -------------------------------------------------------------- state
    def _adopt(self, droplet: Droplet, shift: PointShift | None = None) -> None:
        """Start from a droplet (at creation and after a resample); its lofting may be new.

        On a polar grid the first ring of control points is first put into one plane through the
        apex (``dofs.flatten_apex_ring``): the unknowns keep it there, so the apex is no cone tip.
        """
        if getattr(self, "model", None) is None or droplet.lofter is not self.state.lofter:
            self.model = EnergyModel(droplet, self.points_per_span)
        self.state = droplet
        self._floor, self._recent = None, []  # a new grid: the area rule's error is measured again
        P = droplet.control_points
        if droplet.layout == "polar":
            P = flatten_apex_ring(P)
            self._set_points(P)
        self.P = np.ascontiguousarray(P)
        self._rebase(metric=self.metric is None or self._metric_age >= _METRIC_AGE, shift=shift)

    def _rebase(self, metric: bool = True, shift: PointShift | None = None) -> None:
        """New motion directions at the current shape; the quasi-Newton memory restarts, unless the
        shape is a resampling's (``shift`` says where its points came from): its pairs are then
        carried to the new points (``_carry_memory``).

        The metric is refactorised only when asked: it merely preconditions and its dof structure
        does not change, so a re-base after a large motion costs a few surface evaluations.
        """
        self.dofs = NormalDofs(self.state)
        if metric:
            if self._assembler is None or not self._assembler.fits(self.state, self.dofs):
                self._assembler = MetricAssembler(self.state, self.dofs)
            self._plain = Metric(self._assembler.assemble(*world_metric_view(self.state, self.dofs)))
            self.metric = self._plain
            stiff = self._crossing_stiffness() if self._stiffen else None
            self._stiffened = stiff is not None
            if stiff is not None:
                self.metric = _StiffenedMetric(self.metric, *stiff)
            if self._free is not None:
                self.metric = _MaskedMetric(self.metric, self._free)
            self._metric_age = 0
        self.w = np.zeros(self.dofs.size)
        self._pair = None  # the memory restarts: a deferred step's pair is not needed
        if shift is not None and self.lbfgs.fits(self.dofs.size):
            self.lbfgs.carried(lambda rows: self._carry(rows, shift), self.metric)
        else:
            self.lbfgs = MetricLBFGS(self.memory)
        self.spacing = _grid_spacing(self.state.points)
        current = getattr(self, "eval", None)
        if current is not None and self._evaluated is self.P:
            self.model.add_gradient(current)  # a deferred step's gradient (nothing if it has one)
        if current is not None and self._evaluated is self.P and current.exact_volume_gradient:
            grad_volume = current.grad_volume  # same points: the evaluation still holds
        else:  # new points (adopted), or the area rule's gradient: the exact one for the restoring motion
            values = self.model.volume_grid.values(self.P)
            grad_volume = self.model.volume_gradient(self.P, values)
            self._volume_values = (self.P, values)  # the restoring cubic at these points needs them again
        a = self.dofs.pull_back(grad_volume)
        if self._free is not None:
            a = a * self._free
        self.h = self.metric.solve(a)  # volume-restoring motion: the metric gradient of V
        self.D = self.dofs.displacement(self.h, self.P.shape)
        self.volume_D = self.model.volume_along(self.D)
        self.rebases += 1

    def _crossing_stiffness(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(B (ndof, c), sigma (c,)): the wetting Hessian's stiff rank-one terms where the contact
        curve crosses a sharp edge at a small angle (``EnergyModel.crossing_stiffness``), on the
        contact points' unknowns (their directions lie in the substrate's plane); None without."""
        terms = self.model.crossing_stiffness(self.P, self.state.physics)
        if terms is None:
            return None
        N, n, sigma = terms
        unknowns = self.dofs.unknowns[-1, :, 0]
        d = self.dofs.directions[-1, :, :2]
        moving = unknowns >= 0
        B = np.zeros((self.dofs.size, len(sigma)))
        B[unknowns[moving]] = (N * (n @ d.T))[:, moving].T
        return B, sigma

    def _unstiffen(self) -> None:
        """Continue in the plain metric: the stiffened one discounts the gradient along the stiff
        directions by their stiffness, which holds only near the crossings' present places (a bulge
        grazing an edge is stiff only until it retracts), so a stop it finds is checked without it.
        The quasi-Newton pairs stay (their K^-1 y recomputed)."""
        self._stiffen = self._stiffened = False
        self.metric = self._plain if self._free is None else _MaskedMetric(self._plain, self._free)
        self.lbfgs.carried(lambda rows: rows, self.metric)

    def carry_memory(self, memory: MetricLBFGS, shift: PointShift) -> None:
        """Start from another solver's quasi-Newton pairs, carried across a resampling (``shift``)
        onto these unknowns (zero on this solver's pinned ones)."""
        if not memory.fits(self.dofs.size):
            return
        self.lbfgs = memory.copy()
        free = self._free if self._free is not None else 1.0
        self.lbfgs.carried(lambda rows: self._carry(rows, shift) * free, self.metric)

    def _carry(self, rows: np.ndarray, shift: PointShift) -> np.ndarray:
        """Vectors on the unknowns (k, size) carried through a resampling: the unknowns that are one
        control point's own take the value interpolated where its point came from (``PointShift``);
        the shared ones (a polar grid's apex plane) keep theirs."""
        own = self.dofs.unknowns[..., 0]  # (m, n), -1 for a point that does not move
        single = np.bincount(own[own >= 0], minlength=self.dofs.size) == 1
        mine = (own >= 0) & single[np.maximum(own, 0)]
        field = np.zeros((rows.shape[0],) + own.shape)
        field[:, own >= 0] = rows[:, own[own >= 0]]
        out = rows.copy()
        out[:, own[mine]] = shift.carry(field)[:, mine]
        return out

    def _restore_volume(self) -> None:
        """Move to the target volume along the restoring direction and evaluate there.

        As in a line-search trial, the restoring cubic's nodal values serve the evaluation too.
        """
        kept = getattr(self, "_volume_values", None)
        values = kept[1] if kept is not None and kept[0] is self.P else None
        self._volume_values = None
        restored = self.volume_D.restore(self.P, self.state.physics.volume, values)
        t = restored.t
        if not np.isfinite(t):
            raise ValueError("volume: the target volume cannot be reached from this shape by a smooth "
                             "offset; start from a shape closer to it")
        P = self.P + t * self.D
        self._set_state(P, self.w + t * self.h, self.model.evaluate(P, self.state.physics, restored=restored))

    def _set_state(self, P: np.ndarray, w: np.ndarray, ev: Evaluation | None = None) -> None:
        """Adopt control points P with their unknowns and evaluation."""
        self.P, self.w = P, w
        self.eval = ev if ev is not None else self.model.evaluate(P, self.state.physics)
        self._evaluated = P  # the points self.eval belongs to
        self._set_points(P)

    def _set_points(self, P: np.ndarray) -> None:
        """The state's data points from control points P: the surface at the frozen parameters, A_u P A_v^T."""
        Bu, Bv = lofting_bases(self.state.lofter).collocation
        nu, nv = P.shape[:2]
        points = np.matmul(Bv, (Bu @ P.reshape(nu, -1)).reshape(-1, nv, 3))  # dense: faster than CSR up to 64 x 64
        if self._line is not None:  # a pinned line stays exactly where it was, not just to rounding
            points[self.state.contact_mask] = self._line
        self.state = self.state._moved(points, control_points=P)

    # -------------------------------------------------------------- quasi-Newton
    def _advance(self) -> float:
        residual, status = self._iterate()
        physics = self.state.physics
        if self._stiffened and status in ("converged", "rounding", "stuck"):
            self._unstiffen()  # convergence is decided in the plain metric
        elif status in ("converged", "rounding"):
            if grid_quality(self.state) > _FINAL_QUALITY and self._final_resamples < _FINAL_RESAMPLES:
                self._final_resamples += 1  # converged on a drifted grid: try a redistributed one
                if not self._try_resample(carry_memory=False):
                    self._final_resamples = _FINAL_RESAMPLES  # this grid beats its redistribution: keep it
            elif (off := self._young_mismatch()) > _YOUNG_MISMATCH_DEG:
                self._finish(False, f"stopped at a stationary point that is no equilibrium: the contact angle is "
                                    f"{off:.0f} deg off the Young angle on the free line (the line has collapsed "
                                    "or folded); start from a smoother shape")
            elif status == "converged":
                self._finish(True, f"converged: residual {residual:.1e} < tol {self.tol:.0e}")
            else:
                self._finish(True, f"converged to rounding: residual {residual:.1e} (tol {self.tol:.0e}) predicts "
                                   "an energy decrease below what double precision resolves")
        elif status == "below":
            self._finish(False, self._below_message())
        elif status == "stuck":
            self.stalled = True  # a kink of the energy (a line on a step edge) may be what stops it
            hint = ("; a Young angle field with jumps makes the energy non-smooth: smooth its steps (e.g. tanh "
                    "over a few grid spacings), or give it as a substrate with sharp patches (exact across "
                    "edges)") if physics.young_angle_field is not None else ""
            self._finish(residual < 1e3 * self.tol,
                         f"stopped: no energy decrease along the search direction (residual {residual:.1e}){hint}")
        elif status == "stepped":
            if self._line_collapsed():
                self._finish(False, "stopped: the contact line has shrunk to a point (base radius below "
                                    f"{_COLLAPSED_LINE:g} of the drop's height): the drop detaches from the substrate"
                                    + (", pulled away by G < 0" if physics.gravity < 0 else "")
                                    + "; it has no equilibrium on it")
            elif self._drift(self._resample_quality) > self._resample_quality:
                self._try_resample(carry_memory=physics.patterned and residual > _CARRY_RESIDUAL)
            elif np.abs(self.w).max() > _REBASE_FRACTION * self.spacing:
                self._rebase(metric=False)
        return residual

    def _iterate(self) -> tuple[float, str]:
        """One constrained quasi-Newton iteration: (residual, status).

        status: "converged" (nothing done), "rounding" (converged as far as the energy's rounding
        lets the line search see: a smaller ``tol`` cannot be met in double precision), "stepped",
        "retry" (the memory or metric was reset), "below" (every step would sink the liquid into the
        substrate) or "stuck".
        """
        g, a = self._gradients()
        Hg, Ha = self.lbfgs.apply(self.metric, np.stack([g, a], axis=1)).T
        lam = (a @ Hg) / (a @ Ha)
        p = -(Hg - lam * Ha)
        slope = float((g - lam * a) @ p)
        energy = self.eval.energy
        residual = float(np.sqrt(max(-slope, 0.0) / max(abs(energy), 1e-300)))
        if residual < self.tol and not self.eval.exact_volume_gradient:
            self.eval.grad_volume = self.model.volume_gradient(self.P)  # decide with the exact gradient
            self.eval.exact_volume_gradient = True
            return self._iterate()
        if residual < self.tol:
            return residual, "converged"
        self.model.exact_volume_gradient = not self._use_area_gradient(residual, lam)
        if 0.5 * residual * residual < _ROUNDING:  # a Newton step would gain less than E can resolve
            return residual, "rounding"
        if slope >= 0:  # the memory gave an ascent direction: drop it, take the plain metric step
            self.lbfgs.clear()
            return residual, "retry"
        Dp = self.dofs.displacement(p, self.P.shape)
        reach = max(np.abs(p).max(), 1e-300)  # the largest control-point motion of a full step
        step = min(1.0, _STEP_FRACTION * self.spacing / reach)
        below = False
        # a dip beyond the allowance (a perturbed start's spline wiggle) may deepen a little with the
        # motion, so that the step that removes it can be taken; sinking as fast as the points move cannot
        floor = min(-_BELOW_FRACTION * self.spacing, self.eval.lowest_z)
        target = self.state.physics.volume
        for _ in range(_MAX_HALVINGS):
            moved = self.P + step * Dp
            restored = self.volume_D.restore(moved, target)
            t = restored.t
            if np.isfinite(t):
                P = moved + t * self.D
                trial = self.model.evaluate(P, self.state.physics, gradient=False, restored=restored)
                if trial.lowest_z < floor - _DIP_RATE * step * reach:  # the liquid would sink into the substrate
                    below = True
                    step *= 0.5
                    continue
                if np.isfinite(trial.energy) and trial.energy <= energy + _ARMIJO * step * slope:
                    self._accept(P, self.w + step * p + t * self.h, trial, g, a, lam)
                    return residual, "stepped"
            step *= 0.5
        if len(self.lbfgs) or self._metric_age > 0:  # retry with fresh memory and metric before giving up
            self._rebase(metric=True)
            return residual, "retry"
        return residual, "below" if below else "stuck"

    def _use_area_gradient(self, residual: float, lam: float) -> bool:
        """Whether the next gradient may take the volume's from the area rule (see the class)."""
        if not self._area_gradient:
            return False
        if self._floor is None and residual < _AREA_GRADIENT_CHECK:
            self._floor = self._area_gradient_floor(lam)
        if self._floor is None:
            return True  # far from the tolerance: the error is a small share of the residual
        if residual <= max(self.tol, _AREA_GRADIENT_MARGIN * self._floor):
            return False
        recent = self._recent if not self.eval.exact_volume_gradient else []
        self._recent = (recent + [residual])[-(_AREA_GRADIENT_STALL + 1):]
        if len(self._recent) > _AREA_GRADIENT_STALL and residual > 0.5 * self._recent[0]:
            self._area_gradient = False  # the rule's error may be what holds the residual up
            return False
        return True

    def _area_gradient_floor(self, lam: float) -> float:
        """The residual that the area rule's volume-gradient error alone would leave at the current
        point: |lam| |dV_area - dV_exact|_K^-1 / sqrt(E), in the residual's units. The exact
        gradient, computed for it, replaces the evaluation's."""
        exact = self.model.volume_gradient(self.P)
        area = self.eval.grad_volume if not self.eval.exact_volume_gradient else self.model.area_volume_gradient(self.P)
        self.eval.grad_volume, self.eval.exact_volume_gradient = exact, True
        error = self.dofs.pull_back(area - exact)
        return abs(lam) * float(np.sqrt(max(error @ self.metric.solve(error), 0.0) / max(abs(self.eval.energy), 1e-300)))

    def _accept(self, P: np.ndarray, w_new: np.ndarray, ev: Evaluation,
                g_old: np.ndarray, a_old: np.ndarray, lam: float) -> None:
        """Take the step; its gradient and curvature pair wait until the next iteration needs them
        (``_gradients``): a step after which the grid is resampled never computes them."""
        self._pair = (w_new - self.w, g_old, a_old, lam)
        self._set_state(P, w_new, ev)

    def _gradients(self) -> tuple[np.ndarray, np.ndarray]:
        """dE/dw and dV/dw at the current point, completing a deferred step: its gradients and the
        curvature pair of the Lagrangian at the step's pressure, y = dg - lam da."""
        ev = self.model.add_gradient(self.eval)
        g, a = self.dofs.pull_back(ev.grad_energy), self.dofs.pull_back(ev.grad_volume)
        if self._free is not None:  # pinned contact points: the iteration lives in the others' subspace
            g, a = g * self._free, a * self._free
        if self._pair is not None:
            s, g_old, a_old, lam = self._pair
            self._pair = None
            self.lbfgs.remember(s, (g - g_old) - lam * (a - a_old), lam)
        return g, a

    def _try_resample(self, carry_memory: bool = True) -> bool:
        """Redistribute the data points on the current surface and keep the new grid only if it pays.

        With ``carry_memory`` the L-BFGS pairs are carried to the new points (``_carry``) instead of
        restarting: a lengthening line is resampled every few steps, and each restart cost the
        curvature it had learnt.

        The redistributed grid is interpolated again, which changes the shape slightly; it is kept
        once a few iterations on it bring the energy below where it was (a better discretisation),
        otherwise the solver returns to the old grid exactly and resamples less eagerly. Either way
        the reported energy never increases.
        """
        saved = dict(self.__dict__, lbfgs=self.lbfgs.copy())
        before = self.eval.energy
        self.resamples += 1
        self._metric_age += 1
        new, shift = resample(self.state, shift=True) if carry_memory else (resample(self.state), None)
        self._adopt(new, shift=shift)
        self._restore_volume()
        for _ in range(_RESAMPLE_TRIAL):
            if self.eval.energy <= before:
                return True
            _, status = self._iterate()
            if status in ("converged", "rounding", "below", "stuck"):
                break
        if self.eval.energy <= before:
            return True
        counters = (self.resamples, self.rebases, self._final_resamples)
        self.__dict__.update(saved)
        self.resamples, self.rebases, self._final_resamples = counters
        self.rejected_resamples += 1  # wait until the grid is twice as drifted as now before trying again
        self._resample_quality = 2.0 * max(self._resample_quality, grid_quality(self.state))
        return False

    def _below_message(self) -> str:
        """Why every step would sink the liquid into the substrate, for the stop message."""
        physics, lowest = self.state.physics, self.eval.lowest_z
        if self._start_dips:
            return (f"stopped: the liquid surface lies below the substrate (lowest point z = {lowest:.2e}) and "
                    "every step would push it further down; start from a shape above the substrate (smaller "
                    "perturbations of a flat drop)")
        if physics.gravity < 0:
            return (f"stopped: the surface is pulled into the substrate next to the line (lowest point z = "
                    f"{lowest:.2e}): with G < 0 a drop this large may have no equilibrium (it would detach); "
                    "try a smaller volume or |G|")
        if physics.pinned:
            return ("stopped: the liquid surface reaches the substrate outside the contact line (the contact "
                    "angle would exceed 180 deg): a pinned line cannot hold this drop")
        return (f"stopped: every step would push the liquid surface below the substrate (lowest point z = "
                f"{lowest:.2e}); try a finer grid")

    def _line_collapsed(self) -> bool:
        """Whether a free line's radius fell below _COLLAPSED_LINE of the apex height (a 179-degree cap,
        the steepest Young angle allowed, has 0.0087)."""
        if self.state.physics.pinned or self.state.layout != "polar":
            return False
        pts = self.state.points
        line = pts[-1, :, :2]  # per step: a ring of points and the apex, not the whole grid
        radius = float(np.sqrt(((line - line.sum(axis=0) / len(line)) ** 2).sum(axis=1).max()))
        return radius < _COLLAPSED_LINE * float(pts[0, 0, 2])

    def _drift(self, above: float) -> float:
        """``grid_quality`` of the state (or a drift beyond ``above``), measured again only once some
        control point has moved _QUALITY_MOTION of a spacing since the last measurement: the data
        points are convex combinations of the control points, so none moved farther, and the slow
        steps near convergence skip it (0.2 ms on 64 x 64)."""
        last = getattr(self, "_quality", None)
        if last is not None and last[1].shape == self.P.shape:
            if np.abs(self.P - last[1]).max() < _QUALITY_MOTION * self.spacing:
                return last[0]
        quality = grid_quality(self.state, above)
        self._quality = (quality, self.P) if quality <= above else None  # beyond it: a lower bound only
        return quality

    def _young_mismatch(self) -> float:
        """Largest |theta - theta_Y| (degrees) at the contact-line data points of a free line, 0 if pinned.

        A free line's equilibrium satisfies Young's condition, theta = theta_Y, to the grid's accuracy
        (hundredths of a degree on 12 x 12 and up); a stationary point far from it is a degenerate
        discretisation - a contact line that collapsed to a point or folded under the drop.
        """
        physics = self.state.physics
        if physics.pinned or self.state.layout != "polar" or self._free is not None:
            return 0.0  # pinned points take whatever angle the volume gives them
        if physics.substrate is not None and physics.substrate.wettability.sharp and physics.patterned:
            return 0.0  # a line resting on a step edge takes any angle between its sides' (Gibbs)
        line = self.state.points[-1]
        young = np.degrees(np.arccos(np.clip(physics.cos_theta(line[:, 0], line[:, 1]), -1.0, 1.0)))
        return float(np.abs(np.degrees(self._contact_angles()) - young).max())

    def _energy_volume(self) -> tuple[float, float]:
        return self.eval.energy, self.eval.volume

    def _contact_angles(self) -> np.ndarray:
        if self.state.layout != "polar":
            return super()._contact_angles()
        topography = self.state.physics.topography
        cached = getattr(self, "_angles", None)  # a wrapping stepper records the same points again
        if cached is None or cached[0] is not self.P or cached[1] is not topography:
            self._angles = cached = (self.P, topography, self.model.contact_angles(self.P, topography))
        return cached[2]


class _StiffenedMetric:
    """The metric plus the wetting term's stiff rank-one terms, K + B diag(sigma) B^T (B (ndof, c),
    sigma > 0), solved through K's factorisation by the Sherman-Morrison-Woodbury identity:
    (K + B S B^T)^-1 x = K^-1 x - W B^T K^-1 x, W = Z (S^-1 + B^T Z)^-1, Z = K^-1 B (c solves, once).

    Where the contact line runs along a step edge, weaving across it, each crossing at a small
    angle alpha is as stiff as 1 / sin(alpha) (``SharpWetting.crossing_stiffness``); the Sobolev
    metric does not see it, and the quasi-Newton pairs learnt it one direction per step: the slow
    tail of a line resting on stripes' edges (the bench's case: 121 steps with the plain metric,
    81 with these terms).
    """

    def __init__(self, metric: Metric, B: np.ndarray, sigma: np.ndarray):
        self.metric, self._B = metric, B
        Z = metric.solve(np.ascontiguousarray(B))
        self._W = Z @ np.linalg.inv(np.diag(1.0 / sigma) + B.T @ Z)

    def solve(self, g: np.ndarray) -> np.ndarray:
        y = self.metric.solve(g)
        return y - self._W @ (self._B.T @ y)


class _MaskedMetric:
    """The metric restricted to the moving unknowns: solve(x) = K_FF^-1 x_F on the free unknowns F,
    zero on the pinned ones E, so quasi-Newton steps leave them where they are. K_FF^-1 comes from
    K's factorisation by the bordered (Schur complement) identity, with Z = K^-1 E and S = E^T Z:
    K_FF^-1 x_F = (K^-1 x - Z S^-1 (K^-1 x)_E)_F for x_E = 0 (a rank-k correction, k pinned points;
    F K^-1 F instead, the plain masking, preconditions the pinned points' neighbours poorly)."""

    def __init__(self, metric: Metric, free: np.ndarray):
        self.metric, self.free = metric, free
        self._pinned = np.flatnonzero(free == 0)
        E = np.zeros((free.size, self._pinned.size))
        E[self._pinned, np.arange(self._pinned.size)] = 1.0
        self._Z = metric.solve(E) if self._pinned.size else E
        self._S = self._Z[self._pinned] if self._pinned.size else None

    def solve(self, g: np.ndarray) -> np.ndarray:
        f = self.free if g.ndim == 1 else self.free[:, None]
        y = self.metric.solve(f * g)
        if self._S is not None:
            y = y - self._Z @ np.linalg.solve(self._S, y[self._pinned])
        return f * y


def _grid_spacing(points: np.ndarray) -> float:
    """Typical distance between neighbouring data points (median; the collapsed apex row ignored)."""
    du, dv = points[1:] - points[:-1], points[:, 1:] - points[:, :-1]
    lengths = np.concatenate([np.einsum("ijk,ijk->ij", du, du).ravel(), np.einsum("ijk,ijk->ij", dv, dv).ravel()])
    positive = lengths[lengths > 0]
    if not positive.size:
        return 1.0
    half = positive.size // 2  # the median by partition (np.median's generality costs 5x more here)
    part = np.partition(positive, [half - 1, half] if positive.size % 2 == 0 else [half])
    if positive.size % 2:
        return float(np.sqrt(part[half]))
    return 0.5 * float(np.sqrt(part[half - 1]) + np.sqrt(part[half]))
