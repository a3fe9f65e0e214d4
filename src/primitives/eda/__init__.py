"""Elementary Dynamic Actions: submovements, oscillations and mechanical impedances.

Kinematic primitives (:class:`Submovement`, :class:`Oscillation`, :class:`FourierSeries`,
:class:`~primitives.trajectory.Constant`) are trajectories and add up into a virtual trajectory;
impedances (:class:`JointImpedance`, :class:`TaskImpedance`, ...) are actions and add up into
one torque command, the Norton equivalent network of the paper.
"""

from __future__ import annotations

from ..trajectory import Constant
from .energy import EnergyLimited, energy_modulation
from .impedance import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    RotationalImpedance,
    TaskImpedance,
)
from .limits import TorqueLimit
from .orientation import (
    FixedOrientation,
    OrientationSubmovement,
    OrientationTrajectory,
    rotation_from_rotvec,
    rotvec_from_rotation,
)
from .oscillation import FourierSeries, Oscillation
from .repeller import Repeller
from .submovement import PROFILES, BetaProfile, MinimumJerk, MinimumSnap, Profile, Submovement
from .tank import EnergyTank
from .variable import Schedule, VariableTaskImpedance

__all__ = [
    "Submovement",
    "Profile",
    "MinimumJerk",
    "MinimumSnap",
    "BetaProfile",
    "PROFILES",
    "Oscillation",
    "FourierSeries",
    "Constant",
    "OrientationTrajectory",
    "FixedOrientation",
    "OrientationSubmovement",
    "rotation_from_rotvec",
    "rotvec_from_rotation",
    "JointImpedance",
    "TaskImpedance",
    "RotationalImpedance",
    "JointDamping",
    "Repeller",
    "GravityCompensation",
    "TorqueLimit",
    "EnergyLimited",
    "energy_modulation",
    "Schedule",
    "VariableTaskImpedance",
    "EnergyTank",
]
