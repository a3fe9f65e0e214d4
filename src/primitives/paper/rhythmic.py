"""Example 5: rhythmic movements in joint and task space (paper Fig. "rhythmic").

Joint space: q_i + q_A sin(pi t), q_i = (0.5, 0.5), q_A = (0.1, 0.3) rad; the arm starts on the
trajectory (q = q_i, dq = pi q_A). Task space: the circle (0, sqrt 2) + 0.5 (-sin pi t, cos pi t),
from the top, counter-clockwise; start q = (1.276846, 0.587901) with dq = J^-1 (-0.5 pi, 0).
EDA: Kq = 150, Bq = 50 (joint), Kp = 90, Bp = 60 (task), 10 s. DMP (12 s): N = 50 von Mises
bases with h_i = 125, r = 1, tau = period / (2 pi) = 1/pi s (the caption says N = 40, h_i = N,
tau = 1), fitted to 100 samples of one period, executed by inverse dynamics (joint) or inverse
kinematics and inverse dynamics (task).
"""

from __future__ import annotations

import numpy as np

from .. import eda
from ._common import joint_run, planar2, task_run
from ._registry import PaperRun

Q_I, Q_A, OMEGA = np.array([0.5, 0.5]), np.array([0.1, 0.3]), np.pi
CENTER, RADIUS = np.array([0.0, np.sqrt(2.0), 0.0]), 0.5
Q_TASK_START = np.array([1.276846, 0.587901])


def joint_oscillation() -> eda.Oscillation:
    """q_i + q_A sin(pi t)."""
    return eda.Oscillation(amplitude=Q_A, frequency=OMEGA, offset=Q_I)


def circle() -> eda.Oscillation:
    """(0, sqrt 2) + 0.5 (-sin pi t, cos pi t): from the top, counter-clockwise."""
    return eda.Oscillation.circle(CENTER, RADIUS, OMEGA, phase=np.pi / 2)


def task_start() -> tuple[np.ndarray, np.ndarray]:
    """Start state of the task-space runs: on the circle's top, moving at its speed."""
    arm = planar2()
    arm.model.update(Q_TASK_START, np.zeros(2))
    J = arm.model.jacobian("ee")[:2]
    return Q_TASK_START, np.linalg.solve(J, circle().velocity(0.0)[:2])


def run_eda_joint() -> PaperRun:
    """Joint impedance on the sinusoid."""
    q0 = joint_oscillation()
    record = (
        planar2()
        .simulation()
        .run(eda.JointImpedance(150, 50, virtual=q0), duration=10.0, q=Q_I, dq=OMEGA * Q_A)
    )
    return joint_run("rhythmic", "eda-joint", record, q0)


def run_eda_task() -> PaperRun:
    """Task impedance on the circle."""
    p0 = circle()
    q, dq = task_start()
    record = (
        planar2()
        .simulation()
        .run(eda.TaskImpedance(90, 60, virtual=p0, frame="ee"), duration=10.0, q=q, dq=dq)
    )
    return task_run("rhythmic", "eda-task", record, p0)


def run_dmp_joint() -> PaperRun:
    """Rhythmic DMP of the sinusoid, executed by inverse dynamics."""
    from ._dmp_common import rhythmic_joint

    return rhythmic_joint("rhythmic", "dmp-joint", joint_oscillation(), Q_I, OMEGA * Q_A, 12.0)


def run_dmp_task() -> PaperRun:
    """Rhythmic DMP of the circle, executed by IK and inverse dynamics."""
    from ._dmp_common import rhythmic_task

    q, dq = task_start()
    return rhythmic_task("rhythmic", "dmp-task", circle(), q, dq, 12.0)
