"""Setup shared by the planar examples (setups page section 1), written with the public API."""

from __future__ import annotations

import functools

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


def paper_run(
    example: str,
    variant: str,
    record: Record,
    reference: object,
    goal: object = None,
    *,
    space: str,
    **extra: np.ndarray,
) -> PaperRun:
    """A PaperRun whose reference (a trajectory, or samples) is taken on the run's ticks."""
    ref = reference.position(record.t) if hasattr(reference, "position") else reference
    ref = np.asarray(ref, dtype=float)
    if space == "task":
        ref = world(ref)
    g = None if goal is None else np.asarray(goal, dtype=float)
    return PaperRun(example, variant, record, space, ref, g, dict(extra))


def world(a: np.ndarray) -> np.ndarray:
    """Planar task samples (m, 2) as world coordinates (m, 3), z = 0; (m, 3) unchanged."""
    a = np.asarray(a, dtype=float)
    return np.hstack([a, np.zeros((a.shape[0], 3 - a.shape[1]))]) if a.shape[1] < 3 else a


task_run = functools.partial(paper_run, space="task")
joint_run = functools.partial(paper_run, space="joint")


def minimum_jerk(
    start: np.ndarray, goal: np.ndarray, duration: float, t0: float = 0.0
) -> eda.Submovement:
    """The paper's minimum-jerk trajectory (Eq. f_MJT), held before t0 and after t0 + D."""
    return eda.Submovement(start=start, goal=goal, duration=duration, t0=t0)
