"""A FilteredGoal passed as the goal drives the rollout with its filtered value, not its steps.

The truth is an ODE solver run on the DMP's equations with the goal trajectory itself.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import primitives as pm


@pytest.mark.parametrize("filter_", [pm.dmp.FirstOrderGoal(alpha_g=1.0),
                                     pm.dmp.SecondOrderGoal(alpha_z=4.0)])
def test_a_goal_that_switches_after_t0_is_followed_through_its_filter(filter_) -> None:
    t = np.linspace(0.0, 1.0, 100)
    demo = pm.eda.Submovement(start=[0.0, 0.5], goal=[-0.7, 1.2], duration=1.0)
    dmp = pm.dmp.DMP.discrete(n_dims=2).fit(t, demo.position(t), demo.velocity(t),
                                           demo.acceleration(t))
    g_old, g_new = np.array([-0.7, 1.2]), np.array([0.8, 1.7])
    goal = filter_.filtered(pm.dmp.GoalSchedule.steps(g_old, (1.0, g_new)), tau=1.0)
    times = np.arange(0.0, 3.0, 1e-3)
    ref = dmp.rollout(times, start=[0.0, 0.5], goal=goal, tau=1.0, t0=0.5)

    k, d = dmp.transformation.stiffness, dmp.alpha_z

    def rhs(s: float, x: np.ndarray) -> np.ndarray:
        y, v = x[:2], x[2:]
        f = dmp.forcing(np.array([s]), start=[0.0, 0.5], goal=g_old, tau=1.0, t0=0.5)[0]
        g = goal.position(np.array([s]))[0]
        return np.concatenate([v, k * (g - y) - d * v + f])

    sol = solve_ivp(rhs, (0.5, 3.0), [0.0, 0.5, 0.0, 0.0], max_step=1e-3, rtol=1e-10,
                    atol=1e-12, dense_output=True)
    at = times[times >= 0.5]
    np.testing.assert_allclose(ref.position(at), sol.sol(at)[:2].T, atol=1e-5)


def test_the_online_runner_takes_a_filtered_goal_and_equals_the_rollout() -> None:
    t = np.linspace(0.0, 1.0, 100)
    demo = pm.eda.Submovement(start=[0.0, 0.5], goal=[-0.7, 1.2], duration=1.0)
    dmp = pm.dmp.DMP.discrete(n_dims=2).fit(t, demo.position(t), demo.velocity(t),
                                           demo.acceleration(t))
    goal = pm.dmp.FirstOrderGoal(alpha_g=1.0).filtered(
        pm.dmp.GoalSchedule.steps([-0.7, 1.2], (1.0, [0.8, 1.7])), tau=1.0)
    times = np.arange(0.0, 2.0, 1e-3)
    ref = dmp.rollout(times, start=[0.0, 0.5], goal=goal, tau=1.0, t0=0.5).position(times)
    runner = dmp.start(start=[0.0, 0.5], goal=goal, tau=1.0, t0=0.5)
    online = [np.array(runner.step(1e-3)) for _ in times[1:]]
    np.testing.assert_allclose(online, ref[1:], atol=1e-9)
    with pytest.raises(pm.InvalidParameterError, match="FilteredGoal"):
        dmp.start(goal=goal, tau=2.0)
    with pytest.raises(pm.InvalidParameterError, match="goal must be"):
        dmp.start(goal="up")
