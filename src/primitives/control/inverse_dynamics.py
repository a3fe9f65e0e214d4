"""Feedforward inverse dynamics of a joint trajectory, and its simulator-consistent reference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_times, readonly
from ..actions import Action, BoundAction
from ..errors import InvalidParameterError
from ..robots.protocol import Robot
from ..trajectory import SampledTrajectory, Trajectory
from ._common import check_dof, check_trajectory

__all__ = ["InverseDynamics", "consistent_reference", "REFERENCES"]

REFERENCES = ("continuous", "euler")


def consistent_reference(trajectory: Trajectory, times: npt.ArrayLike) -> SampledTrajectory:
    r"""The trajectory re-discretised so that semi-implicit Euler reproduces it exactly.

    MuJoCo's ``Euler`` integrator steps ``dq[k+1] = dq[k] + dt ddq[k]``,
    ``q[k+1] = q[k] + dt dq[k+1]``. The returned reference keeps the positions of
    ``trajectory`` on the grid and takes velocities and accelerations from differences:

    .. math::

        \dot q_k = (q_k - q_{k-1}) / dt_k, \qquad
        \ddot q_k = (\dot q_{k+1} - \dot q_k) / dt_{k+1},

    with ``dq[0]`` the trajectory's velocity at ``times[0]``. Integrated by that scheme from
    ``(q[0], dq[0])``, these accelerations land on ``q[k]`` at every tick, so an exact
    inverse-dynamics model tracks the *original* positions to round-off.

    Parameters
    ----------
    trajectory : Trajectory
        Any joint (or task) trajectory.
    times : array_like, shape (m,)
        The simulation's tick grid [s] (``arange(steps) * dt``).

    Returns
    -------
    SampledTrajectory
        Positions, difference velocities and accelerations on ``times``.
    """
    check_trajectory(trajectory)
    t = as_times(times, "times", min_len=2)
    # one tick past the end: the torque of the last tick still acts for one step
    t_ext = np.append(t, 2.0 * t[-1] - t[-2])
    q = trajectory.position(t_ext)
    h = np.diff(t_ext)[:, None]
    dq = np.empty_like(q)
    dq[0] = trajectory.velocity(t[0])
    dq[1:] = np.diff(q, axis=0) / h
    ddq = np.diff(dq, axis=0) / h
    return SampledTrajectory(t, q[:-1], dq[:-1], ddq)


@dataclass(frozen=True, eq=False)
class InverseDynamics(Action):
    r"""Feedforward torque that makes an exact model follow a joint trajectory.

    .. math::

        \tau = M(q_{des}) \ddot q_{des} + C(q_{des}, \dot q_{des}) \dot q_{des}
                + G(q_{des})

    computed by the robot's recursive Newton-Euler (``robot.inverse_dynamics``) at the desired
    state; there is no feedback (add a :class:`JointPD` for that: ``InverseDynamics(ref) +
    JointPD(50, 30, ref)``).

    Parameters
    ----------
    trajectory : Trajectory, shape (n,)
        The desired joint trajectory (a DMP rollout, a submovement, ...) [rad].
    gravity : bool
        Include ``G(q_des)`` (zero on a robot without gravity). False leaves gravity to another
        term, e.g. a gravity compensation evaluated at the measured ``q``.
    reference : {"continuous", "euler"}
        ``"continuous"`` (default) evaluates the trajectory at each tick time, as the paper's
        equation reads; with MuJoCo's semi-implicit Euler at 1 ms that leaves a tracking error
        of about 1e-3 rad, which is the integrator's, not the model's. ``"euler"`` uses
        :func:`consistent_reference` on the run's tick grid, with which tracking is exact to
        round-off. The default is the continuous one because the controller should not depend
        on how the plant is integrated: on a real robot, or in a simulator with another
        integrator or step, ``"euler"`` would encode a wrong assumption; use it to check a
        model or to reproduce figures that show round-off tracking.

    Signals
    -------
    ``q_ref`` (n,), ``dq_ref`` (n,), ``q_error`` = ``q_ref - q`` (n,) [rad, rad/s].

    References
    ----------
    The paper, Section "The Existence of an Inverse Dynamics Model", Eq. (robot manipulator).
    """

    trajectory: Trajectory
    gravity: bool = True
    reference: str = "continuous"

    def __post_init__(self) -> None:
        if not isinstance(self.trajectory, Trajectory):
            raise InvalidParameterError(
                f"trajectory must be a Trajectory (position, velocity, acceleration); "
                f"got {type(self.trajectory).__name__}")
        if not isinstance(self.gravity, bool):
            raise InvalidParameterError(f"gravity must be True or False; got {self.gravity!r}")
        if not isinstance(self.reference, str) or self.reference not in REFERENCES:
            raise InvalidParameterError(
                f"reference must be one of {list(REFERENCES)}; got {self.reference!r}")

    def _tau(self, robot: Robot, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        tau = robot.inverse_dynamics(q, dq, ddq)
        if not self.gravity:
            tau = tau - robot.inverse_dynamics(q, np.zeros_like(q), np.zeros_like(q))
        return tau

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Feedforward torque at time ``t`` [s] (the trajectory evaluated at ``t``), shape (n,)."""
        check_dof(self.trajectory, robot)
        tr = self.trajectory
        return self._tau(robot, tr.position(t), tr.velocity(t), tr.acceleration(t))

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Sample the reference on the tick grid and compute every feedforward torque once."""
        check_dof(self.trajectory, robot)
        ref = (consistent_reference(self.trajectory, times) if self.reference == "euler"
               else self.trajectory.sample(times))
        Q, DQ, DDQ = ref.positions, ref.velocities, ref.accelerations
        tau = np.array([self._tau(robot, Q[k], DQ[k], DDQ[k]) for k in range(Q.shape[0])])
        return _BoundFeedforward(robot, Q, DQ, readonly(tau))

    def __repr__(self) -> str:
        extra = "" if self.gravity else ", gravity=False"
        extra += "" if self.reference == "continuous" else f", reference={self.reference!r}"
        return f"InverseDynamics({self.trajectory!r}{extra})"


class _BoundFeedforward(BoundAction):
    """Plays back precomputed torques; reports the reference and the tracking error."""

    def __init__(self, robot: Robot, Q: np.ndarray, DQ: np.ndarray, tau: np.ndarray) -> None:
        self.robot, self.Q, self.DQ, self.tau = robot, Q, DQ, tau
        n = robot.dof
        # the signal buffers, kept typed: signals' values are float | ndarray in general
        self._q_ref, self._dq_ref, self._q_error = np.zeros(n), np.zeros(n), np.zeros(n)
        self.signals = {"q_ref": self._q_ref, "dq_ref": self._dq_ref, "q_error": self._q_error}

    def torque(self, k: int, t: float) -> np.ndarray:
        self._q_ref[:] = self.Q[k]
        self._dq_ref[:] = self.DQ[k]
        np.subtract(self.Q[k], self.robot.q, out=self._q_error)
        return self.tau[k].copy()
