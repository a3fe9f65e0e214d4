"""Example 4: a discrete movement around an obstacle point (paper Fig. "obstacle").

Start and goal as in example 2; no physical obstacle. Obstacle point o = (-0.001, 1.1176381):
the paper says (0, 1.14) with a 2 cm offset; the figure used a 1 mm offset to -x, so the arm
passes on the +x side (setups page). EDA (t0 = 0.3 s): Kp = 60, Bp = 20 plus the repeller
k = 0.1, n = 6. DMP (t0 = 0), integrated online with the coupling term computed from the
measured end-effector state: C = 300 R dp exp(-3 theta) with the fixed -90 degree rotation
R = [[0, 1], [-1, 0]] and no theta factor (the authors' variant of Hoffmann's term); C = 0 at
rest.
"""

from __future__ import annotations

import numpy as np

from .. import eda
from ._common import Q_INIT, minimum_jerk, p_i, planar2, task_run
from ._registry import PaperRun

D, DURATION = 1.0, 3.0
OBSTACLE = np.array([-0.001, 1.1176381, 0.0])


def goal() -> np.ndarray:
    """p_i + (0, 1.2, 0)."""
    return p_i() + [0.0, 1.2, 0.0]


def run_eda() -> PaperRun:
    """Task impedance plus a repeller at the obstacle: superposition of impedances."""
    p0 = minimum_jerk(p_i(), goal(), D, 0.3)
    Z = eda.TaskImpedance(60, 20, virtual=p0, frame="ee") + eda.Repeller(
        OBSTACLE, k=0.1, n=6, frame="ee"
    )
    record = planar2().simulation().run(Z, duration=DURATION, q=Q_INIT)
    return task_run("obstacle-avoidance", "eda", record, p0, goal())


def run_dmp() -> PaperRun:
    """DMP with the obstacle coupling term, online, tracked by IK and inverse dynamics."""
    from ._dmp_common import online_obstacle_dmp

    return online_obstacle_dmp(OBSTACLE, goal(), D, DURATION)
