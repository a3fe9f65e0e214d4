import numpy as np
import pytest
from scipy.integrate import solve_ivp

from primitives.dmp import TransformationSystem
from primitives.errors import InvalidParameterError


def test_exact_propagation_matches_an_ode_solver():
    ts = TransformationSystem(10.0, 2.5)
    tau = 0.8
    t = np.linspace(0.0, 2.0, 2001)

    def force(t):
        return np.stack([np.sin(3 * t), t**2], axis=-1)

    g = np.array([1.0, -0.5])
    u = g + force(t) / ts.stiffness
    y, v = ts.propagate(t, u, np.array([0.2, 0.0]), np.array([0.0, 1.0]), tau)

    def rhs(tt, x):
        yy, vv = x[:2], x[2:]
        return np.concatenate([vv, ts.acceleration(yy, vv, g, force(np.array(tt)), tau)])

    sol = solve_ivp(rhs, (0, 2), [0.2, 0.0, 0.0, 1.0], t_eval=t, rtol=1e-11, atol=1e-12)
    assert np.abs(y - sol.y[:2].T).max() < 1e-7
    assert np.abs(v - sol.y[2:].T).max() < 1e-6


def test_non_uniform_grid_and_first_interval():
    ts = TransformationSystem(10.0)
    t = np.concatenate([[0.0], np.cumsum(np.random.default_rng(1).uniform(1e-3, 2e-3, 500))])
    u = np.ones((t.shape[0], 1))
    y, v = ts.propagate(t, u, np.zeros(1), np.zeros(1), 1.0)
    lam = 5.0  # critically damped step response: 1 - (1 + lam t) exp(-lam t)
    assert np.allclose(y[:, 0], 1 - (1 + lam * t) * np.exp(-lam * t), atol=1e-12)


def test_default_beta_is_critical_damping():
    assert TransformationSystem(12.0).beta_z == 3.0
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        TransformationSystem(0.0)
