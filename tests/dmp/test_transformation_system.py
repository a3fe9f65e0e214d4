import numpy as np
import pytest
from scipy.integrate import solve_ivp

from primitives.dmp import TransformationSystem
from primitives.errors import InvalidParameterError


@pytest.mark.parametrize("beta", [2.5, 1.0, 6.0])  # critically, over- and underdamped
@pytest.mark.parametrize("hold", ["linear", "step"])
def test_exact_propagation_matches_an_ode_solver(beta, hold):
    ts = TransformationSystem(10.0, beta)
    tau = 0.8
    t = np.linspace(0.0, 2.0, 2001)

    def force(t):
        return np.stack([np.sin(3 * t), t**2], axis=-1)

    g = np.array([1.0, -0.5])
    y, v = ts.propagate(t, force(t), np.array([0.2, 0.0]), np.array([0.0, 1.0]), tau,
                        np.broadcast_to(g, (t.shape[0], 2)), hold)

    def rhs(tt, x):
        yy, vv = x[:2], x[2:]
        return np.concatenate([vv, ts.acceleration(yy, vv, g, force(np.array(tt)), tau)])

    sol = solve_ivp(rhs, (0, 2), [0.2, 0.0, 0.0, 1.0], t_eval=t, rtol=1e-11, atol=1e-12)
    assert np.abs(y - sol.y[:2].T).max() < 1e-7
    assert np.abs(v - sol.y[2:].T).max() < 1e-6


def test_non_uniform_grid_and_first_interval():
    ts = TransformationSystem(10.0)
    t = np.concatenate([[0.0], np.cumsum(np.random.default_rng(1).uniform(1e-3, 2e-3, 500))])
    one = np.ones((t.shape[0], 1))
    y, v = ts.propagate(t, 0 * one, np.zeros(1), np.zeros(1), 1.0, one)
    lam = 5.0  # critically damped step response: 1 - (1 + lam t) exp(-lam t)
    assert np.allclose(y[:, 0], 1 - (1 + lam * t) * np.exp(-lam * t), atol=1e-12)


def test_default_beta_is_critical_damping():
    assert TransformationSystem(12.0).beta_z == 3.0
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        TransformationSystem(0.0)


def test_a_held_goal_jump_at_a_sample_is_exact():
    # a unit jump of the goal at t = 0.3 (a sample): the step response from there, no ramp
    ts = TransformationSystem(10.0)
    t = np.arange(0.0, 1.0, 1e-3)
    g = np.where(t >= t[300], 1.0, 0.0)[:, None]
    y, v = ts.propagate(t, 0 * g, np.zeros(1), np.zeros(1), 1.0, g, "step")
    lam, s = 10.0 / 2, np.maximum(t - t[300], 0.0)
    assert np.abs(y[:, 0] - (1 - (1 + lam * s) * np.exp(-lam * s))).max() < 1e-12
    ramp, _ = ts.propagate(t, 0 * g, np.zeros(1), np.zeros(1), 1.0, g, "linear")
    assert np.abs(ramp[:, 0] - y[:, 0]).max() > 1e-5  # the linear hold is first order here
