"""Orientation trajectories: a rotation and its angular velocity at any time.

The orientation counterpart of :class:`~primitives.trajectory.Trajectory`, shared by both
families: an EDA's virtual orientation (``eda.OrientationSubmovement``) and a DMP's rollout
(``dmp.QuaternionRollout``) are both orientation trajectories, so a quaternion DMP can drive a
rotational impedance directly.

Conventions: rotation matrices map the frame's axes to world axes, shape (3, 3); angular
velocities are in world axes [rad/s], shape (3,).
"""

from __future__ import annotations

import abc

import numpy as np
import numpy.typing as npt

from .errors import InvalidParameterError

__all__ = ["OrientationTrajectory"]


class OrientationTrajectory(abc.ABC):
    """A rotation as a function of time, with its world-axis angular velocity."""

    @abc.abstractmethod
    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotations, shape (m, 3, 3), and angular velocities [rad/s], shape (m, 3), at ``t``."""

    def _call(self, t: npt.ArrayLike, which: int) -> np.ndarray:
        ta = np.asarray(t, dtype=float)
        if ta.ndim > 1 or not np.all(np.isfinite(ta)):
            raise InvalidParameterError("t must be a finite scalar or 1-D array of times")
        out = self._evaluate(np.atleast_1d(ta))[which]
        return out[0] if ta.ndim == 0 else out

    def rotation(self, t: npt.ArrayLike) -> np.ndarray:
        """Rotation at ``t`` [s]: shape (3, 3), or (m, 3, 3) for ``m`` times."""
        return self._call(t, 0)

    def angular_velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Angular velocity in world axes [rad/s]: shape (3,), or (m, 3)."""
        return self._call(t, 1)


