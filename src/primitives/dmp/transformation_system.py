"""Transformation system of a DMP: a critically damped spring driven by the forcing term.

Given the forcing term ``f(t)`` (and any coupling term ``C(t)``) the system is linear and time
invariant, so it is discretised exactly (matrix exponential) with a first-order hold on the
input, and the recurrence runs in compiled code (``scipy.signal.lfilter``) over every
dimension at once.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal

from .._validation import positive
from .goal import FirstOrderGoal, SecondOrderGoal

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
    def propagate(self, times: np.ndarray, u: np.ndarray, y0: np.ndarray, v0: np.ndarray,
                  tau: float) -> tuple[np.ndarray, np.ndarray]:
        """Integrate exactly for an input linear between the samples (first-order hold).

        Parameters
        ----------
        times : ndarray, shape (m,), [s]
            Strictly increasing; ``times[0]`` is the time of the initial state.
        u : ndarray, shape (m, n)
            The equilibrium input ``g + (f + C) / (alpha_z beta_z)`` at ``times``.
        y0, v0 : ndarray, shape (n,)
            Initial position and velocity.
        tau : float, [s]
            Time constant.

        Returns
        -------
        y, v : ndarray, shape (m, n)
            Position and velocity at ``times``.
        """
        m, n = u.shape
        y = np.empty((m, n))
        v = np.empty((m, n))
        y[0], v[0] = y0, v0
        if m == 1:
            return y, v
        dts = np.diff(times)
        # a first interval of another length (e.g. from t0 to the grid) is one exact step
        k = 1 if m > 2 and not _close(dts[0], dts[1]) else 0
        if k:
            self._uniform_run(float(dts[0]), 0, 1, u, y, v, tau)
        rest = dts[k:]
        dt = float(rest.mean())
        eps = 1e-13 * max(abs(float(times[0])), abs(float(times[-1])))
        if np.max(np.abs(rest - dt)) <= 1e-9 * dt + eps:
            self._uniform_run(dt, k, m - 1, u, y, v, tau)
            return y, v
        # non-uniform grid: runs of equal steps, one filter pass each
        dl = dts.tolist()
        a, ref = k, dl[k]
        for j in range(k + 1, m):
            if j == m - 1 or abs(dl[j] - ref) > 1e-9 * ref + eps:
                self._uniform_run(ref if j - a == 1 else float(dts[a:j].mean()), a, j, u, y, v,
                                  tau)
                if j < m - 1:
                    a, ref = j, dl[j]
        return y, v

    def _uniform_run(self, dt: float, k: int, end: int, u: np.ndarray, y: np.ndarray,
                     v: np.ndarray, tau: float) -> None:
        """Steps ``k .. end - 1``, all of length ``dt``, from the state at ``k``, in place."""
        phi, b0, b1 = _foh(self.alpha_z, self.beta_z, tau, dt)
        x1 = phi @ np.stack([y[k], v[k]]) + np.outer(b0, u[k]) + np.outer(b1, u[k + 1])
        y[k + 1], v[k + 1] = x1
        if end - k < 2:
            return
        # Cayley-Hamilton: each state component obeys the same 2nd-order recurrence
        # x[j+2] + a1 x[j+1] + a2 x[j] = b2 u[j+2] + b1 u[j+1] + b0 u[j]
        a1 = -float(np.trace(phi))
        a2 = float(np.linalg.det(phi))
        den = np.array([1.0, a1, a2])
        p = phi + a1 * np.eye(2)
        beta2, beta1, beta0 = b1, b0 + p @ b1, p @ b0
        ut = np.ascontiguousarray(u[k:end + 1].T)  # (n, end + 1 - k)
        n = ut.shape[0]
        for c, out in ((0, y), (1, v)):
            num = np.array([beta2[c], beta1[c], beta0[c]])
            xm1, xm2 = out[k + 1], out[k]
            zi = np.empty((n, 2))
            zi[:, 0] = num[1] * ut[:, 1] + num[2] * ut[:, 0] - a1 * xm1 - a2 * xm2
            zi[:, 1] = num[2] * ut[:, 1] - a2 * xm1
            res, _ = scipy.signal.lfilter(num, den, ut[:, 2:], axis=-1, zi=zi)
            out[k + 2:end + 1] = res.T

    def online_matrix(self, tau: float, dt: float,
                      goal_filter: FirstOrderGoal | SecondOrderGoal | None) -> np.ndarray:
        """One exact step of the state ``[y, v, goal states]`` (internal, for the runner).

        Returns ``M`` of shape (k, k + 4) with ``x_next = M @ [x; g0; f_now; f_next; C]``:
        ``g0`` and the coupling ``C`` are held over the step, ``f`` is linear in it.
        """
        return _online(self.alpha_z, self.beta_z, float(tau), float(dt), goal_filter)

    def __repr__(self) -> str:
        return f"TransformationSystem(alpha_z={self.alpha_z:g}, beta_z={self.beta_z:g})"


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b))


@functools.lru_cache(maxsize=64)
def _foh(alpha: float, beta: float, tau: float, dt: float
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact step with first-order hold: ``x+ = phi x + b0 u_k + b1 u_{k+1}``."""
    k = alpha * beta / tau**2
    z = np.zeros((4, 4))
    z[0, 1] = 1.0
    z[1, 0], z[1, 1], z[1, 2] = -k, -alpha / tau, k
    z[2, 3] = 1.0
    e = scipy.linalg.expm(z * dt)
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
    e = scipy.linalg.expm(z * dt)[:nx]
    m = np.empty((nx, nx + 4))
    m[:, :nx] = e[:, :nx]
    m[:, nx] = e[:, nx]                               # g0
    m[:, nx + 1] = e[:, nx + 2] - e[:, nx + 3] / dt   # f now
    m[:, nx + 2] = e[:, nx + 3] / dt                  # f next
    m[:, nx + 3] = e[:, nx + 1]                       # coupling
    m.setflags(write=False)
    return m
