"""Dynamic Movement Primitives: canonical system, forcing term, transformation system, DMP.

Importing this package loads neither MuJoCo nor Pinocchio: a DMP rollout is a plain
:class:`~primitives.trajectory.SampledTrajectory`. Orientation: :class:`QuaternionDMP`
(quaternions w, x, y, z), and :class:`PoseDMP`, position and orientation on one phase.
"""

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
