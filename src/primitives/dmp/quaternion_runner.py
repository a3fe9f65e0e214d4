"""The online run of a quaternion DMP: step by step, with a coupling term per step.

``start_quaternion`` begins a :class:`QuaternionRunner`, the orientation counterpart of
:class:`~primitives.dmp.DMPRunner`: each :meth:`~QuaternionRunner.step` integrates the
quaternion DMP over ``dt`` with the same classical Runge-Kutta substeps (at most
``tau / 400``, split at ``t0`` and at the end of the forcing window) as
:meth:`QuaternionDMP.rollout`, so stepping on the rollout's grid reproduces the rollout to
round-off. A coupling term (3,), added to ``tau d eta / dt`` as the forcing term is, may be
given for each step (e.g. computed from the measured orientation) and is held over it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive
from ..errors import InvalidParameterError
from ..rotations import _align, _orientation
from .quaternion_integration import MAX_STEP, integrate, substeps

if TYPE_CHECKING:
    from .quaternion import QuaternionDMP

__all__ = ["QuaternionRunner", "start_quaternion"]


def start_quaternion(dmp: QuaternionDMP, *, start: npt.ArrayLike | None = None,
                     goal: npt.ArrayLike | None = None, tau: float | None = None,
                     t0: float = 0.0, time: float = 0.0,
                     velocity: npt.ArrayLike | None = None,
                     forcing_window: bool = True) -> QuaternionRunner:
    """Begin an online run of ``dmp``; arguments as :meth:`QuaternionDMP.rollout`.

    ``time`` [s] is the runner's clock at the start (it rests at ``start`` before ``t0``),
    ``velocity`` the world-axis angular velocity [rad/s] at ``t0``.
    """
    q0 = dmp.demo_start if start is None else _orientation(start, "start")
    if goal is None and start is None:
        g = dmp.demo_goal
    else:
        g_in = dmp.demo_goal if goal is None else _orientation(goal, "goal")
        demo_side = float(dmp.demo_goal @ dmp.demo_start) >= 0.0
        g = _align(g_in, q0, demo_side)
    tau_ = dmp.tau if tau is None else positive(tau, "tau")
    if not (math.isfinite(t0) and math.isfinite(time)):
        raise InvalidParameterError("t0 and time must be finite")
    v0 = np.zeros(3) if velocity is None else as_vector(velocity, "velocity", 3)
    return QuaternionRunner(dmp, q0, g, tau_, float(t0), float(time), v0, bool(forcing_window))


class QuaternionRunner:
    """A running quaternion DMP (mutable; one per run). Build with ``start_quaternion``.

    Attributes
    ----------
    time : float, [s]
    quaternion : ndarray, shape (4,)
        Current orientation ``(w, x, y, z)``.
    angular_velocity : ndarray, shape (3,), [rad/s]
        World axes.
    """

    def __init__(self, dmp: QuaternionDMP, q0: np.ndarray, goal: np.ndarray, tau: float,
                 t0: float, time: float, v0: np.ndarray, forcing_window: bool) -> None:
        self.dmp, self.goal, self.tau, self.t0, self.time = dmp, goal, tau, t0, time
        self._eta = v0 * tau
        self.quaternion = np.array(q0, dtype=float)
        self._t_end = t0 + tau if forcing_window else math.inf
        wz = np.empty((dmp.n_basis, 4))
        wz[:, :3] = (dmp._scale_matrix(q0, goal) @ dmp.weights).T
        wz[:, 3] = 1.0
        self._wz = wz

    @property
    def angular_velocity(self) -> np.ndarray:
        """World-axis angular velocity [rad/s], shape (3,)."""
        return self._eta / self.tau if self.time >= self.t0 else np.zeros(3)

    def step(self, dt: float, coupling: npt.ArrayLike | None = None) -> np.ndarray:
        """Advance by ``dt`` [s]; ``coupling`` (3,) is added to the forcing term over the step.

        Returns the new quaternion (a copy).
        """
        dt = positive(dt, "dt")
        t, t1 = self.time, self.time + dt
        if t1 <= self.t0:
            self.time = t1
            return self.quaternion.copy()
        c = np.zeros(3) if coupling is None else as_vector(coupling, "coupling", 3)
        a0 = max(t, self.t0)
        brk = [b for b in (self.t0, self._t_end) if a0 < b < t1]
        a, hs, _ = substeps(np.array([a0, t1]), brk, MAX_STEP * self.tau)
        mid = a + 0.5 * hs
        on = (mid >= self.t0) & (mid <= self._t_end)
        stage = np.stack([a, mid, a + hs], axis=1).ravel()
        fs = np.zeros((stage.shape[0], 3))
        rep = np.repeat(on, 3)
        if np.any(rep):
            s = self.dmp.canonical.phase(stage[rep], self.tau, self.t0)
            fs[rep] = self.dmp.forcing_term.evaluate_fast(s, self._wz)
        fs += c
        gs = np.broadcast_to(self.goal, (stage.shape[0], 4)).reshape(-1, 3, 4)
        states = integrate(self.quaternion, self._eta, hs, fs.reshape(-1, 3, 3), gs,
                           self.dmp.alpha_z, self.dmp.transformation.stiffness, self.tau)
        self.quaternion = states[-1, :4].copy()
        self._eta = states[-1, 4:].copy()
        self.time = t1
        return self.quaternion.copy()

    def __repr__(self) -> str:
        return f"QuaternionRunner(time={self.time:.4g} s, quaternion={self.quaternion.round(4)})"

    def _state(self) -> dict[str, Any]:
        return {"time": self.time, "quaternion": self.quaternion.copy(), "eta": self._eta}
