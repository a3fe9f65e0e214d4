"""Updaters on closed-form costs: the PI^BB formula, convergence on quadratics, seeding."""

from __future__ import annotations

import numpy as np
import pytest

from primitives.errors import InvalidParameterError, UnknownNameError
from primitives.learn.updaters import CMAES, PI2, PIBB, make_updater, reward_weights

D = 5
TARGET = np.array([0.3, -0.7, 1.1, 0.0, 2.0])
INF = np.full(D, np.inf)


def _quadratic(X: np.ndarray) -> np.ndarray:
    return np.sum((X - TARGET) ** 2, axis=1)


def test_pibb_mean_is_the_reward_weighted_average_of_the_formula() -> None:
    u = PIBB(np.zeros(D), np.ones(D), -INF, INF, 6, seed=4)
    X = u.ask()
    c = np.array([3.0, 1.0, 7.0, 2.0, 5.0, 1.5])
    # by hand: w_k = exp(-10 (c_k - 1) / 6), normalised
    w = np.exp(-10 * (c - 1.0) / 6.0)
    w /= w.sum()
    u.tell(X, c)
    assert np.allclose(u.mean, (w[:, None] * X).sum(axis=0), rtol=1e-13, atol=1e-15)
    assert np.allclose(u.sigma, 0.95)
    assert np.allclose(reward_weights(c, 10.0), w)


def test_failed_samples_weigh_nothing() -> None:
    w = reward_weights(np.array([1.0, np.inf, 2.0]), 10.0)
    assert w[1] == 0.0 and np.isclose(w.sum(), 1.0)
    assert np.allclose(reward_weights(np.array([np.inf, np.inf]), 10.0), 0.5)


@pytest.mark.parametrize("method", ["pibb", "cma"])
def test_black_box_updaters_converge_on_a_quadratic(method: str) -> None:
    u = make_updater(method, np.zeros(D), np.ones(D), -INF, INF, 10, 7,
                     {"decay": 0.9} if method == "pibb" else {})
    for _ in range(80):
        X = u.ask()
        u.tell(X, _quadratic(X))
    assert np.linalg.norm(u.mean - TARGET) < 0.05


def test_pi2_uses_per_step_costs_to_update_each_parameter_where_it_acts() -> None:
    # parameter j acts only at step j, and the cost of step j depends on it alone:
    # PI^2 separates the problem and converges; the same total cost as one number is harder
    T = D
    g = np.eye(T)
    u = PI2(np.zeros(D), np.ones(D), -INF, INF, 10, 3, activations=g, decay=0.9)
    for _ in range(40):
        X = u.ask()
        steps = (X - TARGET) ** 2  # (K, T): r_{k,j} = (theta_kj - target_j)^2
        u.tell(X, steps.sum(axis=1), steps)
    assert np.linalg.norm(u.mean - TARGET) < 0.05


def test_bounds_clip_the_samples() -> None:
    lo, hi = np.full(D, -0.1), np.full(D, 0.1)
    for cls in (PIBB, CMAES):
        X = cls(np.zeros(D), np.ones(D), lo, hi, 20, 1).ask()
        assert X.min() >= -0.1 and X.max() <= 0.1


def test_same_seed_same_samples_even_seed_zero_for_cma() -> None:
    a = CMAES(np.zeros(D), np.ones(D), -INF, INF, 8, 0)
    b = CMAES(np.zeros(D), np.ones(D), -INF, INF, 8, 0)
    assert np.array_equal(a.ask(), b.ask())
    c = CMAES(np.zeros(D), np.ones(D), -INF, INF, 8, 1)
    assert not np.array_equal(a.ask(), c.ask())


def test_unknown_options_and_methods_are_refused() -> None:
    with pytest.raises(InvalidParameterError, match=r"unknown option\(s\) \['hh'\]"):
        make_updater("pibb", np.zeros(D), np.ones(D), -INF, INF, 10, 0, {"hh": 1})
    with pytest.raises(InvalidParameterError, match="unknown cma option"):
        CMAES(np.zeros(D), np.ones(D), -INF, INF, 8, 0, cma_options={"popsiz": 3})
    with pytest.raises(UnknownNameError, match="pibb"):
        make_updater("pi3", np.zeros(D), np.ones(D), -INF, INF, 10, 0, {})
    with pytest.raises(InvalidParameterError, match="samples"):
        PIBB(np.zeros(D), np.ones(D), -INF, INF, 1, 0)
    with pytest.raises(InvalidParameterError, match="seed"):
        PIBB(np.zeros(D), np.ones(D), -INF, INF, 4, -1)
