"""Probabilistic Movement Primitives (Paraschos et al. 2013, 2018): distributions of trajectories.

A :class:`ProMP` is learnt from several demonstrations (:meth:`ProMP.fit`), knows its mean,
standard deviation and covariance at any time (:meth:`ProMP.mean`, :meth:`ProMP.std`,
:meth:`ProMP.covariance`), passes through new via-points by Gaussian conditioning
(:meth:`ProMP.condition`), draws trajectories (:meth:`ProMP.sample`) and combines with others
(:func:`coactivate`, :func:`blend`). Its mean is a :class:`~primitives.trajectory.Trajectory`
(:meth:`ProMP.mean_trajectory`), so an impedance can follow it, and
:class:`VariabilityImpedance` is a task-space impedance whose stiffness follows its variability.
"""

from __future__ import annotations

from .basis import Basis
from .blend import TrajectoryDistribution, blend, coactivate
from .condition import CONDITION_LIMIT, MISS_LIMIT, ConditioningWarning
from .impedance import VariabilityImpedance, stiffness_from_covariance
from .mean import ProMPMean
from .promp import ProMP

__all__ = [
    "ProMP",
    "ProMPMean",
    "Basis",
    "ConditioningWarning",
    "CONDITION_LIMIT",
    "MISS_LIMIT",
    "coactivate",
    "blend",
    "TrajectoryDistribution",
    "VariabilityImpedance",
    "stiffness_from_covariance",
]
