import numpy as np
import pytest

from primitives.dmp import DMP, FirstOrderGoal, GoalSchedule, SecondOrderGoal
from primitives.errors import ShapeError


def test_schedule_is_piecewise_constant():
    g = GoalSchedule.steps([0, 0], (1.0, [1, 1]), (2.0, [3, 0]))
    assert np.array_equal(g.position(np.array([0.5, 1.0, 1.5, 2.5])),
                          [[0, 0], [1, 1], [1, 1], [3, 0]])
    assert np.all(g.velocity(1.5) == 0)
    with pytest.raises(ShapeError, match="goals"):
        GoalSchedule.steps([0, 0], (1.0, [1, 1, 1]))


def test_first_order_filter_closed_form():
    g_old, g_new = np.array([-0.7, 1.22]), np.array([0.8, 1.72])
    filt = FirstOrderGoal(alpha_g=2.0)
    tg = FirstOrderGoal(2.0).filtered(GoalSchedule.steps(g_old, (1.0, g_new)), tau=0.5)
    t = np.linspace(1.0, 3.0, 50)
    expect = g_new + (g_old - g_new) * np.exp(-2.0 * (t - 1.0) / 0.5)[:, None]
    assert np.allclose(tg.position(t), expect, atol=1e-14)
    assert np.allclose(tg.velocity(t), -(2.0 / 0.5) * (expect - g_new))
    assert filt.alpha_g == 2.0


def test_second_order_goal_is_critically_damped_step_response():
    sys = SecondOrderGoal(alpha_z=10.0, beta_z=2.5, tau=1 / np.pi)
    tg = sys.filtered(GoalSchedule.steps([0.5], (3.5, [1.5])), tau=1.0)
    t = np.linspace(3.5, 6.0, 40)
    lam = 5.0 * np.pi  # alpha / (2 tau)
    x = t - 3.5
    assert np.allclose(tg.position(t)[:, 0], 0.5 + 1.0 * (1 - (1 + lam * x) * np.exp(-lam * x)))
    assert np.allclose(tg.velocity(t)[:, 0], lam**2 * x * np.exp(-lam * x))


def test_rollout_goal_filter_matches_closed_form_and_position_converges():
    # plain spring (no forcing): g and y respond to the goal jump as the closed forms say
    dmp = DMP.discrete(1)
    t = np.arange(0.0, 6.0, 1e-3)
    r = dmp.rollout(t, start=[0.0], goal=GoalSchedule.steps([0.0], (1.0, [1.0])),
                    goal_filter=FirstOrderGoal(1.0), tau=1.0)
    g = np.where(t >= 1.0, 1.0 - np.exp(-(t - 1.0)), 0.0)
    assert np.allclose(r.goals[:, 0], g, atol=1e-14)
    # third-order system closed form for alpha_g = 1, lam = 5: y = 1 - sum of modes
    x = np.maximum(t - 1.0, 0.0)
    lam = 5.0
    # y'' + 10 y' + 25 y = 25 g with g = 1 - e^{-x} and y(0) = y'(0) = 0:
    # y = 1 - a e^{-x} + (a - 1) e^{-lam x} + c x e^{-lam x}
    a = 25.0 / (lam - 1.0) ** 2
    c = -(a - lam * (a - 1))
    yexp = 1 - a * np.exp(-x) + (a - 1) * np.exp(-lam * x) + c * x * np.exp(-lam * x)
    assert np.abs(r.positions[:, 0] - yexp).max() < 1e-6
    run = dmp.start(start=[0.0], goal=[0.0], goal_filter=FirstOrderGoal(1.0), tau=1.0)
    ys = []
    for k in range(t.shape[0]):
        ys.append(run.position[0])
        run.step(1e-3, goal=[1.0] if abs(t[k] - 1.0) < 1e-9 else None)
    assert np.abs(np.array(ys) - yexp).max() < 1e-6
