"""Example 9 (beyond the paper's eight): position and orientation of a 7-DOF arm.

The authors used a KUKA iiwa14, which example-robot-data does not ship; we use the Franka Panda
(gravity on). Start: a comfortable posture at rest, the "ready" pose turned by 45 degrees about
the base. Goal position: the start mirrored through the XZ plane (y negated); goal orientation:
the start orientation turned 90 degrees about its own x axis. The movement starts at 2 s and
lasts 2 s; 8 s in all (the heavily damped translational impedance settles slowly).
EDA: translational Kp = 1600, Bp = 800; rotational stiffness 80 on the SO(3) error with
damping 8 on the angular velocity; joint damping 20, except 2 on the last joint; gravity
compensation. (Damping is explicit in the torque command, so 1 ms steps are stable only
while B < 2 M_jj / dt: about 13 N m s/rad for the Panda's light last link, of which the
rotational damping already takes its share. The iiwa's wrist is heavier; 20 there chatters
against the actuator limit.)
DMP: a position DMP and a quaternion DMP on one canonical system (one phase, one tau) learn
the EDA's virtual trajectory; their rollout is turned into a joint trajectory offline by
closed-loop resolved-rate IK (gain 100/s, a null-space pull toward the start posture), which
inverse dynamics tracks, with a joint PD (400, 5) as a safety net against the open-loop drift.
"""

from __future__ import annotations

import numpy as np

from .. import control, dmp, eda, robots
from ..trajectory import SampledTrajectory
from ._common import task_run
from ._registry import PaperRun

Q_START = np.array([np.pi / 4, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
T0, D, DURATION = 2.0, 2.0, 8.0
#: Resolved-rate IK: task-space feedback gain [1/s] and null-space posture gain [1/s].
IK_GAIN, POSTURE_GAIN = 100.0, 2.0
#: The DMP variant's joint PD safety net [N m/rad, N m s/rad] (damping below the wrist's
#: explicit-damping limit of about 13 N m s/rad at 1 ms).
PD_STIFFNESS, PD_DAMPING = 400.0, 5.0


def panda() -> robots.RobotArm:
    """The Panda from example-robot-data."""
    return robots.load("panda")


def start_and_goal() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Start position and rotation, goal position and rotation of the end effector."""
    p, R = panda().model.frame_pose(Q_START, "ee")
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # 90 deg about x
    return p, R, p * [1.0, -1.0, 1.0], R @ Rx


def run_eda() -> PaperRun:
    """Translational + rotational impedance + joint damping + gravity compensation."""
    p_s, R_s, p_g, R_g = start_and_goal()
    p0 = eda.Submovement(start=p_s, goal=p_g, duration=D, t0=T0)
    R0 = eda.OrientationSubmovement(R_s, R_g, duration=D, t0=T0)
    Z = (
        eda.TaskImpedance(1600, 800, virtual=p0, frame="ee")
        + eda.RotationalImpedance(80, 8, virtual=R0, frame="ee")
        + eda.JointDamping([20, 20, 20, 20, 20, 20, 2])
        + eda.GravityCompensation()
    )
    record = panda().simulation().run(Z, duration=DURATION, q=Q_START)
    return task_run("pose", "eda", record, p0, p_g, R_ref=R0.rotation(record.t))


def learn_pose_dmp(samples: int = 200) -> dmp.PoseDMP:
    """The pose DMP learned from the demonstration: minimum-jerk position, slerp orientation.

    Both parts of the demonstration run from ``T0`` for ``D`` (the EDA variant's virtual
    trajectory, sampled at ``samples`` points), and are fitted with one ``tau = D`` on one
    canonical system (N = 50, alpha_z = 10, beta_z = 2.5, alpha_s = 1, as the setups page's DMPs).
    """
    p_s, R_s, p_g, R_g = start_and_goal()
    p0 = eda.Submovement(start=p_s, goal=p_g, duration=D, t0=T0)
    R0 = eda.OrientationSubmovement(R_s, R_g, duration=D, t0=T0)
    t = np.linspace(T0, T0 + D, samples)
    model = dmp.PoseDMP.discrete(n_basis=50, alpha_z=10.0, beta_z=2.5, alpha_s=1.0)
    return model.fit(t, p0.position(t), R0.rotation(t), p0.velocity(t), p0.acceleration(t),
                     R0.angular_velocity(t))


def resolved_rate_ik(
    arm: robots.RobotArm,
    q0: np.ndarray,
    times: np.ndarray,
    p_des: np.ndarray,
    dp_des: np.ndarray,
    R_des: np.ndarray,
    w_des: np.ndarray,
    gain: float = IK_GAIN,
    posture_gain: float = POSTURE_GAIN,
) -> np.ndarray:
    r"""Joint positions that track a pose, by closed-loop resolved-rate control, shape (m, n).

    .. math::

        \dot q = J^+ \begin{bmatrix} \dot p_d + K (p_d - p(q)) \\
                  \omega_d + K \log(R_d R(q)^T) \end{bmatrix}
                  + (I - J^+ J)\, k_0 (q_0 - q)

    with the world-aligned Jacobian ``J`` (6, n) of the end effector, integrated by explicit
    Euler on the grid ``times``. The null-space term keeps the redundant arm near its start
    posture (and so away from its joint limits).
    """
    model = arm.model
    n = model.dof
    q = np.array(q0, dtype=float)
    out = np.empty((times.shape[0], n))
    eye = np.eye(n)
    dts = np.diff(times, append=times[-1])
    for k in range(times.shape[0]):
        out[k] = q
        p, R = model.frame_pose(q, "ee")
        J = model.frame_jacobian_at(q, "ee")
        e_rot = eda.rotvec_from_rotation(R_des[k] @ R.T)
        v = np.concatenate([dp_des[k] + gain * (p_des[k] - p), w_des[k] + gain * e_rot])
        J_pinv = np.linalg.pinv(J)
        dq = J_pinv @ v + (eye - J_pinv @ J) @ (posture_gain * (q0 - q))
        q = q + dts[k] * dq
    return out


def run_dmp() -> PaperRun:
    """Position and quaternion DMPs on one phase, resolved-rate IK, inverse dynamics."""
    arm = panda()
    pose = learn_pose_dmp()
    dt = float(arm.mj_model.opt.timestep)
    times = np.arange(int(round(DURATION / dt))) * dt
    ref = pose.rollout(times, t0=T0)
    R_ref = ref.orientation.rotation(times)
    Q = resolved_rate_ik(arm, Q_START, times, ref.position.positions, ref.position.velocities,
                         R_ref, ref.orientation.angular_velocities)
    # the joint reference as MuJoCo's Euler step reproduces it: inverse dynamics then tracks it
    # to the model's accuracy, and the PD (on the same samples) adds nothing while it does.
    # Without the PD, feedforward alone is open-loop unstable on the Panda (gravity acts as an
    # anti-spring on the raised links): round-off grows from 1e-15 to metres within 4 s.
    joint_ref = control.consistent_reference(SampledTrajectory(times, Q), times)
    controller = control.InverseDynamics(joint_ref, reference="euler") + control.JointPD(
        PD_STIFFNESS, PD_DAMPING, joint_ref
    )
    record = arm.simulation().run(controller, duration=DURATION, q=Q_START)
    m = len(record.t)
    p_g = pose.position.demo_goal
    return task_run("pose", "dmp", record, ref.position.positions[:m], p_g,
                    R_ref=R_ref[:m])
