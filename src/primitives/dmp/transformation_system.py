"""Transformation system of a DMP: a critically damped spring driven by the forcing term.

Given the forcing term ``f(t)`` (and any coupling term ``C(t)``) the system is linear and time
invariant, so it is discretised exactly (matrix exponential) with a first-order hold on the
forcing term, and the recurrence runs over every dimension at once
(:mod:`~primitives.dmp.recurrence`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .._validation import positive
from .goal import FirstOrderGoal, SecondOrderGoal
from .recurrence import expm, hold_recurrence, linear_recurrence

__all__ = ["TransformationSystem"]


@dataclass(frozen=True, eq=False, init=False)
class TransformationSystem:
    r"""The second-order system shared by all dimensions of a DMP (the paper's equation 4).

    .. math::

        \tau \dot y = z, \qquad
        \tau \dot z = \alpha_z (\beta_z (g - y) - z) + f + C

    In this library the state is ``(y, dy/dt)`` with ``dy/dt = z / tau`` [units of y per s].

    Parameters
    ----------
    alpha_z : float, [-]
        Damping gain.
    beta_z : float, optional, [-]
        Stiffness gain; ``alpha_z / 4`` (critically damped for ``f = 0``) when omitted.

    Both are stored as floats, ``beta_z`` filled in.
    """

    alpha_z: float
    beta_z: float

    def __init__(self, alpha_z: float = 10.0, beta_z: float | None = None) -> None:
        object.__setattr__(self, "alpha_z", positive(alpha_z, "alpha_z"))
        b = self.alpha_z / 4.0 if beta_z is None else beta_z
        object.__setattr__(self, "beta_z", positive(b, "beta_z"))

    @property
    def stiffness(self) -> float:
        """``alpha_z beta_z`` [-]."""
        return self.alpha_z * self.beta_z

    def acceleration(self, y: np.ndarray, dy: np.ndarray, goal: np.ndarray, forcing: np.ndarray,
                     tau: float) -> np.ndarray:
        """``d^2y/dt^2`` [units/s^2] from the state, goal and forcing (+ coupling) term."""
        return (self.stiffness * (goal - y) - self.alpha_z * tau * dy + forcing) / (tau * tau)

    def forcing_target(self, y: np.ndarray, dy: np.ndarray, ddy: np.ndarray, goal: np.ndarray,
                       tau: float) -> np.ndarray:
        """The forcing term that reproduces a demonstration exactly (paper, imitation learning).

        ``f_target = tau^2 ddy + alpha_z tau dy + alpha_z beta_z (y - g)``.
        """
        return tau * tau * ddy + self.alpha_z * tau * dy + self.stiffness * (y - goal)

    # --- exact discretisation -------------------------------------------------------------
    def propagate(self, times: np.ndarray, forcing: np.ndarray, y0: np.ndarray, v0: np.ndarray,
                  tau: float, goal: np.ndarray, hold: str = "linear",
                  goal_filter: FirstOrderGoal | SecondOrderGoal | None = None,
                  filter_states: np.ndarray | None = None,
                  forcing_start: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Integrate exactly between the samples for a given input (internal, for rollouts).

        The forcing (plus coupling) term is linear between samples (first-order hold). The
        goal is linear between samples (``hold="linear"``, any goal trajectory), or held from
        each sample to the next (``hold="step"``: a goal schedule, exact when its jumps are
        samples), or, with ``goal_filter``, the held input ``g0`` of a goal filter whose states
        at the samples are ``filter_states`` (shape (m, n_states, n); exact as well).

        Parameters
        ----------
        times : ndarray, shape (m,), [s]
            Strictly increasing; ``times[0]`` is the time of the initial state.
        forcing : ndarray, shape (m, n)
            ``f + C`` at ``times``.
        y0, v0 : ndarray, shape (n,)
            Initial position and velocity.
        tau : float, [s]
            Time constant.
        goal : ndarray, shape (m, n)
            The goal (or the filter's input) at ``times``.
        forcing_start : ndarray, shape (m, n), optional
            The forcing term where a step starts, if it jumps at a sample (``forcing`` is
            then the value where a step ends, e.g. the left limit at the end of a window).

        Returns
        -------
        y, v : ndarray, shape (m, n)
            Position and velocity at ``times``.
        """
        m, n = forcing.shape
        if goal_filter is not None:
            return self._propagate_filtered(times, forcing, y0, v0, tau, goal, goal_filter,
                                            filter_states, forcing_start)
        y, v = np.empty((m, n)), np.empty((m, n))
        y[0], v[0] = y0, v0
        if m == 1:
            return y, v
        dts = np.diff(times)
        eps = 1e-13 * max(abs(float(times[0])), abs(float(times[-1])))
        # runs of equal steps (up to rounding), split where an input jumps (a held goal, the
        # forcing term at the window's end): the input is then linear over each run
        cut = np.abs(np.diff(dts)) > 1e-9 * dts[1:] + eps  # cut[j]: a run starts at node j+1
        if hold == "step":
            cut |= np.any(goal[1:-1] != goal[:-2], axis=1)
        if forcing_start is not None:
            cut |= np.any(forcing_start[1:-1] != forcing[1:-1], axis=1)
        starts = np.concatenate(([0], np.flatnonzero(cut) + 1))
        ends = np.append(starts[1:], dts.shape[0])
        k = self.stiffness
        u = forcing / k
        if hold == "linear":
            u += goal
        for a, b in zip(starts.tolist(), ends.tolist()):
            dt = float(dts[a]) if b - a == 1 else float(dts[a:b].mean())
            ur = u[a:b + 1]
            if hold == "step" or forcing_start is not None:
                ur = ur.copy()
                if forcing_start is not None:  # the run starts from the right limit
                    ur[0] = forcing_start[a] / k + (goal[a] if hold == "linear" else 0.0)
                if hold == "step":
                    ur += goal[a]  # held over the run (it jumps only where a run starts)
            self._uniform_run(dt, ur, y, v, a, b, tau)
        return y, v

    def _uniform_run(self, dt: float, u: np.ndarray, y: np.ndarray, v: np.ndarray, k: int,
                     end: int, tau: float) -> None:
        """Steps ``k .. end - 1``, all of length ``dt``, input ``u`` (end + 1 - k, n), in place."""
        phi, b0, b1 = _foh(self.alpha_z, self.beta_z, tau, dt)
        # x[j+1] = phi x[j] + b0 u[j] + b1 u[j+1], all dimensions at once (time last)
        x = hold_recurrence(phi, b0, b1, np.stack([y[k], v[k]]), u.T)
        y[k + 1:end + 1] = x[0].T
        v[k + 1:end + 1] = x[1].T

    def _propagate_filtered(self, times: np.ndarray, forcing: np.ndarray, y0: np.ndarray,
                            v0: np.ndarray, tau: float, goal: np.ndarray,
                            goal_filter: FirstOrderGoal | SecondOrderGoal,
                            filter_states: np.ndarray | None,
                            forcing_start: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`propagate` with a goal filter: the filter's states enter as inputs."""
        m, n = forcing.shape
        x = np.empty((2, n, m))  # time last: every operation streams long rows
        x[0, :, 0], x[1, :, 0] = y0, v0
        if m == 1:
            return x[0].T, x[1].T
        fe = np.ascontiguousarray(forcing.T)
        fs = fe if forcing_start is None else np.ascontiguousarray(forcing_start.T)
        gt = np.ascontiguousarray(goal.T)
        gst = None if filter_states is None else np.ascontiguousarray(
            np.moveaxis(filter_states, 0, -1))  # (n_states, n, m)
        dts = np.diff(times)
        eps = 1e-13 * max(abs(float(times[0])), abs(float(times[-1])))
        change = np.abs(np.diff(dts)) > 1e-9 * dts[1:] + eps
        starts = np.concatenate(([0], np.flatnonzero(change) + 1))
        ends = np.append(starts[1:], dts.shape[0])
        for a, b in zip(starts.tolist(), ends.tolist()):
            dt = float(dts[a]) if b - a == 1 else float(dts[a:b].mean())
            phi, w = self._inputs(tau, dt, fs[:, a:b], fe[:, a + 1:b + 1], gt[:, a:b + 1],
                                  "step", goal_filter, None if gst is None else gst[:, :, a:b])
            x[:, :, a:b + 1] = linear_recurrence(phi, x[:, :, a], w)
        return x[0].T, x[1].T

    def _inputs(self, tau: float, dt: float, fa: np.ndarray, fb: np.ndarray, g: np.ndarray,
                hold: str, goal_filter: FirstOrderGoal | SecondOrderGoal | None,
                gs: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """The step matrix and the input ``w`` (2, n, K) of K steps, forcing ``fa`` -> ``fb``.

        Time is the last axis: ``fa``, ``fb`` (n, K), the goal ``g`` (n, K + 1) at the
        samples (only the first K count when it is held), filter states ``gs`` (s, n, K).
        """
        w = np.empty((2,) + fa.shape)
        if goal_filter is not None:
            mm = _online(self.alpha_z, self.beta_z, float(tau), dt, goal_filter)
            nx = 2 + goal_filter.n_states
            assert gs is not None
            for c in range(2):
                w[c] = mm[c, nx + 1] * fa + mm[c, nx + 2] * fb + mm[c, nx] * g[:, :-1]
                for j in range(nx - 2):
                    w[c] += mm[c, 2 + j] * gs[j]
            return mm[:2, :2], w
        phi, b0, b1 = _foh(self.alpha_z, self.beta_z, tau, dt)
        k = self.stiffness
        if hold == "linear":
            ua, ub = fa / k + g[:, :-1], fb / k + g[:, 1:]
            for c in range(2):
                w[c] = b0[c] * ua + b1[c] * ub
            return phi, w
        ua, ub = fa / k, fb / k
        for c in range(2):
            w[c] = b0[c] * ua + b1[c] * ub + (b0[c] + b1[c]) * g[:, :-1]
        return phi, w

    def online_matrix(self, tau: float, dt: float,
                      goal_filter: FirstOrderGoal | SecondOrderGoal | None) -> np.ndarray:
        """One exact step of the state ``[y, v, goal states]`` (internal, for the runner).

        Returns ``M`` of shape (k, k + 4) with ``x_next = M @ [x; g0; f_now; f_next; C]``:
        ``g0`` and the coupling ``C`` are held over the step, ``f`` is linear in it.
        """
        return _online(self.alpha_z, self.beta_z, float(tau), float(dt), goal_filter)

    def __repr__(self) -> str:
        return f"TransformationSystem(alpha_z={self.alpha_z:g}, beta_z={self.beta_z:g})"


@functools.lru_cache(maxsize=64)
def _foh(alpha: float, beta: float, tau: float, dt: float
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact step with first-order hold: ``x+ = phi x + b0 u_k + b1 u_{k+1}``."""
    k = alpha * beta / tau**2
    z = np.zeros((4, 4))
    z[0, 1] = 1.0
    z[1, 0], z[1, 1], z[1, 2] = -k, -alpha / tau, k
    z[2, 3] = 1.0
    e = expm(z * dt)
    phi = e[:2, :2]
    bw = e[:2, 3] / dt
    return phi, e[:2, 2] - bw, bw


@functools.lru_cache(maxsize=64)
def _online(alpha: float, beta: float, tau: float, dt: float,
            goal_filter: FirstOrderGoal | SecondOrderGoal | None) -> np.ndarray:
    k = alpha * beta / tau**2
    ng = 0 if goal_filter is None else goal_filter.n_states
    nx = 2 + ng
    # augmented state: [x (nx), g0, C, f, slope of f]
    size = nx + 4
    z = np.zeros((size, size))
    z[0, 1] = 1.0
    z[1, 0], z[1, 1] = -k, -alpha / tau
    if goal_filter is None:
        z[1, nx] = k
    else:
        z[1, 2] = k
        ag, bg = goal_filter.continuous(tau)
        z[2:nx, 2:nx] = ag
        z[2:nx, nx] = bg
    z[1, nx + 1] = 1.0 / tau**2  # coupling
    z[1, nx + 2] = 1.0 / tau**2  # forcing
    z[nx + 2, nx + 3] = 1.0
    e = expm(z * dt)[:nx]
    m = np.empty((nx, nx + 4))
    m[:, :nx] = e[:, :nx]
    m[:, nx] = e[:, nx]                               # g0
    m[:, nx + 1] = e[:, nx + 2] - e[:, nx + 3] / dt   # f now
    m[:, nx + 2] = e[:, nx + 3] / dt                  # f next
    m[:, nx + 3] = e[:, nx + 1]                       # coupling
    m.setflags(write=False)
    return m
