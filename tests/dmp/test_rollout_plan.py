"""The plans kept per rollout grid: the same rollout bit for bit as the general path."""

import threading

import numpy as np
import pytest

from primitives.dmp import DMP, GoalSchedule
from primitives.dmp import rollout_plan as plan_module
from primitives.trajectory import Constant

FIELDS = ("times", "positions", "velocities", "accelerations", "phases", "goals", "forcing")


def _dmp(rng, n=3, n_basis=8, kind="discrete"):
    base = DMP.discrete(n, n_basis) if kind == "discrete" else DMP.rhythmic(n, n_basis, tau=0.3)
    return DMP(base.canonical, base.forcing_term, base.transformation,
               rng.normal(size=(n, n_basis)) * 300.0, base.tau, rng.normal(size=n),
               rng.normal(size=n))


def _same(a, b):
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape and np.array_equal(x, y), name
        assert np.array_equal(np.signbit(x), np.signbit(y)), name
        assert x.flags.c_contiguous == y.flags.c_contiguous and not x.flags.writeable, name


def _grids():
    rng = np.random.default_rng(3)
    return {
        "ms": np.arange(1500) * 1e-3,
        "coarse": np.arange(76) * 0.02,
        "late": 0.5 + np.arange(600) * 1e-3,
        "irregular": np.cumsum(rng.uniform(1e-4, 3e-3, 700)),
    }


@pytest.mark.parametrize("kind", ["discrete", "rhythmic"])
@pytest.mark.parametrize("grid", sorted(_grids()))
@pytest.mark.parametrize("t0", [0.0, 0.2, 0.7])
def test_a_constant_goal_on_a_plan_is_the_general_path_bit_for_bit(kind, grid, t0):
    # a Constant trajectory as the goal takes the general path (goal evaluated on the nodes)
    rng = np.random.default_rng(7)
    d = _dmp(rng, kind=kind)
    ts = _grids()[grid]
    for window in (True, False):
        for _ in range(3):  # the second and third rollouts run on the kept plan
            g = rng.normal(size=3)
            y0, v0 = rng.normal(size=3), rng.normal(size=3)
            kw = dict(t0=t0, start=y0, start_velocity=v0, forcing_window=window)
            fast = d.rollout(ts, goal=g, **kw)
            _same(fast, d.rollout(ts, goal=Constant(g), **kw))


@pytest.mark.parametrize("t0", [0.0, 0.2])
def test_a_plan_with_zero_weights_is_the_critically_damped_closed_form(t0):
    # tau z' = alpha (beta (g - y) - z), tau y' = z with beta = alpha / 4, from rest at y0:
    # y(t) = g + (y0 - g) (1 + w s) e^(-w s), w = alpha / (2 tau), s = t - t0
    d = DMP.discrete(2, 8)
    ts = np.arange(1500) * 1e-3
    g, y0 = np.array([1.0, -0.5]), np.array([0.2, 0.3])
    w = d.alpha_z / (2 * d.tau)
    s = np.clip(ts - t0, 0.0, None)[:, None]
    for _ in range(2):  # built, then on the kept plan
        r = d.rollout(ts, goal=g, start=y0, t0=t0)
        np.testing.assert_allclose(r.positions, g + (y0 - g) * (1 + w * s) * np.exp(-w * s),
                                   rtol=0, atol=1e-12)


def test_a_goal_schedule_of_one_constant_goal_rolls_out_as_that_goal():
    d = _dmp(np.random.default_rng(2))
    ts = np.arange(1500) * 1e-3
    g = np.array([0.3, -1.0, 2.0])
    _same(d.rollout(ts, goal=g, t0=0.2), d.rollout(ts, goal=GoalSchedule.constant(g), t0=0.2))


def test_zero_weights_end_the_window_without_a_jump():
    # the forcing term is zero at t0 + tau: no run starts there (the other list of runs)
    d = DMP.discrete(2, 8)
    ts = np.arange(1500) * 1e-3
    g = np.array([1.0, -0.0])
    _same(d.rollout(ts, goal=g, t0=0.2), d.rollout(ts, goal=Constant(g), t0=0.2))


def test_a_kept_plan_answers_only_for_its_own_grid():
    # same length, same ends, other times in between: another plan, the fresh result
    rng = np.random.default_rng(1)
    d = _dmp(rng)
    a = np.arange(1500) * 1e-3
    b = a.copy()
    b[1:-1] += 3e-4
    plan_module.clear_plans()
    first_a = d.rollout(a, t0=0.2)
    on_b = d.rollout(b, t0=0.2)
    plan_module.clear_plans()
    _same(on_b, d.rollout(b, t0=0.2))
    _same(first_a, d.rollout(a, t0=0.2))
    assert not np.array_equal(first_a.positions, on_b.positions)
    # t0 = -0.0 and 0.0 are kept apart (the node at t0 keeps its sign)
    _same(d.rollout(a, t0=-0.0), d.rollout(a, t0=-0.0, goal=Constant(d.demo_goal)))


def test_the_kept_plans_are_bounded_and_short_grids_are_not_kept():
    d = DMP.discrete(3, 8)
    plan_module.clear_plans()
    for i in range(12):
        d.rollout(np.arange(300 + i) * 1e-3)
    assert len(plan_module._PLANS) == 8
    plan_module.clear_plans()
    d.rollout(np.arange(plan_module.MIN_KEPT - 1) * 1e-3)
    assert len(plan_module._PLANS) == 0
    plan = plan_module.plan_for(d, np.arange(400) * 1e-3, 1.0, 0.1, True)
    assert plan is plan_module.plan_for(d, np.arange(400) * 1e-3, 1.0, 0.1, True)
    assert not plan.nodes.flags.writeable and not plan.phases.flags.writeable
    # a rollout's arrays are its own: writing to a copy of the phases leaves the plan alone
    r = d.rollout(np.arange(400) * 1e-3, t0=0.1)
    assert r.phases is not plan.phases and not np.shares_memory(r.phases, plan.phases)


def test_rollouts_in_threads_on_two_grids_match_the_serial_ones():
    rng = np.random.default_rng(5)
    dmps = [_dmp(rng) for _ in range(6)]
    grids = [np.arange(1500) * 1e-3, np.arange(1500) * 1e-3 + 1e-4]
    ref = [[d.rollout(t, t0=0.2, goal=Constant(d.demo_goal)) for t in grids] for d in dmps]
    plan_module.clear_plans()
    got = [[None, None] for _ in dmps]

    def work(i):
        for _ in range(3):
            for j, t in enumerate(grids):
                got[i][j] = dmps[i].rollout(t, t0=0.2)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(dmps))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for i in range(len(dmps)):
        for j in range(2):
            _same(got[i][j], ref[i][j])
