"""Example 9 (beyond the paper's eight): position and orientation of a 7-DOF arm.

The authors used a KUKA iiwa14, which example-robot-data does not ship; we use the Franka Panda
(gravity on). Start: a comfortable posture at rest, the "ready" pose turned by 45 degrees about
the base. Goal position: the start mirrored through the XZ plane (y negated); goal orientation:
the start orientation turned 90 degrees about its own x axis. The movement starts at 2 s and
lasts 2 s; 8 s in all (the heavily damped translational impedance settles slowly). EDA: translational Kp = 1600, Bp = 800; rotational stiffness 80 on the
SO(3) error with damping 8 on the angular velocity; joint damping 20, except 2 on the last joint;
gravity compensation. (Damping is explicit in the torque command, so 1 ms steps are stable only
while B < 2 M_jj / dt: about 13 N m s/rad for the Panda's light last link, of which the
rotational damping already takes its share. The iiwa's wrist is heavier; 20 there chatters
against the actuator limit.)
DMP: a position DMP and a quaternion DMP on one canonical system, tracked by resolved-rate
control with inverse dynamics.
"""

from __future__ import annotations

import numpy as np

from .. import eda, robots
from ._common import task_run
from ._registry import PaperRun

Q_START = np.array([np.pi / 4, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
T0, D, DURATION = 2.0, 2.0, 8.0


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
        + eda.RotationalImpedance(80, 8, virtual_orientation=R0, frame="ee")
        + eda.JointDamping([20, 20, 20, 20, 20, 20, 2])
        + eda.GravityCompensation()
    )
    record = panda().simulation().run(Z, duration=DURATION, q=Q_START)
    return task_run("pose", "eda", record, p0, p_g, R_ref=R0.rotation(record.t))


def run_dmp() -> PaperRun:
    """Position and quaternion DMPs, resolved-rate control with inverse dynamics."""
    from ._dmp_common import pose_dmp

    return pose_dmp()
