"""Named learning tasks: the published set-ups, for the command line, the docs and benchmarks.

``"via-point"``
    The variable-impedance via-point task of Buchli et al. (2011) on the paper's planar 2-link
    arm: from ``p_i`` to ``p_i + (0, 1.2)`` through the via-point ``p_i + (0.4, 0.6)`` at
    ``t = 0.7 s``, under random force pulses on the hand, sensor noise and an unknown payload.
    Per-tick costs (PI^2 uses them as such): ``1e4 |p(t_via) - via|^2`` at the via-point tick,
    and ``1e-3 K(t)`` averaged over the episode. Precision pays only near the via-point, and
    stiffness costs everywhere: the learned ``K(t)`` rises before the via-point and falls after.
``"reach"``
    The undisturbed reach of the docs' first snippet: pass the via-point at any time (its
    minimum distance), with a small stiffness cost.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import UnknownNameError
from .policy import ImpedancePolicy
from .task import Disturbance, Task

__all__ = ["TASKS", "make_task", "LibraryTask", "VIA_TIME"]

Q_INIT = np.array([np.pi / 12, 5 * np.pi / 6])
VIA_TIME = 0.7  # [s]
DURATION = 1.5  # [s]


@dataclass(frozen=True)
class LibraryTask:
    """A task with what the command line needs to show it."""

    task: Task
    via_time: float | None
    defaults: dict[str, Any]


def _geometry() -> tuple[Any, np.ndarray, np.ndarray, np.ndarray]:
    from ..robots import load

    arm = load("planar2")
    p_i = arm.forward_kinematics(Q_INIT, frame="ee")
    return arm, p_i, p_i + [0.4, 0.6, 0.0], p_i + [0.0, 1.2, 0.0]


def _policy(p_i: np.ndarray, goal: np.ndarray) -> ImpedancePolicy:
    from ..dmp import DMP
    from ..eda.variable import Schedule

    return ImpedancePolicy(DMP.discrete(n_dims=3, n_basis=8), p_i, goal, duration=1.0, t0=0.2,
                           stiffness=Schedule(n_basis=8, value=200.0, bounds=(20.0, 1000.0)),
                           damping_ratio=1.0)


class ViaPointCost:
    """Per-tick cost: the via-point miss at its tick, and the stiffness (picklable)."""

    def __init__(self, via: np.ndarray, via_time: float, weight: float = 1e4,
                 stiffness_weight: float = 1e-3) -> None:
        self.via, self.via_time = via, via_time
        self.weight, self.stiffness_weight = weight, stiffness_weight

    def __call__(self, run: Any) -> np.ndarray:
        r = self.stiffness_weight * np.asarray(run.signals["stiffness"]) / len(run.t)
        k = int(np.searchsorted(run.t, self.via_time))
        r[k] += self.weight * float(np.sum((run.p[k] - self.via) ** 2))
        return r


class ReachCost:
    """The first snippet's cost: the via-point's smallest distance, and the stiffness."""

    def __init__(self, via: np.ndarray) -> None:
        self.via = via

    def __call__(self, run: Any) -> float:
        miss = np.linalg.norm(run.p - self.via, axis=1).min()
        return float(1e4 * miss**2 + 1e-3 * np.mean(run.signals["stiffness"]))


def via_point(repeats: int = 4, engine: str = "python") -> LibraryTask:
    """Buchli et al.'s via-point task with a disturbance model (see the module).

    ``engine="native"`` runs its episodes compiled (see :class:`~primitives.learn.Task`).
    """
    arm, p_i, via, goal = _geometry()
    dist = Disturbance(force=15.0, pulses=3, pulse_duration=0.1, sensor_noise=2e-4,
                       payload=0.3)
    task = Task(arm, _policy(p_i, goal), ViaPointCost(via, VIA_TIME), DURATION, q=Q_INIT,
                disturbance=dist, repeats=repeats, engine=engine)
    return LibraryTask(task, VIA_TIME, {"method": "pibb", "updates": 40, "samples": 12})


def reach(engine: str = "python") -> LibraryTask:
    """The undisturbed via-point reach of the first snippet (``engine`` as for via_point)."""
    arm, p_i, via, goal = _geometry()
    task = Task(arm, _policy(p_i, goal), ReachCost(via), DURATION, q=Q_INIT, engine=engine)
    return LibraryTask(task, None, {"method": "pibb", "updates": 40, "samples": 12})


TASKS: dict[str, tuple[Callable[..., LibraryTask], str]] = {
    "via-point": (via_point, "Buchli et al. 2011: variable impedance through a via-point, "
                  "under random pushes"),
    "reach": (reach, "the docs' via-point reach, undisturbed"),
}


def make_task(name: str, engine: str = "python") -> LibraryTask:
    """The named task (see :data:`TASKS`), its episodes on ``engine`` ("python", "native")."""
    if name not in TASKS:
        raise UnknownNameError("learning task", name, TASKS)
    return TASKS[name][0](engine=engine)
