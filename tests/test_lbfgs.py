"""The compact L-BFGS against the textbook two-loop recursion (Nocedal & Wright Alg. 7.4)."""
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from engine.droplet.solvers.lbfgs import MetricLBFGS


class _Metric:
    def __init__(self, K):
        self.K = K
        self._lu = spla.splu(K.tocsc())

    def solve(self, g):
        return self._lu.solve(g)


def _two_loop(pairs, K, G, gamma=None):
    """H G with H0 = gamma K^-1, gamma = s.y / y.K^-1 y of the newest pair unless given."""
    Q = G.copy()
    alphas = []
    for s, y in reversed(pairs):
        alpha = (s @ Q) / (s @ y)
        alphas.append(alpha)
        Q -= np.outer(y, alpha)
    s, y = pairs[-1]
    if gamma is None:
        gamma = (s @ y) / (y @ np.linalg.solve(K, y))
    R = gamma * np.linalg.solve(K, Q)
    for (s, y), alpha in zip(pairs, reversed(alphas)):
        beta = (y @ R) / (s @ y)
        R += np.outer(s, alpha - beta)
    return R


def test_compact_form_equals_the_two_loop_recursion():
    rng = np.random.default_rng(0)
    n = 40
    A = rng.standard_normal((n, n))
    K = sp.csr_matrix(A @ A.T + n * np.eye(n))
    Hess = np.diag(rng.uniform(1, 10, n))  # the quadratic whose curvature the pairs sample
    metric = _Metric(K)
    lbfgs = MetricLBFGS(memory=4)
    x = rng.standard_normal(n)
    a_dir = rng.standard_normal(n)
    pairs = []
    for step in range(7):
        g, a = Hess @ x, a_dir + 0.1 * x  # gradients of the objective and of a constraint
        G = np.column_stack([g, a])
        HG = lbfgs.apply(metric, G)
        if pairs:
            np.testing.assert_allclose(HG, _two_loop(pairs[-4:], K.toarray(), G), rtol=1e-9, atol=1e-12)
        else:
            np.testing.assert_allclose(HG, np.linalg.solve(K.toarray(), G), rtol=1e-9)
        lam = 0.3
        s = -0.1 * HG[:, 0]
        x_new = x + s
        y = (Hess @ x_new - g) - lam * ((a_dir + 0.1 * x_new) - a)
        lbfgs.remember(s, y, lam)
        pairs.append((s, y))
        x = x_new
    assert len(lbfgs) == 4  # the pair of the last step waits for the next apply


def test_pairs_without_positive_curvature_are_skipped():
    lbfgs = MetricLBFGS(memory=3)
    metric = _Metric(sp.identity(3, format="csr"))
    lbfgs.apply(metric, np.eye(3)[:, :2])
    lbfgs.remember(np.array([1.0, 0, 0]), np.array([-1.0, 0, 0]), 0.0)
    lbfgs.apply(metric, np.eye(3)[:, :2])
    assert len(lbfgs) == 0


def test_masked_metric_is_the_inverse_of_the_free_block():
    """Pinned contact points: the solver's metric solve on the free unknowns F is K_FF^-1 (the
    metric of the subspace it iterates in; checked against a dense solve of that block) and zero
    on the pinned ones, for one column and for two."""
    from engine.droplet.preconditioner import Metric
    from engine.droplet.solvers.equilibrium import _MaskedMetric
    rng = np.random.default_rng(3)
    n = 40
    A = sp.random(n, n, density=0.15, random_state=4)
    K = sp.csc_matrix(A @ A.T + sp.identity(n) * 2.0)
    free = np.ones(n)
    free[[3, 17, 18, 39]] = 0.0
    masked = _MaskedMetric(Metric(K), free)
    F = np.flatnonzero(free)
    G = rng.normal(size=(n, 2))
    expected = np.zeros((n, 2))
    expected[F] = np.linalg.solve(K.toarray()[np.ix_(F, F)], G[F])
    np.testing.assert_allclose(masked.solve(G), expected, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(masked.solve(G[:, 0]), expected[:, 0], rtol=1e-10, atol=1e-12)


def test_pairs_kept_across_a_new_metric_use_it():
    """A resampled grid keeps the stored pairs (``carried``, here unmoved) under its new metric: H G is then the
    two-loop recursion of the same pairs with H0 = K_new^-1 (unscaled until a pair of the new grid
    arrives), not with the old K; the next pair brings back gamma = s.y / y.K^-1 y."""
    rng = np.random.default_rng(5)
    n = 30
    A, B = rng.standard_normal((2, n, n))
    K_old = sp.csr_matrix(A @ A.T + n * np.eye(n))
    K_new = sp.csr_matrix(B @ B.T + n * np.eye(n))
    Hess = np.diag(rng.uniform(1, 10, n))
    lbfgs = MetricLBFGS(memory=3)
    x, pairs = rng.standard_normal(n), []
    for _ in range(5):
        G = np.column_stack([Hess @ x, np.ones(n)])
        s = -0.1 * lbfgs.apply(_Metric(K_old), G)[:, 0]
        lbfgs.remember(s, Hess @ s, 0.0)
        pairs.append((s, Hess @ s))
        x = x + s
    lbfgs.apply(_Metric(K_old), np.column_stack([Hess @ x, np.ones(n)]))  # stores the last pair
    assert lbfgs.fits(n) and not lbfgs.fits(n + 1)
    lbfgs.carried(lambda rows: rows, _Metric(K_new))
    G = rng.standard_normal((n, 2))
    np.testing.assert_allclose(lbfgs.apply(_Metric(K_new), G), _two_loop(pairs[-3:], K_new.toarray(), G, 1.0),
                               rtol=1e-9, atol=1e-12)
    assert not np.allclose(lbfgs.apply(_Metric(K_new), G), _two_loop(pairs[-3:], K_old.toarray(), G, 1.0), rtol=1e-3)
    s = rng.standard_normal(n)
    lbfgs.remember(s, Hess @ s, 0.0)
    pairs.append((s, Hess @ s))
    G = G + np.column_stack([Hess @ s, np.zeros(n)])  # the gradients at the step's end: y = their change
    np.testing.assert_allclose(lbfgs.apply(_Metric(K_new), G), _two_loop(pairs[-3:], K_new.toarray(), G),
                               rtol=1e-9, atol=1e-12)
