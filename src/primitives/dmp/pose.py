"""Pose DMPs: position and orientation on one canonical system (one phase, one time base)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import positive
from ..errors import InvalidParameterError
from .canonical_system import CanonicalSystem
from .dmp import DMP
from .pose_runner import PoseRunner, start_pose
from .quaternion import QuaternionDMP, Scaling
from .quaternion_rollout import QuaternionRollout
from .regression import Method
from .rollout import DMPRollout

__all__ = ["PoseDMP", "PoseRollout"]


@dataclass(frozen=True, eq=False)
class PoseRollout:
    """A pose rollout: position and orientation rollouts on one time grid and one phase.

    Attributes
    ----------
    position : DMPRollout
        Positions, velocities, accelerations, shape (m, 3).
    orientation : QuaternionRollout
        Quaternions (m, 4), angular velocities and accelerations (m, 3).
    """

    position: DMPRollout
    orientation: QuaternionRollout

    @property
    def times(self) -> np.ndarray:
        """The common time grid, shape (m,) [s]."""
        return self.position.times

    @property
    def phases(self) -> np.ndarray:
        """The common phase ``s``, shape (m,)."""
        return self.position.phases  # type: ignore[return-value]

    def pose(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) or (m, 3) [m] and rotation (3, 3) or (m, 3, 3) at ``t`` [s]."""
        return self.position.position(t), self.orientation.rotation(t)

    def __repr__(self) -> str:
        t = self.times
        return f"PoseRollout({t.shape[0]} samples, t in [{t[0]:g}, {t[-1]:g}] s)"


@dataclass(frozen=True, eq=False)
class PoseDMP:
    """A position DMP and a quaternion DMP driven by ONE canonical system.

    Both share the canonical-system object (the orientation DMP's is replaced by the position
    DMP's, which must have the same ``alpha_s``), one ``tau`` and, in :meth:`rollout`, one
    ``t0``: position and orientation run on one time base, so temporal scaling stretches both
    together and ``rollout(...).position.phases`` equals ``.orientation.phases`` bit for bit.

    Parameters
    ----------
    position : DMP
        A discrete 3-D position DMP.
    orientation : QuaternionDMP
        The orientation DMP (same ``alpha_s`` and ``tau``).
    """

    position: DMP
    orientation: QuaternionDMP

    def __post_init__(self) -> None:
        if not isinstance(self.position, DMP) or self.position.kind != "discrete" \
                or self.position.n_dims != 3:
            raise InvalidParameterError(
                f"position must be a discrete 3-D DMP; got {self.position!r}")
        if not isinstance(self.orientation, QuaternionDMP):
            raise InvalidParameterError(
                f"orientation must be a QuaternionDMP; got {self.orientation!r}")
        if self.position.alpha_s != self.orientation.alpha_s:
            raise InvalidParameterError(
                "position and orientation must share one canonical system; alpha_s is "
                f"{self.position.alpha_s!r} and {self.orientation.alpha_s!r}")
        if self.position.tau != self.orientation.tau:
            raise InvalidParameterError(
                "position and orientation must share one time constant; tau is "
                f"{self.position.tau!r} and {self.orientation.tau!r}")
        if self.orientation.canonical is not self.position.canonical:
            object.__setattr__(self, "orientation",
                               self.orientation._copy_with(canonical=self.position.canonical))

    @classmethod
    def discrete(cls, n_basis: int = 50, alpha_z: float = 10.0, beta_z: float | None = None,
                 alpha_s: float = 1.0, *, tau: float = 1.0,
                 scaling: Scaling = "similarity") -> PoseDMP:
        """Position and orientation DMPs with the same basis, gains and phase, zero weights."""
        pos = DMP.discrete(3, n_basis, alpha_z, beta_z, alpha_s, tau=tau)
        ori = QuaternionDMP(pos.canonical, pos.forcing_term, pos.transformation,
                            np.zeros((3, pos.n_basis)), pos.tau, scaling=scaling)
        return cls(pos, ori)

    @property
    def canonical(self) -> CanonicalSystem:
        """The one canonical system of both DMPs."""
        return self.position.canonical

    @property
    def tau(self) -> float:
        """The common time constant [s]."""
        return self.position.tau

    def fit(self, t: npt.ArrayLike, positions: npt.ArrayLike, orientations: npt.ArrayLike,
            velocities: npt.ArrayLike | None = None,
            accelerations: npt.ArrayLike | None = None,
            angular_velocities: npt.ArrayLike | None = None,
            angular_accelerations: npt.ArrayLike | None = None, *,
            method: Method = "lstsq") -> PoseDMP:
        """Fit both DMPs to one pose demonstration sampled at ``t`` (one ``tau``).

        Parameters
        ----------
        t : array_like, shape (P,), [s]
            Sample times.
        positions : array_like, shape (P, 3), [m]
            Demonstrated positions; ``velocities``, ``accelerations`` optional, as :meth:`DMP.fit`.
        orientations : array_like, shape (P, 3, 3) or (P, 4)
            Demonstrated orientations; angular velocities and accelerations optional, as
            :meth:`QuaternionDMP.fit`.
        method : {"lstsq", "lwr"}
            Regression, for both.
        """
        pos = self.position.fit(t, positions, velocities, accelerations, method=method)
        ori = self.orientation.fit(t, orientations, angular_velocities, angular_accelerations,
                                   method=method)
        return PoseDMP(pos, ori)

    def rollout(self, times: npt.ArrayLike, *, start_position: npt.ArrayLike | None = None,
                goal_position: npt.ArrayLike | None = None,
                start_orientation: npt.ArrayLike | None = None,
                goal_orientation: npt.ArrayLike | None = None, tau: float | None = None,
                t0: float = 0.0, forcing_window: bool = True) -> PoseRollout:
        """Roll out position and orientation on one phase (one ``tau``, one ``t0``).

        Parameters are those of :meth:`DMP.rollout` and :meth:`QuaternionDMP.rollout`
        (orientations as (4,) quaternions or (3, 3) rotations); the defaults are the
        demonstration's.
        """
        tau_ = self.tau if tau is None else positive(tau, "tau")
        pos = self.position.rollout(times, start=start_position, goal=goal_position, tau=tau_,
                                    t0=t0, forcing_window=forcing_window)
        ori = self.orientation.rollout(pos.times, start=start_orientation,
                                       goal=goal_orientation, tau=tau_, t0=t0,
                                       forcing_window=forcing_window)
        return PoseRollout(pos, ori)

    def __repr__(self) -> str:
        return f"PoseDMP({self.position!r}, {self.orientation!r})"

    def start(self, *, start_position: npt.ArrayLike | None = None,
              goal_position: npt.ArrayLike | None = None,
              start_orientation: npt.ArrayLike | None = None,
              goal_orientation: npt.ArrayLike | None = None, tau: float | None = None,
              t0: float = 0.0, forcing_window: bool = True, time: float = 0.0,
              velocity: npt.ArrayLike | None = None,
              angular_velocity: npt.ArrayLike | None = None) -> PoseRunner:
        """Begin an online run: a mutable :class:`PoseRunner` stepping both parts on one clock.

        Arguments as :meth:`rollout` (without the grid) and
        ``primitives.dmp.pose_runner.start_pose``.
        """
        return start_pose(self, start_position=start_position, goal_position=goal_position,
                          start_orientation=start_orientation,
                          goal_orientation=goal_orientation, tau=tau, t0=t0,
                          forcing_window=forcing_window, time=time, velocity=velocity,
                          angular_velocity=angular_velocity)
