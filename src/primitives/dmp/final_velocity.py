r"""A discrete DMP that reaches its goal with a given final velocity (hitting, throwing).

Muelling, Kober, Kroemer and Peters (2013; after Kober et al. 2010) let the goal move: it
passes ``g`` at the end of the movement with the desired final velocity ``v_f``,

.. math::

    g_m(t) = g + v_f\,(t - t_0 - \tau), \qquad
    \tau \dot z = \alpha_z (\beta_z (g_m - y) + \tau \dot g_m - z) + f(s).

With ``dy/dt = z / tau`` this is the library's transformation system attracted to the
effective goal ``g_m(t) + alpha_z tau v_f / (alpha_z beta_z)``, so the rollout is the exact
rollout of :meth:`DMP.rollout` with that goal trajectory: once the forcing term has decayed
the error ``y - g_m`` decays as a critically damped spring, and a DMP fitted to a movement
that ends at ``g`` with velocity ``v_f`` reproduces that end. New goals and final velocities
generalise the hit. The forcing term is scaled, as every goal trajectory's, by
``g_eff(t_0) - y_0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_times, as_vector, readonly
from ..errors import InvalidParameterError
from ..trajectory import Trajectory
from .dmp import DMP
from .fit_report import degenerate_mask
from .regression import lstsq_operator, samples
from .rollout import DMPRollout

__all__ = ["FinalVelocityDMP", "MovingGoal"]


@dataclass(frozen=True, eq=False, init=False)
class MovingGoal(Trajectory):
    """``g + v (t - t_end) + offset``: a goal moving at constant velocity (a Trajectory)."""

    goal: np.ndarray
    goal_velocity: np.ndarray
    t_end: float
    offset: np.ndarray

    def __init__(self, goal: npt.ArrayLike, goal_velocity: npt.ArrayLike, t_end: float,
                 offset: npt.ArrayLike) -> None:
        for k, v in (("goal", goal), ("goal_velocity", goal_velocity), ("offset", offset)):
            object.__setattr__(self, k, readonly(np.array(v, dtype=float)))
        object.__setattr__(self, "t_end", float(t_end))

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return int(self.goal.shape[0])

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        if order == 0:
            return self.goal + self.offset + np.outer(t - self.t_end, self.goal_velocity)
        if order == 1:
            return np.broadcast_to(self.goal_velocity, (t.shape[0], self.n_dims)).copy()
        return np.zeros((t.shape[0], self.n_dims))


@dataclass(frozen=True, eq=False)
class FinalVelocityDMP:
    """A fitted discrete DMP and the final velocity of its demonstration.

    Build with :meth:`fit`; generate with :meth:`rollout`.

    Attributes
    ----------
    dmp : DMP
        The underlying DMP (its weights fitted against the moving goal).
    final_velocity : ndarray, shape (n,), [units/s]
        The demonstration's final velocity (the default of :meth:`rollout`).
    """

    dmp: DMP
    final_velocity: np.ndarray

    @classmethod
    def fit(cls, model: DMP, t: npt.ArrayLike, y: npt.ArrayLike,
            dy: npt.ArrayLike | None = None, ddy: npt.ArrayLike | None = None, *,
            final_velocity: npt.ArrayLike | None = None) -> FinalVelocityDMP:
        """Fit ``model`` (a discrete DMP) to a demonstration that ends moving.

        Parameters
        ----------
        model : DMP
            Discrete; its basis and gains are used.
        t : array_like, shape (P,), [s]
        y, dy, ddy : array_like, shape (P, n)
            Positions and, optionally, velocities and accelerations (numerically
            differentiated, second order, when omitted: give them for noisy data).
        final_velocity : array_like, shape (n,), optional, [units/s]
            ``v_f``; the demonstration's last velocity by default.
        """
        if model.kind != "discrete":
            raise InvalidParameterError("FinalVelocityDMP needs a discrete DMP")
        ts = as_times(t, "t", min_len=3)
        n = model.n_dims
        ya = samples(y, "y", (ts.shape[0], n), n)
        dya = np.gradient(ya, ts, axis=0, edge_order=2) if dy is None \
            else samples(dy, "dy", ya.shape, n)
        ddya = np.gradient(dya, ts, axis=0, edge_order=2) if ddy is None \
            else samples(ddy, "ddy", ya.shape, n)
        vf = dya[-1] if final_velocity is None else as_vector(final_velocity,
                                                              "final_velocity", n)
        ts0 = ts - ts[0]
        tau = float(ts0[-1])
        tr = model.transformation
        y0, g = ya[0], ya[-1]
        goal = cls._goal(tr.alpha_z, tr.stiffness, g, vf, tau, 0.0)
        geff = goal.position(ts0)
        f = tr.forcing_target(ya, dya, ddya, geff, tau)
        scaled = degenerate_mask(ya[None], y0[None], geff[0][None])[0]
        scale = np.where(scaled, geff[0] - y0, 1.0)
        s = np.exp(-model.alpha_s / tau * ts0)
        w = lstsq_operator(model.forcing_term.design_matrix(s)) @ (f / scale)
        fitted = model._copy_with(weights=np.ascontiguousarray(w.T), tau=tau,
                                  demo_start=np.array(y0), demo_goal=np.array(g),
                                  amplitude=np.array(model.amplitude), scaled=scaled)
        return cls(fitted, readonly(np.array(vf)))

    @staticmethod
    def _goal(alpha_z: float, stiffness: float, g: np.ndarray, vf: np.ndarray, tau: float,
              t0: float) -> MovingGoal:
        return MovingGoal(g, vf, t0 + tau, alpha_z * tau * vf / stiffness)

    def goal(self, *, goal: npt.ArrayLike | None = None,
             final_velocity: npt.ArrayLike | None = None, tau: float | None = None,
             t0: float = 0.0) -> MovingGoal:
        """The effective goal trajectory the rollout is attracted to."""
        n = self.dmp.n_dims
        g = self.dmp.demo_goal if goal is None else as_vector(goal, "goal", n)
        vf = self.final_velocity if final_velocity is None else as_vector(
            final_velocity, "final_velocity", n)
        tau_ = self.dmp.tau if tau is None else float(tau)
        tr = self.dmp.transformation
        return self._goal(tr.alpha_z, tr.stiffness, g, vf, tau_, float(t0))

    def rollout(self, times: npt.ArrayLike, *, start: npt.ArrayLike | None = None,
                goal: npt.ArrayLike | None = None, final_velocity: npt.ArrayLike | None = None,
                tau: float | None = None, t0: float = 0.0) -> DMPRollout:
        """Generate the hit: at ``goal`` with ``final_velocity`` at ``t0 + tau``.

        Defaults are the demonstration's; the forcing term is kept on after ``t0 + tau``
        (where it has decayed with the phase).
        """
        g = self.goal(goal=goal, final_velocity=final_velocity, tau=tau, t0=t0)
        return self.dmp.rollout(times, start=start, goal=g, tau=tau, t0=t0,
                                forcing_window=False)
