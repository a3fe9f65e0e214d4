"""SlidingMode on the redundant 5-link arm: the paper's formula, the single and the sequence run."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import DT, Q_INIT, minimum_jerk, ticks

import primitives as pm
from primitives.control import SlidingMode
from primitives.trajectory import SampledTrajectory

Q5 = np.array([0, np.pi / 2, 0, 0, np.pi / 2])  # tip at (0, 3)


def moving_goal_reference(p_i, g_old, g_new, duration):
    """A DMP without forcing term (alpha_z = 10, beta_z = 2.5, tau = 2 s) whose goal moves as in
    SETUP's sequence run: p_i until 0.5 s, g_old until 1.5 s, then g_new + (g_old - g_new)
    exp(-2 (t - 1.5)); integrated by explicit Euler at the tick rate."""
    times = ticks(duration)
    tau, az, bz = 2.0, 10.0, 2.5
    y, z = np.array(p_i, float), np.zeros(2)
    Y, DY, DDY = (np.empty((len(times), 2)) for _ in range(3))
    for k, t in enumerate(times):
        g = (p_i if t < 0.5 else g_old if t < 1.5
             else g_new + (g_old - g_new) * np.exp(-2 * (t - 1.5)))
        dz = az * (bz * (g - y) - z) / tau
        Y[k], DY[k], DDY[k] = y, z / tau, dz / tau
        z, y = z + DT * dz, y + DT * z / tau
    return SampledTrajectory(times, Y, DY, DDY)


def test_torque_is_the_papers_formula(planar5, rng):
    model = planar5.model
    q, dq = Q5 + rng.uniform(-0.3, 0.3, 5), rng.uniform(-1, 1, 5)
    task = minimum_jerk([0, 3], [3, 3], 0.0, 2.0, ticks(2.0))
    t = 0.7
    model.update(q, dq)
    J = model.jacobian("ee")[:2]
    Jp = np.linalg.pinv(J)
    p, dp = model.frame_position("ee")[:2], J @ dq
    dq_r = Jp @ (task.velocity(t) + 80 * (task.position(t) - p))
    ddq_r = Jp @ (task.acceleration(t) + 80 * (task.velocity(t) - dp)
                  - model.jacobian_dot_dq("ee")[:2])
    truth = (model.mass_matrix() @ ddq_r + model.coriolis_matrix() @ dq_r + model.gravity()
             - 100 * (dq - dq_r))
    assert np.allclose(SlidingMode(task).torque(model, t), truth, atol=1e-9)
    # the null-space term adds (I - J^+ J) dq0 to dq_r, which M, C and Lambda_2 then act on
    dq0 = rng.uniform(-1, 1, 5)
    N = np.eye(5) - Jp @ J
    extra = model.coriolis_matrix() @ N @ dq0 + 100 * N @ dq0
    ctrl = SlidingMode(task, null_space=lambda robot, t: dq0)
    assert np.allclose(ctrl.torque(model, t), truth + extra, atol=1e-9)


@pytest.fixture(scope="module")
def single(planar5):
    """SETUP example 8, single movement: p_i -> p_i + (3, 0) from 0.5 s in 2 s, 3 s."""
    p_i = planar5.forward_kinematics(Q5)
    task = minimum_jerk(p_i, p_i + [3, 0, 0], 0.5, 2.0, ticks(3.0))
    return p_i, task, planar5.simulation().run(SlidingMode(task, lambda1=80, lambda2=100),
                                               3.0, q=Q5)


def test_single_movement_reaches_the_goal_and_the_error_converges(single):
    p_i, task, run = single
    assert np.allclose(p_i, [0, 3, 0], atol=1e-12)
    assert run.stopped is None
    assert np.linalg.norm(run.p[-1] - (p_i + [3, 0, 0])) < 1e-3
    e = np.linalg.norm(run.signals["p_error"], axis=1)
    assert np.allclose(run.signals["p_error"], task.positions[:, :2] - run.p[:, :2], atol=1e-12)
    assert e.max() < 2e-3  # tracked along the whole path, 3 m long
    after = e[2500:]  # the movement has ended: the error decays
    assert after[-1] < 0.6 * after[0]
    assert np.all(np.diff(after[::100]) < 0)


def test_sequence_follows_the_moving_goal_without_blowing_up(planar5):
    q0 = 0.9 * np.ones(5)
    p_i = planar5.forward_kinematics(q0)[:2]
    assert np.allclose(p_i, [-1.62, 0.76], atol=5e-3)  # the paper's figure
    g_old = p_i + [-2, 1]
    g_new = g_old + [6, 1.5]
    ref = moving_goal_reference(p_i, g_old, g_new, 4.0)
    run = planar5.simulation().run(SlidingMode(ref), 4.0, q=q0)
    assert run.stopped is None
    e = np.linalg.norm(run.signals["p_error"], axis=1)
    assert e.max() < 5e-3
    assert np.abs(run.dq).max() < 5.0 and np.abs(run.tau).max() < 1e3
    assert np.linalg.norm(run.p[-1, :2] - ref.positions[-1]) < 5e-3
    assert np.linalg.norm(run.p[-1, :2] - g_new) < np.linalg.norm(p_i - g_new) / 10


def test_damped_inverse_agrees_away_from_singularities(planar5, single):
    p_i, task, run = single
    damped = planar5.simulation().run(SlidingMode(task, inverse="damped", damping=0.01),
                                      3.0, q=Q5)
    assert np.abs(damped.p - run.p).max() < 1e-4


def test_null_space_term_moves_the_posture_not_the_tip(planar5, single):
    p_i, task, run = single
    posture = np.array([0.3, 0.9, 0.3, 0.0, 0.5])
    ctrl = SlidingMode(task, null_space=lambda robot, t: 2.0 * (posture - robot.q))
    ns = planar5.simulation().run(ctrl, 3.0, q=Q5)
    assert np.linalg.norm(ns.p[-1] - (p_i + [3, 0, 0])) < 1e-3
    assert np.linalg.norm(ns.q[-1] - posture) < 0.8 * np.linalg.norm(run.q[-1] - posture)


def test_exact_pseudo_inverse_stops_at_a_singularity_damped_passes(planar2):
    p_i = planar2.forward_kinematics(Q_INIT)
    task = minimum_jerk(p_i, [0, 2.0, 0], 0.0, 1.0, ticks(1.5))
    with pytest.raises(pm.SingularityError, match="singular at t = ") as info:
        planar2.simulation().run(SlidingMode(task), 1.5, q=Q_INIT)
    assert 0.9 < info.value.time < 1.5
    assert info.value.record is not None and np.isfinite(info.value.record.q).all()
    run = planar2.simulation().run(SlidingMode(task, inverse="damped"), 1.5, q=Q_INIT)
    assert np.isfinite(run.tau).all() and np.linalg.norm(run.p[-1] - [0, 2, 0]) < 0.01


def test_bad_input_names_the_argument(planar5):
    task = minimum_jerk([0, 3], [3, 3], 0.0, 2.0, ticks(2.0))
    with pytest.raises(pm.InvalidParameterError, match="lambda1"):
        SlidingMode(task, lambda1=-80)
    with pytest.raises(pm.InvalidParameterError, match="lambda2"):
        SlidingMode(task, lambda2=0.0)
    with pytest.raises(pm.ShapeError, match="lambda2"):
        planar5.simulation().run(SlidingMode(task, lambda2=[1.0, 2.0]), 0.01, q=Q5)
    with pytest.raises(pm.InvalidParameterError, match="null_space"):
        SlidingMode(task, null_space=3.0)
    with pytest.raises(pm.InvalidParameterError, match="inverse"):
        SlidingMode(task, inverse="transpose")
    with pytest.raises(pm.InvalidParameterError, match="trajectory"):
        SlidingMode(np.zeros(2))
    assert repr(SlidingMode(task)).startswith("SlidingMode(SampledTrajectory")
