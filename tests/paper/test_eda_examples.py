"""The EDA runs agree with the paper's figures and the authors' data, in numbers.

Reference values come from the paper's text and figures and from the two calibration figures
of the authors' data (SETUP.md); tolerances are those of the published-data comparison
(about 1e-2 rad or m, a few ms).
"""

from __future__ import annotations

import numpy as np


def test_joint_discrete_eda_matches_the_calibration_figure(get) -> None:
    run = get("joint-discrete", "eda")
    err = np.linalg.norm(run.record.q - run.reference, axis=1)
    k = int(err.argmax())
    assert abs(err[k] - 0.152) < 0.005 and abs(run.record.t[k] - 0.78) < 0.01
    q_at_1s = run.record.q[np.searchsorted(run.record.t, 1.0)]
    np.testing.assert_allclose(q_at_1s, [0.783, 0.804], atol=5e-3)
    assert run.metrics()["final_error"] < 1e-3          # converges to the goal


def test_task_discrete_eda_matches_the_calibration_figure(get) -> None:
    run = get("task-discrete", "eda")
    err = np.linalg.norm(run.record.p - run.reference, axis=1)
    k = int(err.argmax())
    assert abs(err[k] - 0.126) < 0.005 and abs(run.record.t[k] - 1.17) < 0.01
    p_at_1s = run.record.p[np.searchsorted(run.record.t, 1.0)]
    np.testing.assert_allclose(p_at_1s[:2], [-0.004, 1.815], atol=5e-3)
    assert p_at_1s[1] > run.goal[1]                       # past the goal in y
    assert run.metrics()["final_error"] < 1e-2


def test_eda_passes_through_the_singularity_near_1_0_and_2_4_s(get) -> None:
    run = get("task-discrete", "eda-singular")
    q2 = run.record.q[:, 1]
    crossings = run.record.t[np.flatnonzero(np.diff(np.sign(q2)))]
    assert len(crossings) >= 2
    assert abs(crossings[0] - 1.0) < 0.05 and abs(crossings[1] - 2.4) < 0.05
    assert np.all(np.isfinite(run.record.tau)) and run.record.stopped is None
    assert run.extra["sigma_ratio"].min() < 1e-3          # really at the singularity


def test_unexpected_contact_eda_reaches_the_goal_once_the_box_has_gone(get) -> None:
    for variant in ("eda", "eda-modulated"):
        run = get("unexpected-contact", variant)
        y = run.record.p[:, 1]
        t = run.record.t
        # the tip sphere (r = 0.16) is stopped at the box face y = 1.1 (MuJoCo contacts are soft:
        # a transient penetration of under 2 cm at impact, settling at the face)
        assert y[t < 1.0].max() < 1.1 - 0.16 + 0.02
        assert abs(y[np.searchsorted(t, 0.95)] - (1.1 - 0.16)) < 3e-3
        assert run.metrics()["final_error"] < 1e-2


def test_energy_modulation_keeps_total_energy_below_2_5_J(get) -> None:
    run = get("unexpected-contact", "eda-modulated")
    assert run.extra["energy"].max() <= 2.5 + 1e-9
    assert run.extra["lam"].min() < 0.1                   # stiffness really was cut down
    plain = get("unexpected-contact", "eda")
    # without modulation the stored elastic energy in the contact is far above the limit
    dp = plain.reference - plain.record.p
    assert (0.5 * 60 * (dp**2).sum(axis=1)).max() > 5.0
    # "a slower movement": after the box leaves, the modulated arm lags the unmodulated one
    k = np.searchsorted(run.record.t, 1.6)
    assert run.record.p[k, 1] < plain.record.p[k, 1]


def test_obstacle_avoidance_eda_goes_around_on_the_plus_x_side(get) -> None:
    run = get("obstacle-avoidance", "eda")
    o = np.array([-0.001, 1.1176381, 0.0])
    dist = np.linalg.norm(run.record.p - o, axis=1)
    assert dist.min() > 0.2
    k = int(dist.argmin())
    assert run.record.p[k, 0] > 0.0
    # the repeller still pushes at the goal: k / d^5 / Kp = 0.1 / 0.6^5 / 60 = 2.1 cm
    assert abs(run.metrics()["final_error"] - 0.1 / 0.6**5 / 60) < 3e-3


def test_rhythmic_eda_has_a_bounded_nonzero_tracking_error(get) -> None:
    joint = get("rhythmic", "eda-joint")
    task = get("rhythmic", "eda-task")
    t = joint.record.t
    late = t > 2.0
    e_joint = np.linalg.norm(joint.record.q - joint.reference, axis=1)[late]
    e_task = np.linalg.norm(task.record.p - task.reference, axis=1)[task.record.t > 2.0]
    assert 0.01 < e_joint.max() < 0.1
    assert 0.02 < e_task.max() < 0.2
    # periodic steady state: the error of one period repeats in the next (2 s period)
    period = int(round(2.0 / 1e-3))
    np.testing.assert_allclose(e_joint[-period:], e_joint[-2 * period:-period], atol=1e-3)


def test_discrete_rhythmic_eda_follows_the_shifted_oscillation(get) -> None:
    run = get("discrete-rhythmic", "eda-joint")
    t, q = run.record.t, run.record.q
    # mean joint position over one period before, between and after the two submovements
    def mean(a: float) -> np.ndarray:
        return q[(t >= a) & (t < a + 2.0)].mean(axis=0)
    assert np.allclose(mean(1.0), [0.5, 0.5], atol=0.05)
    assert np.allclose(mean(6.0), [1.5, 1.5], atol=0.05)
    task = get("discrete-rhythmic", "eda-task")
    assert np.isfinite(task.record.p).all()
    k = (task.record.t > 6.0) & (task.record.t < 8.0)
    centre = task.record.p[k].mean(axis=0)
    np.testing.assert_allclose(centre[:2], [0.53, 0.90], atol=0.05)


def test_sequencing_eda_reaches_the_new_goal(get) -> None:
    run = get("sequencing", "eda")
    np.testing.assert_allclose(run.reference[-1], run.goal, atol=1e-12)  # sum ends at g_new
    m = run.metrics()
    assert m["final_error"] < 1e-3 and m["time_to_goal"] < 3.0


def test_redundancy_eda_reaches_its_goals_without_inverse_kinematics(get) -> None:
    for variant in ("eda", "eda-sequence"):
        m = get("redundancy", variant).metrics()
        assert m["final_error"] < 1e-3, variant


def test_pose_eda_reaches_position_and_orientation(get) -> None:
    run = get("pose", "eda")
    assert run.metrics()["final_error"] < 5e-3
    R, R_ref = run.record.R[-1], run.extra["R_ref"][-1]
    angle = np.arccos(np.clip((np.trace(R.T @ R_ref) - 1) / 2, -1, 1))
    assert np.degrees(angle) < 1.0
