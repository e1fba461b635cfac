"""The droplet's energy, volume and their exact gradients with respect to the control points.

E = A_lv - integral over the base of cos(theta_Y) dA + G * integral(z dV), by Gauss-Legendre
per knot span on the NURBS itself (no mesh), with two rules:

- the volume V = integral z (x_u y_v - x_v y_u) du dv (divergence theorem; the base z = 0 adds
  nothing) is a cubic polynomial of the control points of degree 3p - 1 in each parameter, so
  ceil(3p / 2) points per span integrate it exactly (``volume_points_per_span``): the solver's
  volume constraint and its gradient are exact;
- the area A_lv = integral |Su x Sv| du dv is no polynomial and G * integral(z dV) =
  G * integral (z^2 / 2)(x_u y_v - x_v y_u) du dv would need 2p points: both use their own rule,
  p points per span by default (the area error falls like h^2p, far below the spline's own
  approximation error), which is most of the speed of a solver step;
- the wetting term from the contact line C: -cos(theta_Y) A_sl with A_sl = 1/2 closed integral of
  (x y' - y x'), or, for a Young angle that varies over the substrate, the base integral of
  cos(theta_Y) taken radially from the base centre, whose gradient is the boundary integral
  -closed integral of cos(theta_Y(C)) N_l (y', -x') dv. A patterned substrate with sharp edges
  (``engine.substrate``) gets the exact integral across its edges (``wetting.SharpWetting``),
  a raster map (smooth) the radial rule; a uniform one the closed form of the first case.

Control points are the distinct ones, shape (nu, nv, 3) (a periodic direction is folded), so the
gradients are exact derivatives of exactly the numbers reported. One exception, on request
(``exact_volume_gradient = False``): the volume gradient from the area rule's nodes, which is
not exact (3e-9 of the gradient on a smooth 64 x 64 cap); a solver takes it only while that error
is below what its step can see, and decides convergence with the exact one
(``solvers.equilibrium``). Nodal values and their pull-back
live in ``nodal``; the kernels here walk them in cache-sized row blocks.

On a substrate topography z = s(x, y) the control points are in the frame (x, y, h) (``frame``):
the volume is unchanged, the area takes the world tangents S_u + e_z (s_x x_u + s_y y_u) (on a curved
substrate x and y join the area rule's components: 9 instead of 7; on a plane the world surface is
an exact linear image of the frame's, so the flat kernel runs on h and the world tangents, formed from
the frame's products, and the adjoints fold back through the shear), gravity integrates
(h^2 / 2 + h s) J, the base integral is the true wetted area (a plane: a constant factor; curved: the
radial rule of cos(theta) times the metric, with the exact derivative of that sum as its gradient;
s and its derivatives at its nodes once per evaluation, ``_RadialNodes``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..geometry.fundamental_forms import cross, cross_last
from ..nurbs.basis import basis_matrices
from ..nurbs.quadrature import span_rule
from ..nurbs.validation import check_integer
from .lofting_bases import lofting_bases
from .model import Droplet, Physics
from .nodal import QuadratureGrid
from .span_products import dense_basis
from .volume_polynomial import VOLUME_COMPONENTS, Restored, VolumeCubic, solve_cubic_nearest
from .wetting import SharpWetting, tangent_plane_angles

__all__ = ["EnergyModel", "Evaluation", "VolumeCubic", "solve_cubic_nearest", "volume_points_per_span"]

_RADIAL_POINTS = 24  # Gauss-Legendre points from the base centre to the contact line
AREA_COMPONENTS = ("z", "xu", "yu", "zu", "xv", "yv", "zv")
TOPOGRAPHY_COMPONENTS = AREA_COMPONENTS + ("x", "y")  # on a topography s(x, y) enters the area and gravity
NORMAL_COMPONENTS = ("x", "y", "z")  # W (Su x Sv) at the area rule's nodes: the volume's adjoints there
# on a plane s = a x + b y, with w = h + s the world height (a grid with shear (a, b)): h and the world
# tangents, the flat kernel's components; with gravity w too (last); the volume's adjoints W (Xu x Xv)
PLANE_COMPONENTS = ("z", "xu", "yu", "wu", "xv", "yv", "wv")
PLANE_NORMAL_COMPONENTS = ("x", "y", "w")


def volume_points_per_span(degree: int) -> int:
    """Points per span that integrate the volume integrand (degree 3p - 1) exactly."""
    return -(-3 * degree // 2)


@dataclass
class Evaluation:
    """Energy terms at one set of control points, with gradients (nu, nv, 3) when requested.

    ``lowest_z``: the lowest height at the area rule's nodes (the liquid must not sink below z = 0).
    ``exact_volume_gradient``: whether ``grad_volume`` came from the exact rule (see the module).
    """
    area: float
    volume: float
    gravity_term: float
    wetting_term: float
    base_area: float
    lowest_z: float = np.nan
    grad_energy: np.ndarray | None = None
    grad_volume: np.ndarray | None = None
    exact_volume_gradient: bool = True
    _pending: tuple | None = field(default=None, repr=False)

    @property
    def energy(self) -> float:
        return self.area + self.wetting_term + self.gravity_term


class _Boundary:
    """The contact line as pieces of iso-curves of the surface, oriented counter-clockwise."""

    def __init__(self, droplet: Droplet, points_per_span: int):
        lofter = droplet.lofter
        nu, nv = droplet.shape
        p = droplet.degree
        self.pieces = []
        if droplet.layout == "polar":  # the volume rule's v nodes: their bases are the lofting's already
            _, w, index, values = lofting_bases(lofter).quadrature(1, points_per_span)
            B = dense_basis(index, values, nv)
            self.pieces.append((np.ravel_multi_index((np.full(nv, nu - 1), np.arange(nv)), (nu, nv)), B, w))
        else:
            xu, wu = span_rule(lofter.knots_u, p, points_per_span)
            xv, wv = span_rule(lofter.knots_v, p, points_per_span)
            Bu = basis_matrices(p, lofter.knots_u, xu, 1)
            Bv = basis_matrices(p, lofter.knots_v, xv, 1)
            i, j = np.arange(nu), np.arange(nv)
            flat = lambda a, b: np.ravel_multi_index((a, b), (nu, nv))
            # counter-clockwise seen from +z: v = 0 (u up), u = 1 (v up), v = 1 (u down), u = 0 (v down)
            self.pieces += [(flat(i, np.zeros_like(i)), Bu, wu), (flat(np.full_like(j, nu - 1), j), Bv, wv),
                            (flat(i, np.full_like(i, nv - 1)), Bu, -wu), (flat(np.zeros_like(j), j), Bv, -wv)]

    def curves(self, P: np.ndarray):
        flat = P.reshape(-1, 3)
        for index, B, w in self.pieces:
            ctrl = flat[index]
            yield index, B, w, B[0] @ ctrl, B[1] @ ctrl

    def sample(self, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nodes C, tangents C' (per unit parameter, sign-corrected) and weights along the whole line."""
        Cs, Ts, Ws = [], [], []
        for _, _, w, C, T in self.curves(P):
            Cs.append(C)
            Ts.append(T * np.sign(w)[:, None])
            Ws.append(np.abs(w))
        return np.concatenate(Cs), np.concatenate(Ts), np.concatenate(Ws)


class EnergyModel:
    """Energy, volume and gradients of droplets sharing one lofting (layout, knots, grid shape).

    ``points_per_span``: Gauss-Legendre points per knot span for the area and gravity terms
    (default: the degree, at least 2); the volume always gets the rule that makes it exact.
    """

    def __init__(self, droplet: Droplet, points_per_span: int | None = None):
        lofter = droplet.lofter
        p = droplet.degree
        self.layout = droplet.layout
        self.shape = droplet.shape
        ng = max(2, p) if points_per_span is None else check_integer(points_per_span, "points_per_span", 1, 20)
        nu, nv = self.shape
        exact = volume_points_per_span(p)
        self.area_grid = QuadratureGrid(lofter, p, self.shape, ng, AREA_COMPONENTS)
        self.volume_grid = QuadratureGrid(lofter, p, self.shape, exact, VOLUME_COMPONENTS)
        self.boundary = _Boundary(droplet, exact)
        self.exact_volume_gradient = True
        self._grids: dict = {}  # the area rule's nodes with other components (``_grid``), on demand
        self._sharp_model: SharpWetting | None = None  # the exact wetting integral of sharp patterns, on demand
        self._lofter = lofter
        self._area_args = (lofter, p, ng)
        if self.layout == "polar":  # the contact row u = 1 at the data azimuths, for per-step angles
            Bu, Bv = lofting_bases(lofter).data  # the last data row is the contact line
            if lofter.sites[0][-1] == lofter.knots_u[-1]:
                self._line_u = np.ascontiguousarray(Bu[:, -1])  # (2, nu)
            else:
                self._line_u = basis_matrices(p, lofter.knots_u, lofter.knots_u[-1:], 1)[:, 0]
            self._line_v = Bv  # (2, n, nv)

    def contact_angles(self, P: np.ndarray, topography=None) -> np.ndarray:
        """Contact angles (radians) at the contact-line data points of a polar grid, from P directly;
        on a ``topography`` against the substrate's tangent plane there (world normals)."""
        nu, nv = self.shape
        rows = (self._line_u @ P.reshape(nu, -1)).reshape(2, nv, 3)  # S(1, .) and d/du there: control rows
        su = self._line_v[0] @ rows[1]
        sv = self._line_v[1] @ rows[0]
        if topography is None:
            n = cross_last(su, sv)
            return np.arctan2(np.hypot(n[:, 0], n[:, 1]), n[:, 2])
        C = self._line_v[0] @ rows[0]
        return tangent_plane_angles(C, su, sv, topography)

    # ------------------------------------------------------------------ energy
    def evaluate(self, P: np.ndarray, physics: Physics, gradient: bool = True,
                 restored: Restored | None = None) -> Evaluation:
        """Energy terms at control points P (nu, nv, 3); gradients too unless ``gradient=False``.

        ``restored``: P came from ``VolumeCubic.restore``, whose cubic already gives its volume,
        so the volume rule's products are skipped (a line-search trial costs the area rule only),
        and the area's adjoints are taken in the same pass (most trials are accepted).
        Without the gradient the nodal values are kept, so ``add_gradient`` can complete an
        accepted trial later without repeating the products.
        """
        G = physics.gravity
        topo = physics.topography
        grid = self._area_nodes(topo, G)
        Xa = grid.values(P)
        Aa = self._adjoints(Xa, grid) if restored is not None else None
        sums = np.zeros(4)  # area, integral z^2 J / 2 (+ z s J on a topography), volume, lowest z
        sums[3] = np.inf
        self._area_kernel(grid, Xa, Aa, sums, G, topo)
        if restored is None:
            Xv = self.volume_grid.values(P)
            _blockwise(_volume_block, self.volume_grid, Xv, None, sums)
            volume = float(sums[2])
        else:
            Xv, volume = restored, restored.volume
        curves = list(self.boundary.curves(P))  # the contact line's nodes, for the energy and its gradient
        wetting, base_area, split, radial = self._wetting(P, curves, physics)
        if split is not None:  # the gradient's nodes cut at the pattern's edges replace the plain ones
            curves = split
        ev = Evaluation(float(sums[0]), volume, G * float(sums[1]), wetting, base_area, float(sums[3]))
        ev._pending = (P, physics, Xa, Aa, Xv, curves, radial)
        if gradient:
            self.add_gradient(ev)
        return ev

    def add_gradient(self, ev: Evaluation) -> Evaluation:
        """Fill ``grad_energy`` and ``grad_volume`` of an evaluation made without them."""
        if ev.grad_energy is not None:
            return ev
        P, physics, Xa, Aa, Xv, curves, radial = ev._pending
        topo = physics.topography
        G = physics.gravity
        grid = self._area_nodes(topo, G)
        if Aa is None:
            sums = np.zeros(4)
            sums[3] = np.inf
            Aa = self._adjoints(Xa, grid)
            self._area_kernel(grid, Xa, Aa, sums, G, topo)
        ev.exact_volume_gradient = len(Aa) == len(grid.components)
        if ev.exact_volume_gradient:
            ev.grad_energy = grid.pull_back(Aa)
            ev.grad_volume = self._exact_volume_gradient(Xv)
        else:  # both gradients from the area rule's nodes, pulled back together
            ev.grad_energy, ev.grad_volume = self._pair_nodes(topo, G).pull_back(Aa)
        if topo is not None and not topo.affine:
            sharp = self._sharp_pattern(physics)
            ev.grad_energy += self._radial_gradient(P, radial, minus_one=sharp)
            if sharp:  # the exact plan part across the edges (its nodes carry cos(theta) already)
                ev.grad_energy += self._wetting_gradient(P, curves, physics)
        else:
            ev.grad_energy += self._wetting_gradient(P, curves, physics)
        ev._pending = None
        return ev

    def _adjoints(self, Xa: np.ndarray, grid: QuadratureGrid) -> np.ndarray:
        """Room for the area's adjoints (one per component of ``grid``), and while the volume's gradient
        comes from the area rule for the volume's (3 more, after the area's tangents): the area kernel
        fills both."""
        extra = 0 if self.exact_volume_gradient else len(NORMAL_COMPONENTS)
        return np.empty((len(grid.components) + extra,) + Xa.shape[1:])

    def _grid(self, components: tuple, outputs: tuple | None = None,
              shear: tuple | None = None) -> QuadratureGrid:
        """The area rule's nodes with these components (outputs, shear), built once."""
        key = (components, outputs, shear)
        if key not in self._grids:
            if len(self._grids) >= 8:  # a tilt protocol's planes: keep the latest few, not all
                self._grids.clear()
            lofter, p, ng = self._area_args
            self._grids[key] = QuadratureGrid(lofter, p, self.shape, ng, components, outputs, shear)
        return self._grids[key]

    def _area_nodes(self, topography, G: float = 0.0) -> QuadratureGrid:
        """The area rule's grid: its plain components; on a plane the flat kernel's of the net
        (x, y, h, w) (with w itself under gravity); on a curved topography with x and y too."""
        if topography is None:
            return self.area_grid
        if topography.affine:
            return self._grid(PLANE_COMPONENTS + (("w",) if G else ()), shear=topography.slope)
        return self._grid(TOPOGRAPHY_COMPONENTS)

    def _area_pair(self) -> QuadratureGrid:
        """The flat area rule's nodes with the area's components and then the volume's (two gradients)."""
        outputs = (0,) * len(AREA_COMPONENTS) + (1,) * len(NORMAL_COMPONENTS)
        return self._grid(AREA_COMPONENTS + NORMAL_COMPONENTS, outputs)

    def _pair_nodes(self, topography, G: float = 0.0) -> QuadratureGrid:
        """:meth:`_area_nodes` with the volume's components after the area's tangents, feeding two
        gradients (the area rule's volume gradient, ``exact_volume_gradient = False``)."""
        if topography is None:
            return self._area_pair()
        if topography.affine:
            own, normal, tail = PLANE_COMPONENTS, PLANE_NORMAL_COMPONENTS, (("w",) if G else ())
        else:
            own, normal, tail = TOPOGRAPHY_COMPONENTS, NORMAL_COMPONENTS, ()
        shear = topography.slope if topography.affine else None
        return self._grid(own + normal + tail, (0,) * len(own) + (1,) * len(normal) + (0,) * len(tail), shear)

    @staticmethod
    def _area_kernel(grid: QuadratureGrid, X: np.ndarray, A: np.ndarray | None, sums: np.ndarray, G: float,
                     topography) -> None:
        if topography is None:
            _blockwise(_area_block, grid, X, A, sums, G)
        elif topography.affine:
            _blockwise(_plane_area_block, grid, X, A, sums, G)
        else:
            _blockwise(_topography_area_block, grid, X, A, sums, G, topography)

    def _exact_volume_gradient(self, Xv: "np.ndarray | Restored") -> np.ndarray:
        """dV/dP from the volume rule's nodal values (formed block by block from a restoring cubic's)."""
        grid = self.volume_grid
        Av = np.empty((len(VOLUME_COMPONENTS),) + grid.W.shape)
        scratch = np.empty((len(VOLUME_COMPONENTS), grid.blocks[0].stop, grid.W.shape[1]))
        sums = np.zeros(4)
        for blk in grid.blocks:
            X = Xv.block(blk, scratch) if isinstance(Xv, Restored) else Xv[:, blk]
            _volume_block(X, grid.W[blk], Av[:, blk], sums)
        return grid.pull_back(Av)

    def area_volume_gradient(self, P: np.ndarray) -> np.ndarray:
        """dV/dP by the area rule: the integral of N_a (Su x Sv) du dv (the first variation of the
        volume; the same as the exact rule's gradient when both are exact), not exact with p points
        per span. A step gets it with its area adjoints (``exact_volume_gradient = False``): three
        value components at nodes it evaluates anyway, 0.9 ms less on 64 x 64."""
        X = self.area_grid.values(P)
        A = np.empty((len(AREA_COMPONENTS) + len(NORMAL_COMPONENTS),) + X.shape[1:])
        sums = np.zeros(4)
        _blockwise(_area_block, self.area_grid, X, A, sums, 0.0)
        return self._area_pair().pull_back(A)[1]

    def _wetting(self, P: np.ndarray, curves: list,
                 physics: Physics) -> tuple[float, float, list | None, object]:
        """Wetting energy -integral(cos theta_Y dA) over the base, the base area, for a sharp
        pattern the contact line's nodes cut at its edges with f folded into the weights (else None),
        and on a curved substrate the radial rule's nodes (``_RadialNodes``, for the gradient; else None).

        On a topography dA is the true substrate area, metric(x, y) dx dy: a plane's metric is a
        constant factor on the flat numbers (sharp patterns stay exact); a curved substrate's
        integral is the radial rule of cos(theta) times the metric (the area: of the metric). A
        sharp pattern there takes the plan integral of cos(theta) exactly and the radial rule only
        for cos(theta) (metric - 1): its edges' steps are sampled with the weight metric - 1,
        small where the substrate is gently curved, instead of metric.
        """
        topo = physics.topography
        if topo is not None and not topo.affine:  # s and cos(theta) once at the radial nodes, for both passes
            radial = _RadialNodes(curves, topo, physics.cos_theta)
            area = radial.integral(radial.metric)
            if not self._sharp_pattern(physics):
                return -radial.integral(radial.cos * radial.metric), area, None, radial
            plan, _, split = self._plan_wetting(P, curves, physics)
            return plan - radial.integral(radial.cos * (radial.metric - 1.0)), area, split, radial
        wetting, base_area, split = self._plan_wetting(P, curves, physics)
        if topo is not None:
            scale = topo.metric_constant
            wetting, base_area = wetting * scale, base_area * scale
        return wetting, base_area, split, None

    def _plan_wetting(self, P: np.ndarray, curves: list, physics: Physics) -> tuple[float, float, list | None]:
        """:meth:`_wetting` over the projected (plan-view) base."""
        base_area = 0.0
        for _, _, w, C, T in curves:
            base_area += 0.5 * float(np.sum(w * (C[:, 0] * T[:, 1] - C[:, 1] * T[:, 0])))
        substrate = physics.substrate
        if substrate is not None and not substrate.uniform:
            if substrate.wettability.sharp and self.layout == "polar":
                return self._sharp(P, physics, base_area)
            return -self._base_integral(P, physics.cos_theta), base_area, None
        if physics.young_angle_field is not None:
            return -self._base_integral(P, physics.cos_theta), base_area, None
        if substrate is not None:
            return -float(np.cos(np.radians(substrate.background.get(physics.wetting_kind)))) * base_area, base_area, None
        return -float(np.cos(np.radians(physics.young_angle))) * base_area, base_area, None

    def _sharp_pattern(self, physics: Physics) -> bool:
        """Whether the wetting term takes the exact integral across sharp edges (``SharpWetting``)."""
        sub = physics.substrate
        return sub is not None and not sub.uniform and sub.wettability.sharp and self.layout == "polar"

    def _sharp(self, P: np.ndarray, physics: Physics, base_area: float) -> tuple[float, float, list]:
        """The exact wetting term of a sharp pattern (``wetting.SharpWetting``) and its gradient nodes."""
        if self._sharp_model is None:
            self._sharp_model = SharpWetting(self._lofter)
        nu, nv = self.shape
        line = P.reshape(nu, nv, 3)[-1]
        f = physics.cos_theta
        total, (B, wf, T) = self._sharp_model.integral(line, physics.substrate.wettability.patches, f)
        index = np.ravel_multi_index((np.full(nv, nu - 1), np.arange(nv)), (nu, nv))
        return -total, base_area, [(index, B, wf, None, T, True)]

    def crossing_stiffness(self, P: np.ndarray, physics: Physics) -> tuple[np.ndarray, ...] | None:
        """``SharpWetting.crossing_stiffness`` of the free contact row of P (a polar grid on a sharp
        pattern), else None."""
        if not self._sharp_pattern(physics) or physics.pinned:
            return None
        if self._sharp_model is None:
            self._sharp_model = SharpWetting(self._lofter)
        nu, nv = self.shape
        line = P.reshape(nu, nv, 3)[-1]
        patches = physics.substrate.wettability.patches
        return self._sharp_model.crossing_stiffness(line, patches, physics.cos_theta)

    def _wetting_gradient(self, P: np.ndarray, curves: list, physics: Physics) -> np.ndarray:
        """d/dP_l of -integral over the base of f = -closed integral f(C) N_l (y', -x') dv, f = cos theta_Y
        (on a plane times its constant metric; a curved substrate's folds f into a sharp pattern's
        weights, and takes :meth:`_radial_gradient` otherwise)."""
        grad = np.zeros(P.shape)
        flat = grad.reshape(-1, 3)
        topo = physics.topography
        density = physics.cos_theta
        scale = topo.metric_constant if topo is not None and topo.affine else None
        for index, B, w, C, T, *folded in curves:
            wf = w if folded else w * density(C[:, 0], C[:, 1])
            if scale is not None:
                wf = wf * scale
            flux = np.zeros((len(T), 3))  # w f (y', -x', 0)
            np.multiply(T[:, 1], wf, out=flux[:, 0])
            np.multiply(T[:, 0], -wf, out=flux[:, 1])
            flat[index] -= B[0].T @ flux  # a piece's indices are distinct; corners get two pieces in turn
        return grad

    def _radial_gradient(self, P: np.ndarray, radial: "_RadialNodes", minus_one: bool = False) -> np.ndarray:
        """d/dP of the curved substrate's wetting term -I, I = the radial rule's sum (``_RadialNodes``)
        of f = cos(theta) metric (``minus_one``: cos(theta) (metric - 1)): the exact derivative of that
        sum (so the line search sees the gradient of exactly the energy it compares), not of the
        integral it approximates.

        I = sum_i w_i J_i sum_k a_k f(c + t_k R_i), R_i = C_i - c, J_i = (R_i x T_i)_z, c the mean of
        the nodes C_i, a_k = w_k t_k; grad f = cos(theta) grad(metric) (cos(theta) taken as constant
        between a pattern's edges: exact for a uniform wettability).
        """
        t, wt = _radial_rule()
        a = wt * t
        cos, metric = radial.cos, radial.metric
        _, sx, sy, sxx, sxy, syy = radial.derivatives
        f = cos * (metric - 1.0) if minus_one else cos * metric
        scale = cos / metric
        fx = (sx * sxx + sy * sxy) * scale
        fy = (sx * sxy + sy * syy) * scale
        af, near_x, near_y = a @ f, (a * t) @ fx, (a * t) @ fy
        far_x, far_y = (a * (1 - t)) @ fx, (a * (1 - t)) @ fy
        grad_c = np.zeros(2)
        parts = []
        for (index, B, w, T, sign, R, J), sl in zip(radial.pieces, radial.slices):
            normal = np.stack([T[:, 1], -T[:, 0]], axis=1)  # dJ/dC
            afs = af[sl]
            near = np.stack([near_x[sl], near_y[sl]], axis=1)
            far = np.stack([far_x[sl], far_y[sl]], axis=1)
            g_C = w[:, None] * (normal * afs[:, None] + J[:, None] * near)
            g_T = w[:, None] * afs[:, None] * np.stack([-R[:, 1], R[:, 0]], axis=1)
            grad_c += np.sum(w[:, None] * (J[:, None] * far - normal * afs[:, None]), axis=0)
            parts.append((index, B, sign, g_C, g_T))
        grad = np.zeros(P.shape)
        flat = grad.reshape(-1, 3)
        for index, B, sign, g_C, g_T in parts:
            flat[index, :2] -= B[0].T @ (g_C + grad_c / radial.count) + B[1].T @ (sign[:, None] * g_T)
        return grad

    def _base_integral(self, P: np.ndarray, f) -> float:
        """integral over the base of f(x, y) (vectorised), radially from the base centre c.

        With B(t, s) = c + t (C(s) - c): dA = t ((C - c) x C')_z dt ds, exact for a star-shaped base.
        """
        C, T, w = self.boundary.sample(P)
        c = C[:, :2].mean(axis=0)
        t, wt = _radial_rule()
        R = C[:, :2] - c
        jac = R[:, 0] * T[:, 1] - R[:, 1] * T[:, 0]
        X = c[0] + t[:, None] * R[None, :, 0]
        Y = c[1] + t[:, None] * R[None, :, 1]
        return float(np.sum((wt * t)[:, None] * f(X, Y) * (w * jac)[None, :]))

    def volume_gradient(self, P: np.ndarray, values: np.ndarray | None = None) -> np.ndarray:
        """dV/dP (nu, nv, 3) alone: the volume rule's products, no area (what a re-base needs).

        ``values``: P's nodal values on the volume rule (``volume_grid.values(P)``) if the caller has them.
        """
        grid = self.volume_grid
        X = grid.values(P) if values is None else values
        A = np.empty_like(X)
        _blockwise(_volume_block, grid, X, A, np.zeros(4))
        return grid.pull_back(A)

    # ------------------------------------------------------------------ volume along a direction
    def volume_along(self, D: np.ndarray) -> VolumeCubic:
        """The volume along control-point direction D (nu, nv, 3): V(X + t D) for any X."""
        return VolumeCubic(self.volume_grid, D)

    def volume_cubic(self, P: np.ndarray, D: np.ndarray) -> np.ndarray:
        """Coefficients c0..c3 with V(P + t D) = c0 + c1 t + c2 t^2 + c3 t^3 (V is cubic in P)."""
        return self.volume_along(D).coefficients(P)


class _RadialNodes:
    """The radial rule's nodes of a curved substrate's base integrals, and s, its derivatives, the
    metric and cos(theta) there, evaluated once per set of control points and shared by the energy
    (the wetted area and the wetting term) and its gradient (:meth:`EnergyModel._radial_gradient`).

    B(t, s) = c + t (C(s) - c) from the mean c of the contact line's nodes C:
    dA = t ((C - c) x C')_z dt ds, exact for a star-shaped base. ``pieces``: per piece of the line
    (index, B, |w|, sign-corrected C', sign of w, R = C - c, J = (R x C')_z); the fields are
    (``_RADIAL_POINTS``, nodes), the pieces' columns ``slices``.
    """

    def __init__(self, curves: list, topography, cos_theta):
        t, _ = _radial_rule()
        raw = [(index, B, np.abs(w), C[:, :2], T[:, :2] * np.sign(w)[:, None], np.sign(w))
               for index, B, w, C, T in curves]
        nodes = np.concatenate([piece[3] for piece in raw])
        c = nodes.mean(axis=0)
        self.count = len(nodes)
        self.pieces, self.slices, start = [], [], 0
        for index, B, w, C, T, sign in raw:
            R = C - c
            J = R[:, 0] * T[:, 1] - R[:, 1] * T[:, 0]
            self.pieces.append((index, B, w, T, sign, R, J))
            self.slices.append(slice(start, start + len(C)))
            start += len(C)
        R = nodes - c
        X = c[0] + t[:, None] * R[None, :, 0]
        Y = c[1] + t[:, None] * R[None, :, 1]
        self.derivatives = topography.derivatives(X, Y)
        sx, sy = self.derivatives[1:3]
        self.metric = np.sqrt(1.0 + sx * sx + sy * sy)
        self.cos = cos_theta(X, Y)
        self._wJ = np.concatenate([w * J for _, _, w, _, _, _, J in self.pieces])

    def integral(self, f: np.ndarray) -> float:
        """sum over the nodes of a_k f w_i J_i: the base integral of the field f (on the nodes)."""
        t, wt = _radial_rule()
        return float(np.sum((wt * t)[:, None] * f * self._wJ[None, :]))


@lru_cache(maxsize=1)
def _radial_rule() -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights of ``_RADIAL_POINTS`` on [0, 1] (computed once: 4 ms)."""
    t, wt = np.polynomial.legendre.leggauss(_RADIAL_POINTS)
    return 0.5 * (t + 1.0), 0.5 * wt


def _blockwise(kernel, grid: QuadratureGrid, X: np.ndarray, A: np.ndarray | None, *args) -> None:
    """Run ``kernel(X_block, W_block, A_block, *args)`` over the grid's row blocks."""
    for blk in grid.blocks:
        kernel(X[:, blk], grid.W[blk], None if A is None else A[:, blk], *args)


def _area_block(X: np.ndarray, W: np.ndarray, A: np.ndarray | None, sums: np.ndarray, G: float) -> None:
    """Add a row block's area and integral of z^2 J / 2 to sums[0:2], its lowest z to sums[3], and
    their adjoints into A.

    X (7, rows, Qu) holds z and the tangents (``AREA_COMPONENTS``), W the weights. A (7 or 10, rows, Qu)
    receives W (Su x Sv) in its last three (``NORMAL_COMPONENTS``) when it has ten, and in its first seven d(area + G z^2 J / 2)/d(component), weights included: d|n|/dSu = Sv x n/|n| and
    d|n|/dSv = n/|n| x Su for the area, dJ/dSu = (y_v, -x_v, 0), dJ/dSv = (-y_u, x_u, 0) for gravity.
    """
    z, xu, yu, zu, xv, yv, zv = X
    Su, Sv = X[1:4], X[4:7]
    n = cross(Su, Sv)  # (nx, ny, J)
    if A is not None and len(A) > 7:  # the volume's adjoints on these nodes, W (Su x Sv)
        np.multiply(n, W, out=A[7:10])
    J = n[2]
    dA = n[0] * n[0]
    dA += n[1] * n[1]
    dA += J * J
    np.sqrt(dA, out=dA)
    sums[0] += np.vdot(W, dA)
    sums[3] = min(sums[3], float(z.min()))
    gz = None
    if G:
        gz = z * z
        gz *= 0.5 * W
        sums[1] += np.vdot(gz, J)
    if A is None:
        return
    np.maximum(dA, 1e-300, out=dA)
    m = n * np.divide(W, dA, out=dA)  # W * unit normal
    cross(Sv, m, out=A[1:4])
    cross(m, Su, out=A[4:7])
    if gz is None:
        A[0] = 0.0
        return
    gz *= G
    A[1] += yv * gz
    A[2] -= xv * gz
    A[4] -= yu * gz
    A[5] += xu * gz
    np.multiply(z, W, out=A[0])
    A[0] *= J
    A[0] *= G


def _topography_area_block(X: np.ndarray, W: np.ndarray, A: np.ndarray | None, sums: np.ndarray, G: float,
                           topography) -> None:
    """:func:`_area_block` on a substrate topography z = s(x, y), in the frame (x, y, h) (``frame``).

    X (9, rows, Qu): h, the frame tangents and x, y (``TOPOGRAPHY_COMPONENTS``). The world tangents
    are X_u = S_u + e_z (s_x x_u + s_y y_u) (alike in v); the area is |X_u x X_v|, whose z
    component is the frame's J. Gravity: G integral z_w dV = G integral (h^2 / 2 + h s) J du dv
    (the liquid between h = 0 and the surface; the divergence theorem on (0, 0, h^2 / 2 + h s)).
    A (9 or 12, rows, Qu): the adjoints by the nine components (x and y through s and its gradient,
    so the Hessian of s enters), then W (S_u x S_v) of the frame (the volume's) when it has twelve.
    """
    z, xu, yu, zu, xv, yv, zv, x, y = X
    s, sx, sy, sxx, sxy, syy = topography.derivatives(x, y)  # (a plane takes _plane_area_block)
    wu = sx * xu  # the world tangents' z components
    wu += sy * yu
    wu += zu
    wv = sx * xv
    wv += sy * yv
    wv += zv
    if A is not None and len(A) > 9:  # the volume's adjoints on these nodes: the frame normal, weighted
        cross(X[1:4], X[4:7], out=A[9:12])
        A[9:12] *= W
    t = np.empty_like(z)
    n0 = yu * wv  # the world normal (n0, n1, J): its z component is the frame's J
    n0 -= np.multiply(wu, yv, out=t)
    n1 = wu * xv
    n1 -= np.multiply(xu, wv, out=t)
    J = xu * yv
    J -= np.multiply(yu, xv, out=t)
    dA = n0 * n0
    dA += np.multiply(n1, n1, out=t)
    dA += np.multiply(J, J, out=t)
    np.sqrt(dA, out=dA)
    sums[0] += np.vdot(W, dA)
    sums[3] = min(sums[3], float(z.min()))
    g = None
    if G:
        g = 0.5 * z
        g += s
        g *= z
        g *= W  # (h^2 / 2 + h s) W
        sums[1] += np.vdot(g, J)
    if A is None:
        return
    np.maximum(dA, 1e-300, out=dA)
    np.divide(W, dA, out=dA)  # W / |n|: m = n W / |n|
    m0, m1, m2 = n0 * dA, n1 * dA, J * dA
    # d area / d X_u = X_v x m and d area / d X_v = m x X_u, the x and y rows taking s_x, s_y of z
    au2 = np.multiply(xv, m1, out=A[3])  # d area / d z_u of the world tangent, and alike in v
    au2 -= np.multiply(yv, m0, out=t)
    av2 = np.multiply(m0, yu, out=A[6])
    av2 -= np.multiply(m1, xu, out=t)
    np.multiply(yv, m2, out=A[1])
    A[1] -= np.multiply(wv, m1, out=t)
    np.multiply(wv, m0, out=A[2])
    A[2] -= np.multiply(xv, m2, out=t)
    np.multiply(m1, wu, out=A[4])
    A[4] -= np.multiply(m2, yu, out=t)
    np.multiply(m2, xu, out=A[5])
    A[5] -= np.multiply(m0, wu, out=t)
    A[1] += np.multiply(au2, sx, out=t)
    A[2] += np.multiply(au2, sy, out=t)
    A[4] += np.multiply(av2, sx, out=t)
    A[5] += np.multiply(av2, sy, out=t)
    # through x and y: the Hessian of s, grad(s_x xu + s_y yu) = H (xu, yu), contracted first
    px = au2 * xu
    px += np.multiply(av2, xv, out=t)
    py = au2 * yu
    py += np.multiply(av2, yv, out=t)
    np.multiply(sxx, px, out=A[7])
    A[7] += np.multiply(sxy, py, out=t)
    np.multiply(sxy, px, out=A[8])
    A[8] += np.multiply(syy, py, out=t)
    if g is None:
        A[0] = 0.0
        return
    g *= G
    A[1] += np.multiply(yv, g, out=t)
    A[2] -= np.multiply(xv, g, out=t)
    A[4] -= np.multiply(yu, g, out=t)
    A[5] += np.multiply(xu, g, out=t)
    J *= W
    J *= G  # G J W
    np.add(z, s, out=A[0])
    A[0] *= J
    np.multiply(z, J, out=t)  # G h J W
    A[7] += np.multiply(t, sx, out=g)
    A[8] += np.multiply(t, sy, out=g)


def _plane_area_block(X: np.ndarray, W: np.ndarray, A: np.ndarray | None, sums: np.ndarray, G: float) -> None:
    """:func:`_area_block` on a plane s = a x + b y: the flat kernel on h and the world tangents
    (``PLANE_COMPONENTS``, w = h + s; the area is the world surface's, the lowest height h's),
    and under gravity G integral (h^2 / 2 + h s) J = G integral h (w - h / 2) J with w (the last
    component) the world height. A: the adjoints by those components (the volume's W (Xu x Xv) after the
    tangents when it has them: the world normal, pulled back through w = h + s to the frame's points;
    the frame normal is M^T times it, M = I + e_z (a, b, 0) of determinant 1)."""
    if not G:
        _area_block(X, W, A, sums, 0.0)
        return
    z, xu, yu, _, xv, yv, _, w = X
    _area_block(X[:7], W, None if A is None else A[:-1], sums, 0.0)
    J = xu * yv
    J -= xv * yu
    g = 0.5 * z
    np.subtract(w, g, out=g)
    g *= z
    g *= W  # h (w - h / 2) W
    sums[1] += np.vdot(g, J)
    if A is None:
        return
    g *= G
    A[1] += yv * g
    A[2] -= xv * g
    A[4] -= yu * g
    A[5] += xu * g
    J *= W
    J *= G  # G J W
    np.subtract(w, z, out=A[0])
    A[0] *= J
    np.multiply(z, J, out=A[-1])


def _volume_block(X: np.ndarray, W: np.ndarray, A: np.ndarray | None, sums: np.ndarray) -> None:
    """Add a row block's volume to sums[2]; its adjoints into A.

    X (5, rows, Qu) holds z, x_u, y_u, x_v, y_v (``VOLUME_COMPONENTS``); A receives dV/d(component):
    J W, y_v z W, -x_v z W, -y_u z W, x_u z W.
    """
    z, xu, yu, xv, yv = X
    J = xu * yv
    J -= xv * yu
    zW = z * W
    sums[2] += np.vdot(zW, J)
    if A is None:
        return
    np.multiply(J, W, out=A[0])
    np.multiply(yv, zW, out=A[1])
    np.multiply(xv, zW, out=A[2])
    np.negative(A[2], out=A[2])
    np.multiply(yu, zW, out=A[3])
    np.negative(A[3], out=A[3])
    np.multiply(xu, zW, out=A[4])
