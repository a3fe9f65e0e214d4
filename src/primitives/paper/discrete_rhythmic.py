"""Example 6: discrete and rhythmic movements combined (paper Fig. "discrete and rhythmic").

EDA: one impedance, and a virtual trajectory that is simply a sum of submovements and an
oscillation. Joint space: start q = (0.5, 0.5), dq = pi (0.1, 0.3);
q0 = sub(3.5 s, 1 s, (0.5, 0.5) -> (1.5, 1.5)) + sub(8.5 s, 1 s, 0 -> (-1, -1)) + q_A sin(pi t),
Kq = 150, Bq = 50, 10 s. Task space: from rest at q_init (off the virtual trajectory);
p0 = 0.3 (cos pi t, sin pi t) + sub(3.5 s, 1 s, (-0.47, 0.90) -> (0.53, 0.90))
+ sub(8.5 s, 1 s, 0 -> (-1, 0)), Kp = 60, Bp = 20, 12 s (setups page; the caption says the
parameters of example 5). DMP (12 s): the rhythmic DMP of example 5 whose goal is the output of
a critically damped second-order goal system (alpha_z = 10, beta_z = 2.5, tau = 1/pi) driven
by a step goal; task DMP start q = IK(-0.47, 1.20), dq = J^-1 (-0.3 pi, 0).
"""

from __future__ import annotations

import numpy as np

from .. import eda
from ._common import Q_INIT, joint_run, minimum_jerk, planar2, task_run
from ._registry import PaperRun

Q_I, Q_A, OMEGA = np.array([0.5, 0.5]), np.array([0.1, 0.3]), np.pi
P_C = np.array([-0.47, 0.90, 0.0])  # centre of the task-space circle before the first movement
R0 = 0.3
#: The times of the two discrete movements [s] (the steps of the DMP's goal g_0).
STEPS = (3.5, 8.5)


def goal_steps(t: np.ndarray, space: str) -> np.ndarray:
    """The DMP's step goal g_0 on ``t``: the centre, + (1, 1) rad or (1, 0) m, back."""
    start, shift = (Q_I, np.ones(2)) if space == "joint" else (P_C, np.array([1.0, 0.0, 0.0]))
    inside = (t >= STEPS[0]) & (t < STEPS[1])
    return start + inside[:, None] * shift


def joint_virtual() -> eda.Submovement:
    """Two submovements and an oscillation, added at the kinematic level."""
    return (
        minimum_jerk(Q_I, Q_I + 1.0, 1.0, 3.5)
        + eda.Submovement(start=0.0, goal=[-1.0, -1.0], duration=1.0, t0=8.5)
        + eda.Oscillation(amplitude=Q_A, frequency=OMEGA)
    )


def task_virtual() -> eda.Submovement:
    """A circle of radius 0.3 m plus two submovements of its centre."""
    return (
        eda.Oscillation.circle(np.zeros(3), R0, OMEGA)
        + minimum_jerk(P_C, P_C + [1.0, 0.0, 0.0], 1.0, 3.5)
        + eda.Submovement(start=0.0, goal=[-1.0, 0.0, 0.0], duration=1.0, t0=8.5)
    )


def run_eda_joint() -> PaperRun:
    """One joint impedance on the summed virtual trajectory."""
    q0 = joint_virtual()
    record = (
        planar2()
        .simulation()
        .run(eda.JointImpedance(150, 50, virtual=q0), duration=10.0, q=Q_I, dq=OMEGA * Q_A)
    )
    return joint_run("discrete-rhythmic", "eda-joint", record, q0)


def run_eda_task() -> PaperRun:
    """One task impedance on the summed virtual trajectory, from rest at q_init."""
    p0 = task_virtual()
    record = (
        planar2()
        .simulation()
        .run(eda.TaskImpedance(60, 20, virtual=p0, frame="ee"), duration=12.0, q=Q_INIT)
    )
    return task_run("discrete-rhythmic", "eda-task", record, p0)


def run_dmp_joint() -> PaperRun:
    """Rhythmic DMP with a second-order goal system stepping q_i -> q_i + 1 -> q_i."""
    from ._dmp_common import rhythmic_with_moving_goal

    return rhythmic_with_moving_goal("dmp-joint", "joint")


def run_dmp_task() -> PaperRun:
    """The same in task space, with IK and inverse dynamics."""
    from ._dmp_common import rhythmic_with_moving_goal

    return rhythmic_with_moving_goal("dmp-task", "task")
