"""Setup shared by the planar examples (SETUP.md section 1), written with the public API."""

from __future__ import annotations

import numpy as np

from .. import eda, robots
from ..simulation import Record
from ._registry import PaperRun

#: The common task-space start: q_init at rest, tip at p_i = (0, 0.5176381, 0) m.
Q_INIT = np.array([np.pi / 12, 5 * np.pi / 6])
DT = 1e-3


def planar2(name: str = "planar2") -> robots.RobotArm:
    """The paper's 2-link arm (or its variant with the box)."""
    return robots.load(name)


def tip(q: np.ndarray, name: str = "planar2") -> np.ndarray:
    """End-effector position at ``q``, shape (3,)."""
    return robots.load(name).forward_kinematics(q, frame="ee")


def p_i() -> np.ndarray:
    """The common start of the task-space examples, computed by forward kinematics."""
    return tip(Q_INIT)


def task_run(
    example: str,
    variant: str,
    record: Record,
    virtual: object,
    goal: object = None,
    **extra: np.ndarray,
) -> PaperRun:
    """A task-space PaperRun whose reference is ``virtual`` (a trajectory) evaluated on the run."""
    ref = virtual.position(record.t) if hasattr(virtual, "position") else np.asarray(virtual)
    return PaperRun(
        example,
        variant,
        record,
        "task",
        np.asarray(ref),
        None if goal is None else np.asarray(goal, dtype=float),
        dict(extra),
    )


def joint_run(
    example: str,
    variant: str,
    record: Record,
    virtual: object,
    goal: object = None,
    **extra: np.ndarray,
) -> PaperRun:
    """A joint-space PaperRun whose reference is ``virtual`` evaluated on the run."""
    ref = virtual.position(record.t) if hasattr(virtual, "position") else np.asarray(virtual)
    return PaperRun(
        example,
        variant,
        record,
        "joint",
        np.asarray(ref),
        None if goal is None else np.asarray(goal, dtype=float),
        dict(extra),
    )


def minimum_jerk(
    start: np.ndarray, goal: np.ndarray, duration: float, t0: float = 0.0
) -> eda.Submovement:
    """The paper's minimum-jerk trajectory (Eq. f_MJT), held before t0 and after t0 + D."""
    return eda.Submovement(start=start, goal=goal, duration=duration, t0=t0)
