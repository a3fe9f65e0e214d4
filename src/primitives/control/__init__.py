"""Controllers that turn desired trajectories (DMP rollouts) into joint torques.

Every controller is an :class:`~primitives.Action`, so they add up like impedances:
``InverseDynamics(ref) + JointPD(50, 30, ref)``. They read the robot model of the tick they are
evaluated in, never one fixed at construction.
"""

from ._common import jacobian_dot_dq_at
from .ik import TaskSpaceInverseDynamics, joint_reference, numerical_ik, planar2_ik
from .inverse_dynamics import InverseDynamics, consistent_reference
from .online import OnlineTaskInverseDynamics
from .pd import JointPD
from .sliding_mode import SlidingMode

__all__ = [
    "InverseDynamics",
    "consistent_reference",
    "JointPD",
    "TaskSpaceInverseDynamics",
    "joint_reference",
    "planar2_ik",
    "numerical_ik",
    "SlidingMode",
    "OnlineTaskInverseDynamics",
    "jacobian_dot_dq_at",
]
