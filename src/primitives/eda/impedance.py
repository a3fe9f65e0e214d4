"""Mechanical impedances: maps from the robot's state and time to joint torques, that add up.

Every impedance is an :class:`~primitives.actions.Action`, so ``Z1 + Z2`` superimposes at the
torque level, ``c * Z`` scales and ``tau = Z(robot, t)`` is a controller. Task-space terms
(:class:`TaskImpedance`, :class:`RotationalImpedance`, and the :class:`~primitives.eda.Repeller`
of :mod:`primitives.eda.repeller`) return a force on one frame; a sum adds all forces on a frame
before a single ``J^T`` product. Actuator limits are in :mod:`primitives.eda.limits`.

Sign convention: the displacement is *virtual minus actual*, ``q0 - q`` (paper Eq. of
mechanical impedance), so positive stiffness pulls the robot towards the virtual trajectory.

For a run, each impedance is bound to the run's tick grid (:meth:`bind`): its virtual
trajectory is evaluated once on the grid, and the constant part of the spring-damper force,
``K x0(t_k) + B dx0(t_k)``, is precomputed, so a tick is a few small matrix-vector products.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_gain, as_real_array, name_string, readonly
from ..actions import Action, BoundAction, BoundTaskAction, TaskSpaceAction
from ..errors import ShapeError, UnknownNameError
from ..robots.protocol import Robot
from ..trajectory import Trajectory, as_trajectory
from ._format import fmt as _fmt
from .orientation import OrientationTrajectory, as_orientation_trajectory, rotvec_from_rotation

__all__ = [
    "JointImpedance",
    "TaskImpedance",
    "RotationalImpedance",
    "JointDamping",
    "GravityCompensation",
]


# --- helpers ------------------------------------------------------------------------------
def check_frame(robot: Robot, frame: str) -> None:
    """Raise :class:`UnknownNameError` listing the robot's frames if ``frame`` is not one."""
    if frame not in robot.frames:
        raise UnknownNameError("frame", frame, robot.frames)


def check_dof(robot: Robot, n: int, what: str) -> None:
    """Raise :class:`ShapeError` if a joint-space quantity does not match the robot's dof."""
    if n != robot.dof:
        raise ShapeError(f"{what} has {n} dimensions; the robot has {robot.dof} joints")


def _lazy_gain(x: npt.ArrayLike, name: str) -> np.ndarray:
    """Validate a gain whose dimension is known only at bind time (scalar kept as 0-d)."""
    a = as_real_array(x, name)
    if a.ndim == 0:
        return readonly(np.array(as_gain(a, name, 1)[0, 0]))
    if a.ndim > 2 or a.shape[0] == 0:
        raise ShapeError(f"{name} must be a scalar, shape (n,) or (n, n); got shape {a.shape}")
    return readonly(as_gain(a, name, a.shape[0]))


def _expand_gain(g: np.ndarray, name: str, n: int) -> np.ndarray:
    if g.ndim == 0:
        return float(g) * np.eye(n)
    if g.shape != (n, n):
        raise ShapeError(f"{name} must be a scalar, shape ({n},) or ({n}, {n}) for this robot; "
                         f"got shape {g.shape}")
    return np.array(g)


def _fmt_gain(g: np.ndarray) -> str:
    if g.ndim == 0:
        return f"{float(g):g}"
    d = np.diag(g)
    if np.array_equal(g, np.diag(d)):
        return f"{d[0]:g}" if np.all(d == d[0]) else _fmt(d)
    return _fmt(g)


def _linear_velocity(robot: Robot, frame: str) -> np.ndarray:
    return robot.jacobian(frame)[:3] @ robot.dq


# --- joint space ------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, init=False)
class JointImpedance(Action):
    r"""First-order joint-space impedance (the paper's joint-space controller).

    .. math:: \tau = K (q_0(t) - q) + B (\dot q_0(t) - \dot q)

    Parameters
    ----------
    stiffness : float or array_like, shape (n,) or (n, n), [N m/rad]
        ``K``, symmetric positive semi-definite (scalar: times the identity; vector: diagonal).
    damping : float or array_like, shape (n,) or (n, n), [N m s/rad]
        ``B``, symmetric positive semi-definite.
    virtual : Trajectory or array_like, shape (n,)
        The virtual joint trajectory ``q0`` [rad] (an array is a constant posture).

    Raises
    ------
    ShapeError, InvalidParameterError
        A gain of the wrong size, not symmetric or with a negative eigenvalue, a non-finite value.
    """

    stiffness: np.ndarray
    damping: np.ndarray
    virtual: Trajectory

    def __init__(self, stiffness: npt.ArrayLike, damping: npt.ArrayLike,
                 virtual: Trajectory | Sequence[float] | np.ndarray) -> None:
        tr = as_trajectory(virtual, "virtual")
        n = tr.n_dims
        object.__setattr__(self, "virtual", tr)
        object.__setattr__(self, "stiffness", readonly(as_gain(stiffness, "stiffness", n)))
        object.__setattr__(self, "damping", readonly(as_gain(damping, "damping", n)))

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Joint torques [N m], shape (n,), at the robot's current state and time ``t`` [s]."""
        check_dof(robot, self.virtual.n_dims, "virtual")
        return (self.stiffness @ (self.virtual.position(t) - robot.q)
                + self.damping @ (self.virtual.velocity(t) - robot.dq))

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Sample the virtual trajectory on the tick grid."""
        check_dof(robot, self.virtual.n_dims, "virtual")
        return _BoundJointImpedance(self, robot, times)

    def __repr__(self) -> str:
        return (f"JointImpedance(stiffness={_fmt_gain(self.stiffness)}, "
                f"damping={_fmt_gain(self.damping)}, virtual={self.virtual!r})")


def _grid_force(K: np.ndarray, B: np.ndarray, virtual: Trajectory, times: np.ndarray
                ) -> np.ndarray:
    """``K x0(t_k) + B dx0(t_k)`` on the grid, shape (m, n): the part of the force known ahead."""
    s = virtual.sample(times)
    return readonly(s.positions @ K.T + s.velocities @ B.T)


class _BoundJointImpedance(BoundAction):
    # ndarray.dot rather than @ throughout the bound forms: on vectors of 2 to 9 entries the
    # call overhead is the cost, and dot's is a fraction of matmul's.
    def __init__(self, z: JointImpedance, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.signals = robot, {}
        self.K, self.B = np.array(z.stiffness), np.array(z.damping)
        self.f0 = _grid_force(self.K, self.B, z.virtual, times)

    def torque(self, k: int, t: float) -> np.ndarray:
        r = self.robot
        return self.f0[k] - self.K.dot(r.q) - self.B.dot(r.dq)


@dataclass(frozen=True, eq=False, init=False)
class JointDamping(Action):
    """Joint damping, the ``K = 0`` joint impedance used for redundancy: ``tau = -B dq``.

    The damping acts between physics steps, as any controller's torque: with MuJoCo's step
    ``dt`` it is stable only while each joint's ``B_jj < 2 M_jj / dt`` (``M_jj`` the joint's
    inertia in the mass matrix). The paper's planar arms are far from it; a light wrist is not
    (about 1 N m s/rad at 1 ms on a UR10's last joint, under 0.1 on a small hobby arm), and
    above it the joint chatters at its torque limit. Scale the gains to the mass matrix or
    take a shorter step.

    Parameters
    ----------
    damping : float or array_like, shape (n,) or (n, n), [N m s/rad]
        ``B``, symmetric positive semi-definite; a scalar fits any robot.
    """

    damping: np.ndarray

    def __init__(self, damping: npt.ArrayLike) -> None:
        object.__setattr__(self, "damping", _lazy_gain(damping, "damping"))

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """``-B dq`` [N m], shape (n,)."""
        return -(_expand_gain(self.damping, "damping", robot.dof) @ robot.dq)

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Expand the gain to the robot's dof once."""
        return _BoundJointDamping(-_expand_gain(self.damping, "damping", robot.dof), robot)

    def __repr__(self) -> str:
        return f"JointDamping({_fmt_gain(self.damping)})"


class _BoundJointDamping(BoundAction):
    def __init__(self, minus_B: np.ndarray, robot: Robot) -> None:
        self.minus_B, self.robot, self.signals = minus_B, robot, {}

    def torque(self, k: int, t: float) -> np.ndarray:
        return self.minus_B.dot(self.robot.dq)


@dataclass(frozen=True, eq=False)
class GravityCompensation(Action):
    """Gravity compensation from the robot model: ``tau = G(q)``."""

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """``G(q)`` [N m], shape (n,)."""
        return robot.gravity()

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Read ``G(q)`` from the robot's cache each tick."""
        return _BoundGravity(robot)

    def __repr__(self) -> str:
        return "GravityCompensation()"


class _BoundGravity(BoundAction):
    def __init__(self, robot: Robot) -> None:
        self.robot, self.signals = robot, {}

    def torque(self, k: int, t: float) -> np.ndarray:
        return self.robot.gravity()


# --- task space -------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, init=False)
class TaskImpedance(TaskSpaceAction):
    r"""First-order translational task-space impedance (the paper's task-space controller).

    .. math:: \tau = J_v(q)^T \left[K (p_0(t) - p) + B (\dot p_0(t) - J_v(q) \dot q)\right]

    ``J_v`` is the linear (top) half of the frame's world-aligned Jacobian. No inverse of ``J``
    appears, so the torque is finite at and through kinematic singularities.

    Parameters
    ----------
    stiffness : float or array_like, shape (3,) or (3, 3), [N/m]
        ``K`` in world axes, symmetric positive semi-definite.
    damping : float or array_like, shape (3,) or (3, 3), [N s/m]
        ``B`` in world axes, symmetric positive semi-definite.
    virtual : Trajectory or array_like, shape (3,)
        The virtual position ``p0`` [m] of the frame origin, world coordinates.
    frame : str
        The frame the impedance acts on (``"ee"`` by default).
    """

    stiffness: np.ndarray
    damping: np.ndarray
    virtual: Trajectory
    frame: str = "ee"

    def __init__(self, stiffness: npt.ArrayLike, damping: npt.ArrayLike,
                 virtual: Trajectory | Sequence[float] | np.ndarray, frame: str = "ee") -> None:
        object.__setattr__(self, "virtual", as_trajectory(virtual, "virtual", 3))
        object.__setattr__(self, "stiffness", readonly(as_gain(stiffness, "stiffness", 3)))
        object.__setattr__(self, "damping", readonly(as_gain(damping, "damping", 3)))
        object.__setattr__(self, "frame", name_string(frame, "frame"))

    def displacement(self, robot: Robot, t: float) -> tuple[np.ndarray, np.ndarray]:
        """``p0 - p`` [m] and ``dp0 - dp`` [m/s], shape (3,) each."""
        check_frame(robot, self.frame)
        return (self.virtual.position(t) - robot.frame_position(self.frame),
                self.virtual.velocity(t) - _linear_velocity(robot, self.frame))

    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Force [N] (and zero moment) on the frame, shape (6,), world axes."""
        dp, dv = self.displacement(robot, t)
        return np.concatenate([self.stiffness @ dp + self.damping @ dv, np.zeros(3)])

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Precompute ``K p0 + B dp0`` on the tick grid."""
        check_frame(robot, self.frame)
        return _BoundTaskImpedance(self, robot, times)

    def __repr__(self) -> str:
        return (f"TaskImpedance(stiffness={_fmt_gain(self.stiffness)}, "
                f"damping={_fmt_gain(self.damping)}, virtual={self.virtual!r}, "
                f"frame={self.frame!r})")


class _BoundTaskImpedance(BoundTaskAction):
    # F = F0[k] - G [p; J dq] with G = [[K, B, 0], [0, 0, 0]] (6 x 9) and F0[k] = [K p0 + B dp0; 0]
    # on the grid: one product per tick, no slicing of J, the (6,) wrench comes out directly.
    def __init__(self, z: TaskImpedance, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.frame, self.signals = robot, z.frame, {}
        K, B = np.array(z.stiffness), np.array(z.damping)
        self.F0 = np.zeros((len(times), 6))
        self.F0[:, :3] = _grid_force(K, B, z.virtual, times)
        self.G = np.zeros((6, 9))
        self.G[:3, :3], self.G[:3, 3:6] = K, B
        self._x = np.zeros(9)

    def force(self, k: int, t: float) -> np.ndarray:
        r, f, x = self.robot, self.frame, self._x
        x[:3] = r.frame_position(f)
        r.jacobian(f).dot(r.dq, out=x[3:])
        return self.F0[k] - self.G.dot(x)


@dataclass(frozen=True, eq=False, init=False)
class RotationalImpedance(TaskSpaceAction):
    r"""Rotational task-space impedance with the orientation error on SO(3).

    .. math:: m = K\, \log(R_0(t) R^T)^\vee + B (\omega_0(t) - J_\omega(q) \dot q),
              \qquad \tau = J_\omega^T m

    The error ``log(R0 R^T)`` is the world-axis rotation vector that takes the frame's current
    orientation ``R`` to the virtual one ``R0`` (angle in [0, pi], no Euler angles, no gimbal
    lock). With an isotropic stiffness the moment is the gradient of the potential
    ``k theta^2 / 2`` and the spring is passive.

    Parameters
    ----------
    stiffness : float or array_like, shape (3,) or (3, 3), [N m/rad]
        ``K`` in world axes, symmetric positive semi-definite.
    damping : float or array_like, shape (3,) or (3, 3), [N m s/rad]
        ``B`` on the angular velocity, world axes.
    virtual : OrientationTrajectory or array_like, shape (3, 3)
        The virtual orientation ``R0`` (frame to world): a rotation matrix, a
        :class:`~primitives.eda.FixedOrientation`, an
        :class:`~primitives.eda.OrientationSubmovement` or a DMP's
        :class:`~primitives.dmp.QuaternionRollout` (the keyword of :class:`TaskImpedance`;
        stored as ``virtual_orientation``, also readable as :attr:`virtual`).
    frame : str
        The frame the impedance acts on.
    virtual_orientation : OrientationTrajectory or array_like, shape (3, 3)
        Deprecated name of ``virtual`` (a DeprecationWarning; removed in the next release).
    """

    stiffness: np.ndarray
    damping: np.ndarray
    virtual_orientation: OrientationTrajectory
    frame: str = "ee"

    def __init__(self, stiffness: npt.ArrayLike, damping: npt.ArrayLike,
                 virtual: OrientationTrajectory | npt.ArrayLike | None = None,
                 frame: str = "ee", *,
                 virtual_orientation: OrientationTrajectory | npt.ArrayLike | None = None
                 ) -> None:
        from .._deprecation import renamed_keyword  # the keyword's rename, for one release

        virtual, name = renamed_keyword("RotationalImpedance", "virtual", virtual,
                                        "virtual_orientation", virtual_orientation,
                                        required=True)
        object.__setattr__(self, "virtual_orientation", as_orientation_trajectory(virtual, name))
        object.__setattr__(self, "stiffness", readonly(as_gain(stiffness, "stiffness", 3)))
        object.__setattr__(self, "damping", readonly(as_gain(damping, "damping", 3)))
        object.__setattr__(self, "frame", name_string(frame, "frame"))

    @property
    def virtual(self) -> OrientationTrajectory:
        """The virtual orientation ``R0(t)`` (the same object as ``virtual_orientation``)."""
        return self.virtual_orientation

    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Zero force and the moment [N m] on the frame, shape (6,), world axes."""
        check_frame(robot, self.frame)
        R0 = self.virtual_orientation.rotation(t)
        w0 = self.virtual_orientation.angular_velocity(t)
        e = rotvec_from_rotation(R0 @ robot.frame_rotation(self.frame).T)
        w = robot.jacobian(self.frame)[3:] @ robot.dq
        return np.concatenate([np.zeros(3), self.stiffness @ e + self.damping @ (w0 - w)])

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Evaluate the virtual orientation on the tick grid."""
        check_frame(robot, self.frame)
        return _BoundRotationalImpedance(self, robot, times)

    def __repr__(self) -> str:
        return (f"RotationalImpedance(stiffness={_fmt_gain(self.stiffness)}, "
                f"damping={_fmt_gain(self.damping)}, "
                f"virtual={self.virtual_orientation!r}, frame={self.frame!r})")


class _BoundRotationalImpedance(BoundTaskAction):
    def __init__(self, z: RotationalImpedance, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.frame, self.signals = robot, z.frame, {}
        self.K, self.B = np.array(z.stiffness), np.array(z.damping)
        R0, w0 = z.virtual_orientation._evaluate(as_real_array(times, "times"))
        self.R0, self.Bw0 = readonly(R0), readonly(w0 @ self.B.T)
        self._out = np.zeros(6)

    def force(self, k: int, t: float) -> np.ndarray:
        r, f = self.robot, self.frame
        e = rotvec_from_rotation(self.R0[k].dot(r.frame_rotation(f).T))
        self._out[3:] = self.K.dot(e) + self.Bw0[k] - self.B.dot(r.jacobian(f)[3:].dot(r.dq))
        return self._out
