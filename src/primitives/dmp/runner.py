"""The online runner of a DMP: one exact step at a time, for closed-loop control."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive
from ..errors import InvalidParameterError
from ..trajectory import Trajectory
from ._base import Coupling, GoalFilter
from .forcing_term import EXPONENT_FLOOR
from .goal import GoalSchedule
from .rollout import MAX_STEP, MAX_STEP_RHYTHMIC

if TYPE_CHECKING:
    from .dmp import DMP

__all__ = ["DMPRunner"]

#: Most substeps one :meth:`DMPRunner.step` takes (a longer step is refused).
MAX_SUBSTEPS = 1_000_000


class DMPRunner:
    """The state of one online DMP run (mutable; the DMP itself stays immutable).

    Each :meth:`step` is exact for the linear part: the state ``[y, dy/dt, goal states]`` is
    advanced with a precomputed matrix exponential, the forcing term linear over the step,
    the coupling term and the commanded goal held. Buffers are preallocated; a step allocates
    nothing but the coupling term's result.

    While the clock is before ``t0`` the system rests at the start, but a goal filter keeps
    running (its state starts at the closed-form output of the schedule at the runner's
    ``time``, as in :meth:`DMP.rollout`). The spatial scale ``g - y0`` of a discrete forcing
    term is taken when the movement begins, from the goal the system is attracted to at
    ``t0`` (the filter's output if there is a filter, else the commanded goal): the same
    definition as :meth:`DMP.rollout`, so a run and a rollout agree.

    Attributes
    ----------
    time : float, [s]
        Clock of the run.
    position, velocity : ndarray, shape (n,)
        Read-only views of the current state (they change on every step; copy to keep).
    """

    __slots__ = ("dmp", "tau", "t0", "time", "_n", "_nx", "_buf", "_m", "_dt",
                 "_filter", "_schedule", "_sched_i", "_coupling", "_q", "_p", "_psi",
                 "_num", "_wz", "_t_end", "_discrete", "_alpha_s", "_kz", "_az",
                 "position", "velocity", "_f_next", "_f_now", "_cvec", "_par", "_m_swap",
                 "_blocks", "_views", "_vviews", "_amp", "_begun", "_time0", "_k", "_h_max", "_r")

    def __init__(self, dmp: DMP, start: np.ndarray, velocity: np.ndarray, schedule: GoalSchedule,
                 tau: float, t0: float, time: float, goal_filter: GoalFilter | None,
                 amplitude: np.ndarray, coupling: Coupling | None, window: bool) -> None:
        n = dmp.n_dims
        ng = 0 if goal_filter is None else goal_filter.n_states
        nx = 2 + ng
        self.dmp, self.tau, self.t0, self.time = dmp, tau, t0, time
        self._n, self._nx, self._filter = n, nx, goal_filter
        self._schedule = schedule
        self._sched_i = int(np.searchsorted(schedule.times, time, side="right"))
        g0 = schedule.goals[self._sched_i]
        # rows [x_A (nx), g0, f_a, f_b, C, x_B (nx)]: a step reads one contiguous block that
        # holds a state and the inputs and writes the other state, so nothing is copied
        self._buf = np.zeros((2 * nx + 4, n))
        self._buf[0], self._buf[1] = start, velocity
        goal_traj: Trajectory = schedule
        if goal_filter is not None:  # the filter's state at `time`, as the rollout's closed form
            goal_traj = goal_filter.filtered(schedule, tau)
            self._buf[2] = goal_traj.position(time)
            if ng == 2:
                self._buf[3] = goal_traj.velocity(time)
        self._buf[nx] = g0
        self._f_now, self._f_next, self._cvec = (self._buf[nx + 1], self._buf[nx + 2],
                                                 self._buf[nx + 3])
        self._par = 0
        self._blocks = ((self._buf[:nx + 4], self._buf[nx + 4:]),
                        (self._buf[nx:], self._buf[:nx]))
        self._views = (self._buf[0].view(), self._buf[nx + 4].view())
        self._vviews = (self._buf[1].view(), self._buf[nx + 5].view())
        for view in self._views + self._vviews:
            view.flags.writeable = False
        self._coupling = coupling
        self._amp = amplitude
        self._wz = np.empty((n + 1, dmp.n_basis))
        self._wz[n] = 1.0
        c, h = dmp.forcing_term.centers, dmp.forcing_term.widths
        self._discrete = dmp.kind == "discrete"
        if self._discrete:
            self._q = np.ascontiguousarray(np.stack([-h * c * c, 2.0 * h * c, -h], axis=1))
        else:
            self._q = np.ascontiguousarray(np.stack([-h, h * np.cos(c), h * np.sin(c)], axis=1))
        self._p = np.ones(3)
        self._psi = np.empty(dmp.n_basis)
        self._num = np.empty(n + 1)
        self._t_end = t0 + tau if (self._discrete and window) else math.inf
        self._h_max = MAX_STEP * tau if self._discrete else MAX_STEP_RHYTHMIC * 2 * math.pi * tau
        self._r = 1
        self._alpha_s = dmp.alpha_s
        self._kz, self._az = dmp.transformation.stiffness, dmp.alpha_z
        self._dt = math.nan  # no step size yet (every first step is validated)
        self._time0, self._k = time, 0
        self._m = np.empty((0, 0))
        self.position = self._views[0]
        self.velocity = self._vviews[0]
        self._begun = time >= t0
        if self._begun:  # started late: the goal at t0 is the schedule's (filtered) one
            self._set_scale(goal_traj.position(t0))
            self._forcing_at(time, self._f_now)

    def _set_scale(self, goal_ref: np.ndarray) -> None:
        """Scale the weights by ``g(t0) - y0`` (discrete) or the amplitude (rhythmic)."""
        scale = self.dmp._scale(self._buf[0], goal_ref, self._amp)
        np.multiply(self.dmp.weights, scale[:, None], out=self._wz[:self._n])

    def _advance_goal_filter(self, m: np.ndarray) -> None:
        """Advance the goal filter's state (at rest, block 0) with a step matrix's rows."""
        nx = self._nx
        g = self._buf[2:nx]
        g[:] = m[2:nx, 2:nx] @ g + m[2:nx, nx:nx + 1] * self._buf[nx]

    def _forcing_at(self, t: float, out: np.ndarray) -> None:
        if t < self.t0 or t > self._t_end:
            out.fill(0.0)
            return
        p = self._p
        if self._discrete:
            s = math.exp(-self._alpha_s * (t - self.t0) / self.tau)
            p[1] = s
            p[2] = s * s
        else:
            s = math.fmod((t - self.t0) / self.tau, 2.0 * math.pi)
            p[1] = math.cos(s)
            p[2] = math.sin(s)
        psi, num = self._psi, self._num
        np.dot(self._q, p, out=psi)
        np.maximum(psi, EXPONENT_FLOOR, out=psi)  # exp into subnormals is ~100x slower
        np.exp(psi, out=psi)
        np.dot(self._wz, psi, out=num)
        den = float(num[self._n])
        if not den > 1e-280:  # every basis function underflowed: factor the largest out
            np.dot(self._q, p, out=psi)
            psi -= psi.max()
            np.exp(psi, out=psi)
            np.dot(self._wz, psi, out=num)
            den = float(num[self._n])
        np.multiply(num[:self._n], (s if self._discrete else 1.0) / den, out=out)

    def _matrix(self, dt: float) -> np.ndarray:
        return self.dmp.transformation.online_matrix(self.tau, dt, self._filter)

    def step(self, dt: float, coupling: Coupling | npt.ArrayLike | None = None,
             goal: npt.ArrayLike | None = None) -> np.ndarray:
        """Advance the run by ``dt`` [s] and return the new position (a read-only view).

        The clock counts steps: after ``k`` steps of one ``dt`` from ``time0`` it reads
        ``time0 + k dt`` (no accumulated rounding), so a run stepped on a grid is the batch
        rollout on that grid. A scheduled goal jump inside a step splits the step there.

        Parameters
        ----------
        dt : float, [s]
            Positive step.
        coupling : array_like (n,) or callable, optional
            Coupling term for this step (e.g. computed from the measured robot state), or a
            callable ``(t, y, dy)``; the runner's default coupling when omitted.
        goal : array_like, shape (n,), optional
            A new commanded goal ``g0`` from now on (filtered if the run has a goal filter).

        Raises
        ------
        InvalidParameterError
            ``dt`` not positive and finite, or so large that the step or the clock overflows.
        """
        if dt != self._dt and not (isinstance(dt, float)
                                   and abs(dt - self._dt) <= 1e-9 * self._dt):
            # a new step size; one equal up to rounding (np.diff of a uniform grid differs
            # in the last bits) reuses the step matrix and the clock's step
            dt = positive(dt, "dt")
            # a step longer than the rollout's largest integration step is taken in equal
            # substeps (the forcing term is linear over each): the same nodes as the rollout
            self._checked_matrix(dt)  # refuses a step whose matrix overflows (1e300 s)
            r = max(math.ceil(dt / self._h_max - 1e-3), 1)
            if r > MAX_SUBSTEPS:
                raise InvalidParameterError(
                    f"dt = {dt!r} s is too long a step: {r} integration steps of at most "
                    f"{self._h_max:.3g} s (take shorter steps)")
            m = self._checked_matrix(dt / r)
            self._m = m
            self._m_swap = _swap_forcing_columns(m, self._nx)
            self._dt, self._r = dt, r
            self._time0, self._k = self.time, 0
        t = self.time
        t_next = self._time0 + (self._k + 1) * self._dt
        if not math.isfinite(t_next):
            raise InvalidParameterError(f"dt = {dt!r} s takes the clock past the largest float")
        nx = self._nx
        buf = self._buf
        sch = self._schedule
        if goal is not None:
            buf[nx] = as_vector(goal, "goal", self._n)
            self._schedule = sch = None  # type: ignore[assignment]
        elif sch is not None and self._sched_i < sch.times.shape[0] \
                and sch.times[self._sched_i] <= t:
            self._sched_i = int(np.searchsorted(sch.times, t, side="right"))
            buf[nx] = sch.goals[self._sched_i]
        c = self._coupling if coupling is None else coupling
        if c is not None and t_next > self.t0:
            val = c(t, self.position, self.velocity) if callable(c) else c
            if type(val) is np.ndarray and val.shape == self._cvec.shape:
                # cheap check (a sum of a few floats); as_vector names the problem
                if not math.isfinite(sum(val.tolist())):
                    val = as_vector(val, "coupling", self._n)
            else:
                val = as_vector(val, "coupling", self._n)
            self._cvec[:] = val
        else:
            self._cvec.fill(0.0)
        jumps = sch is not None and self._sched_i < sch.times.shape[0] \
            and sch.times[self._sched_i] < t_next
        if self._r == 1 and not jumps and not t < self._t_end < t_next:
            self._advance(t, t_next, self._m)
        else:  # substeps, and breakpoints inside the step: goal jumps, end of the window
            h = (t_next - t) / self._r
            ends = [t + i * h for i in range(1, self._r)] + [t_next]
            if t < self._t_end < t_next:
                ends.append(self._t_end)
            n_jumps = 0
            if jumps:
                assert sch is not None
                n_jumps = int(np.searchsorted(sch.times, t_next, side="left")) - self._sched_i
                ends += sch.times[self._sched_i:self._sched_i + n_jumps].tolist()
            a = t
            for b in sorted(set(ends)):
                exact = abs((b - a) - h) <= 1e-9 * h
                self._advance(a, b, self._m if exact else None)
                while n_jumps and sch is not None and sch.times[self._sched_i] <= b:
                    self._sched_i += 1  # the goal jumps here: switch, go on
                    buf[nx] = sch.goals[self._sched_i]
                    n_jumps -= 1
                a = b
        self._k += 1
        self.time = t_next
        return self.position

    def _sync_clock(self, t: float) -> None:
        """Set the clock to the grid time ``t`` it reached up to rounding (internal).

        For :func:`~primitives.dmp.rollout.rollout_online`, which steps on a given grid.
        """
        self.time = self._time0 = t
        self._k = 0

    def _checked_matrix(self, dt: float) -> np.ndarray:
        with np.errstate(all="ignore"):
            m = self._matrix(dt)
        if not np.all(np.isfinite(m)):
            raise InvalidParameterError(
                f"dt = {dt!r} s is too long a step: its step matrix overflows (take shorter "
                "steps)")
        return m

    def _advance(self, t: float, t_next: float, m_step: np.ndarray | None) -> None:
        """Integrate from ``t`` to ``t_next`` (``m_step``: the step matrix if known)."""
        nx = self._nx
        if m_step is None:
            m_step = self._checked_matrix(t_next - t)
            m_swap = _swap_forcing_columns(m_step, nx)
        else:
            m_swap = self._m_swap
        if t_next <= self.t0:  # resting at the start until the movement begins
            if self._filter:
                self._advance_goal_filter(m_step)
            return
        # the two forcing rows alternate between "now" and "next" (no copy per step)
        par = self._par
        m = m_swap if par else m_step
        if not self._begun:  # the movement begins at max(t, t0), inside or at the start
            if t < self.t0:  # of this step (still at rest: par == 0)
                if self._filter:
                    self._advance_goal_filter(self._checked_matrix(self.t0 - t))
                m = self._checked_matrix(t_next - self.t0)
            buf = self._buf
            self._set_scale(buf[2] if self._filter else buf[nx])
            self._forcing_at(max(t, self.t0), self._f_now)
            self._begun = True
        if t >= self._t_end:  # the window has closed: the forcing term is 0 from here on
            self._f_now.fill(0.0)  # (the value at t_end was its left limit)
        self._forcing_at(t_next, self._f_next)
        src, dst = self._blocks[par]
        np.dot(m, src, out=dst)
        self._f_now, self._f_next = self._f_next, self._f_now
        par ^= 1
        self._par = par
        self.position = self._views[par]
        self.velocity = self._vviews[par]

    @property
    def goal(self) -> np.ndarray:
        """The goal ``g`` the system is attracted to now (filtered if there is a filter)."""
        nx = self._nx
        if not self._filter:
            return self._buf[nx].copy()
        return self._buf[2 if self._par == 0 else nx + 6].copy()

    @property
    def forcing(self) -> np.ndarray:
        """Forcing term plus coupling term at the current time, shape (n,)."""
        return self._f_now + self._cvec

    @property
    def phase(self) -> float:
        """Canonical-system phase ``s`` now."""
        return float(self.dmp.canonical.phase(self.time, self.tau, self.t0))

    @property
    def acceleration(self) -> np.ndarray:
        """``d^2y/dt^2`` now [units/s^2], from the state, goal, forcing and last coupling."""
        if self.time < self.t0:
            return np.zeros(self._n)
        return self.dmp.transformation.acceleration(self.position, self.velocity, self.goal,
                                                    self.forcing, self.tau)

    def __repr__(self) -> str:
        return f"DMPRunner(t={self.time:g} s, {self._n} dims)"



def _swap_forcing_columns(m: np.ndarray, nx: int) -> np.ndarray:
    """The step matrix for the odd block ``[g0, f_a (next), f_b (now), C, x]``."""
    return np.ascontiguousarray(np.concatenate(
        [m[:, nx:nx + 1], m[:, nx + 2:nx + 3], m[:, nx + 1:nx + 2], m[:, nx + 3:], m[:, :nx]],
        axis=1))

