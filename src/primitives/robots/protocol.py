"""The `Robot` protocol: everything a controller may read about the robot.

A robot model holds one state ``(q, dq)``. :meth:`Robot.update` sets it; every quantity below
refers to that state and is computed at most once per update (backends cache), so every term of
a controller that reads, say, the Jacobian of ``"ee"`` in one control tick shares one computation.

Conventions
-----------
- Jacobians are ``(6, n)``: rows 0-2 map ``dq`` to the linear velocity of the frame origin,
  rows 3-5 to its angular velocity, both in world-aligned axes.
- ``jacobian_dot_dq(frame)`` is ``dJ/dt dq`` in the same axes: the frame's classical
  acceleration at ``ddq = 0``.
- Positions in metres, angles in radians, torques in N m (N for prismatic joints).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

__all__ = ["Robot"]


@runtime_checkable
class Robot(Protocol):
    """What controllers and impedances read; implemented by `PinocchioModel` and `MujocoModel`."""

    @property
    def dof(self) -> int:
        """Number of joints ``n``."""

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, in the order of ``q``."""

    @property
    def frames(self) -> tuple[str, ...]:
        """Names of the frames that :meth:`frame_position` and :meth:`jacobian` accept."""

    @property
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits, shape (n,) each (``-inf``/``inf`` when unlimited)."""

    @property
    def torque_limits(self) -> np.ndarray:
        """Actuator torque limits, shape (n,) (``inf`` when unlimited) [N m]."""

    @property
    def q(self) -> np.ndarray:
        """Joint positions of the current state, shape (n,) [rad], read-only."""

    @property
    def dq(self) -> np.ndarray:
        """Joint velocities of the current state, shape (n,) [rad/s], read-only."""

    def update(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        """Set the state; cached kinematics and dynamics are recomputed on demand."""

    def frame_position(self, frame: str) -> np.ndarray:
        """Origin of ``frame`` in world coordinates, shape (3,) [m]."""

    def frame_rotation(self, frame: str) -> np.ndarray:
        """Rotation matrix from ``frame`` to world, shape (3, 3)."""

    def jacobian(self, frame: str) -> np.ndarray:
        """World-aligned Jacobian of ``frame``, shape (6, n): linear rows, then angular."""

    def jacobian_dot_dq(self, frame: str) -> np.ndarray:
        """``dJ/dt dq`` of ``frame``, shape (6,), in world-aligned axes."""

    def mass_matrix(self) -> np.ndarray:
        """Joint-space inertia matrix ``M(q)``, shape (n, n) [kg m^2]."""

    def bias_forces(self) -> np.ndarray:
        """``C(q, dq) dq + G(q)``, shape (n,) [N m]."""

    def gravity(self) -> np.ndarray:
        """Gravity torques ``G(q)``, shape (n,) [N m] (zero when gravity is off)."""

    def kinetic_energy(self) -> float:
        """Kinetic energy ``1/2 dq^T M(q) dq`` of the current state [J]."""

    def coriolis_matrix(self) -> np.ndarray:
        """A Coriolis matrix ``C(q, dq)`` with ``C dq`` the Coriolis and centrifugal torques."""

    def inverse_dynamics(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike
                         ) -> np.ndarray:
        """``M(q) ddq + C(q, dq) dq + G(q)`` at the given state (does not change the state)."""

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at configuration ``q`` (does not change the state), shape (3,)."""

    def frame_jacobian_at(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """World-aligned Jacobian of ``frame`` at ``q``, shape (6, n); the state is unchanged."""
