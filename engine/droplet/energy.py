"""The droplet's energy, volume and their exact gradients with respect to the control points.

E = A_lv - integral over the base of cos(theta_Y) dA + G * integral(z dV), all by Gauss-Legendre
per knot span on the NURBS itself (no mesh):

- A_lv = integral |Su x Sv| du dv;
- V = integral z (x_u y_v - x_v y_u) du dv (divergence theorem; the base z = 0 adds nothing), a
  cubic polynomial of the control points, exact with ceil(3p / 2) points per span;
- G * integral(z dV) = G * integral (z^2 / 2)(x_u y_v - x_v y_u) du dv, likewise;
- the wetting term from the contact line C: -cos(theta_Y) A_sl with A_sl = 1/2 closed integral of
  (x y' - y x'), or, for a Young angle that varies over the substrate, the base integral of
  cos(theta_Y) taken radially from the base centre, whose gradient is the boundary integral
  -closed integral of cos(theta_Y(C)) N_l (y', -x') dv.

Control points are the distinct ones, shape (nu, nv, 3) (a periodic direction is folded), so
the gradients are exact derivatives of exactly the numbers reported. Fields on the quadrature
grid use the layout (Qu, 3, Qv) so that every product is one BLAS call.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..nurbs.basis import basis_matrices
from ..nurbs.quadrature import span_rule
from .model import Droplet, Physics

_RADIAL_POINTS = 24  # Gauss-Legendre points from the base centre to the contact line


def volume_points_per_span(degree: int) -> int:
    """Points per span that integrate the volume integrand (degree 3p - 1) exactly."""
    return -(-3 * degree // 2)


@dataclass
class Fields:
    """Surface S, Su and Sv at the quadrature nodes, each (Qv, 3, Qu): node (u_i, v_j) at [j, :, i].

    They are linear in the control points, so the fields of P + t D are ``a.plus(b, t)``: a line
    search needs no new products.
    """
    S: np.ndarray
    Su: np.ndarray
    Sv: np.ndarray

    def plus(self, other: "Fields", t: float) -> "Fields":
        return Fields(self.S + t * other.S, self.Su + t * other.Su, self.Sv + t * other.Sv)


@dataclass
class Evaluation:
    """Energy terms at one set of control points, with gradients (nu, nv, 3) when requested."""
    area: float
    volume: float
    gravity_term: float
    wetting_term: float
    base_area: float
    grad_energy: np.ndarray | None = None
    grad_volume: np.ndarray | None = None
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
        if droplet.layout == "polar":
            x, w = span_rule(lofter.knots_v, p, points_per_span)
            B = basis_matrices(p, lofter.knots_v, x, 1, fold=nv)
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

    ``points_per_span`` defaults to the count that makes the volume exact.
    """

    def __init__(self, droplet: Droplet, points_per_span: int | None = None):
        lofter = droplet.lofter
        p = droplet.degree
        self.layout = droplet.layout
        self.shape = droplet.shape
        ng = volume_points_per_span(p) if points_per_span is None else int(points_per_span)
        nu, nv = self.shape
        xu, self.wu = span_rule(lofter.knots_u, p, ng)
        xv, self.wv = span_rule(lofter.knots_v, p, ng)
        fold_v = nv if lofter.periodic_v else None
        self.Bu0, self.Bu1 = basis_matrices(p, lofter.knots_u, xu, 1, sparse=True)  # (Qu, nu)
        self.Bv0, self.Bv1 = basis_matrices(p, lofter.knots_v, xv, 1, fold=fold_v, sparse=True)  # (Qv, nv)
        self.Bu0T, self.Bu1T = self.Bu0.T.tocsr(), self.Bu1.T.tocsr()
        self.Bv0T, self.Bv1T = self.Bv0.T.tocsr(), self.Bv1.T.tocsr()
        self.nodes_u, self.nodes_v = xu, xv
        self.W = self.wv[:, None] * self.wu[None, :]  # (Qv, Qu): node (u_i, v_j) at [j, i]
        self.boundary = _Boundary(droplet, ng)
        if self.layout == "polar":  # the contact row u = 1 at the data azimuths, for per-step angles
            end = np.array([lofter.knots_u[-1]])
            self._line_u = basis_matrices(p, lofter.knots_u, end, 1)[:, 0]  # (2, nu)
            self._line_v = basis_matrices(p, lofter.knots_v, lofter.sites[1], 1, fold=fold_v)  # (2, n, nv)

    def contact_angles(self, P: np.ndarray) -> np.ndarray:
        """Contact angles (radians) at the contact-line data points of a polar grid, from P directly."""
        # einsum, not BLAS: these products are tiny, and a threaded BLAS call costs more than them
        row0 = np.einsum("k,klc->lc", self._line_u[0], P)  # (nv, 3): S(1, .) control row
        row1 = np.einsum("k,klc->lc", self._line_u[1], P)  # d/du at u = 1
        su = np.einsum("jl,lc->jc", self._line_v[0], row1)
        sv = np.einsum("jl,lc->jc", self._line_v[1], row0)
        n = np.cross(su, sv)
        return np.arctan2(np.hypot(n[:, 0], n[:, 1]), n[:, 2])

    # ------------------------------------------------------------------ forward
    def fields(self, P: np.ndarray) -> Fields:
        """S, Su, Sv at the nodes from control points (nu, nv, 3): banded sparse products only."""
        nu, nv = self.shape
        flat = np.ascontiguousarray(P).reshape(nu, nv * 3)
        out = []
        for Bu in (self.Bu0, self.Bu1):
            T = (Bu @ flat).reshape(-1, nv, 3).transpose(1, 2, 0).reshape(nv, -1)  # (nv, 3 Qu)
            out.append(T)
        Qu = self.nodes_u.size
        S = (self.Bv0 @ out[0]).reshape(-1, 3, Qu)
        Sv = (self.Bv1 @ out[0]).reshape(-1, 3, Qu)
        Su = (self.Bv0 @ out[1]).reshape(-1, 3, Qu)
        return Fields(S=S, Su=Su, Sv=Sv)

    def _backprop(self, dSu: np.ndarray, dSv: np.ndarray, dSz: np.ndarray) -> np.ndarray:
        """Gradients of the energy and the volume with respect to P, shape (2, nu, nv, 3).

        Inputs (weights included) are the derivatives by the nodal fields, only where non-zero:
        dSu, dSv of shape (Qv, 5, Qu) hold energy x, y, z and volume x, y (the volume has no z part
        there); dSz of shape (Qv, 2, Qu) the derivatives by S_z of energy (gravity) and volume.
        """
        nu, nv = self.shape
        Qv, Qu = self.W.shape
        V0 = np.zeros((nv, 6, Qu))
        V0[:, :5] = (self.Bv1T @ dSv.reshape(Qv, -1)).reshape(nv, 5, Qu)
        V0[:, 2::3] += (self.Bv0T @ dSz.reshape(Qv, -1)).reshape(nv, 2, Qu)
        V1 = np.zeros((nv, 6, Qu))
        V1[:, :5] = (self.Bv0T @ dSu.reshape(Qv, -1)).reshape(nv, 5, Qu)
        to_u = lambda V: V.transpose(2, 0, 1).reshape(Qu, nv * 6)
        out = self.Bu0T @ to_u(V0) + self.Bu1T @ to_u(V1)  # (nu, nv * 6)
        return out.reshape(nu, nv, 2, 3).transpose(2, 0, 1, 3)

    def evaluate(self, P: np.ndarray, physics: Physics, gradient: bool = True,
                 fields: Fields | None = None) -> Evaluation:
        """Energy terms at control points P (nu, nv, 3); gradients too unless ``gradient=False``.

        ``fields`` may pass the precomputed fields of P (the line search's linear combinations).
        Without the gradient the intermediate arrays are kept, so ``add_gradient`` can complete an
        accepted trial later without repeating the forward pass.
        """
        f = self.fields(P) if fields is None else fields
        W = self.W
        (xu, yu, zu), (xv, yv, zv) = f.Su.transpose(1, 0, 2), f.Sv.transpose(1, 0, 2)
        nx, ny, J = yu * zv - zu * yv, zu * xv - xu * zv, xu * yv - xv * yu  # Su x Sv; J = its z
        dA = np.sqrt(nx * nx + ny * ny + J * J)
        z = f.S[:, 2]
        zW = z * W
        zJW = zW * J
        area = float(np.sum(W * dA))
        volume = float(np.sum(zJW))
        G = physics.gravity
        gravity_term = 0.5 * G * float(np.sum(z * zJW))
        wetting, base_area = self._wetting(P, physics)
        out = Evaluation(area, volume, gravity_term, wetting, base_area)
        out._pending = (P, physics, f, nx, ny, J, dA, z, zW)
        if gradient:
            self.add_gradient(out)
        return out

    def add_gradient(self, ev: Evaluation) -> Evaluation:
        """Fill ``grad_energy`` and ``grad_volume`` of an evaluation made without them."""
        if ev.grad_energy is not None:
            return ev
        P, physics, f, nx, ny, J, dA, z, zW = ev._pending
        W = self.W
        G = physics.gravity
        (xu, yu, zu), (xv, yv, zv) = f.Su.transpose(1, 0, 2), f.Sv.transpose(1, 0, 2)
        inv = W / np.where(dA > 0, dA, 1.0)
        mx, my, mz = nx * inv, ny * inv, J * inv  # W * unit normal
        # d|n|/dSu = Sv x n, d|n|/dSv = n x Su; dJ/dSu = (y_v, -x_v, 0), dJ/dSv = (-y_u, x_u, 0)
        dSu = np.empty((z.shape[0], 5, z.shape[1]))
        dSv = np.empty_like(dSu)
        dSu[:, 0] = yv * mz - zv * my
        dSu[:, 1] = zv * mx - xv * mz
        dSu[:, 2] = xv * my - yv * mx
        dSv[:, 0] = my * zu - mz * yu
        dSv[:, 1] = mz * xu - mx * zu
        dSv[:, 2] = mx * yu - my * xu
        np.multiply(yv, zW, out=dSu[:, 3])
        np.multiply(xv, -zW, out=dSu[:, 4])
        np.multiply(yu, -zW, out=dSv[:, 3])
        np.multiply(xu, zW, out=dSv[:, 4])
        if G:
            gz = 0.5 * G * z * zW
            dSu[:, 0] += yv * gz
            dSu[:, 1] -= xv * gz
            dSv[:, 0] -= yu * gz
            dSv[:, 1] += xu * gz
        dSz = np.empty((z.shape[0], 2, z.shape[1]))
        np.multiply(J, G * zW, out=dSz[:, 0])
        np.multiply(J, W, out=dSz[:, 1])
        grads = self._backprop(dSu, dSv, dSz)
        ev.grad_energy = grads[0] + self._wetting_gradient(P, physics)
        ev.grad_volume = grads[1]
        ev._pending = None
        return ev

    def _wetting(self, P: np.ndarray, physics: Physics) -> tuple[float, float]:
        """Wetting energy -integral(cos theta_Y dA) over the base, and the base area."""
        base_area = 0.0
        for _, _, w, C, T in self.boundary.curves(P):
            base_area += 0.5 * float(np.sum(w * (C[:, 0] * T[:, 1] - C[:, 1] * T[:, 0])))
        if physics.young_angle_field is not None:
            return -self._base_integral(P, physics), base_area
        return -float(np.cos(np.radians(physics.young_angle))) * base_area, base_area

    def _wetting_gradient(self, P: np.ndarray, physics: Physics) -> np.ndarray:
        """d/dP_l of -integral over the base of f = -closed integral f(C) N_l (y', -x') dv, f = cos theta_Y."""
        grad = np.zeros(P.shape)
        for index, B, w, C, T in self.boundary.curves(P):
            f = physics.cos_young(C[:, 0], C[:, 1])
            normal_flux = np.stack([T[:, 1], -T[:, 0], np.zeros(len(C))], axis=1)
            np.add.at(grad.reshape(-1, 3), index, -(B[0].T @ ((w * f)[:, None] * normal_flux)))
        return grad

    def _base_integral(self, P: np.ndarray, physics: Physics) -> float:
        """integral over the base of cos(theta_Y(x, y)), radially from the base centre c.

        With B(t, s) = c + t (C(s) - c): dA = t ((C - c) x C')_z dt ds, exact for a star-shaped base.
        """
        C, T, w = self.boundary.sample(P)
        c = C[:, :2].mean(axis=0)
        t, wt = np.polynomial.legendre.leggauss(_RADIAL_POINTS)
        t, wt = 0.5 * (t + 1.0), 0.5 * wt
        R = C[:, :2] - c
        jac = R[:, 0] * T[:, 1] - R[:, 1] * T[:, 0]
        X = c[0] + t[:, None] * R[None, :, 0]
        Y = c[1] + t[:, None] * R[None, :, 1]
        f = physics.cos_young(X, Y)
        return float(np.sum((wt * t)[:, None] * f * (w * jac)[None, :]))

    # ------------------------------------------------------------------ volume along a direction
    def volume_cubic(self, P: np.ndarray, D: np.ndarray) -> np.ndarray:
        """Coefficients c0..c3 with V(P + t D) = c0 + c1 t + c2 t^2 + c3 t^3 (V is cubic in P)."""
        return self.volume_cubic_fields(self.fields(P), self.fields(D))

    def volume_cubic_fields(self, a: Fields, b: Fields) -> np.ndarray:
        """The same from the fields a of P and b of D."""
        return VolumeCubic(self.W, b).coefficients(a.S[:, 2], a.Su[:, 0], a.Su[:, 1], a.Sv[:, 0], a.Sv[:, 1])


class VolumeCubic:
    """V(X + t D) = c0 + c1 t + c2 t^2 + c3 t^3 for a fixed direction D (fields FD) and any X.

    With J(t) = (x_u + t dx_u)(y_v + t dy_v) - (x_v + t dx_v)(y_u + t dy_u) = j0 + j1 t + j2 t^2 and
    z(t) = z0 + t dz, V = integral z J. The parts of D alone (dz, j2, c3) are computed once, so each
    X costs only the five components of its fields that enter the volume.
    """

    def __init__(self, W: np.ndarray, FD: Fields):
        self.W = W
        self.bz = FD.S[:, 2]
        self.bxu, self.byu = FD.Su[:, 0], FD.Su[:, 1]
        self.bxv, self.byv = FD.Sv[:, 0], FD.Sv[:, 1]
        self.Wbz = W * self.bz
        j2 = self.bxu * self.byv - self.bxv * self.byu
        self.Wj2 = W * j2
        self.c3 = float(np.sum(self.Wbz * j2))

    def coefficients(self, z0, xu, yu, xv, yv) -> np.ndarray:
        """c0..c3 for X whose fields have these components at the nodes."""
        j0 = xu * yv - xv * yu
        j1 = xu * self.byv + self.bxu * yv - xv * self.byu - self.bxv * yu
        Wz0 = self.W * z0
        return np.array([float(np.sum(Wz0 * j0)), float(np.sum(Wz0 * j1) + np.sum(self.Wbz * j0)),
                         float(np.sum(z0 * self.Wj2) + np.sum(self.Wbz * j1)), self.c3])


class VolumeLine(VolumeCubic):
    """The volume along a line search with exact restoration: V(P + alpha Dp + t D), with D fixed.

    All fields are linear in the control points, so a trial alpha needs no new products: only the
    five components of F + alpha Fp that enter the volume.
    """

    def __init__(self, model: "EnergyModel", F: Fields, Fp: Fields, FD: Fields):
        super().__init__(model.W, FD)
        self.F, self.Fp, self.FD = F, Fp, FD

    def offset(self, alpha: float, target: float) -> float:
        """t with V(P + alpha Dp + t D) = target (NaN if the cubic has no real root)."""
        F, Fp = self.F, self.Fp
        parts = [F.S[:, 2] + alpha * Fp.S[:, 2]] + [getattr(F, n)[:, c] + alpha * getattr(Fp, n)[:, c]
                                                  for n, c in (("Su", 0), ("Su", 1), ("Sv", 0), ("Sv", 1))]
        return solve_cubic_nearest(self.coefficients(*parts), target)

    def fields(self, alpha: float, t: float) -> Fields:
        """Fields of P + alpha Dp + t D."""
        F, Fp, FD = self.F, self.Fp, self.FD
        out = []
        for name in ("S", "Su", "Sv"):
            a = getattr(F, name) + alpha * getattr(Fp, name)
            a += t * getattr(FD, name)
            out.append(a)
        return Fields(*out)


def solve_cubic_nearest(coeffs: np.ndarray, target: float) -> float:
    """The real root t of c0 + c1 t + c2 t^2 + c3 t^3 = target closest to 0 (NaN if none)."""
    c = np.array(coeffs, dtype=float)
    c[0] -= target
    scale = np.abs(c).max()
    if scale == 0:
        return 0.0
    c /= scale
    while len(c) > 1 and abs(c[-1]) < 1e-14:
        c = c[:-1]
    if len(c) == 1:
        return np.nan
    roots = np.roots(c[::-1])
    real = roots[np.abs(roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(roots.real))].real
    if real.size == 0:
        return np.nan
    t = real[np.argmin(np.abs(real))]
    for _ in range(2):  # polish in the original scaling
        f = np.polyval(c[::-1], t)
        df = np.polyval(np.polyder(c[::-1]), t)
        if df != 0:
            t -= f / df
    return float(t)
