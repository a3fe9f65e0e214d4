"""Task-space tracking on a redundant arm: velocity-based control, no joint-velocity integration.

Nakanishi et al. (2008), equivalent to Slotine and Li's sliding-mode controller; the paper's
Section "Managing Kinematic Redundancy".
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .._validation import as_vector
from ..actions import Action, BoundAction
from ..errors import InvalidParameterError, SingularityError
from ..robots.protocol import Robot
from ..trajectory import Trajectory
from ._common import Gain, JacobianInverse, check_inverse, task_axes, task_columns

__all__ = ["SlidingMode"]

NullSpace = Callable[[Robot, float], np.ndarray]


@dataclass(frozen=True, eq=False)
class SlidingMode(Action):
    r"""Track a task trajectory with reference velocities from the Jacobian pseudo-inverse.

    .. math::

        \dot p_r &= \dot p_{des} + \Lambda_1 (p_{des} - p), \qquad
        \dot q_r = J^+ \dot p_r \; [+ (I - J^+ J)\, \dot q_0] \\
        \ddot p_r &= \ddot p_{des} + \Lambda_1 (\dot p_{des} - \dot p), \qquad
        \ddot q_r = J^+ (\ddot p_r - \dot J \dot q) \\
        \tau &= M(q) \ddot q_r + C(q, \dot q) \dot q_r + G(q) - \Lambda_2 (\dot q - \dot q_r)

    everything at the measured state (``J^+ = J^T (J J^T)^{-1}``). With an exact model the
    sliding variable ``dq - dq_r`` decays, and with it the task error ``p_des - p``.

    Parameters
    ----------
    trajectory : Trajectory, shape (3,) or one dimension per task axis, [m]
        The desired position of ``frame`` (a DMP rollout).
    frame : str
        The controlled frame.
    lambda1 : float or array_like, shape (m,) or (m, m), [1/s]
        Task-space error gain ``Lambda_1``, symmetric positive definite (80 in the paper).
    lambda2 : float or array_like, shape (n,) or (n, n), [N m s/rad]
        Joint-velocity gain ``Lambda_2``, symmetric positive definite (100 in the paper).
    inverse : {"exact", "damped"}
        ``"exact"``: the Moore-Penrose ``J^+``, refused where ``sigma_min / sigma_max <
        threshold`` (a :class:`~primitives.SingularityError`); ``"damped"``:
        ``(J^T J + damping^2 I)^-1 J^T``, finite at singularities.
    damping : float, [m]
        Damping of the damped inverse.
    threshold : float
        Singularity threshold of the exact inverse.
    null_space : callable, optional
        ``dq0 = null_space(robot, t)`` (n,) [rad/s], a joint velocity projected onto the null
        space of ``J`` and added to ``dq_r`` (e.g. towards a posture); its time derivative is
        not fed forward.
    axes : {"auto", "xy", "xyz", ...} or sequence of int
        Task axes; ``"auto"``: x, y for planar arms, else x, y, z.
    gravity : bool
        Include ``G(q)``.

    Signals
    -------
    ``p_ref`` (m,), ``p_error`` = ``p_ref - p`` (m,) [m], ``dq_r`` (n,) [rad/s],
    ``sigma_ratio`` = ``sigma_min / sigma_max`` of ``J(q)``.

    References
    ----------
    J. Nakanishi et al., "Operational space control: a theoretical and empirical comparison",
    IJRR 27(6), 2008; J.-J. Slotine and W. Li, "On the adaptive control of robot manipulators",
    IJRR 6(3), 1987.
    """

    trajectory: Trajectory
    frame: str = "ee"
    lambda1: Gain | float = 80.0
    lambda2: Gain | float = 100.0
    inverse: str = "exact"
    damping: float = 0.1
    threshold: float = 1e-3
    null_space: NullSpace | None = None
    axes: str | Sequence[int] = "auto"
    gravity: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.trajectory, Trajectory):
            raise InvalidParameterError(
                f"trajectory must be a Trajectory; got {type(self.trajectory).__name__}")
        for name in ("lambda1", "lambda2"):
            value = getattr(self, name)
            if not isinstance(value, Gain):
                object.__setattr__(self, name, Gain(value, name, definite=True))
        _, d, th = check_inverse(self.inverse, self.damping, self.threshold)
        object.__setattr__(self, "damping", d)
        object.__setattr__(self, "threshold", th)
        if self.null_space is not None and not callable(self.null_space):
            raise InvalidParameterError(
                f"null_space must be a callable f(robot, t) -> dq0 or None; "
                f"got {self.null_space!r}")
        if not (isinstance(self.axes, str) and self.axes == "auto"):
            task_axes(self.axes, None, self.frame, np.zeros(0))  # type: ignore[arg-type]
        if not isinstance(self.gravity, bool):
            raise InvalidParameterError(f"gravity must be True or False; got {self.gravity!r}")

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Torque for the robot's current state at ``t`` [s], shape (n,) [N m]."""
        b = self._bound(robot, np.array([float(t), float(t) + 1e-3]))
        return b.torque(0, float(t))

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Sample the task trajectory once on the tick grid."""
        return self._bound(robot, np.asarray(times, dtype=float))

    def _bound(self, robot: Robot, times: np.ndarray) -> _BoundSlidingMode:
        rows = task_axes(self.axes, robot, self.frame, np.array(robot.q))
        cols = task_columns(self.trajectory, rows)
        ref = self.trajectory.sample(times)
        P, DP, DDP = (a[:, cols] for a in (ref.positions, ref.velocities, ref.accelerations))
        assert isinstance(self.lambda1, Gain) and isinstance(self.lambda2, Gain)
        return _BoundSlidingMode(self, robot, times, rows, P, DP, DDP,
                                 self.lambda1.matrix(rows.size), self.lambda2.matrix(robot.dof))

    def __repr__(self) -> str:
        opts = f", inverse='damped', damping={self.damping:g}" if self.inverse == "damped" else ""
        return (f"SlidingMode({self.trajectory!r}, frame={self.frame!r}, "
                f"lambda1={self.lambda1!r}, lambda2={self.lambda2!r}{opts})")


class _BoundSlidingMode(BoundAction):
    def __init__(self, a: SlidingMode, robot: Robot, times: np.ndarray, rows: np.ndarray,
                 P: np.ndarray, DP: np.ndarray, DDP: np.ndarray, L1: np.ndarray,
                 L2: np.ndarray) -> None:
        self.a, self.robot, self.times, self.rows = a, robot, times, rows
        self.P, self.DP, self.DDP, self.L1, self.L2 = P, DP, DDP, L1, L2
        self.inv = JacobianInverse(a.inverse, a.damping, a.threshold)
        n, m = robot.dof, rows.size
        self.eye = np.eye(n)
        # the signal buffers, kept typed: signals' values are float | ndarray in general
        self._p_ref, self._p_error, self._dq_r = np.zeros(m), np.zeros(m), np.zeros(n)
        self._sigma_ratio = np.zeros(())
        self.signals = {"p_ref": self._p_ref, "p_error": self._p_error, "dq_r": self._dq_r,
                        "sigma_ratio": self._sigma_ratio}

    def torque(self, k: int, t: float) -> np.ndarray:
        r, a, rows = self.robot, self.a, self.rows
        dq = r.dq
        J = r.jacobian(a.frame)[rows]
        Jinv, ratio = self.inv(J)
        if Jinv is None:
            raise SingularityError(
                f"J(q) is singular at t = {t:.4f} s: sigma_min/sigma_max = {ratio:.3g} < "
                f"threshold {a.threshold:g} at q = "
                f"{np.array2string(r.q, precision=6, separator=', ')} rad; "
                "use inverse='damped' to pass it", time=t, q=r.q, dq=dq)
        e = self._p_error
        np.subtract(self.P[k], r.frame_position(a.frame)[rows], out=e)
        dq_r = Jinv @ (self.DP[k] + self.L1 @ e)
        if a.null_space is not None:
            dq0 = as_vector(a.null_space(r, t), "null_space output", r.dof)
            dq_r += (self.eye - Jinv @ J) @ dq0
        ddp_r = self.DDP[k] + self.L1 @ (self.DP[k] - J @ dq)
        ddq_r = Jinv @ (ddp_r - r.jacobian_dot_dq(a.frame)[rows])
        tau = r.mass_matrix() @ ddq_r + r.coriolis_matrix() @ dq_r - self.L2 @ (dq - dq_r)
        if a.gravity:
            tau += r.gravity()
        self._p_ref[:] = self.P[k]
        self._dq_r[:] = dq_r
        self._sigma_ratio[()] = ratio
        return tau
