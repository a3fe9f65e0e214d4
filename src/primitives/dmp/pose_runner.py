"""The online run of a pose DMP: position and orientation stepped together on one clock.

``start_pose`` begins a :class:`PoseRunner`, the pose counterpart of
:class:`~primitives.dmp.DMPRunner` and :class:`~primitives.dmp.QuaternionRunner`. Each
:meth:`~PoseRunner.step` advances the position runner (exact for the linear part) and the
quaternion runner (classical Runge-Kutta substeps) over the same ``dt``, so both parts keep
one clock, one ``tau``, one ``t0`` and therefore one phase of the shared canonical system.
Stepping on the grid of :meth:`PoseDMP.rollout` reproduces the rollout to round-off.

Coupling terms, one per part, may be given for each step (e.g. computed from the measured
pose): ``coupling_position`` (3,) is added to ``tau dz/dt`` of the position DMP,
``coupling_orientation`` (3,) to ``tau d eta/dt`` of the orientation DMP, as the forcing
terms are; each is held over its step.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive, real
from ..errors import InvalidParameterError
from ..rotations import _orientation, rotation_from_quaternion
from .dmp import DMP
from .goal import GoalSchedule
from .quaternion import QuaternionDMP
from .quaternion_runner import QuaternionRunner, start_quaternion
from .runner import DMPRunner

if TYPE_CHECKING:
    from .pose import PoseDMP

__all__ = ["PoseRunner", "start_pose"]


def start_pose(dmp: PoseDMP, *, start_position: npt.ArrayLike | None = None,
               goal_position: npt.ArrayLike | GoalSchedule | None = None,
               start_orientation: npt.ArrayLike | None = None,
               goal_orientation: npt.ArrayLike | None = None, tau: float | None = None,
               t0: float = 0.0, forcing_window: bool = True, time: float = 0.0,
               velocity: npt.ArrayLike | None = None,
               angular_velocity: npt.ArrayLike | None = None) -> PoseRunner:
    """Begin an online run of ``dmp``; arguments as :meth:`PoseDMP.rollout`.

    Parameters
    ----------
    dmp : PoseDMP
        The pose DMP to run.
    start_position, goal_position : array_like, shape (3,), optional, [m]
        Start and goal of the position DMP (the demonstration's by default); the goal may be
        a :class:`GoalSchedule`, as in :meth:`DMP.start`.
    start_orientation, goal_orientation : array_like, shape (4,) or (3, 3), optional
        Start and goal orientation, quaternion ``(w, x, y, z)`` or rotation matrix.
    tau : float, optional, [s]
        The one time constant of both parts (the fitted one by default).
    t0 : float, [s]
        Start of the movement; the pose rests at the start while the clock is before it.
    forcing_window : bool
        Switch both forcing terms off after ``t0 + tau``.
    time : float, [s]
        The runner's clock at the start.
    velocity : array_like, shape (3,), optional, [m/s]
        Linear velocity at the start (zero by default).
    angular_velocity : array_like, shape (3,), optional, [rad/s]
        World-axis angular velocity at the start (zero by default).
    """
    if not (isinstance(getattr(dmp, "position", None), DMP)
            and isinstance(getattr(dmp, "orientation", None), QuaternionDMP)):
        raise InvalidParameterError(f"dmp must be a PoseDMP; got {dmp!r}")
    tau_ = dmp.tau if tau is None else positive(tau, "tau")
    t0_, time_ = real(t0, "t0"), real(time, "time")
    # validated here so that errors name the pose-level arguments
    sp = None if start_position is None else as_vector(start_position, "start_position", 3)
    gp = goal_position
    if gp is not None and not isinstance(gp, GoalSchedule):
        gp = as_vector(gp, "goal_position", 3)
    so = None if start_orientation is None else _orientation(start_orientation,
                                                              "start_orientation")
    go = None if goal_orientation is None else _orientation(goal_orientation,
                                                             "goal_orientation")
    v0 = None if velocity is None else as_vector(velocity, "velocity", 3)
    w0 = None if angular_velocity is None else as_vector(angular_velocity,
                                                         "angular_velocity", 3)
    window = bool(forcing_window)
    pos = dmp.position.start(start=sp, goal=gp, tau=tau_, t0=t0_, time=time_, velocity=v0,
                             forcing_window=window)
    ori = start_quaternion(dmp.orientation, start=so, goal=go, tau=tau_, t0=t0_, time=time_,
                           velocity=w0, forcing_window=window)
    return PoseRunner(dmp, pos, ori)


class PoseRunner:
    """A running pose DMP (mutable; one per run). Build with ``start_pose``.

    Attributes
    ----------
    dmp : PoseDMP
    position_runner : DMPRunner
        The position part (its state is the pose's position and velocity).
    orientation_runner : QuaternionRunner
        The orientation part.
    tau, t0 : float, [s]
        The common time constant and start of the movement.
    """

    __slots__ = ("dmp", "position_runner", "orientation_runner", "tau", "t0")

    def __init__(self, dmp: PoseDMP, position_runner: DMPRunner,
                 orientation_runner: QuaternionRunner) -> None:
        if dmp.orientation.canonical is not dmp.position.canonical:
            raise InvalidParameterError("dmp's position and orientation must share one "
                                        "canonical system")
        if (position_runner.tau != orientation_runner.tau
                or position_runner.t0 != orientation_runner.t0
                or position_runner.time != orientation_runner.time):
            raise InvalidParameterError(
                "the position and orientation runners must share tau, t0 and time; got "
                f"{(position_runner.tau, position_runner.t0, position_runner.time)} and "
                f"{(orientation_runner.tau, orientation_runner.t0, orientation_runner.time)}")
        self.dmp = dmp
        self.position_runner = position_runner
        self.orientation_runner = orientation_runner
        self.tau, self.t0 = position_runner.tau, position_runner.t0

    def step(self, dt: float, coupling_position: npt.ArrayLike | None = None,
             coupling_orientation: npt.ArrayLike | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
        """Advance both parts by ``dt`` [s]; returns copies of ``(position, quaternion)``.

        Parameters
        ----------
        dt : float, [s]
            Positive step.
        coupling_position : array_like, shape (3,), optional
            Added to ``tau dz/dt`` of the position DMP over the step (zero when omitted).
        coupling_orientation : array_like, shape (3,), optional
            Added to ``tau d eta/dt`` of the orientation DMP over the step (world axes).

        Every argument is checked before either part moves, so a bad one leaves the run as
        it was.
        """
        dt = positive(dt, "dt")
        cp = None if coupling_position is None else as_vector(coupling_position,
                                                               "coupling_position", 3)
        co = None if coupling_orientation is None else as_vector(coupling_orientation,
                                                                  "coupling_orientation", 3)
        pos = self.position_runner.step(dt, coupling=cp)
        quat = self.orientation_runner.step(dt, co)
        # both clocks are t + dt in the same floating-point arithmetic; one clock for both
        self.orientation_runner.time = self.position_runner.time
        if not (math.isfinite(float(pos.sum())) and math.isfinite(float(quat.sum()))):
            raise InvalidParameterError(
                f"the pose run diverged at t = {self.time:g} s; check the coupling terms")
        return pos.copy(), quat

    @property
    def time(self) -> float:
        """The common clock [s]."""
        return float(self.position_runner.time)

    @property
    def phase(self) -> float:
        """The common phase ``s`` of the shared canonical system now."""
        return float(self.dmp.canonical.phase(self.time, self.tau, self.t0))

    @property
    def position(self) -> np.ndarray:
        """Current position, shape (3,) [m] (a copy)."""
        return self.position_runner.position.copy()

    @property
    def velocity(self) -> np.ndarray:
        """Current linear velocity, shape (3,) [m/s] (a copy)."""
        return self.position_runner.velocity.copy()

    @property
    def quaternion(self) -> np.ndarray:
        """Current orientation ``(w, x, y, z)``, shape (4,) (a copy)."""
        return self.orientation_runner.quaternion.copy()

    @property
    def rotation(self) -> np.ndarray:
        """Current orientation as a rotation matrix, shape (3, 3)."""
        return rotation_from_quaternion(self.orientation_runner.quaternion)

    @property
    def angular_velocity(self) -> np.ndarray:
        """Current world-axis angular velocity, shape (3,) [rad/s]."""
        return self.orientation_runner.angular_velocity

    def __repr__(self) -> str:
        return (f"PoseRunner(time={self.time:.4g} s, position={self.position.round(4)}, "
                f"quaternion={self.quaternion.round(4)})")
