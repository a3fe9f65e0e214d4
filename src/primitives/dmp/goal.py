"""Goals that move: piecewise-constant schedules g0(t) and the filters that smooth them.

The paper's sequencing example low-pass filters the goal, ``tau dg/dt = alpha_g (g0 - g)``
(Eq. 15), and its discrete-plus-rhythmic example drives the goal of a rhythmic DMP with a
critically damped second-order system (the transformation system without forcing term). Both
have closed forms for a piecewise-constant ``g0``; both are used online by the DMP runner too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_matrix, as_times, positive, readonly
from ..errors import InvalidParameterError, ShapeError
from ..trajectory import Trajectory

__all__ = ["GoalSchedule", "FirstOrderGoal", "SecondOrderGoal", "FilteredGoal"]


@dataclass(frozen=True, eq=False)
class GoalSchedule(Trajectory):
    """A goal that jumps: ``goals[0]`` before ``times[0]``, ``goals[k]`` from ``times[k-1]`` on.

    Parameters
    ----------
    times : array_like, shape (K,), [s]
        Strictly increasing switch times (may be empty).
    goals : array_like, shape (K + 1, n)
        The goal before the first switch and after each switch.

    Examples
    --------
    >>> g0 = GoalSchedule.steps([0, 0], (1.0, [1, 1]), (2.0, [0, 0]))
    """

    times: np.ndarray
    goals: np.ndarray

    def __post_init__(self) -> None:
        t = np.asarray(self.times, dtype=float).reshape(-1)
        t = as_times(t, "times", min_len=0) if t.size else t
        g = np.asarray(self.goals, dtype=float)
        if g.ndim == 1:
            g = g[:, None]
        g = as_matrix(g, "goals", (t.shape[0] + 1, None))
        object.__setattr__(self, "times", readonly(t.copy()))
        object.__setattr__(self, "goals", readonly(g.copy()))

    @classmethod
    def steps(cls, initial: npt.ArrayLike, *changes: tuple[float, npt.ArrayLike]
              ) -> GoalSchedule:
        """Schedule from an initial goal and ``(time, new_goal)`` pairs."""
        g = [np.atleast_1d(np.asarray(initial, dtype=float))]
        g += [np.atleast_1d(np.asarray(c[1], dtype=float)) for c in changes]
        if len({x.shape for x in g}) != 1:
            raise ShapeError(f"goals must all have the same shape; got {[x.shape for x in g]}")
        return cls(np.array([float(c[0]) for c in changes]), np.stack(g))

    @classmethod
    def constant(cls, goal: npt.ArrayLike) -> GoalSchedule:
        """A goal that never changes."""
        return cls(np.zeros(0), np.atleast_2d(np.asarray(goal, dtype=float)))

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return int(self.goals.shape[1])

    def value(self, t: npt.ArrayLike) -> np.ndarray:
        """``g0(t)``: shape (n,) for scalar ``t``, (m, n) for an array."""
        return self.goals[np.searchsorted(self.times, np.asarray(t, dtype=float), side="right")]

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        if order == 0:
            return self.value(t)
        return np.zeros((t.shape[0], self.n_dims))

    def __repr__(self) -> str:
        return f"GoalSchedule({self.times.shape[0]} switches, {self.n_dims} dims)"


def expm2(a: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``exp(a t)`` for a real 2x2 matrix ``a`` at many times ``t``, shape (m, 2, 2).

    Uses ``exp(At) = e^{mt} (cosh(qt) I + sinh(qt)/q (A - mI))`` with ``m = tr A / 2`` and
    ``q^2 = m^2 - det A``; the critically damped case ``q = 0`` is the limit ``(1, t)``.
    """
    m = 0.5 * (a[0, 0] + a[1, 1])
    q2 = m * m - (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
    t = np.asarray(t, dtype=float)
    if abs(q2) <= 1e-12 * max(m * m, 1e-300):
        c, s = np.ones_like(t), t
    elif q2 > 0:
        q = np.sqrt(q2)
        c, s = np.cosh(q * t), np.sinh(q * t) / q
    else:
        q = np.sqrt(-q2)
        c, s = np.cos(q * t), np.sin(q * t) / q
    e = np.exp(m * t)
    b = a - m * np.eye(2)
    out = (c[:, None, None] * np.eye(2) + s[:, None, None] * b) * e[:, None, None]
    return out


@dataclass(frozen=True, eq=False)
class FirstOrderGoal:
    r"""First-order goal filter ``tau dg/dt = alpha_g (g0 - g)`` (the paper's equation 15).

    After a jump of ``g0`` from ``g_old`` to ``g_new`` at ``t_s``:
    :math:`g(t) = g_{new} + (g_{old} - g_{new}) e^{-\alpha_g (t - t_s)/\tau}`.

    Parameters
    ----------
    alpha_g : float, [-]
        Rate; the paper's figures use 1, ``alpha_z / 2`` gives three repeated eigenvalues.
    tau : float, optional, [s]
        Time constant; None uses the DMP's ``tau``.
    """

    alpha_g: float
    tau: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha_g", positive(self.alpha_g, "alpha_g"))
        if self.tau is not None:
            object.__setattr__(self, "tau", positive(self.tau, "tau"))

    n_states = 1

    def continuous(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """State matrix and input vector of the filter state ``[g]`` driven by ``g0``."""
        k = self.alpha_g / (self.tau or tau)
        return np.array([[-k]]), np.array([k])

    def step_response(self, t: np.ndarray, tau: float) -> tuple[np.ndarray, ...]:
        """Unit step response and its two derivatives at ``t >= 0``."""
        k = self.alpha_g / (self.tau or tau)
        e = np.exp(-k * t)
        return 1.0 - e, k * e, -k * k * e

    def filtered(self, schedule: GoalSchedule, tau: float) -> FilteredGoal:
        """The filter's output for a schedule, as a trajectory (closed form)."""
        return FilteredGoal(schedule, self, positive(tau, "tau"))


@dataclass(frozen=True, eq=False, init=False)
class SecondOrderGoal:
    r"""Second-order goal system ``tau^2 g'' = alpha (beta (g0 - g) - tau g')`` (example 6).

    Critically damped when ``beta = alpha / 4`` (the default), as the transformation system
    without forcing term that the paper uses to move the goal of a rhythmic DMP.

    Parameters
    ----------
    alpha_z, beta_z : float, [-]
        Gains; ``beta_z`` defaults to ``alpha_z / 4``.
    tau : float, optional, [s]
        Time constant; None uses the DMP's ``tau``.
    """

    alpha_z: float
    beta_z: float
    tau: float | None

    def __init__(self, alpha_z: float = 10.0, beta_z: float | None = None,
                 tau: float | None = None) -> None:
        # Stored: floats, beta_z filled in.
        object.__setattr__(self, "alpha_z", positive(alpha_z, "alpha_z"))
        b = self.alpha_z / 4.0 if beta_z is None else beta_z
        object.__setattr__(self, "beta_z", positive(b, "beta_z"))
        object.__setattr__(self, "tau", None if tau is None else positive(tau, "tau"))

    n_states = 2

    def continuous(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """State matrix and input vector of the filter state ``[g, dg/dt]`` driven by ``g0``."""
        tg = self.tau or tau
        k = self.alpha_z * self.beta_z / tg**2
        return np.array([[0.0, 1.0], [-k, -self.alpha_z / tg]]), np.array([0.0, k])

    def step_response(self, t: np.ndarray, tau: float) -> tuple[np.ndarray, ...]:
        """Unit step response and its two derivatives at ``t >= 0``."""
        a, _ = self.continuous(tau)
        e = expm2(a, t)  # error dynamics from (g - 1, g') = (-1, 0)
        return 1.0 - e[:, 0, 0], -e[:, 1, 0], -(a[1, 0] * e[:, 0, 0] + a[1, 1] * e[:, 1, 0])

    def filtered(self, schedule: GoalSchedule, tau: float) -> FilteredGoal:
        """The system's output for a schedule, as a trajectory (closed form)."""
        return FilteredGoal(schedule, self, positive(tau, "tau"))


GoalFilter = FirstOrderGoal | SecondOrderGoal


@dataclass(frozen=True, eq=False)
class FilteredGoal(Trajectory):
    """The closed-form output ``g(t)`` of a goal filter driven by a schedule.

    The filter rests at ``schedule.goals[0]`` before the first switch; every later jump adds a
    step response (the filters are linear and time invariant).

    Parameters
    ----------
    schedule : GoalSchedule
        The commanded goal ``g0(t)``.
    filter : FirstOrderGoal or SecondOrderGoal
        The dynamics.
    tau : float, [s]
        The DMP's time constant (used when the filter has none of its own).
    """

    schedule: GoalSchedule
    filter: GoalFilter
    tau: float

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return self.schedule.n_dims

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        sch = self.schedule
        out = np.zeros((t.shape[0], sch.n_dims))
        if order == 0:
            out += sch.goals[0]
        jumps = np.diff(sch.goals, axis=0)
        for ts, dg in zip(sch.times, jumps):
            after = t >= ts
            if np.any(after):
                r = self.filter.step_response(t[after] - ts, self.tau)[order]
                out[after] += r[:, None] * dg
        return out

    def __repr__(self) -> str:
        return f"FilteredGoal({self.schedule!r}, {type(self.filter).__name__})"


def as_schedule(goal: object, n: int, name: str = "goal") -> GoalSchedule:
    """Accept a schedule or a constant goal of dimension ``n``."""
    if isinstance(goal, GoalSchedule):
        sch = goal
    else:
        try:
            value = np.atleast_1d(np.asarray(goal, dtype=float))
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"{name} must be a GoalSchedule, a FilteredGoal or {n} numbers; got {goal!r}"
            ) from None
        sch = GoalSchedule.constant(value)
    if sch.n_dims != n:
        raise ShapeError(f"{name} must have {n} dimensions; got {sch.n_dims}")
    return sch


def online_goal(goal: object, goal_filter: object, tau: float, n: int
                ) -> tuple[GoalSchedule, FirstOrderGoal | SecondOrderGoal | None]:
    """The schedule and filter an online run takes from ``goal`` and ``goal_filter``.

    A :class:`FilteredGoal` brings its own schedule and filter (it must have been built for the
    run's ``tau``, and no other ``goal_filter`` may be given).
    """
    if goal_filter is not None and not isinstance(goal_filter, FirstOrderGoal | SecondOrderGoal):
        raise InvalidParameterError(
            f"goal_filter must be a FirstOrderGoal or SecondOrderGoal; got {goal_filter!r}")
    if isinstance(goal, FilteredGoal):
        if goal_filter is not None or goal.tau != tau:
            raise InvalidParameterError(
                f"goal: a FilteredGoal (built for tau = {goal.tau:g} s) runs online without "
                f"goal_filter= and with that tau; got goal_filter={goal_filter!r}, "
                f"tau = {tau:g} s")
        return as_schedule(goal.schedule, n), goal.filter
    return as_schedule(goal, n), goal_filter
