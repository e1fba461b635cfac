"""The solver's metric: an H^1 (Laplace-Beltrami) inner product on control-point motions.

Explicit curvature flow is limited to time steps dt ~ h^2 because the area's Hessian behaves like
the surface Laplacian. Using that Laplacian as the metric of a quasi-Newton method (a Sobolev
gradient) removes the limit: K = integral over the surface of grad(N_a) . grad(N_b) dA + mu N_a N_b,
for the motion fields of the unknowns, approximates the Hessian of E - p V up to lower-order
curvature terms, is sparse, symmetric positive definite, and is factorised once per re-base.
The quadrature is coarse on purpose: K only needs to be spectrally close to the Hessian.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..nurbs.basis import basis_matrices
from ..nurbs.quadrature import span_rule
from .dofs import NormalDofs
from .model import Droplet


def sobolev_metric(droplet: Droplet, dofs: NormalDofs, points_per_span: int | None = None) -> sp.csc_matrix:
    """K (ndof x ndof): Dirichlet energy of the motion field on the current surface plus a mass term.

    The mass weight mu = 2 pi / A_lv + |G| (1/length^2) keeps K definite where the Dirichlet part
    vanishes (rigid motions of a free droplet) and matches the scale of the curvature terms.
    """
    lofter = droplet.lofter
    p = droplet.degree
    nu, nv = droplet.shape
    if points_per_span is None:  # enough for the metric to stay definite at every degree
        points_per_span = max(2, p)
    xu, wu = span_rule(lofter.knots_u, p, points_per_span)
    xv, wv = span_rule(lofter.knots_v, p, points_per_span)
    fold = nv if lofter.periodic_v else None
    Bu0, Bu1 = basis_matrices(p, lofter.knots_u, xu, 1, sparse=True)
    Bv0, Bv1 = basis_matrices(p, lofter.knots_v, xv, 1, fold=fold, sparse=True)
    d = droplet.surface.derivatives_grid(xu, xv, 1)
    su, sv = d[..., 1, 0, :], d[..., 0, 1, :]
    E = np.einsum("...i,...i", su, su).ravel()
    F = np.einsum("...i,...i", su, sv).ravel()
    G = np.einsum("...i,...i", sv, sv).ravel()
    jac = np.sqrt(np.maximum(E * G - F * F, 1e-300))
    w = np.outer(wu, wv).ravel()
    area = float(np.sum(w * jac))
    mu = 2.0 * np.pi / area + abs(droplet.physics.gravity)
    phi0 = sp.kron(Bu0, Bv0, format="csr")
    phiu = sp.kron(Bu1, Bv0, format="csr")
    phiv = sp.kron(Bu0, Bv1, format="csr")
    diag = sp.diags
    K = (phiu.T @ diag(w * G / jac) @ phiu + phiv.T @ diag(w * E / jac) @ phiv
         - phiu.T @ diag(w * F / jac) @ phiv - phiv.T @ diag(w * F / jac) @ phiu
         + mu * (phi0.T @ diag(w * jac) @ phi0))
    K3 = sp.kron(K, sp.identity(3), format="csr")
    return (dofs.MT @ K3 @ dofs.M).tocsc()


class Metric:
    """Factorised metric: ``solve(g)`` applies K^-1 (one sparse LU, reused until the next re-base)."""

    def __init__(self, K: sp.csc_matrix):
        self.K = K
        self._lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A")  # symmetric ordering: least fill

    def solve(self, g: np.ndarray) -> np.ndarray:
        return self._lu.solve(g)
