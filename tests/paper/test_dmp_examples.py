"""The DMP runs agree with what the paper's figures show, in numbers."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.mark.parametrize("name, variant", [
    ("joint-discrete", "dmp"), ("rhythmic", "dmp-joint"), ("discrete-rhythmic", "dmp-joint"),
])
def test_joint_space_dmp_tracks_perfectly(get, name: str, variant: str) -> None:
    # the paper: "perfect tracking"; with the simulator-consistent reference, to round-off
    run = get(name, variant)
    assert run.metrics()["max_tracking_error"] < 1e-9
    assert run.record.stopped is None


@pytest.mark.parametrize("name, variant", [
    ("task-discrete", "dmp"), ("rhythmic", "dmp-task"), ("discrete-rhythmic", "dmp-task"),
    ("sequencing", "dmp"), ("obstacle-avoidance", "dmp"),
])
def test_task_space_dmp_tracks_its_desired_trajectory(get, name: str, variant: str) -> None:
    # exact IK and the simulator-consistent reference: round-off (the authors' 1e-14), except
    # the online obstacle run, whose coupling term comes from the measured state each tick
    limit = 5e-3 if name == "obstacle-avoidance" else 1e-5
    assert get(name, variant).metrics()["max_tracking_error"] < limit


def test_joint_discrete_dmp_reproduces_the_minimum_jerk_trajectory(get) -> None:
    run = get("joint-discrete", "dmp")
    eda = get("joint-discrete", "eda")  # its reference is the minimum-jerk trajectory itself
    assert np.abs(run.record.q - eda.reference).max() < 1e-3   # 1e-3 of the 1 rad amplitude
    assert run.metrics()["final_error"] < 1e-3


def test_exact_task_dmp_stops_near_0_99_s_at_the_singular_goal(get) -> None:
    run = get("task-discrete", "dmp-singular")
    assert run.record.stopped and "SingularityError" in run.record.stopped
    t_stop = run.record.t[-1]
    assert 0.98 < t_stop < 1.0
    assert np.all(np.isfinite(run.record.q)) and np.all(np.isfinite(run.record.tau))
    # it tracked perfectly until it was stopped
    assert run.metrics()["max_tracking_error"] < 5e-3


def test_damped_task_dmp_reaches_the_stretched_arm(get) -> None:
    run = get("task-discrete", "dmp-damped")
    assert run.record.stopped is None
    assert run.metrics()["final_error"] < 5e-3
    # an approximate inverse: a real tracking error near the singularity
    assert 5e-3 < run.metrics()["max_tracking_error"] < 0.1


def test_unexpected_contact_dmp_bounces_back_without_pd_and_recovers_with_it(get) -> None:
    ff, pd = get("unexpected-contact", "dmp"), get("unexpected-contact", "dmp-pd")
    goal = ff.goal
    assert ff.metrics()["final_error"] > 0.5          # feedforward alone is lost after contact
    assert pd.metrics()["final_error"] < 0.05         # the PD brings it back toward the goal
    # both are stopped by the box (the tip sphere touches its face y = 1.1) before it moves
    for run in (ff, pd):
        t, y = run.record.t, run.record.p[:, 1]
        assert y[t < 1.0].max() < 1.1 - 0.16 + 0.03
    assert np.linalg.norm(pd.record.p[-1] - goal) < np.linalg.norm(ff.record.p[-1] - goal)


def test_obstacle_avoidance_dmp_goes_around_the_obstacle(get) -> None:
    run = get("obstacle-avoidance", "dmp")
    o = np.array([-0.001, 1.1176381, 0.0])
    dist = np.linalg.norm(run.record.p - o, axis=1)
    assert dist.min() > 0.2
    assert run.record.p[int(dist.argmin()), 0] > 0.0      # on the +x side, as in the figure
    assert run.metrics()["final_error"] < 1e-2


def test_rhythmic_task_dmp_follows_the_circle(get) -> None:
    run = get("rhythmic", "dmp-task")
    eda = get("rhythmic", "eda-task")               # its reference is the circle itself
    late = run.record.t > 2.0                         # after the first period
    n = min(len(run.record.t), len(eda.reference))
    err = np.linalg.norm(run.record.p[:n] - eda.reference[:n], axis=1)[late[:n]]
    assert err.max() < 1e-2


def test_discrete_rhythmic_dmp_goal_is_a_second_order_response(get) -> None:
    run = get("discrete-rhythmic", "dmp-joint")
    g, t = run.extra["g"], run.record.t
    # critically damped: tau^2 g'' = alpha (beta (g0 - g) - tau g'), tau = 1/pi, alpha = 10,
    # beta = 2.5: g(t) = g0 + (g_prev - g0)(1 + w s) exp(-w s), w = 5 pi, s = t - 3.5
    w = np.sqrt(10 * 2.5) * np.pi
    s = t[(t >= 3.5) & (t < 8.5)] - 3.5
    expected = 1.5 - 1.0 * (1 + w * s) * np.exp(-w * s)
    np.testing.assert_allclose(g[(t >= 3.5) & (t < 8.5), 0], expected, atol=1e-9)


def test_eda_reaches_the_new_goal_before_the_dmp(get) -> None:
    dmp, eda = get("sequencing", "dmp"), get("sequencing", "eda")
    g_new = eda.goal

    def first_within(run, tol=0.05):
        d = np.linalg.norm(run.record.p - g_new, axis=1)
        inside = np.flatnonzero(d < tol)
        return run.record.t[inside[0]] if len(inside) else np.inf

    assert first_within(eda) < first_within(dmp)
    # the DMP's goal follows the closed form g_new + (g_old - g_new) exp(-(t - 1))
    t, g = dmp.record.t, dmp.extra["g"]
    late = t >= 1.0
    g_old = g[np.searchsorted(t, 0.9)]
    expected = g_new + (g_old - g_new) * np.exp(-(t[late] - 1.0))[:, None]
    np.testing.assert_allclose(g[late], expected, atol=1e-9)


def test_redundant_arm_reaches_its_goal_with_sliding_mode(get) -> None:
    run = get("redundancy", "dmp")
    assert run.metrics()["final_error"] < 1e-3
    err = np.linalg.norm(run.record.p - run.reference, axis=1)
    # the tracking error converges: it decays once the movement is over (t > 2.5 s)
    t = run.record.t
    assert err[-1] < 0.5 * err.max() and err[-1] < err[np.searchsorted(t, 2.6)]
    seq = get("redundancy", "dmp-sequence")
    assert np.all(np.isfinite(seq.record.q)) and seq.record.stopped is None
    assert seq.metrics()["max_tracking_error"] < 5e-3   # follows the moving goal
