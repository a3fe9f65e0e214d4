"""The final-velocity DMP: it hits the goal moving, against a closed form and an ODE solver."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from primitives.dmp import DMP
from primitives.dmp.final_velocity import FinalVelocityDMP
from primitives.errors import InvalidParameterError


def quintic(t, T, y0, g, vf):
    """Rest at y0 at t = 0; at g with velocity vf and no acceleration at T (closed form)."""
    a = np.linalg.solve(np.array([[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4],
                                  [6 * T, 12 * T**2, 20 * T**3]]),
                        np.stack([g - y0, vf, np.zeros_like(g)]))
    p = np.stack([t**3, t**4, t**5], 1)
    dp = np.stack([3 * t**2, 4 * t**3, 5 * t**4], 1)
    ddp = np.stack([6 * t, 12 * t**2, 20 * t**3], 1)
    return y0 + p @ a, dp @ a, ddp @ a


T, Y0, G, VF = 0.8, np.array([0.0, 0.2]), np.array([0.6, 0.5]), np.array([1.5, -0.4])


@pytest.fixture
def hit():
    t = np.linspace(0, T, 200)
    y, dy, ddy = quintic(t, T, Y0, G, VF)
    return FinalVelocityDMP.fit(DMP.discrete(2, n_basis=40), t, y, dy, ddy)


def test_rollout_ends_at_the_goal_with_the_final_velocity(hit):
    r = hit.rollout(np.linspace(0, T, 801))
    assert np.allclose(r.position(T), G, atol=2e-3)
    assert np.allclose(r.velocity(T), VF, atol=2e-2)
    # an ordinary DMP fitted to the same movement stops at the goal instead
    t = np.linspace(0, T, 200)
    y, dy, ddy = quintic(t, T, Y0, G, VF)
    still = DMP.discrete(2, n_basis=40).fit(t, y, dy, ddy).rollout(np.linspace(0, 3, 801))
    assert np.allclose(still.velocity(3.0), 0.0, atol=1e-2)


def test_rollout_equals_the_moving_goal_ode_solved_by_solve_ivp(hit):
    d, tr = hit.dmp, hit.dmp.transformation
    goal = hit.goal()
    g_ref = goal.position(0.0)

    def rhs(t, x):
        y, v = x[:2], x[2:]
        f = d.forcing(t, goal=g_ref, forcing_window=False)[0]
        gm = G + VF * (t - T)                  # the paper's moving goal, written out
        a = (tr.alpha_z * (tr.beta_z * (gm - y) + d.tau * VF - d.tau * v) + f) / d.tau**2
        return np.concatenate([v, a])

    ts = np.linspace(0, 1.2, 121)
    sol = solve_ivp(rhs, (0, 1.2), np.concatenate([Y0, [0, 0]]), t_eval=ts, rtol=1e-10,
                    atol=1e-12, max_step=1e-3)
    r = hit.rollout(ts)
    assert np.abs(r.position(ts) - sol.y[:2].T).max() < 1e-5   # the rollout: O(h^2), h = tau/400


def test_new_goal_and_final_velocity_are_hit(hit):
    r = hit.rollout(np.linspace(0, T, 801), goal=[0.7, 0.4], final_velocity=[2.0, 0.0])
    assert np.allclose(r.position(T), [0.7, 0.4], atol=0.03)
    assert np.allclose(r.velocity(T), [2.0, 0.0], atol=0.3)


def test_rhythmic_model_is_refused():
    t = np.linspace(0, 1, 50)
    with pytest.raises(InvalidParameterError, match="discrete"):
        FinalVelocityDMP.fit(DMP.rhythmic(1), t, t)
