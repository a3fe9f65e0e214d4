"""Dynamic Movement Primitives: canonical system, forcing term, transformation system, DMP.

Importing this package loads neither MuJoCo nor Pinocchio: a DMP rollout is a plain
:class:`~primitives.trajectory.SampledTrajectory`.
"""

from .canonical_system import CanonicalSystem
from .coupling import ObstacleCoupling, rotation_about
from .dmp import DMP, FORMAT_VERSION, DMPRollout, DMPRunner
from .forcing_term import ForcingTerm, default_centers, default_widths
from .goal import FilteredGoal, FirstOrderGoal, GoalSchedule, SecondOrderGoal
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
]
