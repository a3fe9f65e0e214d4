"""Virtual orientations of the EDA family: a fixed rotation and a rotational submovement.

Rotations are ``(3, 3)`` matrices (frame to world). Angular velocities are in world axes, so
that they compare directly with the angular rows of the robot's world-aligned Jacobian. The
SO(3) exponential and logarithm live in :mod:`primitives.rotations` (re-exported here and in
:mod:`primitives.eda` under their old names).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive, readonly
from ..orientation import OrientationTrajectory
from ..rotations import as_rotation, rotation_from_rotvec, rotvec_from_rotation
from ._format import fmt as _fmt
from .submovement import Profile, as_profile

__all__ = [
    "rotation_from_rotvec",
    "rotvec_from_rotation",
    "as_rotation",
    "OrientationTrajectory",
    "FixedOrientation",
    "OrientationSubmovement",
    "as_orientation_trajectory",
]


@dataclass(frozen=True, eq=False)
class FixedOrientation(OrientationTrajectory):
    """A constant orientation.

    Parameters
    ----------
    rotation_matrix : array_like, shape (3, 3)
        The rotation (frame to world).
    """

    rotation_matrix: np.ndarray

    def __post_init__(self) -> None:
        R = as_rotation(self.rotation_matrix, "rotation_matrix")
        object.__setattr__(self, "rotation_matrix", readonly(np.array(R)))

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m = t.shape[0]
        return np.broadcast_to(self.rotation_matrix, (m, 3, 3)).copy(), np.zeros((m, 3))

    def __repr__(self) -> str:
        rv = rotvec_from_rotation(self.rotation_matrix)
        return f"FixedOrientation(rotvec={_fmt(rv)})"


@dataclass(frozen=True, eq=False, init=False)
class OrientationSubmovement(OrientationTrajectory):
    r"""A rotational submovement: geodesic interpolation (slerp) timed by a submovement profile.

    .. math:: R_0(t) = R_s \exp(s(u)\, [r]_\times), \qquad r = \log(R_s^T R_g),
              \qquad \omega_0 = \dot s\, R_s r

    Parameters
    ----------
    start, goal : array_like, shape (3, 3)
        Rotations before ``t0`` and after ``t0 + duration``.
    duration : float
        Duration [s] > 0.
    t0 : float
        Start time [s].
    profile : str or Profile
        Time scaling, as for :class:`~primitives.eda.Submovement` (minimum jerk by default).
    """

    start: np.ndarray
    goal: np.ndarray
    duration: float
    t0: float
    profile: Profile

    def __init__(self, start: npt.ArrayLike, goal: npt.ArrayLike, duration: float,
                 t0: float = 0.0, profile: str | Profile = "minimum_jerk") -> None:
        object.__setattr__(self, "start", readonly(np.array(as_rotation(start, "start"))))
        object.__setattr__(self, "goal", readonly(np.array(as_rotation(goal, "goal"))))
        object.__setattr__(self, "duration", positive(duration, "duration"))
        object.__setattr__(self, "t0", float(as_vector([t0], "t0")[0]))
        object.__setattr__(self, "profile", as_profile(profile))

    @property
    def rotvec(self) -> np.ndarray:
        """Rotation vector ``r = log(R_s^T R_g)`` in the start frame, shape (3,)."""
        return rotvec_from_rotation(self.start.T @ self.goal)

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = self.rotvec
        u = np.clip((t - self.t0) / self.duration, 0.0, 1.0)
        s = self.profile.evaluate(u, 0)
        ds = self.profile.evaluate(u, 1) / self.duration
        ds[(t <= self.t0) | (t >= self.t0 + self.duration)] = 0.0
        Rs = np.empty((t.shape[0], 3, 3))
        for i, si in enumerate(s):  # once per run (bind), not per tick
            Rs[i] = self.start @ rotation_from_rotvec(si * r)
        Rs[t >= self.t0 + self.duration] = self.goal
        return Rs, np.multiply.outer(ds, self.start @ r)

    def __repr__(self) -> str:
        r = _fmt(self.rotvec)
        return (f"OrientationSubmovement(rotvec={r}, duration={self.duration:g}, "
                f"t0={self.t0:g}, profile={self.profile!r})")


def as_orientation_trajectory(x: OrientationTrajectory | npt.ArrayLike, name: str
                              ) -> OrientationTrajectory:
    """Accept an orientation trajectory or a constant rotation matrix."""
    if isinstance(x, OrientationTrajectory):
        return x
    return FixedOrientation(as_rotation(x, name))
