"""The online runner's numbers: its clock, exact goal jumps, and step-by-step = batch rollout."""

import numpy as np
import pytest
from dmp_support import dmp_ode

from primitives.dmp import DMP, FirstOrderGoal, GoalSchedule, SecondOrderGoal
from primitives.errors import InvalidParameterError


@pytest.fixture
def fitted(paper_demo):
    t, y, dy, ddy = paper_demo
    return DMP.discrete(2).fit(t, y, dy, ddy)


def _steps(run, dt, n):
    out = [run.position.copy()]
    for _ in range(n):
        out.append(run.step(dt).copy())
    return np.array(out)


def test_the_clock_counts_steps_and_does_not_drift(fitted):
    run = fitted.start()
    for _ in range(1000):
        run.step(1e-3)
    assert run.time == 1000 * 1e-3 == 1.0  # was 1.0000000000000007 (t += dt)
    run.step(2.5e-4)  # a new step size: the count starts again from here
    for _ in range(3):
        run.step(2.5e-4)
    assert run.time == 1.0 + 4 * 2.5e-4


@pytest.mark.parametrize("dt", [1e-3, 7e-4, 2.0**-10, 3.3e-3, 0.0123])
@pytest.mark.parametrize("goal_filter", [None, FirstOrderGoal(2.0), SecondOrderGoal(10.0)])
def test_step_by_step_equals_the_batch_rollout_with_goal_switches(fitted, dt, goal_filter):
    # switches off the grid, the window's end (t0 + tau = 1.1) off it for most dt, and steps
    # coarser than the rollout's largest integration step (tau / 400) for the last two
    sched = GoalSchedule.steps([1.0, 0.5], (0.5123, [2.0, 1.0]), (1.7, [0.0, 0.0]))
    n = int(3.0 / dt)
    times = np.arange(n + 1) * dt
    kw = dict(start=[0, 0], goal=sched, t0=0.1, goal_filter=goal_filter)
    batch = fitted.rollout(times, **kw)
    assert np.abs(_steps(fitted.start(**kw), dt, n) - batch.positions).max() < 1e-9
    online = fitted.rollout(times, coupling=lambda t, p, v: np.zeros(2), **kw)
    assert np.abs(online.positions - batch.positions).max() < 1e-9


def test_a_goal_jump_is_exact_in_the_rollout_not_a_ramp():
    # zero weights: the critically damped step response, from the jump time on (off the grid)
    dmp = DMP.discrete(1, 10)
    times = np.arange(0.0, 2.0, 1e-3)
    ts = 0.4567
    r = dmp.rollout(times, start=[0.0], goal=GoalSchedule.steps([0.0], (ts, [1.0])))
    lam, s = dmp.alpha_z / 2.0, np.maximum(times - ts, 0.0)
    assert np.abs(r.positions[:, 0] - (1 - (1 + lam * s) * np.exp(-lam * s))).max() < 1e-12


def test_rollout_with_goal_jumps_and_window_matches_an_ode_solver(fitted):
    times = np.arange(0.0, 2.5, 1e-3)
    sched = GoalSchedule.steps([1.0, 1.0], (0.7391, [1.5, 0.5]))
    r = fitted.rollout(times, start=[0, 0], goal=sched, t0=0.2005)
    truth = dmp_ode(fitted, times, [0, 0], [1.0, 1.0], t0=0.2005, goal_fn=sched.position,
                    breaks=(0.7391,))
    # the forcing term is linear between nodes (second order); goal and window are exact
    assert np.abs(r.positions - truth).max() < 1e-6


def test_negative_t0_and_late_starts(fitted):
    times = np.arange(-1.0, 1.5, 1e-3)
    batch = fitted.rollout(times, start=[0, 0], goal=[1, 1], t0=-0.5)
    run = fitted.start(start=[0, 0], goal=[1, 1], t0=-0.5, time=-1.0)
    assert np.abs(_steps(run, 1e-3, times.shape[0] - 1) - batch.positions).max() < 1e-9
    late = fitted.start(start=[0, 0], goal=[1, 1], t0=-0.5)  # clock at 0: already moving
    assert late.time == 0.0 and np.isfinite(late.step(1e-3)).all()


@pytest.mark.parametrize("dt", [-1.0, 0.0, float("nan"), float("inf"), 1e300, "a"])
def test_bad_steps_are_refused_by_name(fitted, dt):
    run = fitted.start()
    with pytest.raises(InvalidParameterError, match="dt"):
        run.step(dt)  # -1.0 as a first step was accepted (it was the "no step yet" mark)
    assert run.time == 0.0 and np.array_equal(run.position, [0.0, 0.0])
    assert np.all(np.isfinite(run.step(1e-3)))
