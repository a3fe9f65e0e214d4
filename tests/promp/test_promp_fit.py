"""Fitting recovers the distribution the demonstrations were drawn from."""

import numpy as np
import pytest

from primitives.demonstrations import Demonstration
from primitives.errors import InvalidParameterError, ShapeError
from primitives.promp import Basis, ProMP


def _truth(rng, D=2, K=8):
    A = rng.standard_normal((D * K, D * K))
    cov = 0.02 * (A @ A.T) / (D * K) + 1e-4 * np.eye(D * K)  # correlated, across dimensions too
    mu = rng.standard_normal(D * K)
    return mu, cov


def _demos(rng, mu, cov, N, K=8, m=(60, 120), noise=0.0, offset="none"):
    b = Basis(K, offset=offset)
    D = mu.shape[0] // b.size
    W = rng.multivariate_normal(mu, cov, size=N)
    demos, durations = [], []
    for w in W:
        T = rng.uniform(0.6, 1.4)
        t = np.sort(rng.uniform(0, T, rng.integers(*m)))
        t[0], t[-1] = 0.0, T                             # irregular stamps, own duration
        y = b.features(t / T) @ w.reshape(D, -1).T
        demos.append(Demonstration(t, y + noise * rng.standard_normal(y.shape)))
        durations.append(T)
    return demos, np.mean(durations)


def test_ridge_fit_recovers_mean_and_covariance(rng):
    mu, cov = _truth(rng)
    N = 3000
    demos, T = _demos(rng, mu, cov, N)
    p = ProMP(2, 8).fit(demos, ridge=1e-10)
    assert p.duration == pytest.approx(T)
    se = np.sqrt(np.diag(cov) / N)                      # standard error of the sample mean
    assert np.all(np.abs(p.weight_mean - mu) < 5 * se)
    # the sample covariance's entries have standard error ~ sqrt((S_ii S_jj + S_ij^2) / N)
    sd = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov**2) / N)
    assert np.all(np.abs(p.weight_covariance - cov) < 5 * sd + 1e-8)
    # and so at the level of positions, with the cross-covariance between the dimensions
    t = np.linspace(0, p.duration, 7)
    F = np.kron(np.eye(2), Basis(8).features(t / p.duration))  # (2*7, 16), dimension-major
    C = F @ cov @ F.T
    got = p.covariance(t)
    for i in range(7):
        truth = C[np.ix_([i, 7 + i], [i, 7 + i])]
        assert np.allclose(got[i], truth, atol=0.15 * np.abs(truth).max())


def test_em_removes_the_noise_from_the_covariance(rng):
    mu, cov = _truth(rng, D=1, K=6)
    demos, _ = _demos(rng, mu, cov, 400, K=6, m=(10, 14), noise=0.1)
    ridge = ProMP(1, 6).fit(demos)
    em = ProMP(1, 6).fit(demos, method="em")
    t = np.linspace(0.05, 0.95, 10) * em.duration
    F = Basis(6).features(t / em.duration)
    true_var = np.einsum("ms,st,mt->m", F, cov, F)
    err_ridge = np.abs(ridge.std(t)[:, 0] ** 2 - true_var).mean()
    err_em = np.abs(em.std(t)[:, 0] ** 2 - true_var).mean()
    assert err_em < 0.5 * err_ridge                     # ridge adds the noise's share
    assert em.noise[0] == pytest.approx(0.01, rel=0.15)  # the noise variance, 0.1 ** 2


def test_noise_estimate_from_residuals(rng):
    mu, cov = _truth(rng, D=2, K=8)
    demos, _ = _demos(rng, mu, cov, 20, m=(400, 500), noise=0.01)
    p = ProMP(2, 8).fit(demos)
    assert np.allclose(p.noise, 1e-4, rtol=0.1)


def test_ramp_offset_fits_a_linear_drift_exactly(rng):
    t = np.linspace(0, 2, 50)
    demos = [(t, np.column_stack([c + 0.5 * t])) for c in (0.0, 1.0, 2.0)]
    p = ProMP(1, 4, offset="ramp").fit(demos, ridge=0.0, regularization=0.0)
    assert np.allclose(p.mean(t)[:, 0], 1.0 + 0.5 * t, atol=1e-8)
    assert np.allclose(p.std(t)[:, 0], 1.0, atol=1e-6)   # the offsets 0, 1, 2: std 1


def test_one_demonstration_gives_its_shape_and_a_small_covariance():
    t = np.linspace(0, 1, 200)
    p = ProMP(1, 15).fit([(t, np.sin(2 * t))])
    assert np.abs(p.mean(t)[:, 0] - np.sin(2 * t)).max() < 1e-3
    assert np.all(np.isfinite(p.std(t))) and p.std(t).max() < 1e-4


def test_bad_fit_arguments():
    t = np.linspace(0, 1, 20)
    with pytest.raises(ShapeError, match="expected 2"):
        ProMP(2).fit([(t, t)])
    with pytest.raises(InvalidParameterError, match="method"):
        ProMP(1).fit([(t, t)], method="mle")
    with pytest.raises(InvalidParameterError, match="ridge"):
        ProMP(1).fit([(t, t)], ridge=-1.0)
