"""Conditioning against the closed form of a Gaussian built directly with numpy."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives.errors import InvalidParameterError, ShapeError
from primitives.promp import Basis, ConditioningWarning, ProMP


def _promp(seed=0, D=2, K=10, T=1.7):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((D * K, D * K))
    return ProMP(D, K, duration=T, mean=rng.standard_normal(D * K),
                 covariance=0.1 * A @ A.T / (D * K) + 1e-3 * np.eye(D * K))


def _rows(p, t, order):
    """Psi for the times t, rows ordered (time, dimension), built with np.kron."""
    phi = Basis(p.n_basis, p.basis.width).features(np.atleast_1d(t) / p.duration, order)
    phi = phi / p.duration**order
    return np.vstack([np.kron(np.eye(p.n_dims), f[None, :]) for f in phi])


def test_position_and_velocity_via_points_match_the_joint_gaussian():
    p = _promp()
    tv = np.array([0.3, 1.2])
    pos = np.array([[0.4, -0.2], [1.0, 0.5]])
    vel = np.array([[0.0, 2.0]])
    new = p.condition(tv, position=pos, std=0.05)
    new = new.condition(0.9, velocity=vel[0], std=0.1)
    # the same posterior from the joint Gaussian of (y on a grid, observations), in one go
    grid = np.linspace(0, p.duration, 9)
    Ha = _rows(p, grid, 0)
    Hb = np.vstack([_rows(p, tv, 0), _rows(p, 0.9, 1)])
    o = np.concatenate([pos.ravel(), vel.ravel()])
    R = np.diag([0.05**2] * 4 + [0.1**2] * 2)
    mu, S = p.weight_mean, p.weight_covariance
    Sab, Sbb = Ha @ S @ Hb.T, Hb @ S @ Hb.T + R
    mean = Ha @ mu + Sab @ np.linalg.solve(Sbb, o - Hb @ mu)
    cov = Ha @ S @ Ha.T - Sab @ np.linalg.solve(Sbb, Sab.T)
    assert np.allclose(new.mean(grid).ravel(), mean, atol=1e-9)
    got = new.covariance(grid)
    for i in range(grid.size):
        blk = slice(2 * i, 2 * i + 2)
        assert np.allclose(got[i], cov[blk, blk], atol=1e-9)


def test_tight_via_point_is_passed_and_std_shrinks_there():
    p = _promp(1)
    new = p.condition(0.5, position=[2.0, -1.0], std=1e-4)
    assert np.allclose(new.mean(0.5), [2.0, -1.0], atol=1e-3)
    assert np.all(new.std(0.5) < 2e-4) and np.all(p.std(0.5) > 0.05)


def test_nan_leaves_a_dimension_free():
    p = _promp(2)
    new = p.condition(0.5, position=[1.0, np.nan], std=1e-3)
    only = ProMP(1, 10, duration=p.duration, mean=p.weight_mean[:10],
                 covariance=p.weight_covariance[:10, :10]).condition(0.5, position=[1.0], std=1e-3)
    assert np.allclose(new.mean(0.5)[0], only.mean(0.5)[0])
    # the free dimension moves only through its correlation with the constrained one
    c = p.covariance(0.5)
    shift = c[1, 0] / (c[0, 0] + 1e-6) * (1.0 - p.mean(0.5)[0])
    assert new.mean(0.5)[1] == pytest.approx(p.mean(0.5)[1] + shift, rel=1e-6)


def test_conditioning_at_once_equals_one_after_the_other():
    p = _promp(3)
    both = p.condition([0.2, 1.0], position=[[0, 0], [1, 1]], std=0.01)
    seq = p.condition(0.2, position=[0, 0], std=0.01).condition(1.0, position=[1, 1], std=0.01)
    assert np.allclose(both.weight_mean, seq.weight_mean, atol=1e-8)
    assert np.allclose(both.weight_covariance, seq.weight_covariance, atol=1e-8)


def test_samples_follow_the_conditioned_distribution():
    p = _promp(4).condition(0.8, position=[0.0, 0.0], std=0.01)
    t = np.linspace(0, p.duration, 5)
    Y = p.sample(20000, t, seed=0)
    assert np.allclose(Y.mean(axis=0), p.mean(t), atol=0.02)
    assert np.allclose(Y.std(axis=0), p.std(t), rtol=0.05, atol=0.002)
    assert np.array_equal(p.sample(3, t, seed=5), p.sample(3, t, seed=5))


@settings(max_examples=30, deadline=None)
@given(t=st.floats(0.0, 1.7), gap=st.floats(0.01, 10.0), std=st.floats(1e-12, 1e-8),
       seed=st.integers(0, 5))
def test_two_tight_conflicting_values_at_one_time_warn(t, gap, std, seed):
    p = _promp(seed)
    with pytest.warns(ConditioningWarning, match="poorly conditioned"):
        new = p.condition([t, t], position=[[0, 0], [gap, gap]], std=std)
    assert np.all(np.isfinite(new.mean(t)))


def test_bad_conditioning_arguments():
    p = _promp()
    with pytest.raises(InvalidParameterError, match="give a position"):
        p.condition(0.5)
    with pytest.raises(ShapeError, match="position must have shape"):
        p.condition(0.5, position=[1.0, 2.0, 3.0])
    with pytest.raises(InvalidParameterError, match="std must be finite and positive"):
        p.condition(0.5, position=[1.0, 2.0], std=0.0)
    with pytest.raises(InvalidParameterError, match="every via-point value is NaN"):
        p.condition(0.5, position=[np.nan, np.nan])


finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(t=st.lists(st.floats(-1.0, 3.0), min_size=1, max_size=4),
       y=finite, v=finite, std=st.floats(1e-6, 1e3), seed=st.integers(0, 5))
def test_conditioning_never_gives_non_finite_values(t, y, v, std, seed):
    p = _promp(seed)
    k = len(t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConditioningWarning)
        new = p.condition(t, position=np.full((k, 2), y), velocity=np.full((k, 2), v), std=std)
    grid = np.linspace(-0.5, 2.5, 13)
    assert np.all(np.isfinite(new.mean(grid))) and np.all(np.isfinite(new.std(grid)))
    assert np.all(np.isfinite(new.sample(2, grid, seed=0)))


@settings(max_examples=40, deadline=None)
@given(t=st.floats(0.0, 1.7), std=st.floats(1e-3, 10.0), seed=st.integers(0, 5))
def test_a_single_reasonable_via_point_does_not_warn(t, std, seed):
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConditioningWarning)
        _promp(seed).condition(t, position=[0.3, 0.3], std=std)
