"""Example 2: a goal-directed discrete movement in task space (paper Fig. "discrete task").

2-link arm from q_init = (pi/12, 5 pi/6) at rest (tip p_i = (0, 0.5176)) to p_i + (0, 1.2), and,
in the singular variants, to (0, 2.0): the fully stretched arm. Both approaches start at t0 = 0
and last D = 1 s (setups page). EDA: Kp = 60, Bp = 20 N/m, N s/m. DMP: a task-space DMP, inverse
kinematics (analytic, q2 >= 0 branch), J^-1 and inverse dynamics; the exact inverse stops at
the stretch (the paper: "halted near 0.99 s"). ``dmp-damped`` is the remedy the paper
describes: a damped least-squares inverse J# = (J^T J + 0.1^2 I)^-1 J^T plus joint PD (50, 30).
The exact variants use the simulator-consistent reference (``reference="euler"``), with which
tracking is exact to round-off as in the authors' figures.
"""

from __future__ import annotations

import numpy as np

from .. import control, eda
from ..errors import SingularityError
from ._common import Q_INIT, minimum_jerk, p_i, planar2, task_run
from ._registry import PaperRun

D, DURATION = 1.0, 3.0


def goal(singular: bool = False) -> np.ndarray:
    """The task-space goal: p_i + (0, 1.2), or (0, 2.0) at the singularity."""
    return np.array([0.0, 2.0, 0.0]) if singular else p_i() + [0.0, 1.2, 0.0]


def _eda(variant: str, singular: bool) -> PaperRun:
    p0 = minimum_jerk(p_i(), goal(singular), D)
    Z = eda.TaskImpedance(60, 20, virtual=p0, frame="ee")
    record = planar2().simulation().run(Z, duration=DURATION, q=Q_INIT)
    return task_run(
        "task-discrete", variant, record, p0, goal(singular), sigma_ratio=_sigma_ratio(record.q)
    )


def _sigma_ratio(q: np.ndarray) -> np.ndarray:
    """sigma_min / sigma_max of the planar Jacobian along the run (paper Fig. panel E)."""
    # For the 2-link arm with unit links the singular values of the 2x2 Jacobian follow from
    # det J = sin q2 and |J|_F^2 = 3 + 2 cos q2.
    det = np.abs(np.sin(q[:, 1]))
    fro2 = 3.0 + 2.0 * np.cos(q[:, 1])
    disc = np.sqrt(np.maximum(fro2**2 - 4 * det**2, 0.0))
    smax = np.sqrt((fro2 + disc) / 2)
    smin = np.sqrt(np.maximum((fro2 - disc) / 2, 0.0))
    return smin / smax


def _dmp(variant: str, singular: bool, damped: bool = False) -> PaperRun:
    from ._dmp_common import imitate_minimum_jerk

    times = np.arange(0.0, DURATION, 1e-3)
    start, g = p_i(), goal(singular)
    ref = imitate_minimum_jerk(start, g, D).rollout(times, start=start, goal=g, tau=D)
    arm = planar2()
    if damped:
        # the J# rates are what makes the damped inverse approximate: keep them (continuous)
        ctrl = control.TaskSpaceInverseDynamics(
            ref, ik="planar2", inverse="damped", damping=0.1, pd=(50, 30)
        )
    else:
        ctrl = control.TaskSpaceInverseDynamics(ref, ik="planar2", reference="euler")
    try:
        record = arm.simulation().run(ctrl, duration=DURATION, q=Q_INIT)
    except SingularityError as exc:  # by design for the exact inverse at the stretch
        record = exc.record
    return task_run("task-discrete", variant, record, ref, g, sigma_ratio=_sigma_ratio(record.q))


def run_eda() -> PaperRun:
    """Task impedance toward p_i + (0, 1.2)."""
    return _eda("eda", singular=False)


def run_eda_singular() -> PaperRun:
    """Task impedance toward the stretched arm: passes through the singularity."""
    return _eda("eda-singular", singular=True)


def run_dmp() -> PaperRun:
    """Task-space DMP toward p_i + (0, 1.2): perfect tracking."""
    return _dmp("dmp", singular=False)


def run_dmp_singular() -> PaperRun:
    """Task-space DMP toward the stretched arm: stopped at the singularity."""
    return _dmp("dmp-singular", singular=True)


def run_dmp_damped() -> PaperRun:
    """Damped least-squares inverse plus joint PD toward the stretched arm."""
    return _dmp("dmp-damped", singular=True, damped=True)
