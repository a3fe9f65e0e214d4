r"""Inverse kinematics and the task-space inverse-dynamics controller of a non-redundant arm.

A task trajectory ``p_des`` becomes a joint trajectory by

.. math::

    q_{des} = h^{-1}(p_{des}), \quad \dot q_{des} = J(q_{des})^{-1} \dot p_{des}, \quad
    \ddot q_{des} = J(q_{des})^{-1} (\ddot p_{des} - \dot J(q_{des}) \dot q_{des}),

which :class:`TaskSpaceInverseDynamics` feeds to inverse dynamics. Near a singularity the exact
inverse fails (the paper's stretched 2-link arm): it is detected by ``sigma_min / sigma_max``
against a threshold and stops the run with a :class:`~primitives.SingularityError`, unless the
damped least-squares inverse is asked for.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .._validation import as_real_array, as_times, as_vector, integer, name_string, positive
from ..actions import Action, BoundAction
from ..errors import InvalidParameterError, JointLimitWarning, ShapeError, SingularityError
from ..robots.protocol import Robot
from ..trajectory import SampledTrajectory, Trajectory
from ._common import (
    Gain,
    JacobianInverse,
    at_limits,
    check_inverse,
    check_robot,
    check_trajectory,
    jacobian_dot_dq_at,
    limits_of,
    task_axes,
    task_columns,
)
from .inverse_dynamics import REFERENCES, consistent_reference

__all__ = ["planar2_ik", "numerical_ik", "joint_reference", "TaskSpaceInverseDynamics"]

IKSolver = Callable[[np.ndarray, np.ndarray], np.ndarray]


def planar2_ik(position: npt.ArrayLike, lengths: tuple[float, float] = (1.0, 1.0)) -> np.ndarray:
    r"""Analytic inverse kinematics of the planar 2-link arm, elbow branch ``q2 >= 0``.

    .. math::

        q_2 = \arccos\Big(\operatorname{clip}\big(\tfrac{x^2 + y^2 - l_1^2 - l_2^2}
              {2 l_1 l_2}, -1, 1\big)\Big), \quad
        q_1 = \operatorname{atan2}(y, x) - \operatorname{atan2}(l_2 \sin q_2,
              l_1 + l_2 \cos q_2)

    With unit links this is the setups page's ``q2 = pi - arccos((2 - x^2 - y^2)/2)``,
    ``q1 = atan2(y, x) - q2/2``. Out-of-reach points map to the stretched (or folded) arm
    pointing at them.

    Parameters
    ----------
    position : array_like, shape (2,), (3,), (m, 2) or (m, 3), [m]
        Tip positions (x, y[, z]); z is ignored.
    lengths : tuple of float, [m]
        Link lengths ``l1, l2``.

    Returns
    -------
    ndarray, shape (2,) or (m, 2)
        Joint angles [rad].
    """
    p = as_real_array(position, "position", finite=False)
    if p.ndim not in (1, 2) or p.shape[-1] not in (2, 3):
        raise ShapeError(f"position must have shape (2,), (3,), (m, 2) or (m, 3); got {p.shape}")
    if not np.isfinite(p).all():
        raise InvalidParameterError(f"position must be finite; got {p.tolist()}")
    if not isinstance(lengths, tuple | list | np.ndarray) or len(lengths) != 2:
        raise InvalidParameterError(
            f"lengths must be two link lengths (l1, l2) [m]; got {lengths!r}")
    l1, l2 = positive(lengths[0], "lengths[0]"), positive(lengths[1], "lengths[1]")
    x, y = p[..., 0], p[..., 1]
    c2 = np.clip((x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0)
    q2 = np.arccos(c2)
    q1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
    return np.stack([q1, q2], axis=-1)


def numerical_ik(robot: Robot, position: npt.ArrayLike, q_guess: npt.ArrayLike,
                 frame: str = "ee", axes: str | Sequence[int] = "auto", *,
                 damping: float = 1e-6, tol: float = 1e-12, max_iter: int = 100,
                 max_step: float = 0.5, strict: bool = True, limits: bool = True) -> np.ndarray:
    """Joint angles that put ``frame`` at ``position``: damped least squares from a warm start.

    Levenberg-Marquardt iterations ``q += J^T (J J^T + (l^2 + |e|^2) I)^-1 e`` on the task rows
    of the position Jacobian, with ``e = p - h(q)``: Newton steps near a regular solution,
    damped ones far from it or near a singularity; each step is capped at ``max_step`` rad.
    Started from the previous solution along a trajectory, it converges in one or two steps and
    stays on the branch it started on. The robot's state is not changed.

    Parameters
    ----------
    robot : Robot
        Any robot model (``forward_kinematics`` and ``frame_jacobian_at`` are used).
    position : array_like, shape (3,) or one entry per task axis, [m]
        The target.
    q_guess : array_like, shape (n,), [rad]
        The warm start.
    frame : str
        The frame to place.
    axes : {"auto", "xy", "xyz", ...} or sequence of int
        Task axes; ``"auto"`` is x, y for a planar arm and x, y, z otherwise.
    damping : float
        Base damping ``l`` [m].
    tol : float
        Stop when ``|e| < tol`` [m].
    max_iter : int
        Iteration limit.
    max_step : float
        Largest joint step per iteration [rad].
    strict : bool
        Raise when not converged (out of reach); otherwise return the closest configuration.
    limits : bool
        Keep every iterate within the robot's joint position limits (``robot.joint_limits``),
        so the answer is one the arm can take; a target reachable only beyond them is not
        reached (``strict`` then raises, naming the joints at their limits).

    Returns
    -------
    ndarray, shape (n,)
        Joint angles [rad].

    Raises
    ------
    InvalidParameterError
        ``strict`` and the target was not reached within ``max_iter`` iterations.
    """
    check_robot(robot)
    q = as_vector(q_guess, "q_guess", robot.dof).copy()
    rows = task_axes(axes, robot, frame, q)
    p = as_vector(position, "position")
    if p.shape[0] == 3 and rows.size != 3:
        p = p[rows]
    elif p.shape[0] != rows.size:
        raise ShapeError(f"position must have 3 entries or one per task axis ({rows.size}); "
                         f"got {p.shape[0]}")
    lam2 = check_inverse("damped", damping, 1.0)[1] ** 2
    return _solve(robot, p, q, frame, rows, lam2, positive(tol, "tol"),
                  integer(max_iter, "max_iter", minimum=1),
                  positive(max_step, "max_step"), strict, limits_of(robot) if limits else None)


def _solve(robot: Robot, p: np.ndarray, q: np.ndarray, frame: str, rows: np.ndarray,
           lam2: float, tol: float, max_iter: int, max_step: float, strict: bool,
           limits: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    # every iterate inside ``limits`` (a projected step): the arm cannot go beyond them
    eye = np.eye(rows.size)
    err = np.inf
    for _ in range(max_iter + 1):
        e = p - robot.forward_kinematics(q, frame)[rows]
        err = float(np.linalg.norm(e))
        if err < tol:
            return q
        J = robot.frame_jacobian_at(q, frame)[rows]
        step = J.T @ np.linalg.solve(J @ J.T + (lam2 + err * err) * eye, e)
        size = float(np.linalg.norm(step))
        q = q + (step if size <= max_step else step * (max_step / size))
        if limits is not None:
            q = np.clip(q, limits[0], limits[1])
    if strict:
        at = [] if limits is None else at_limits(q, limits)
        why = (f"; joints {at} are at their limits" if at else "; is it out of reach?")
        raise InvalidParameterError(
            f"position {p.tolist()} not reached by frame {frame!r} within {max_iter} iterations "
            f"(residual {err:.3g} m, closest q = {q.tolist()}){why}")
    return q



def _planar2_solver(robot: Robot, frame: str) -> IKSolver:
    """The analytic solver with link lengths read off the model.

    ``|h(0, 0)| = l1 + l2`` and ``h(0, pi)`` lies at ``l1 - l2`` on the x axis; the result is
    checked on a test configuration.
    """
    if robot.dof != 2:
        raise InvalidParameterError(f"ik='planar2' needs a 2-joint arm; this one has {robot.dof}")
    total = float(np.linalg.norm(robot.forward_kinematics(np.zeros(2), frame)))
    diff = float(robot.forward_kinematics(np.array([0.0, np.pi]), frame)[0])
    lengths = (0.5 * (total + diff), 0.5 * (total - diff))
    q_test = np.array([0.4, 1.1])
    p_test = robot.forward_kinematics(q_test, frame)
    if (min(lengths) <= 0 or abs(p_test[2]) > 1e-9
            or not np.allclose(planar2_ik(p_test, lengths), q_test, atol=1e-9)):
        raise InvalidParameterError(
            f"ik='planar2' does not fit this robot's frame {frame!r} (not a planar 2-link arm in "
            "the xy plane with its base at the origin); use ik='numerical'")

    def solve(p: np.ndarray, q_guess: np.ndarray) -> np.ndarray:
        return planar2_ik(p, lengths)

    return solve


@dataclass
class _Resolved:
    """A joint reference resolved from a task trajectory on a tick grid."""

    rows: np.ndarray
    p: np.ndarray        # task positions / velocities (m_ticks, m)
    dp: np.ndarray
    q: np.ndarray        # joint reference (m_ticks, n); rows from `stop` on are unused
    dq: np.ndarray
    ddq: np.ndarray
    ratio: np.ndarray    # sigma_min / sigma_max of J(q_des)
    stop: int | None     # first singular tick (exact inverse), else None


def _resolve(robot: Robot, trajectory: Trajectory, times: np.ndarray, q_start: np.ndarray,
             frame: str, rows: np.ndarray, ik: str | IKSolver,
             inverse: JacobianInverse) -> _Resolved:
    n = robot.dof
    if inverse.exact and rows.size != n:
        raise ShapeError(
            f"the exact inverse J^-1 needs one task axis per joint; the task has {rows.size} "
            f"axes and the robot {n} joints (use inverse='damped', or SlidingMode for a "
            "redundant arm)")
    cols = task_columns(trajectory, rows)
    ref = trajectory.sample(times)
    P, DP, DDP = (a[:, cols] for a in (ref.positions, ref.velocities, ref.accelerations))
    if ik == "planar2":
        solver = _planar2_solver(robot, frame)
    elif ik == "numerical":
        bounds = limits_of(robot)

        def solver(p: np.ndarray, q_guess: np.ndarray) -> np.ndarray:
            return _solve(robot, p, q_guess, frame, rows, 1e-12, 1e-12, 100, 0.5,
                          strict=False, limits=bounds)  # out of reach: the singularity check
            # speaks; beyond the joint limits: the warning below
    elif callable(ik):
        solver = ik
    else:
        raise InvalidParameterError(
            f"ik must be 'numerical', 'planar2' or a callable ik(p, q_guess) -> q; got {ik!r}")
    m = P.shape[0]
    Q, DQ, DDQ = np.zeros((m, n)), np.zeros((m, n)), np.zeros((m, n))
    ratio = np.full(m, np.nan)
    guess, stop = q_start, None
    held = ik == "numerical" and bounds is not None
    for k in range(m):
        q = as_real_array(solver(P[k], guess), "the joint angles returned by ik", finite=False)
        if held:  # the first target the limits keep the hand from: said once
            at = at_limits(q, bounds)  # type: ignore[arg-type]
            gap = float(np.linalg.norm(P[k] - robot.forward_kinematics(q, frame)[rows])) \
                if at else 0.0
            if gap > 1e-6:
                warnings.warn(
                    f"the task trajectory leaves what the arm reaches within its joint limits "
                    f"at t = {times[k]:.4f} s: joints {at} hold their limits, the hand "
                    f"{gap:.3g} m off the target there (a start or path inside the limits "
                    f"avoids it)", JointLimitWarning, stacklevel=4)
                held = False
        Jinv, ratio[k] = inverse(robot.frame_jacobian_at(q, frame)[rows])
        if Jinv is None:
            Q[k], stop = q, k
            break
        dq = Jinv @ DP[k]
        Q[k], DQ[k] = q, dq
        DDQ[k] = Jinv @ (DDP[k] - jacobian_dot_dq_at(robot, q, dq, frame, rows))
        if k + 1 < m:  # first-order predictor: the next solve starts one step ahead
            guess = q + (times[k + 1] - times[k]) * dq
    return _Resolved(rows, P, DP, Q, DQ, DDQ, ratio, stop)


def _singular(res: _Resolved, times: np.ndarray, k: int, threshold: float) -> SingularityError:
    q = res.q[k]
    return SingularityError(
        f"J(q_des) is singular at t = {times[k]:.4f} s: sigma_min/sigma_max = "
        f"{res.ratio[k]:.3g} < threshold {threshold:g} at q_des = "
        f"{np.array2string(q, precision=6, separator=', ')} rad "
        f"(p_des = {np.array2string(res.p[k], precision=6, separator=', ')} m); "
        "use inverse='damped' to pass it", time=float(times[k]), q=q)


def joint_reference(robot: Robot, trajectory: Trajectory, times: npt.ArrayLike,
                    q_start: npt.ArrayLike, frame: str = "ee", *,
                    axes: str | Sequence[int] = "auto", ik: str | IKSolver = "numerical",
                    inverse: str = "exact", damping: float = 0.1,
                    threshold: float = 1e-3) -> SampledTrajectory:
    """The joint trajectory ``(q_des, dq_des, ddq_des)`` of a task trajectory, on a grid.

    Parameters are those of :class:`TaskSpaceInverseDynamics`; ``q_start`` [rad] warm-starts
    the numerical IK (and picks its branch).

    Raises
    ------
    SingularityError
        With the exact inverse, at the first time ``sigma_min / sigma_max < threshold``.

    Warns
    -----
    primitives.errors.JointLimitWarning
        The numerical IK keeps the joints within the robot's limits; where the task would take
        them beyond, the reference holds the limit, and this says from when (once).
    """
    check_robot(robot)
    check_trajectory(trajectory)
    t = as_times(times, "times")
    inv = JacobianInverse(*check_inverse(inverse, damping, threshold))
    q0 = as_vector(q_start, "q_start", robot.dof)
    res = _resolve(robot, trajectory, t, q0, frame, task_axes(axes, robot, frame, q0), ik, inv)
    if res.stop is not None:
        raise _singular(res, t, res.stop, inv.threshold)
    return SampledTrajectory(t, res.q, res.dq, res.ddq)


@dataclass(frozen=True, eq=False)
class TaskSpaceInverseDynamics(Action):
    r"""Track a task-space trajectory on a non-redundant arm: IK, ``J^-1``, inverse dynamics.

    .. math::

        \tau = M(q_{des}) \ddot q_{des} + C(q_{des}, \dot q_{des}) \dot q_{des} + G(q_{des})
                \; [+ K (q_{des} - q) + B (\dot q_{des} - \dot q)]

    with the joint reference from the task trajectory (module docstring). The reference is
    resolved once per run at the first tick (the numerical IK is warm-started from the
    measured initial configuration), by warm-started IK from tick to tick.

    Parameters
    ----------
    trajectory : Trajectory, shape (3,) or one dimension per task axis, [m]
        The desired position of ``frame`` (a DMP rollout, a submovement).
    frame : str
        The controlled frame.
    ik : {"numerical", "planar2"} or callable
        ``"numerical"``: :func:`numerical_ik` (any robot; within its joint limits, a
        ``primitives.errors.JointLimitWarning`` where the task leaves them); ``"planar2"``:
        :func:`planar2_ik`
        with the link lengths of the model (the paper's elbow convention); or a callable
        ``ik(p, q_guess) -> q``.
    inverse : {"exact", "damped"}
        ``"exact"``: ``J^-1``, and a singularity stops the run; ``"damped"``:
        ``J# = (J^T J + damping^2 I)^-1 J^T``, finite everywhere.
    damping : float, [m]
        The damping of the damped inverse (0.1 in the paper's example).
    threshold : float
        The exact inverse is refused where ``sigma_min / sigma_max < threshold``; the default
        1e-3 stops the paper's stretched 2-link run at 0.994 s (the paper: "halted near 0.99 s").
    axes : {"auto", "xy", "xyz", ...} or sequence of int
        Task axes (rows of the position Jacobian); ``"auto"``: x, y for planar arms, else x, y, z.
    gravity : bool
        Include ``G(q_des)``.
    pd : tuple (stiffness, damping), optional
        Joint PD gains on the joint reference, e.g. ``(50, 30)`` [N m/rad, N m s/rad].
    reference : {"continuous", "euler"}
        As for :class:`InverseDynamics`: ``"euler"`` re-discretises the joint reference from
        the IK consistently with MuJoCo's semi-implicit Euler step, so that an exact model
        tracks it to round-off (the authors' figures); ``"continuous"`` (default) uses the
        IK's ``J^-1`` rates.

    Raises
    ------
    SingularityError
        During a run with the exact inverse, at the tick where the reference turns singular;
        ``.time``, ``.q`` (the singular ``q_des``) and ``.record`` (the run up to there).

    Signals
    -------
    ``p_ref`` (m,), ``p_error`` = ``p_ref - p`` (m,) [m], ``q_ref`` (n,), ``q_error`` (n,)
    [rad], ``sigma_ratio`` = ``sigma_min / sigma_max`` of ``J(q_des)``.
    """

    trajectory: Trajectory
    frame: str = "ee"
    ik: str | IKSolver = "numerical"
    inverse: str = "exact"
    damping: float = 0.1
    threshold: float = 1e-3
    axes: str | Sequence[int] = "auto"
    gravity: bool = True
    pd: tuple[Any, Any] | None = None
    reference: str = "continuous"

    def __post_init__(self) -> None:
        if not isinstance(self.trajectory, Trajectory):
            raise InvalidParameterError(
                f"trajectory must be a Trajectory; got {type(self.trajectory).__name__}")
        if not isinstance(self.reference, str) or self.reference not in REFERENCES:
            raise InvalidParameterError(
                f"reference must be one of {list(REFERENCES)}; got {self.reference!r}")
        if not (callable(self.ik) or (isinstance(self.ik, str)
                                      and self.ik in ("numerical", "planar2"))):
            raise InvalidParameterError(
                f"ik must be 'numerical', 'planar2' or a callable ik(p, q_guess) -> q; "
                f"got {self.ik!r}")
        if not isinstance(self.gravity, bool):
            raise InvalidParameterError(f"gravity must be True or False; got {self.gravity!r}")
        name_string(self.frame, "frame")
        _, d, th = check_inverse(self.inverse, self.damping, self.threshold)
        object.__setattr__(self, "damping", d)
        object.__setattr__(self, "threshold", th)
        if not (isinstance(self.axes, str) and self.axes == "auto"):
            task_axes(self.axes, None, self.frame, np.zeros(0))  # type: ignore[arg-type]
        if self.pd is not None:
            if not isinstance(self.pd, tuple | list) or len(self.pd) != 2:
                raise InvalidParameterError(
                    f"pd must be a pair (stiffness, damping) or None; got {self.pd!r}")
            object.__setattr__(self, "pd", (Gain(self.pd[0], "pd stiffness", definite=False),
                                            Gain(self.pd[1], "pd damping", definite=False)))

    def _inverse(self) -> JacobianInverse:
        return JacobianInverse(self.inverse, self.damping, self.threshold)

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Torque at ``t`` [s]: IK warm-started from the current ``q``, shape (n,) [N m]."""
        times = np.array([float(t), float(t) + 1e-3])  # a grid of two; only the first is used
        rows = task_axes(self.axes, robot, self.frame, robot.q)
        res = _resolve(robot, self.trajectory, times, robot.q, self.frame, rows, self.ik,
                       self._inverse())
        if res.stop == 0:
            raise _singular(res, times, 0, self.threshold)
        return _BoundTaskID(self, robot, times, rows, res).torque(0, float(t))

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Prepare the run; the joint reference is resolved at the first tick."""
        # J's identically-zero rows do not depend on q: the stale state serves for "auto"
        rows = task_axes(self.axes, robot, self.frame, np.array(robot.q))
        task_columns(self.trajectory, rows)  # fail now, not at the first tick
        if self.inverse == "exact" and rows.size != robot.dof:
            raise ShapeError(
                f"the exact inverse J^-1 needs one task axis per joint; axes has {rows.size} "
                f"and the robot {robot.dof} joints (use inverse='damped', or SlidingMode for "
                "a redundant arm)")
        return _BoundTaskID(self, robot, np.asarray(times, dtype=float), rows, None)

    def __repr__(self) -> str:
        opts = f", inverse='damped', damping={self.damping:g}" if self.inverse == "damped" else ""
        pd = "" if self.pd is None else f", pd=({self.pd[0]!r}, {self.pd[1]!r})"
        return f"TaskSpaceInverseDynamics({self.trajectory!r}, frame={self.frame!r}{opts}{pd})"


class _BoundTaskID(BoundAction):
    def __init__(self, action: TaskSpaceInverseDynamics, robot: Robot, times: np.ndarray,
                 rows: np.ndarray, res: _Resolved | None) -> None:
        self.a, self.robot, self.times, self.rows, self.res = action, robot, times, rows, res
        n = robot.dof
        self.K = self.B = None
        if action.pd is not None:
            self.K, self.B = action.pd[0].matrix(n), action.pd[1].matrix(n)
        self.tau: np.ndarray | None = None
        if res is not None:
            self._feedforward()
        m = rows.size
        # the signal buffers, kept typed: signals' values are float | ndarray in general
        self._p_ref, self._p_error = np.zeros(m), np.zeros(m)
        self._q_ref, self._q_error, self._sigma_ratio = np.zeros(n), np.zeros(n), np.zeros(())
        self.signals = {"p_ref": self._p_ref, "p_error": self._p_error, "q_ref": self._q_ref,
                        "q_error": self._q_error, "sigma_ratio": self._sigma_ratio}

    def _feedforward(self) -> None:
        res, robot = self.res, self.robot
        assert res is not None
        end = res.q.shape[0] if res.stop is None else res.stop
        if self.a.reference == "euler" and end > 1:
            joint = SampledTrajectory(self.times[:end], res.q[:end], res.dq[:end], res.ddq[:end])
            euler = consistent_reference(joint, self.times[:end])
            res.dq[:end], res.ddq[:end] = euler.velocities, euler.accelerations
        tau = np.zeros_like(res.q)
        for k in range(end):
            tau[k] = robot.inverse_dynamics(res.q[k], res.dq[k], res.ddq[k])
            if not self.a.gravity:
                tau[k] -= robot.inverse_dynamics(res.q[k], np.zeros(robot.dof),
                                                 np.zeros(robot.dof))
        self.tau = tau

    def torque(self, k: int, t: float) -> np.ndarray:
        if self.res is None:  # first tick: the measured q warm-starts the IK
            self.res = _resolve(self.robot, self.a.trajectory, self.times, self.robot.q,
                                self.a.frame, self.rows, self.a.ik, self.a._inverse())
            self._feedforward()
        res, r = self.res, self.robot
        assert self.tau is not None
        if res.stop is not None and k >= res.stop:
            raise _singular(res, self.times, res.stop, self.a.threshold)
        qd = res.q[k]
        np.subtract(qd, r.q, out=self._q_error)
        self._q_ref[:] = qd
        self._p_ref[:] = res.p[k]
        np.subtract(res.p[k], r.frame_position(self.a.frame)[res.rows], out=self._p_error)
        self._sigma_ratio[()] = res.ratio[k]
        tau = self.tau[k].copy()
        if self.K is not None:
            tau += self.K @ self._q_error + self.B @ (res.dq[k] - r.dq)
        return tau
