"""Dynamic Movement Primitives: canonical system, forcing term, transformation system, DMP.

Importing this package loads neither MuJoCo nor Pinocchio: a DMP rollout is a plain
:class:`~primitives.trajectory.SampledTrajectory`. Orientation: :class:`QuaternionDMP`
(quaternions w, x, y, z), and :class:`PoseDMP`, position and orientation on one phase.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from ..rotations import quaternion_from_rotation, rotation_from_quaternion
    from .canonical_system import CanonicalSystem
    from .coupling import ObstacleCoupling, rotation_about
    from .dmp import DMP
    from .final_velocity import FinalVelocityDMP
    from .fit_report import FitReport
    from .forcing_term import ForcingTerm, default_centers, default_widths
    from .goal import FilteredGoal, FirstOrderGoal, GoalSchedule, SecondOrderGoal
    from .period import PeriodWarning
    from .persistence import FORMAT_VERSION, QUATERNION_FORMAT_VERSION
    from .pose import PoseDMP, PoseRollout
    from .pose_runner import PoseRunner
    from .quaternion import QuaternionDMP
    from .quaternion_rollout import QuaternionRollout
    from .quaternion_runner import QuaternionRunner
    from .rollout import DMPRollout
    from .runner import DMPRunner
    from .transformation_system import TransformationSystem

#: Where each exported name lives: loaded on first use, so that a first DMP imports only what
#: it needs (the quaternion and pose DMPs, files and couplings cost ~0.05 s cold).
_WHERE = {
    "CanonicalSystem": ".canonical_system", "ForcingTerm": ".forcing_term",
    "default_centers": ".forcing_term", "default_widths": ".forcing_term",
    "TransformationSystem": ".transformation_system", "GoalSchedule": ".goal",
    "FirstOrderGoal": ".goal", "SecondOrderGoal": ".goal", "FilteredGoal": ".goal",
    "ObstacleCoupling": ".coupling", "rotation_about": ".coupling", "DMP": ".dmp",
    "FitReport": ".fit_report", "FinalVelocityDMP": ".final_velocity", "DMPRollout": ".rollout",
    "DMPRunner": ".runner", "FORMAT_VERSION": ".persistence",
    "QUATERNION_FORMAT_VERSION": ".persistence", "PeriodWarning": ".period",
    "QuaternionDMP": ".quaternion", "QuaternionRollout": ".quaternion_rollout",
    "PoseDMP": ".pose", "PoseRollout": ".pose", "PoseRunner": ".pose_runner",
    "QuaternionRunner": ".quaternion_runner", "quaternion_from_rotation": "..rotations",
    "rotation_from_quaternion": "..rotations",
}


def __getattr__(name: str) -> Any:
    where = _WHERE.get(name)
    if where is None:
        try:  # a submodule (primitives.dmp.rollout, ...) read as an attribute
            return importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":  # a real submodule failed to import: say why
                raise
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(where, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "CanonicalSystem",
    "ForcingTerm",
    "default_centers",
    "default_widths",
    "TransformationSystem",
    "GoalSchedule",
    "FirstOrderGoal",
    "SecondOrderGoal",
    "FilteredGoal",
    "ObstacleCoupling",
    "rotation_about",
    "DMP",
    "FitReport",
    "FinalVelocityDMP",
    "DMPRollout",
    "DMPRunner",
    "FORMAT_VERSION",
    "PeriodWarning",
    "QuaternionDMP",
    "QuaternionRollout",
    "PoseDMP",
    "PoseRollout",
    "PoseRunner",
    "QuaternionRunner",
    "quaternion_from_rotation",
    "rotation_from_quaternion",
    "QUATERNION_FORMAT_VERSION",
]
