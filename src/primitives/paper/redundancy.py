"""Example 8: managing kinematic redundancy on the 5-link arm (paper Fig. "redundancy").

EDA: tau = J^T (Kp (p0 - p) + Bp (dp0 - dp)) - Bq dq with Kp = 300, Bp = 100, Bq = 30, 6 s: a
task impedance plus joint damping, no inverse kinematics. Single movement: q_init =
(0, pi/2, 0, 0, pi/2) (tip (0, 3)), p0 = sub(0.3 s, 2 s, p_i -> p_i + (3, 0)). Sequence:
q_init = 0.9 (1, 1, 1, 1, 1), g_old = p_i + (-2, 1), g_new = g_old + (6, 1.5),
p0 = sub(0.3 s, 2 s, p_i -> g_old) + sub(1.3 s, 3 s, 0 -> g_new - g_old). DMP: sliding-mode
control with Lambda_1 = 80, Lambda_2 = 100, tau = D = 2 s, movement start 0.5 s; single 3 s to
p_i + (3, 0); sequence 7 s (the authors ran 4 s, when the DMP's third-order response is still
0.46 m short of g_new; it is within 1 cm at 6.2 s), goal p_i until 0.5 s, g_old until 1.5 s,
then g_new + (g_old - g_new) exp(-2 (t - 1.5)).
"""

from __future__ import annotations

import numpy as np

from .. import eda, robots
from ._common import minimum_jerk, task_run
from ._registry import PaperRun

Q_SINGLE = np.array([0.0, np.pi / 2, 0.0, 0.0, np.pi / 2])
Q_SEQUENCE = 0.9 * np.ones(5)


def arm() -> robots.RobotArm:
    """The 5-link planar arm."""
    return robots.load("planar5")


def sequence_goals() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """p_i, g_old and g_new of the sequence."""
    p0 = arm().forward_kinematics(Q_SEQUENCE)
    g_old = p0 + [-2.0, 1.0, 0.0]
    return p0, g_old, g_old + [6.0, 1.5, 0.0]


def _impedance(virtual: eda.Submovement) -> object:
    return eda.TaskImpedance(300, 100, virtual=virtual, frame="ee") + eda.JointDamping(30)


def run_eda() -> PaperRun:
    """Task impedance plus joint damping: one movement of 3 m."""
    start = arm().forward_kinematics(Q_SINGLE)
    g = start + [3.0, 0.0, 0.0]
    p0 = minimum_jerk(start, g, 2.0, 0.3)
    record = arm().simulation().run(_impedance(p0), duration=6.0, q=Q_SINGLE)
    return task_run("redundancy", "eda", record, p0, g)


def run_eda_sequence() -> PaperRun:
    """Two superimposed submovements, the second toward the new goal."""
    start, g_old, g_new = sequence_goals()
    p0 = minimum_jerk(start, g_old, 2.0, 0.3) + eda.Submovement(
        start=0.0, goal=g_new - g_old, duration=3.0, t0=1.3
    )
    record = arm().simulation().run(_impedance(p0), duration=6.0, q=Q_SEQUENCE)
    return task_run("redundancy", "eda-sequence", record, p0, g_new)


def run_dmp() -> PaperRun:
    """Sliding-mode control of a DMP trajectory: one movement."""
    return _run_dmp_variant(sequence=False)


def run_dmp_sequence() -> PaperRun:
    """Sliding-mode control with a goal change."""
    return _run_dmp_variant(sequence=True)


def _run_dmp_variant(sequence: bool) -> PaperRun:
    """Example 8, DMP: sliding-mode control of a DMP trajectory on the 5-link arm."""
    from .. import control
    from ..trajectory import Constant, Trajectory
    from ._common import DT, world
    from ._dmp_common import imitate_minimum_jerk, switching_goal

    t0, tau = 0.5, 2.0
    if sequence:
        start, g_old, g_new = sequence_goals()
        q, run_time = Q_SEQUENCE, 7.0
        model = imitate_minimum_jerk(start[:2], g_old[:2], tau)
        # exp(-2 (t - 1.5)): alpha_g / tau = 4 / 2
        goal = switching_goal(start[:2], t0, g_old[:2], 1.5, g_new[:2], alpha_g=4.0, tau=tau)
        final = g_new
        variant = "dmp-sequence"
    else:
        q, run_time = Q_SINGLE, 3.0
        start = arm().forward_kinematics(q)
        final = start + [3.0, 0.0, 0.0]
        model = imitate_minimum_jerk(start[:2], final[:2], tau)
        goal = final[:2]
        variant = "dmp"
    times = np.arange(0.0, run_time, DT)
    ref = model.rollout(times, start=start[:2], goal=goal, tau=tau, t0=t0)
    ctrl = control.SlidingMode(ref, lambda1=80.0, lambda2=100.0)
    record = arm().simulation().run(ctrl, duration=run_time, q=q)
    goal_trajectory = goal if isinstance(goal, Trajectory) else Constant(goal)
    return task_run("redundancy", variant, record, ref.position(record.t), final,
                    g=world(goal_trajectory.position(record.t)))
