"""The solver's metric K: its quadratic form against an independent quadrature of its definition.

K is assembled in band storage from batched per-span products and a precomputed scatter plan
(``engine/droplet/preconditioner.py``); here w.K.w is recomputed directly from the definition,

    w.K.w = integral (g^ij dF/du_i . dF/du_j + mu |F|^2) dA,  F = sum_a w_a N_a d_a,

with the motion field F as a NURBS surface of its own (control points = the unknowns' motion),
on the same Gauss-Legendre rule, and the factorised solves against a dense solve.
"""
import numpy as np
import pytest

from engine.droplet import bump_perturbation, quartic_dome, spherical_cap
from engine.droplet import preconditioner
from engine.droplet.dofs import NormalDofs
from engine.droplet.preconditioner import Metric, MetricAssembler, SymmetricBand
from engine.nurbs.quadrature import span_rule

CASES = {
    "pinned cap": lambda: bump_perturbation(spherical_cap(10, volume=1.0, base_radius=1.0), 0.08, 0.4),
    "free cap, gravity": lambda: bump_perturbation(
        spherical_cap(9, volume=1.0, contact_line="free", young_angle=70.0, gravity=2.0), 0.08, 0.4),
    "square dome": lambda: quartic_dome(8, degree=2),
}


def _form_by_definition(drop, dofs, w, ng):
    lofter, p = drop.lofter, drop.degree
    xu, wu = span_rule(lofter.knots_u, p, ng)
    xv, wv = span_rule(lofter.knots_v, p, ng)
    d = drop.surface.derivatives_grid(xu, xv, 1)
    su, sv = d[..., 1, 0, :], d[..., 0, 1, :]
    E, F, G = (np.sum(a * b, axis=-1) for a, b in ((su, su), (su, sv), (sv, sv)))
    jac = np.sqrt(E * G - F * F)
    weights = np.outer(wu, wv)
    mu = 2 * np.pi / np.sum(weights * jac) + abs(drop.physics.gravity)
    motion = lofter.surface(dofs.displacement(w, drop.control_points.shape)).derivatives_grid(xu, xv, 1)
    f, fu, fv = motion[..., 0, 0, :], motion[..., 1, 0, :], motion[..., 0, 1, :]
    dot = lambda a, b: np.sum(a * b, axis=-1)
    dirichlet = (G * dot(fu, fu) - 2 * F * dot(fu, fv) + E * dot(fv, fv)) / jac  # g^ij . jac
    return float(np.sum(weights * (dirichlet + mu * dot(f, f) * jac)))


def _dense(K):
    return (K.to_sparse() if isinstance(K, SymmetricBand) else K).toarray()


@pytest.mark.parametrize("name", CASES)
def test_quadratic_form_matches_the_definition(name):
    drop = CASES[name]()
    dofs = NormalDofs(drop)
    assembler = MetricAssembler(drop, dofs)
    K = _dense(assembler.assemble(drop, dofs))
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())
    rng = np.random.default_rng(2)
    for _ in range(3):
        w = rng.standard_normal(dofs.size)
        reference = _form_by_definition(drop, dofs, w, assembler.ng)
        assert w @ K @ w == pytest.approx(reference, rel=1e-10)


def test_banded_and_sparse_paths_agree(monkeypatch):
    """Grids whose band would be too large are assembled as sparse matrices and factorised by
    SuperLU: both paths must give the same matrix and the same solves."""
    drop = CASES["pinned cap"]()
    dofs = NormalDofs(drop)
    banded = MetricAssembler(drop, dofs).assemble(drop, dofs)
    assert isinstance(banded, SymmetricBand)
    monkeypatch.setattr(preconditioner, "_BAND_ENTRIES", 1)
    sparse = MetricAssembler(drop, dofs).assemble(drop, dofs)
    assert not isinstance(sparse, SymmetricBand)
    np.testing.assert_allclose(_dense(banded), _dense(sparse), rtol=0, atol=1e-13 * np.abs(_dense(sparse)).max())
    g = np.random.default_rng(4).standard_normal((dofs.size, 2))
    exact = np.linalg.solve(_dense(sparse), g)
    for K in (banded, sparse):
        np.testing.assert_allclose(Metric(K).solve(g), exact, rtol=1e-9, atol=1e-12 * np.abs(exact).max())


def test_pull_back_is_the_transpose_of_the_motion():
    """dofs.pull_back(grad) must be M^T grad for the map w -> displacement (the gradient identity)."""
    drop = CASES["free cap, gravity"]()
    dofs = NormalDofs(drop)
    rng = np.random.default_rng(6)
    w, grad = rng.standard_normal(dofs.size), rng.standard_normal(drop.control_points.shape)
    lhs = float(np.sum(grad * dofs.displacement(w, drop.control_points.shape)))
    assert lhs == pytest.approx(float(dofs.pull_back(grad) @ w), rel=1e-12)
