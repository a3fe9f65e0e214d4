"""Shared pieces of the controllers: gains, task axes, Jacobian inverses, dJ dq at a state."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .._validation import as_gain, as_real_array, positive
from ..errors import InvalidParameterError, ShapeError
from ..robots.protocol import Robot
from ..trajectory import Trajectory

__all__ = ["INVERSES", "Gain", "JacobianInverse", "task_axes", "task_columns",
           "jacobian_dot_dq_at"]

INVERSES = ("exact", "damped")
_AXES = {"x": 0, "y": 1, "z": 2}


class Gain:
    """A gain given as a scalar, a diagonal ``(m,)`` or a full ``(m, m)`` SPD matrix.

    Validated (symmetric, positive (semi-)definite) at construction; :meth:`matrix` broadcasts
    it to the dimension known only once a robot is bound.
    """

    def __init__(self, value: npt.ArrayLike, name: str, *, definite: bool) -> None:
        a = as_real_array(value, name)
        if a.ndim > 2 or (a.ndim and a.shape[0] == 0):
            raise ShapeError(f"{name} must be a scalar, shape (m,) or (m, m); got shape {a.shape}")
        size = 1 if a.ndim == 0 else a.shape[0]
        as_gain(a, name, size, definite=definite)  # raises with the argument's name
        self.value = np.array(a, dtype=float)
        self.value.setflags(write=False)
        self.name, self.definite = name, definite

    def matrix(self, n: int) -> np.ndarray:
        """The gain as an ``(n, n)`` matrix (a ShapeError names the gain if ``n`` misfits)."""
        return as_gain(self.value, self.name, n, definite=self.definite)

    def __repr__(self) -> str:
        v = self.value
        return f"{float(v):g}" if v.ndim == 0 else np.array2string(v, precision=4, separator=", ")


def check_inverse(inverse: str, damping: object, threshold: object) -> tuple[str, float, float]:
    """Validate the ``inverse``, ``damping`` and ``threshold`` arguments."""
    if not isinstance(inverse, str) or inverse not in INVERSES:
        raise InvalidParameterError(f"inverse must be one of {list(INVERSES)}; got {inverse!r}")
    d = positive(damping, "damping")
    if d > 1e100:  # squared in the damped inverse
        raise InvalidParameterError(f"damping must be at most 1e100; got {d:g}")
    return inverse, d, positive(threshold, "threshold")


def check_robot(robot: object, name: str = "robot") -> Robot:
    """``robot`` if it implements the Robot protocol (a model or a loaded arm's ``.model``)."""
    if not isinstance(robot, Robot):
        hint = " (pass arm.model)" if hasattr(robot, "model") else ""
        raise InvalidParameterError(
            f"{name} must be a Robot model (PinocchioModel, MujocoModel){hint}; "
            f"got {type(robot).__name__}")
    return robot


def check_trajectory(trajectory: object, name: str = "trajectory") -> Trajectory:
    """``trajectory`` if it is a :class:`~primitives.trajectory.Trajectory`."""
    if not isinstance(trajectory, Trajectory):
        raise InvalidParameterError(
            f"{name} must be a Trajectory (a Submovement, a DMP rollout, ...); "
            f"got {type(trajectory).__name__}")
    return trajectory


class JacobianInverse:
    """``J^-1`` (``J^+`` for a wide ``J``) or the damped least-squares ``(J^T J + l^2 I)^-1 J^T``.

    Both from one SVD ``J = U S V^T``: exact ``V S^-1 U^T``, damped ``V S/(S^2 + l^2) U^T``.
    :meth:`__call__` also returns ``sigma_min / sigma_max``, which the exact inverse compares
    against ``threshold`` (scale-free, unlike the smallest singular value alone).
    """

    def __init__(self, inverse: str, damping: float, threshold: float) -> None:
        self.exact = inverse == "exact"
        self.damping2 = damping**2
        self.threshold = threshold

    def __call__(self, J: np.ndarray) -> tuple[np.ndarray | None, float]:
        """``(inverse, ratio)``; the inverse is None when exact and ``ratio < threshold``."""
        U, S, Vt = np.linalg.svd(J, full_matrices=False)
        ratio = float(S[-1] / S[0]) if S[0] > 0.0 else 0.0
        if self.exact:
            if ratio < self.threshold:
                return None, ratio
            return (Vt.T / S) @ U.T, ratio
        return (Vt.T * (S / (S * S + self.damping2))) @ U.T, ratio


def task_axes(axes: str | Sequence[int], robot: Robot, frame: str, q: np.ndarray) -> np.ndarray:
    """Rows of the position Jacobian that form the task space.

    ``"auto"`` keeps the rows that are not identically zero (x, y for the planar arms, x, y, z
    otherwise), judged at ``q`` and at a second, generic configuration.
    """
    if isinstance(axes, str) and axes == "auto":
        J1 = robot.frame_jacobian_at(q, frame)[:3]
        J2 = robot.frame_jacobian_at(q + np.linspace(0.3, 0.7, q.shape[0]), frame)[:3]
        scale = max(float(np.abs(J1).max()), float(np.abs(J2).max()), 1e-300)
        live = (np.abs(J1).max(axis=1) > 1e-12 * scale) | (np.abs(J2).max(axis=1) > 1e-12 * scale)
        return np.flatnonzero(live)
    if isinstance(axes, str):
        if not axes or any(c not in _AXES for c in axes) or len(set(axes)) != len(axes):
            raise InvalidParameterError(
                f"axes must be 'auto' or distinct letters of 'xyz' (e.g. 'xy'); got {axes!r}")
        return np.array([_AXES[c] for c in axes], dtype=int)
    rows = np.asarray(axes, dtype=int)
    bad = rows.ndim != 1 or rows.size == 0 or np.any((rows < 0) | (rows > 2))
    if bad or len(set(rows.tolist())) != rows.size:
        raise InvalidParameterError(f"axes must be distinct indices in 0..2; got {axes!r}")
    return rows


def task_columns(trajectory: Trajectory, rows: np.ndarray) -> np.ndarray:
    """Columns of a task trajectory that are the task axes.

    All of a trajectory with one column per axis, or the axes' columns of a 3-D trajectory.
    """
    m = trajectory.n_dims
    if m == rows.size:
        return np.arange(m)
    if m == 3:
        return rows
    raise ShapeError(
        f"trajectory must have 3 dimensions or one per task axis ({rows.size}: "
        f"{''.join('xyz'[r] for r in rows)}); got {m}")


def jacobian_dot_dq_at(robot: Robot, q: np.ndarray, dq: np.ndarray, frame: str,
                       rows: np.ndarray) -> np.ndarray:
    """``dJ/dt dq`` of the position rows at the state ``(q, dq)``, without changing the state.

    A central difference of ``J`` along ``dq``: ``(J(q + s dq) - J(q - s dq)) / (2 s) dq`` with
    ``|s dq| = 1e-5`` rad, accurate to about 1e-10 relative.
    """
    speed = float(np.abs(dq).max())
    if speed == 0.0:
        return np.zeros(rows.size)
    s = 1e-5 / speed
    Jp = robot.frame_jacobian_at(q + s * dq, frame)[rows]
    Jm = robot.frame_jacobian_at(q - s * dq, frame)[rows]
    return (Jp - Jm) @ dq / (2.0 * s)


def check_dof(trajectory: Trajectory, robot: Robot, name: str = "trajectory") -> None:
    """A joint-space trajectory must have one dimension per joint."""
    if trajectory.n_dims != robot.dof:
        raise ShapeError(
            f"{name} must have one dimension per joint ({robot.dof}); got {trajectory.n_dims}")


def limits_of(robot: Robot) -> tuple[np.ndarray, np.ndarray] | None:
    """The robot's joint position limits, or None when no joint has any."""
    lo, hi = (np.asarray(x, dtype=float) for x in robot.joint_limits)
    return None if np.all(np.isinf(lo)) and np.all(np.isinf(hi)) else (lo, hi)


def at_limits(q: np.ndarray, limits: tuple[np.ndarray, np.ndarray]) -> list[int]:
    """Indices of the joints of ``q`` at a limit (to 1e-9)."""
    lo, hi = limits
    return [int(i) for i in np.flatnonzero((q <= lo + 1e-9) | (q >= hi - 1e-9))]
