"""Example 9, DMP variant: a position DMP and a quaternion DMP on one phase, on the Panda.

Truths: the goal pose from ``start_and_goal()`` (forward kinematics and a 90-degree turn), the
Panda's joint limits, and the demonstration's shared minimum-jerk time profile.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation as Rot

from primitives.paper import pose


def _angle_deg(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Rotation angle of Ra Rb^T in degrees, for stacks (m, 3, 3)."""
    rel = Rot.from_matrix(np.einsum("...ij,...kj->...ik", Ra, Rb))
    return np.degrees(np.linalg.norm(rel.as_rotvec(), axis=-1))


def test_pose_dmp_reaches_goal_position_and_orientation(get) -> None:
    run = get("pose", "dmp")
    p_s, R_s, p_g, R_g = pose.start_and_goal()
    assert run.record.stopped is None and run.space == "task"
    np.testing.assert_array_equal(run.goal, p_g)
    # measured: 7e-9 m and 2e-6 degrees
    assert np.linalg.norm(run.record.p[-1] - p_g) < 1e-2
    assert run.metrics()["final_error"] < 1e-2
    assert _angle_deg(run.record.R[-1], R_g) < 2.0
    # and it really turned: 90 degrees about the tool's x axis
    assert abs(_angle_deg(run.record.R[0], R_g) - 90.0) < 1e-6


def test_pose_dmp_tracks_its_reference_and_respects_the_joint_limits(get) -> None:
    run = get("pose", "dmp")
    m = len(run.record.t)
    assert run.reference.shape == (m, 3) and run.extra["R_ref"].shape == (m, 3, 3)
    # measured: 6e-6 m and 1e-3 degrees
    assert np.linalg.norm(run.record.p - run.reference, axis=1).max() < 5e-3
    assert run.metrics()["max_tracking_error"] < 5e-3
    assert _angle_deg(run.record.R, run.extra["R_ref"]).max() < 0.5
    lo, hi = pose.panda().model.joint_limits
    assert np.all(run.record.q >= lo) and np.all(run.record.q <= hi)
    assert np.all(np.abs(run.record.tau) <= pose.panda().model.torque_limits)


def test_pose_dmp_position_and_orientation_share_one_time_base(get) -> None:
    # the learned DMPs: one canonical-system object, one tau, bit-identical phases
    model = pose.learn_pose_dmp()
    assert model.position.canonical is model.orientation.canonical
    assert model.position.tau == model.orientation.tau == pose.D
    times = np.arange(0.0, pose.DURATION, 1e-3)
    ro = model.rollout(times, t0=pose.T0)
    assert np.array_equal(ro.position.phases, ro.orientation.phases)
    # in the run: both references progress along the same minimum-jerk profile in time
    run = get("pose", "dmp")
    p_s, R_s, p_g, R_g = pose.start_and_goal()
    t = run.record.t
    progress_p = np.linalg.norm(run.reference - p_s, axis=1) / np.linalg.norm(p_g - p_s)
    progress_R = _angle_deg(run.extra["R_ref"], np.broadcast_to(R_s, (len(t), 3, 3))) / 90.0
    u = np.clip((t - pose.T0) / pose.D, 0.0, 1.0)
    min_jerk = 10 * u**3 - 15 * u**4 + 6 * u**5
    assert np.abs(progress_p - min_jerk).max() < 2e-3
    assert np.abs(progress_R - min_jerk).max() < 2e-3
    assert np.abs(progress_p - progress_R).max() < 2e-3
    # both rest until t0 and have arrived at t0 + D
    assert np.all(run.reference[t < pose.T0] == p_s)
    assert np.abs(progress_p[t >= pose.T0 + pose.D] - 1).max() < 1e-3
