"""Learning by trial: policy improvement over DMPs and variable impedance, rollouts in parallel.

A :class:`Task` (robot, :class:`ImpedancePolicy`, cost, duration, disturbances) is improved by
:func:`optimize` with PI^BB, PI^2 or CMA-ES; rollouts run on a sequential, multi-process or Ray
executor with identical results; :func:`sweep` searches any parameters on the same executors.
"""

from __future__ import annotations

from ..eda.variable import Schedule
from .executors import Executor, Outcome, ProcessExecutor, RayExecutor, SequentialExecutor
from .optimize import optimize
from .policy import ImpedancePolicy
from .result import Failure, LearningResult
from .sweep import SweepResult, sweep
from .task import Disturbance, Episode, Task
from .updaters import CMAES, PI2, PIBB, Updater, reward_weights

__all__ = [
    "Schedule",
    "ImpedancePolicy",
    "Task",
    "Disturbance",
    "Episode",
    "optimize",
    "sweep",
    "SweepResult",
    "LearningResult",
    "Failure",
    "Executor",
    "Outcome",
    "SequentialExecutor",
    "ProcessExecutor",
    "RayExecutor",
    "Updater",
    "PIBB",
    "PI2",
    "CMAES",
    "reward_weights",
]
