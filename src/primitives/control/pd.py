"""Joint-space PD feedback on a desired trajectory: the DMP side's low-gain safety net."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..actions import Action, BoundAction
from ..robots.protocol import Robot
from ..trajectory import Trajectory, as_trajectory
from ._common import Gain, check_dof

__all__ = ["JointPD"]


@dataclass(frozen=True, eq=False, init=False)
class JointPD(Action):
    r"""Proportional-derivative feedback towards a joint trajectory.

    .. math::

        \tau = K (q_{des} - q) + B (\dot q_{des} - \dot q)

    Added to :class:`InverseDynamics` of the same trajectory it gives the controller of the
    paper's unexpected-contact example (``K = 50``, ``B = 30``).

    Its damping ``B`` is bounded as :class:`~primitives.eda.JointDamping`'s is (stable only
    while each joint's ``B_jj < 2 M_jj / dt``): the paper's gains suit its planar arms, not
    the light wrist of a real arm.

    Parameters
    ----------
    stiffness : float or array_like, shape (n,) or (n, n), [N m/rad]
        ``K``, symmetric positive semi-definite.
    damping : float or array_like, shape (n,) or (n, n), [N m s/rad]
        ``B``, symmetric positive semi-definite.
    trajectory : Trajectory or array_like, shape (n,)
        The desired joint trajectory, or a constant posture [rad].

    Signals
    -------
    ``q_ref`` (n,) and ``q_error`` = ``q_ref - q`` (n,) [rad].
    """

    stiffness: Gain
    damping: Gain
    trajectory: Trajectory

    def __init__(self, stiffness: npt.ArrayLike, damping: npt.ArrayLike,
                 trajectory: Trajectory | Sequence[float] | np.ndarray) -> None:
        object.__setattr__(self, "stiffness", Gain(stiffness, "stiffness", definite=False))
        object.__setattr__(self, "damping", Gain(damping, "damping", definite=False))
        object.__setattr__(self, "trajectory", as_trajectory(trajectory, "trajectory"))

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """PD torque at time ``t`` [s] for the robot's current state, shape (n,) [N m]."""
        check_dof(self.trajectory, robot)
        n = robot.dof
        tr = self.trajectory
        return (self.stiffness.matrix(n) @ (tr.position(t) - robot.q)
                + self.damping.matrix(n) @ (tr.velocity(t) - robot.dq))

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Sample the trajectory once on the tick grid."""
        check_dof(self.trajectory, robot)
        ref = self.trajectory.sample(times)
        n = robot.dof
        return _BoundPD(robot, self.stiffness.matrix(n), self.damping.matrix(n),
                        ref.positions, ref.velocities)

    def __repr__(self) -> str:
        return f"JointPD({self.stiffness!r}, {self.damping!r}, {self.trajectory!r})"


class _BoundPD(BoundAction):
    def __init__(self, robot: Robot, K: np.ndarray, B: np.ndarray, Q: np.ndarray,
                 DQ: np.ndarray) -> None:
        self.robot, self.K, self.B, self.Q, self.DQ = robot, K, B, Q, DQ
        n = robot.dof
        # the signal buffers, kept typed: signals' values are float | ndarray in general
        self._q_ref, self._q_error = np.zeros(n), np.zeros(n)
        self.signals = {"q_ref": self._q_ref, "q_error": self._q_error}

    def torque(self, k: int, t: float) -> np.ndarray:
        r = self.robot
        e = self._q_error
        np.subtract(self.Q[k], r.q, out=e)
        self._q_ref[:] = self.Q[k]
        return self.K @ e + self.B @ (self.DQ[k] - r.dq)
