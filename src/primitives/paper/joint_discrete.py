"""Example 1: a goal-directed discrete movement in joint space (paper Fig. "discrete joint").

2-link arm from q = (0, 0) at rest to the goal (1, 1) rad; both movements start at t0 = 0.3 s
and last 1 s (the start time is not in the paper; setups page). EDA: Kq = 150, Bq = 50 on a
minimum-jerk virtual trajectory. DMP: the minimum-jerk trajectory imitated by a DMP
(N = 50, P = 100, alpha_z = 10, beta_z = 2.5, alpha_s = 1, tau = T = 1 s, least squares),
executed by inverse dynamics without feedback. Like the authors' figures (tracking to 1e-14),
the reference is discretised consistently with MuJoCo's semi-implicit Euler step
(``reference="euler"``); the continuous reference tracks to about 4e-3 rad.
"""

from __future__ import annotations

import numpy as np

from .. import control, eda
from ._common import joint_run, minimum_jerk, planar2
from ._registry import PaperRun

START, GOAL, T0, D, DURATION = np.zeros(2), np.ones(2), 0.3, 1.0, 3.0


def run_eda() -> PaperRun:
    """Joint impedance on a minimum-jerk virtual trajectory."""
    q0 = minimum_jerk(START, GOAL, D, T0)
    Z = eda.JointImpedance(stiffness=150, damping=50, virtual=q0)
    record = planar2().simulation().run(Z, duration=DURATION, q=START)
    return joint_run("joint-discrete", "eda", record, q0, GOAL)


def run_dmp() -> PaperRun:
    """The imitated minimum-jerk trajectory, executed by inverse dynamics."""
    from ._dmp_common import imitate_minimum_jerk

    times = np.arange(0.0, DURATION, 1e-3)
    ref = imitate_minimum_jerk(START, GOAL, D).rollout(times, start=START, goal=GOAL, tau=D, t0=T0)
    record = (
        planar2()
        .simulation()
        .run(control.InverseDynamics(ref, reference="euler"), duration=DURATION, q=START)
    )
    return joint_run("joint-discrete", "dmp", record, ref, GOAL)
