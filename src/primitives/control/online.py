"""A task-space DMP integrated during the run, coupled to the measured robot state."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from ..actions import Action, BoundAction
from ..errors import InvalidParameterError, SingularityError
from ..robots.protocol import Robot
from ._common import JacobianInverse, check_inverse, jacobian_dot_dq_at, limits_of, task_axes
from .ik import IKSolver, _planar2_solver, _solve

__all__ = ["OnlineTaskInverseDynamics"]


class Runner(Protocol):
    """An online trajectory generator (such as ``DMPRunner``): a state advanced step by step."""

    position: np.ndarray
    velocity: np.ndarray

    def step(self, dt: float, coupling: Any = None) -> np.ndarray: ...


class Startable(Protocol):
    """What starts a run of a :class:`Runner` (such as a ``DMP``): ``start(time=..., ...)``."""

    def start(self, *args: Any, **kwargs: Any) -> Runner: ...


Coupling = Callable[[float, np.ndarray, np.ndarray], np.ndarray]


class OnlineTaskInverseDynamics(Action):
    r"""Track a task-space DMP that is integrated online, its coupling term from measurements.

    Every tick: the coupling term ``C = coupling(t, p, dp)`` is computed from the *measured*
    position and velocity of ``frame`` (the paper's obstacle avoidance, example 4); the DMP
    advances one step with it; its desired state ``p_des, dp_des`` at the start of the step and
    the acceleration that takes it through the step, ``ddp_des = (dp_des(t + dt) - dp_des) /
    dt`` (coupling included), go through inverse kinematics, ``J^-1`` and inverse dynamics:

    .. math:: \tau = M(q_{des}) \ddot q_{des} + C(q_{des}, \dot q_{des}) \dot q_{des} + G(q_{des})

    Parameters
    ----------
    dmp : object with ``start(**kwargs)``
        The movement, e.g. a fitted :class:`primitives.dmp.DMP` with one dimension per task axis.
        ``start(time=t_first_tick, **start)`` begins its run.
    coupling : callable, optional
        ``coupling(t, p, dp) -> C`` [units of the DMP's ``tau dz/dt``], e.g.
        :class:`primitives.dmp.ObstacleCoupling`; none by default.
    frame : str
        The controlled frame.
    ik : {"planar2", "numerical"} or callable
        Inverse kinematics, as for :class:`TaskSpaceInverseDynamics`.
    inverse : {"exact", "damped"}
        ``J^-1`` (a singular configuration stops the run with a
        :class:`~primitives.SingularityError`) or the damped least-squares inverse.
    damping, threshold : float
        As for :class:`TaskSpaceInverseDynamics`.
    axes : {"auto", "xy", "xyz", ...} or sequence of int
        Task axes; ``"auto"``: x, y for planar arms, else x, y, z.
    start : dict, optional
        Keyword arguments of ``dmp.start`` (``start``, ``goal``, ``tau``, ``t0``, ...).

    Signals
    -------
    ``p_ref`` (m,) [m], the DMP's desired position; ``coupling`` (m,), the coupling term.
    """

    def __init__(self, dmp: Startable, *, coupling: Coupling | None = None, frame: str = "ee",
                 ik: str | IKSolver = "planar2", inverse: str = "exact", damping: float = 0.1,
                 threshold: float = 1e-3, axes: str | Sequence[int] = "auto",
                 start: dict[str, Any] | None = None) -> None:
        if not callable(getattr(dmp, "start", None)):
            raise InvalidParameterError(
                f"dmp must have a start(**kwargs) method (a DMP); got {type(dmp).__name__}")
        if coupling is not None and not callable(coupling):
            raise InvalidParameterError(f"coupling must be callable(t, p, dp); got {coupling!r}")
        if not (ik in ("numerical", "planar2") or callable(ik)):
            raise InvalidParameterError(
                f"ik must be 'numerical', 'planar2' or a callable ik(p, q_guess) -> q; got {ik!r}")
        self.dmp, self.coupling, self.frame, self.ik, self.axes = dmp, coupling, frame, ik, axes
        self.inverse, self.damping, self.threshold = check_inverse(inverse, damping, threshold)
        self.start = dict(start or {})

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Not available outside a run: the DMP's state lives in the run."""
        raise InvalidParameterError(
            "OnlineTaskInverseDynamics integrates a DMP during a run: use it in a simulation")

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Start the DMP at the run's first tick."""
        return _BoundOnline(self, robot, np.asarray(times, dtype=float))

    def __repr__(self) -> str:
        return f"OnlineTaskInverseDynamics({self.dmp!r}, coupling={self.coupling!r})"


class _BoundOnline(BoundAction):
    def __init__(self, a: OnlineTaskInverseDynamics, robot: Robot, times: np.ndarray) -> None:
        self.a, self.robot, self.times = a, robot, times
        self.runner = a.dmp.start(time=float(times[0]), **a.start)
        self.dt = float(times[1] - times[0])
        q = np.array(robot.q)
        self.rows = task_axes(a.axes, robot, a.frame, q)
        m = self.rows.size
        if a.ik == "planar2":
            self.solve = _planar2_solver(robot, a.frame)
        elif a.ik == "numerical":
            rows, frame, bounds = self.rows, a.frame, limits_of(robot)

            def solve(p: np.ndarray, q_guess: np.ndarray) -> np.ndarray:  # within the limits
                return _solve(robot, p, q_guess, frame, rows, 1e-12, 1e-12, 100, 0.5, False,
                              bounds)

            self.solve = solve
        else:
            self.solve = a.ik  # type: ignore[assignment]
        self.inverse = JacobianInverse(a.inverse, a.damping, a.threshold)
        self.q_guess = q
        # the signal buffers, kept typed: signals' values are float | ndarray in general
        self._p_ref, self._coupling = np.zeros(m), np.zeros(m)
        self.signals = {"p_ref": self._p_ref, "coupling": self._coupling}

    def torque(self, k: int, t: float) -> np.ndarray:
        r, run, rows, frame = self.robot, self.runner, self.rows, self.a.frame
        p = r.frame_position(frame)[rows]
        dp = (r.jacobian(frame) @ r.dq)[rows]
        c = np.zeros(rows.size) if self.a.coupling is None else self.a.coupling(t, p, dp)
        p_des, dp_des = np.array(run.position), np.array(run.velocity)
        run.step(self.dt, coupling=c)
        ddp_des = (run.velocity - dp_des) / self.dt
        q_des = np.asarray(self.solve(p_des, self.q_guess), dtype=float)
        J_inv, ratio = self.inverse(r.frame_jacobian_at(q_des, frame)[rows])
        if J_inv is None:
            raise SingularityError(
                f"J(q_des) is singular at t = {t:.4f} s: sigma_min/sigma_max = {ratio:.3g} at "
                f"q_des = {q_des.tolist()} rad; use inverse='damped' to pass it",
                time=t, q=q_des)
        dq_des = J_inv @ dp_des
        ddq_des = J_inv @ (ddp_des - jacobian_dot_dq_at(r, q_des, dq_des, frame, rows))
        self.q_guess = q_des + self.dt * dq_des
        self._p_ref[:] = p_des
        self._coupling[:] = c
        return r.inverse_dynamics(q_des, dq_des, ddq_des)
