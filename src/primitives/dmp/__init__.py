"""Dynamic Movement Primitives: canonical system, forcing term, transformation system, DMP.

Importing this package loads neither MuJoCo nor Pinocchio: a DMP rollout is a plain
:class:`~primitives.trajectory.SampledTrajectory`. Orientation: :class:`QuaternionDMP`
(quaternions w, x, y, z), and :class:`PoseDMP`, position and orientation on one phase.
"""

from .canonical_system import CanonicalSystem
from .coupling import ObstacleCoupling, rotation_about
from .dmp import DMP, FORMAT_VERSION, DMPRollout, DMPRunner
from .forcing_term import ForcingTerm, default_centers, default_widths
from .goal import FilteredGoal, FirstOrderGoal, GoalSchedule, SecondOrderGoal
from .quaternion import (
    QUATERNION_FORMAT_VERSION,
    PoseDMP,
    PoseRollout,
    QuaternionDMP,
    QuaternionRollout,
    quaternion_from_rotation,
    rotation_from_quaternion,
)
from .transformation_system import TransformationSystem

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
    "DMPRollout",
    "DMPRunner",
    "FORMAT_VERSION",
    "QuaternionDMP",
    "QuaternionRollout",
    "PoseDMP",
    "PoseRollout",
    "quaternion_from_rotation",
    "rotation_from_quaternion",
    "QUATERNION_FORMAT_VERSION",
]
