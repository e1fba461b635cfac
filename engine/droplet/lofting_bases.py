"""Basis matrices of one frozen lofting, computed once and shared by every droplet on it.

A solver keeps its lofter (parameters and knots) for many steps, and a resample keeps it while the
chord parameters allow. Every evaluation at fixed parameters - the tangents and normals at the
data points (``dofs``), the fine sampling grids of a resample (``resample``) - is then a product
with the same basis matrices, so they are built once per lofter here instead of going through the
general NurbsSurface evaluation (spans, basis functions, collapsed-edge handling) every time.

The cache is keyed by the lofter's identity and holds it weakly: a lofter nobody uses any more
takes its bases with it.
"""
from __future__ import annotations

import weakref
from functools import cached_property

import numpy as np

from ..loft import Lofter
from ..nurbs.basis import basis_matrices
from ..nurbs.quadrature import span_rule
from .span_products import span_basis

FINE_SAMPLES = 16  # samples per data interval along which a resample measures arc lengths
APEX_AZIMUTHS = 16  # directions whose limit normals are averaged at a collapsed apex (as NurbsSurface)


class LoftingBases:
    """Dense basis matrices of one lofter (shape (m, n), degrees, knots and data parameters).

    Every matrix maps the distinct control points of one direction (nu, or nv folded when the
    direction is periodic) to values at fixed parameters; stacked ones hold the value in [0] and
    the first derivative in [1].
    """

    def __init__(self, lofter: Lofter):
        # no reference to the lofter itself: the cache holds this object as long as the lofter lives
        self.degrees = (lofter.degree_u, lofter.degree_v)
        self.knots = (lofter.knots_u, lofter.knots_v)
        self.sites = lofter.sites
        self.shape = lofter.shape
        self.periodic_v = lofter.periodic_v
        if lofter.periodic_u:
            raise ValueError("lofting_bases: a periodic u direction is not supported (droplet grids close in v)")
        self._rules: dict = {}

    def _basis(self, axis: int, t: np.ndarray, order: int) -> np.ndarray:
        fold = self.shape[1] if axis == 1 and self.periodic_v else None
        return basis_matrices(self.degrees[axis], self.knots[axis], t, order, fold=fold)

    def domain(self, axis: int) -> tuple[float, float]:
        """The knot domain [U[p], U[n]] of direction ``axis`` (0 = u, 1 = v)."""
        p, U = self.degrees[axis], self.knots[axis]
        return float(U[p]), float(U[U.size - p - 1])

    @cached_property
    def data(self) -> tuple[np.ndarray, np.ndarray]:
        """(Bu, Bv): values and first derivatives at the data parameters, (2, m, nu) and (2, n, nv)."""
        return self._basis(0, self.sites[0], 1), self._basis(1, self.sites[1], 1)

    def quadrature(self, axis: int, ng: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Gauss-Legendre nodes and weights with ng points per knot span of direction ``axis`` and
        their span basis (:func:`span_products.span_basis`): (nodes, weights, index, values),
        shared by the energy's rules and the metric that use the same ng."""
        key = (axis, ng)
        if key not in self._rules:
            p, U = self.degrees[axis], self.knots[axis]
            nodes, weights = span_rule(U, p, ng)
            fold = self.shape[1] if axis == 1 and self.periodic_v else None
            self._rules[key] = (nodes, weights) + span_basis(p, U, nodes, ng, fold)
        return self._rules[key]

    @cached_property
    def collocation(self) -> tuple[np.ndarray, np.ndarray]:
        """(Au, Av): the collocation matrices (m, nu) and (n, nv), dense and contiguous: data points
        = Au P Av^T for control points P."""
        Bu, Bv = self.data
        return np.ascontiguousarray(Bu[0]), np.ascontiguousarray(Bv[0])

    @cached_property
    def control_sites(self) -> tuple[np.ndarray, np.ndarray]:
        """The Greville abscissae of the distinct control points of each direction (m,), (n,): the
        average of the p knots after each basis function's first, where its control point acts
        most on the surface (a periodic direction's taken modulo its domain).

        A periodic basis of degree p numbers its functions from (p - 1) / 2 spans before the first
        data parameter, so control column j is not next to data column j there: at degree 3 it
        sits one azimuth step before it, at degree 5 two.
        """
        out = []
        for axis in (0, 1):
            p, U = self.degrees[axis], self.knots[axis]
            count = self.shape[axis]
            sums = np.concatenate([[0.0], np.cumsum(U)])
            g = (sums[p + 1:p + 1 + count] - sums[1:1 + count]) / p  # mean of U[j + 1 .. j + p]
            if axis == 1 and self.periodic_v:
                lo, hi = self.domain(1)
                g = lo + (g - lo) % (hi - lo)
            out.append(g)
        return out[0], out[1]

    @cached_property
    def at_control(self) -> tuple[np.ndarray, np.ndarray]:
        """(Bu, Bv): values and first derivatives at the control points' Greville abscissae,
        (2, m, nu) and (2, n, nv): the surface where each control point acts most."""
        su, sv = self.control_sites
        return self._basis(0, su, 1), self._basis(1, sv, 1)

    @cached_property
    def apex_v(self) -> np.ndarray:
        """Values and first derivatives (2, APEX_AZIMUTHS, nv) at the azimuths of the apex normal:
        mid-points of APEX_AZIMUTHS equal steps around the v domain."""
        lo, hi = self.domain(1)
        s = np.linspace(lo, hi, APEX_AZIMUTHS, endpoint=False) + 0.5 * (hi - lo) / APEX_AZIMUTHS
        return self._basis(1, s, 1)

    @cached_property
    def fine_u(self) -> tuple[np.ndarray, np.ndarray]:
        """(t, B): FINE_SAMPLES (m - 1) + 1 equally spaced u over the domain and the basis (F, nu) there."""
        t = np.linspace(*self.domain(0), FINE_SAMPLES * (self.shape[0] - 1) + 1)
        return t, self._basis(0, t, 0)[0]

    @cached_property
    def fine_v(self) -> tuple[np.ndarray, np.ndarray]:
        """(t, B): FINE_SAMPLES n + 1 equally spaced v over the domain and the basis (F, nv) there."""
        t = np.linspace(*self.domain(1), FINE_SAMPLES * self.shape[1] + 1)
        return t, self._basis(1, t, 0)[0]


_CACHE: "weakref.WeakKeyDictionary[Lofter, LoftingBases]" = weakref.WeakKeyDictionary()


def lofting_bases(lofter: Lofter) -> LoftingBases:
    """The (cached) basis matrices of ``lofter``."""
    bases = _CACHE.get(lofter)
    if bases is None:
        bases = _CACHE[lofter] = LoftingBases(lofter)
    return bases


def tensor(Bu: np.ndarray, P: np.ndarray, Bv: np.ndarray) -> np.ndarray:
    """sum_ab Bu[i, a] P[a, b] Bv[j, b] for control points P (nu, nv, 3), coordinates first: (3, I, J).

    Two BLAS products; the coordinate-first layout is what the cross and dot products downstream
    want (``geometry.fundamental_forms.cross``: contiguous rows per coordinate).
    """
    nu, nv, c = P.shape
    rows = (Bu @ P.reshape(nu, nv * c)).reshape(-1, nv, c)  # (I, nv, c)
    return (rows.transpose(2, 0, 1).reshape(-1, nv) @ Bv.T).reshape(c, rows.shape[0], -1)
