"""The DMP facade: discrete and rhythmic DMPs that learn, roll out, step online and persist."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
import numpy.typing as npt
import scipy.linalg
import scipy.linalg.lapack
import scipy.sparse

from .._io import atomic_savez, load_npz
from .._validation import as_matrix, as_times, as_vector, positive, readonly
from ..errors import FileFormatError, InvalidParameterError, ShapeError
from ..trajectory import SampledTrajectory, Trajectory
from ._base import DMPBase
from .canonical_system import CanonicalSystem
from .forcing_term import EXPONENT_FLOOR, ForcingTerm
from .goal import FirstOrderGoal, GoalSchedule, SecondOrderGoal, as_schedule
from .transformation_system import TransformationSystem

__all__ = ["DMP", "DMPRollout", "DMPRunner", "FORMAT_VERSION"]

FORMAT_NAME = "primitives.dmp"
FORMAT_VERSION = 1
Method = Literal["lstsq", "lwr"]
Coupling = Callable[[float, np.ndarray, np.ndarray], npt.ArrayLike]
GoalFilter = FirstOrderGoal | SecondOrderGoal

#: Largest integration step of :meth:`DMP.rollout`: a fraction of ``tau`` (discrete: the
#: duration) or of the period ``2 pi tau`` (rhythmic). A coarser output grid, or the stretch
#: from ``t0`` to a grid that starts later, is integrated on a finer one.
MAX_STEP = 1.0 / 400.0
MAX_STEP_RHYTHMIC = 1.0 / 1000.0
#: A discrete dimension counts as degenerate (``g == y0``) below this relative size of g - y0.
DEGENERATE_TOL = 1e-10


@dataclass(frozen=True, eq=False, init=False)
class DMPRollout(SampledTrajectory):
    """A DMP rollout: a sampled trajectory, plus the phase, goal and forcing term on its grid.

    It is a :class:`~primitives.trajectory.SampledTrajectory`, so it can be tracked by a
    controller or used as the virtual trajectory of an impedance.

    Parameters
    ----------
    times, positions, velocities, accelerations
        As for :class:`~primitives.trajectory.SampledTrajectory`, shapes (m,) and (m, n).
    phases : ndarray, shape (m,)
        Canonical-system phase ``s`` at ``times``.
    goals : ndarray, shape (m, n)
        Goal ``g(t)`` that the transformation system was attracted to.
    forcing : ndarray, shape (m, n)
        Forcing term ``f`` (plus coupling term) at ``times``.
    """

    phases: np.ndarray | None = None
    goals: np.ndarray | None = None
    forcing: np.ndarray | None = None

    def __init__(self, times: npt.ArrayLike, positions: npt.ArrayLike,
                 velocities: npt.ArrayLike | None = None,
                 accelerations: npt.ArrayLike | None = None, phases: npt.ArrayLike | None = None,
                 goals: npt.ArrayLike | None = None, forcing: npt.ArrayLike | None = None) -> None:
        super().__init__(times, positions, velocities, accelerations)
        for name, a in (("phases", phases), ("goals", goals), ("forcing", forcing)):
            object.__setattr__(self, name,
                               None if a is None else readonly(np.array(a, dtype=float)))

    @classmethod
    def _own(cls, times: np.ndarray, positions: np.ndarray, velocities: np.ndarray,
             accelerations: np.ndarray, phases: np.ndarray, goals: np.ndarray,
             forcing: np.ndarray) -> DMPRollout:
        """Wrap arrays this module just computed (no copies, no re-validation)."""
        obj = object.__new__(cls)
        for name, a in (("times", times), ("positions", positions), ("velocities", velocities),
                        ("accelerations", accelerations), ("phases", phases), ("goals", goals),
                        ("forcing", forcing)):
            if a.base is not None or not a.flags.owndata:
                a = np.array(a)
            object.__setattr__(obj, name, readonly(a))
        return obj

    def __repr__(self) -> str:
        return (f"DMPRollout({self.times.shape[0]} samples, {self.n_dims} dims, "
                f"t in [{self.times[0]:g}, {self.times[-1]:g}] s)")


@dataclass(frozen=True, eq=False, init=False)
class DMP(DMPBase):
    r"""A Dynamic Movement Primitive: one canonical system driving ``n`` transformation systems.

    .. math::

        \tau \dot s = -\alpha_s s \ \text{or}\ 1, \qquad
        \tau \dot y = z, \qquad
        \tau \dot z = \alpha_z (\beta_z (g - y) - z) + f(s) + C

    Build with :meth:`discrete` or :meth:`rhythmic`, learn with :meth:`fit` (which returns a new
    DMP), generate with :meth:`rollout` or online with :meth:`start`. Instances are immutable.

    **Degenerate dimensions.** The discrete forcing term scales with ``g - y0``; a dimension
    whose demonstration ends where it started (``|g - y0| <= 1e-10 max(1, |y|)``) would have
    to divide by zero. For such a dimension (``scaled[j] == False``) the weights are fitted on
    the unscaled target (scale 1) and rollouts apply them unscaled, whatever the new start and
    goal: the demonstrated shape is kept in absolute units, the attractor still moves to the
    new goal. Every other dimension scales with its own ``g - y0`` as in the paper.

    Parameters
    ----------
    canonical : CanonicalSystem
        The phase (its kind makes the DMP discrete or rhythmic).
    forcing_term : ForcingTerm
        Basis functions (Gaussian for discrete, von Mises for rhythmic).
    transformation : TransformationSystem
        Gains ``alpha_z, beta_z``.
    weights : array_like, shape (n, N)
        Weights of the forcing term, one row per dimension.
    tau : float, [s]
        Time constant: duration of the movement (discrete), period / (2 pi) (rhythmic).
    start_position, goal_position : array_like, shape (n,)
        Start and goal (rhythmic: centre of the oscillation) of the demonstration; the
        defaults of :meth:`rollout` and :meth:`start`.
    amplitude : array_like, shape (n,)
        Rhythmic amplitude ``r`` of the forcing term (ones by default; unused if discrete).
    scaled : array_like of bool, shape (n,)
        Discrete only: which dimensions scale their forcing term with ``g - y0``.

    Notes
    -----
    **The cache.** Immutable as it is, a DMP holds one mutable field, ``_cache``: a small
    dict (at most 8 entries, cleared when full) of the regression operators that
    :meth:`fit` and :meth:`fit_batch` build, keyed by method, ``tau`` and the demonstration's
    time grid. Each entry is a pure function of the basis, the gains and that grid, so the
    cache never changes a result beyond rounding: it only makes refitting demonstrations
    sampled alike one matrix product (from the second fit on a grid without given
    derivatives, the numerical differentiation is folded into the operator; the weights
    agree with a cold fit to about 1e-12 relative). Every DMP (a fitted one included)
    starts with an empty cache of its own (it is not a constructor argument); it is not
    saved and not part of ``repr``.
    """

    canonical: CanonicalSystem
    forcing_term: ForcingTerm
    transformation: TransformationSystem
    weights: np.ndarray
    tau: float
    start_position: np.ndarray
    goal_position: np.ndarray
    amplitude: np.ndarray
    scaled: np.ndarray
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False, init=False)
    _FIELDS: ClassVar[tuple[str, ...]] = (
        "canonical", "forcing_term", "transformation", "weights", "tau", "start_position",
        "goal_position", "amplitude", "scaled")

    def __init__(self, canonical: CanonicalSystem, forcing_term: ForcingTerm,
                 transformation: TransformationSystem, weights: npt.ArrayLike,
                 tau: float = 1.0, start_position: npt.ArrayLike | None = None,
                 goal_position: npt.ArrayLike | None = None,
                 amplitude: npt.ArrayLike | None = None,
                 scaled: npt.ArrayLike | None = None) -> None:
        # Stored: read-only arrays, the optional ones filled in (zeros, ones, all True).
        object.__setattr__(self, "canonical", canonical)
        object.__setattr__(self, "forcing_term", forcing_term)
        object.__setattr__(self, "transformation", transformation)
        object.__setattr__(self, "_cache", {})
        if self.canonical.kind != self.forcing_term.kind:
            raise InvalidParameterError(
                f"forcing_term is {self.forcing_term.kind} but canonical is {self.canonical.kind}"
            )
        w = np.asarray(weights, dtype=float)
        w = as_matrix(w, "weights", (None, self.forcing_term.n_basis))
        n = w.shape[0]
        if n < 1:
            raise ShapeError("weights must have at least one row (one per dimension)")
        z = np.zeros(n)
        vals = {
            "weights": w,
            "start_position": z if start_position is None
            else as_vector(start_position, "start_position", n),
            "goal_position": z if goal_position is None
            else as_vector(goal_position, "goal_position", n),
            "amplitude": np.ones(n) if amplitude is None
            else as_vector(amplitude, "amplitude", n, broadcast=True),
        }
        sc = np.ones(n, dtype=bool) if scaled is None else np.asarray(scaled, dtype=bool)
        if sc.shape != (n,):
            raise ShapeError(f"scaled must have shape ({n},); got {sc.shape}")
        vals["scaled"] = sc
        for k, v in vals.items():
            object.__setattr__(self, k, readonly(np.array(v)))
        object.__setattr__(self, "tau", positive(tau, "tau"))

    # --- constructors ---------------------------------------------------------------------
    @classmethod
    def discrete(cls, n_dims: int, n_basis: int = 50, alpha_z: float = 10.0,
                 beta_z: float | None = None, alpha_s: float = 1.0, *,
                 centers: npt.ArrayLike | None = None, widths: npt.ArrayLike | None = None,
                 tau: float = 1.0) -> DMP:
        """A discrete (point-to-point) DMP with zero weights.

        Parameters
        ----------
        n_dims : int
            Number of dimensions ``n``.
        n_basis : int
            Number of Gaussian basis functions ``N``.
        alpha_z, beta_z : float
            Gains; ``beta_z = alpha_z / 4`` (critically damped) when omitted.
        alpha_s : float
            Decay rate of the phase.
        centers, widths : array_like, shape (N,), optional
            Override the paper's ``c_i = exp(-alpha_s (i-1)/(N-1))``, ``h_i = 1/(c_{i+1}-c_i)^2``.
        tau : float, [s]
            Time constant (replaced by the demonstration's duration in :meth:`fit`).
        """
        n = _count(n_dims, "n_dims")
        cs = CanonicalSystem.discrete(alpha_s)
        ft = ForcingTerm.gaussian(n_basis, cs.alpha_s, centers, widths)
        return cls(cs, ft, TransformationSystem(alpha_z, beta_z), np.zeros((n, ft.n_basis)), tau)

    @classmethod
    def rhythmic(cls, n_dims: int, n_basis: int = 50, alpha_z: float = 10.0,
                 beta_z: float | None = None, *, centers: npt.ArrayLike | None = None,
                 widths: npt.ArrayLike | float | None = None, tau: float = 1.0,
                 amplitude: npt.ArrayLike = 1.0) -> DMP:
        """A rhythmic (periodic) DMP with zero weights.

        Parameters
        ----------
        n_dims, n_basis, alpha_z, beta_z
            As for :meth:`discrete` (von Mises basis functions).
        centers, widths : array_like, optional
            Override the paper's ``c_i = 2 pi (i-1)/N`` and ``h_i = N`` (the figures: 125).
        tau : float, [s]
            Period / (2 pi) (replaced in :meth:`fit`).
        amplitude : float or array_like, shape (n,)
            The amplitude ``r`` of the forcing term.
        """
        n = _count(n_dims, "n_dims")
        ft = ForcingTerm.von_mises(n_basis, centers, widths)
        return cls(CanonicalSystem.rhythmic(), ft, TransformationSystem(alpha_z, beta_z),
                   np.zeros((n, ft.n_basis)), tau, amplitude=np.broadcast_to(
                       np.asarray(amplitude, dtype=float), (n,)))

    # --- properties -----------------------------------------------------------------------
    @property
    def kind(self) -> str:
        """``"discrete"`` or ``"rhythmic"``."""
        return self.canonical.kind

    @property
    def n_dims(self) -> int:
        """Number of dimensions ``n``."""
        return int(self.weights.shape[0])

    # --- learning -------------------------------------------------------------------------
    def fit(self, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None = None,
            ddy: npt.ArrayLike | None = None, *, method: Method = "lstsq",
            period: float | None = None) -> DMP:
        """Imitation learning from one demonstration; returns a new, fitted DMP.

        Discrete: ``tau = t[-1] - t[0]``, ``y0 = y[0]``, ``g = y[-1]``. Rhythmic: ``tau`` is the
        period / (2 pi), ``g`` the midpoint of each dimension's range.

        Parameters
        ----------
        t : array_like, shape (P,), [s]
            Strictly increasing sample times (``P >= 3``).
        y : array_like, shape (P, n) (or (P,) when n = 1)
            Demonstrated positions.
        dy, ddy : array_like, shape (P, n), optional
            Velocities and accelerations; numerically differentiated (second order) if omitted.
        method : {"lstsq", "lwr"}
            Linear least squares over all basis functions (needs ``P >= N``), or the paper's
            locally weighted regression ``w_i = a^T Phi_i f / a^T Phi_i a``.
        period : float, optional, [s]
            Rhythmic only: the period. If omitted it is estimated from the autocorrelation of
            the demonstration; a demonstration shorter than two periods is taken to span
            exactly one period (``t[-1] - t[0]`` when it closes on itself, else one more
            sample interval).

        Raises
        ------
        InvalidParameterError, ShapeError
            NaN or infinite samples, too few samples, time stamps not increasing, shapes that
            do not match, an unknown method, a non-positive period.

        References
        ----------
        Paper, Section "Imitation Learning" (f_target and Eq. 6).
        """
        fitted = self._fit(t, y, dy, ddy, method, period, batch=False)
        return fitted[0]

    def fit_batch(self, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None = None,
                  ddy: npt.ArrayLike | None = None, *, method: Method = "lstsq",
                  period: float | None = None) -> tuple[DMP, ...]:
        """Fit ``B`` demonstrations sampled at the same times in one call.

        The regression matrix is the same for every demonstration, so all ``B n`` right-hand
        sides are solved together.

        Parameters
        ----------
        t : array_like, shape (P,), [s]
            Common sample times.
        y : array_like, shape (B, P, n)
            Demonstrations; ``dy``, ``ddy`` likewise (optional).
        method, period
            As for :meth:`fit` (a rhythmic period, if given, is shared).

        Returns
        -------
        tuple of DMP, length B
        """
        return self._fit(t, y, dy, ddy, method, period, batch=True)

    def _fit(self, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None,
             ddy: npt.ArrayLike | None, method: str, period: float | None, batch: bool
             ) -> tuple[DMP, ...]:
        if method not in ("lstsq", "lwr"):
            raise InvalidParameterError(f"method must be one of ['lstsq', 'lwr']; got {method!r}")
        ts = as_times(t, "t", min_len=3)
        p, n = ts.shape[0], self.n_dims
        if method == "lstsq" and p < self.n_basis:
            raise InvalidParameterError(
                f"y needs at least n_basis = {self.n_basis} samples for method='lstsq'; got {p} "
                "(use fewer basis functions or method='lwr')"
            )
        shape = (None, p, n) if batch else (p, n)
        ya = _samples(y, "y", shape, n)
        derived = dy is None and ddy is None  # the whole fit is then linear in y: one product
        dya = ddya = ya
        if not derived:
            dya = np.gradient(ya, ts, axis=-2, edge_order=2) if dy is None \
                else _samples(dy, "dy", ya.shape, n)
            ddya = np.gradient(dya, ts, axis=-2, edge_order=2) if ddy is None \
                else _samples(ddy, "ddy", ya.shape, n)
        if not batch:
            ya, dya, ddya = ya[None], dya[None], ddya[None]
        b = ya.shape[0]
        ts0 = ts - ts[0]
        tr = self.transformation
        if self.kind == "discrete":
            tau = float(ts0[-1])
            y0, g = ya[:, 0, :], ya[:, -1, :]
            s = np.exp(-self.alpha_s / tau * ts0)
            tol = DEGENERATE_TOL * np.maximum(1.0, np.abs(ya).max(axis=1))
            scaled = np.abs(g - y0) > tol
            scale = np.where(scaled, g - y0, 1.0)
            amplitude = np.broadcast_to(self.amplitude, (b, n))
        else:
            per = _estimate_period(ts, ya) if period is None else positive(period, "period")
            tau = per / (2.0 * math.pi)
            y0 = ya[:, 0, :]
            g = 0.5 * (ya.max(axis=1) + ya.min(axis=1))
            s = np.mod(ts0 / tau, 2.0 * math.pi)
            scaled = np.ones((b, n), dtype=bool)
            amplitude = np.broadcast_to(self.amplitude, (b, n))
            scale = amplitude
        # the regression operator depends only on the time grid: keep the last few, so that
        # fitting many demonstrations sampled alike solves one matrix product each
        key = (method, tau, ts0.tobytes())
        op = self._cache.get(key)
        seen = op is not None
        if op is None:
            if method == "lstsq":
                op = _lstsq_operator(self.forcing_term.design_matrix(s))
            else:
                psi = self.forcing_term.basis(s)  # (P, N)
                a = s if self.kind == "discrete" else np.ones(p)
                den = (psi * (a * a)[:, None]).sum(axis=0)
                op = np.divide((psi * a[:, None]).T, den[:, None],
                               out=np.zeros((self.n_basis, p)), where=den[:, None] > 0)
            if len(self._cache) >= 8:
                self._cache.clear()
            self._cache[key] = op
        if derived and not seen:  # first fit on this grid: differentiate, build no operator
            dya = np.gradient(ya, ts, axis=-2, edge_order=2)
            ddya = np.gradient(dya, ts, axis=-2, edge_order=2)
            derived = False
        if derived:
            # W = op (tau^2 D^2 + alpha tau D + alpha beta I) y - alpha beta (op 1) g, with D the
            # (second-order, as numpy.gradient) differentiation matrix of the grid
            dkey = ("derived", key)
            lin = self._cache.get(dkey)
            if lin is None:
                d1 = _gradient_matrix(ts)
                full = (tau * tau) * (d1 @ d1) + (tr.alpha_z * tau) * d1 \
                    + tr.stiffness * scipy.sparse.identity(p, format="csr")
                # full is banded: a sparse product costs O(N P), not O(N P^2)
                folded = np.asarray((full.T @ op.T).T)
                lin = (folded, tr.stiffness * op.sum(axis=1))
                self._cache[dkey] = lin
            yflat = np.moveaxis(ya, 1, 0).reshape(p, b * n)
            w = lin[0] @ yflat - np.outer(lin[1], g.reshape(-1))
            w = w / scale.reshape(-1)
        else:
            f = tr.forcing_target(ya, dya, ddya, g[:, None, :], tau)  # (B, P, n)
            rhs = np.moveaxis(f / scale[:, None, :], 1, 0).reshape(p, b * n)
            w = op @ rhs
        weights = np.ascontiguousarray(w.T.reshape(b, n, self.n_basis))
        tau_v = float(tau)
        return tuple(
            self._copy_with(weights=weights[i], tau=tau_v, start_position=np.array(y0[i]),
                      goal_position=np.array(g[i]), amplitude=np.array(amplitude[i]),
                      scaled=np.array(scaled[i]))
            for i in range(b)
        )

    # --- generation -----------------------------------------------------------------------
    def _scale(self, start: np.ndarray, goal_ref: np.ndarray, amplitude: np.ndarray
               ) -> np.ndarray:
        if self.kind == "discrete":
            return np.where(self.scaled, goal_ref - start, 1.0)
        return amplitude

    def forcing(self, t: npt.ArrayLike, *, start: npt.ArrayLike | None = None,
                goal: npt.ArrayLike | None = None, tau: float | None = None, t0: float = 0.0,
                amplitude: npt.ArrayLike | None = None, forcing_window: bool = True
                ) -> np.ndarray:
        """The forcing term ``f(s(t))`` at the times ``t``, shape (m, n).

        Zero before ``t0`` and, for a discrete DMP with ``forcing_window``, after
        ``t0 + tau``.
        """
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        st, gl, tau_, amp = self._resolve(start, goal, tau, amplitude)
        return self._forcing_on(ta, st, as_vector(gl, "goal", self.n_dims), tau_, float(t0),
                                amp, forcing_window)

    def _forcing_on(self, ta: np.ndarray, start: np.ndarray, goal_ref: np.ndarray, tau: float,
                    t0: float, amplitude: np.ndarray, window: bool) -> np.ndarray:
        n = self.n_dims
        out = np.zeros((ta.shape[0], n))
        active = ta >= t0
        if self.kind == "discrete" and window:
            active &= ta <= t0 + tau
        if not np.any(active):
            return out
        i0 = int(np.argmax(active))
        i1 = ta.shape[0] - int(np.argmax(active[::-1]))
        sl = slice(i0, i1)  # active samples are contiguous for increasing times
        s = self.canonical.phase(ta[sl], tau, t0)
        scale = self._scale(start, goal_ref, amplitude)
        wz = np.empty((self.n_basis, n + 1))
        wz[:, :n] = (self.weights * scale[:, None]).T
        wz[:, n] = 1.0
        out[sl] = self.forcing_term.evaluate_fast(s, wz)
        out[sl][~active[sl]] = 0.0
        return out

    def _resolve(self, start: Any, goal: Any, tau: Any, amplitude: Any
                 ) -> tuple[np.ndarray, Any, float, np.ndarray]:
        n = self.n_dims
        st = self.start_position if start is None else as_vector(start, "start", n, broadcast=True)
        gl = self.goal_position if goal is None else goal
        tau_ = self.tau if tau is None else positive(tau, "tau")
        amp = self.amplitude if amplitude is None else as_vector(
            amplitude, "amplitude", n, broadcast=True)
        return st, gl, tau_, amp

    def rollout(self, times: npt.ArrayLike, *, start: npt.ArrayLike | None = None,
                goal: npt.ArrayLike | GoalSchedule | Trajectory | None = None,
                tau: float | None = None, t0: float = 0.0,
                start_velocity: npt.ArrayLike | None = None,
                goal_filter: GoalFilter | None = None, amplitude: npt.ArrayLike | None = None,
                coupling: Coupling | None = None, forcing_window: bool = True) -> DMPRollout:
        """Generate the movement on a time grid (temporal and spatial scaling, moving goals).

        The system rests at ``start`` until ``t0``, then runs from ``(start, start_velocity)``.
        As in the paper's figures (:doc:`/paper_setups`), a discrete DMP's forcing term is off
        outside ``[t0, t0 + tau]`` by default (``forcing_window=False`` keeps it on after
        ``t0 + tau``, where it decays with the phase as in the classic formulation).

        Parameters
        ----------
        times : array_like, shape (m,), [s]
            Strictly increasing output times (m >= 2), any spacing (see Notes); a uniform
            grid is fastest.
        start : array_like, shape (n,), optional
            Start ``y0``; the demonstration's by default.
        goal : array_like (n,), GoalSchedule or Trajectory, optional
            Constant goal, a schedule of goal jumps ``g0(t)`` or any goal trajectory ``g(t)``;
            the demonstration's goal by default. With ``goal_filter`` it is the filter input.
            The spatial scale of the forcing term, ``g - y0``, is taken once, from the goal
            ``g(t0)`` the system is attracted to at ``t0`` (with ``goal_filter``, the filter's
            output at ``t0``, which runs from the start of the schedule even while the system
            rests): later changes move the attractor and keep the learned shape (as in the
            paper's sequencing example). :meth:`start` uses the same definition.
        tau : float, optional, [s]
            Time constant; larger is slower (temporal scaling). The fitted one by default.
        t0 : float, [s]
            Start time of the movement.
        start_velocity : array_like, shape (n,), optional, [units/s]
            Velocity at ``t0`` (zero by default).
        goal_filter : FirstOrderGoal or SecondOrderGoal, optional
            Smooths a goal schedule (paper Eq. 15, or the second-order system of example 6).
        amplitude : float or array_like, shape (n,), optional
            Rhythmic amplitude ``r`` (spatial scaling of a rhythmic DMP).
        coupling : callable, optional
            ``coupling(t, y, dy) -> (n,)`` added to ``tau dz/dt`` (e.g.
            :class:`ObstacleCoupling`); evaluated on the state, so the rollout then steps
            online (held over each step) instead of filtering in one pass.
        forcing_window : bool
            Discrete only: switch the forcing term off after ``t0 + tau``.

        Returns
        -------
        DMPRollout
            Positions, velocities and accelerations at ``times``; a ``SampledTrajectory``.

        Notes
        -----
        Given the forcing term the transformation system is linear: it is integrated with its
        exact discretisation, the input (goal and forcing term) linear between integration
        nodes, and the recurrence runs over all dimensions at once in ``scipy.signal.lfilter``.
        The nodes are ``t0`` and the output times from ``t0`` on, refined so that no step
        exceeds ``MAX_STEP * tau`` (discrete, ``tau / 400``) or ``MAX_STEP_RHYTHMIC`` of the
        period (rhythmic, ``2 pi tau / 1000``); outputs are sampled at the requested times.
        So any strictly increasing grid is as accurate as a fine one (a grid may start after
        ``t0`` or be coarse); a uniform grid no coarser than that, starting at or before
        ``t0``, is integrated on itself (the fastest case).
        """
        ts = as_times(times, "times", min_len=2)
        n = self.n_dims
        st, gl, tau_, amp = self._resolve(start, goal, tau, amplitude)
        t0 = float(t0)
        if not np.isfinite(t0):
            raise InvalidParameterError(f"t0 must be finite; got {t0!r}")
        v0 = np.zeros(n) if start_velocity is None else as_vector(
            start_velocity, "start_velocity", n)
        if coupling is not None:
            return self._rollout_online(ts, st, gl, tau_, t0, v0, goal_filter, amp, coupling,
                                        forcing_window)
        goal_traj = self._goal_trajectory(gl, goal_filter, tau_)
        g_ref = goal_traj.position(t0)
        k0 = int(np.searchsorted(ts, t0, side="left"))
        m = ts.shape[0]
        pos = np.empty((m, n))
        vel = np.zeros((m, n))
        acc = np.zeros((m, n))
        pos[:k0] = st
        goals = goal_traj.position(ts)
        frc = np.zeros((m, n))
        phases = self.canonical.phase(ts, tau_, t0)
        if k0 < m:
            # the output grid from t0 on, refined where needed; out[i] is the node of ts[k0 + i]
            h_max = MAX_STEP * tau_ if self.kind == "discrete" \
                else MAX_STEP_RHYTHMIC * 2.0 * math.pi * tau_
            grid, out = _integration_nodes(ts[k0:], t0, h_max)
            gg = goals[k0:] if out is None else goal_traj.position(grid)
            f = self._forcing_on(grid, st, g_ref, tau_, t0, amp, forcing_window)
            k = self.transformation.stiffness
            u = gg + f / k
            y, v = self.transformation.propagate(grid, u, st, v0, tau_)
            a = (k * (u - y) - self.alpha_z * tau_ * v) / (tau_ * tau_)
            if out is not None:
                y, v, a, f = y[out], v[out], a[out], f[out]
            pos[k0:], vel[k0:], acc[k0:], frc[k0:] = y, v, a, f
        if not np.all(np.isfinite(pos[-1])):
            raise InvalidParameterError("the rollout diverged; check the gains and tau")
        return DMPRollout._own(ts.copy(), pos, vel, acc, phases, goals, frc)

    def _goal_trajectory(self, goal: Any, goal_filter: GoalFilter | None, tau: float
                         ) -> Trajectory:
        n = self.n_dims
        if goal_filter is not None:
            if not isinstance(goal_filter, FirstOrderGoal | SecondOrderGoal):
                raise InvalidParameterError(
                    f"goal_filter must be a FirstOrderGoal or SecondOrderGoal; got {goal_filter!r}"
                )
            return goal_filter.filtered(as_schedule(goal, n), tau)
        if isinstance(goal, Trajectory):
            if goal.n_dims != n:
                raise ShapeError(f"goal must have {n} dimensions; got {goal.n_dims}")
            return goal
        return GoalSchedule.constant(as_vector(goal, "goal", n, broadcast=True))

    def _rollout_online(self, ts: np.ndarray, st: np.ndarray, gl: Any, tau: float, t0: float,
                        v0: np.ndarray, goal_filter: GoalFilter | None, amp: np.ndarray,
                        coupling: Coupling, window: bool) -> DMPRollout:
        if isinstance(gl, Trajectory) and not isinstance(gl, GoalSchedule):
            raise InvalidParameterError(
                "goal must be constant or a GoalSchedule when a coupling term is given"
            )
        t_begin = min(float(ts[0]), t0)
        run = self.start(start=st, goal=gl, tau=tau, t0=t0, time=t_begin, velocity=v0,
                         goal_filter=goal_filter, amplitude=amp, coupling=coupling,
                         forcing_window=window)
        if ts[0] > t_begin:
            run.step(float(ts[0]) - t_begin)
        m, n = ts.shape[0], self.n_dims
        pos, vel, acc = np.empty((m, n)), np.empty((m, n)), np.empty((m, n))
        goals, frc = np.empty((m, n)), np.empty((m, n))
        dts = np.diff(ts)
        for i in range(m):
            if i:
                run.step(float(dts[i - 1]))
            pos[i], vel[i] = run.position, run.velocity
            acc[i] = run.acceleration
            goals[i] = run.goal
            frc[i] = run.forcing
        return DMPRollout(ts, pos, vel, acc, phases=self.canonical.phase(ts, tau, t0),
                          goals=goals, forcing=frc)

    def start(self, *, start: npt.ArrayLike | None = None,
              goal: npt.ArrayLike | GoalSchedule | None = None, tau: float | None = None,
              t0: float = 0.0, time: float = 0.0, velocity: npt.ArrayLike | None = None,
              goal_filter: GoalFilter | None = None, amplitude: npt.ArrayLike | None = None,
              coupling: Coupling | None = None, forcing_window: bool = True) -> DMPRunner:
        """Begin an online run: a mutable :class:`DMPRunner` that you :meth:`~DMPRunner.step`.

        Parameters are those of :meth:`rollout`; ``time`` [s] is the runner's clock at the
        start (it rests at ``start`` while the clock is before ``t0``, the goal filter
        running), ``velocity`` the initial velocity, and ``coupling`` a default coupling term
        for every step. The forcing term is scaled with the goal at ``t0`` as in
        :meth:`rollout` (including goals commanded by :meth:`DMPRunner.step` before ``t0``).
        """
        st, gl, tau_, amp = self._resolve(start, goal, tau, amplitude)
        v0 = np.zeros(self.n_dims) if velocity is None else as_vector(
            velocity, "velocity", self.n_dims)
        if goal_filter is not None and not isinstance(goal_filter, FirstOrderGoal
                                                      | SecondOrderGoal):
            raise InvalidParameterError(
                f"goal_filter must be a FirstOrderGoal or SecondOrderGoal; got {goal_filter!r}"
            )
        sch = as_schedule(gl, self.n_dims)
        t0 = float(t0)
        time = float(time)
        if not (np.isfinite(t0) and np.isfinite(time)):
            raise InvalidParameterError("t0 and time must be finite")
        return DMPRunner(self, st, v0, sch, tau_, t0, time, goal_filter, amp, coupling,
                         forcing_window)

    # --- persistence ----------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the DMP to a plain, versioned ``.npz`` file, atomically.

        The file holds only numeric and string arrays (no pickles): weights, centres,
        widths, gains, tau, start, goal, amplitude and the degenerate-dimension mask. It is
        written to a temporary file in the same folder and moved over ``path`` with
        ``os.replace``, so an interrupted save leaves any previous file intact.

        Returns
        -------
        Path
            The path written (exactly ``path``; no suffix is added).
        """
        data = {
            "kind": np.array(self.kind),
            "weights": self.weights,
            "centers": self.forcing_term.centers,
            "widths": self.forcing_term.widths,
            "alpha_z": np.array(self.alpha_z),
            "beta_z": np.array(self.beta_z),
            "alpha_s": np.array(self.alpha_s),
            "tau": np.array(self.tau),
            "start_position": self.start_position,
            "goal_position": self.goal_position,
            "amplitude": self.amplitude,
            "scaled": self.scaled,
        }
        return atomic_savez(path, FORMAT_NAME, FORMAT_VERSION, data)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> DMP:
        """Read a DMP written by :meth:`save`; bit-for-bit the same values.

        Raises
        ------
        FileFormatError
            Not a DMP file, truncated or corrupt, or written with another format version.
        """
        d, _ = load_npz(path, FORMAT_NAME, FORMAT_VERSION)
        try:
            kind = str(d["kind"])
            cs = CanonicalSystem(kind, float(d["alpha_s"]))  # type: ignore[arg-type]
            ft = ForcingTerm(kind, d["centers"], d["widths"])  # type: ignore[arg-type]
            ts = TransformationSystem(float(d["alpha_z"]), float(d["beta_z"]))
            return cls(cs, ft, ts, d["weights"], float(d["tau"]), d["start_position"],
                       d["goal_position"],
                       d["amplitude"], d["scaled"])
        except (KeyError, TypeError, ValueError) as exc:  # missing, malformed (e.g. a
            # scalar of shape (2,): TypeError) or invalid (InvalidParameterError) fields
            raise FileFormatError(f"{os.fspath(path)!r} is not a valid DMP file: {exc}") from exc

    def __repr__(self) -> str:
        return (f"DMP.{self.kind}(n_dims={self.n_dims}, n_basis={self.n_basis}, "
                f"alpha_z={self.alpha_z:g}, beta_z={self.beta_z:g}, tau={self.tau:g})")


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
                 "_blocks", "_views", "_vviews", "_amp", "_begun")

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
        self._alpha_s = dmp.alpha_s
        self._kz, self._az = dmp.transformation.stiffness, dmp.alpha_z
        self._dt = -1.0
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

        Parameters
        ----------
        dt : float, [s]
            Positive step.
        coupling : array_like (n,) or callable, optional
            Coupling term for this step (e.g. computed from the measured robot state), or a
            callable ``(t, y, dy)``; the runner's default coupling when omitted.
        goal : array_like, shape (n,), optional
            A new commanded goal ``g0`` from now on (filtered if the run has a goal filter).
        """
        if dt != self._dt and not (isinstance(dt, float)
                                   and abs(dt - self._dt) <= 1e-9 * self._dt):
            # a new step size; one equal up to rounding (np.diff of a uniform grid differs
            # in the last bits) reuses the step matrix, as the clock still advances by dt
            dt = positive(dt, "dt")
            self._m = self._matrix(dt)
            self._m_swap = _swap_forcing_columns(self._m, self._nx)
            self._dt = dt
        nx = self._nx
        buf = self._buf
        t = self.time
        t_next = t + dt
        if goal is not None:
            buf[nx] = as_vector(goal, "goal", self._n)
            self._schedule = None  # type: ignore[assignment]
        elif self._schedule is not None and self._sched_i < self._schedule.times.shape[0] \
                and self._schedule.times[self._sched_i] <= t:
            self._sched_i = int(np.searchsorted(self._schedule.times, t, side="right"))
            buf[nx] = self._schedule.goals[self._sched_i]
        if t_next <= self.t0:  # resting at the start until the movement begins
            if self._filter:
                self._advance_goal_filter(self._m)
            self.time = t_next
            return self.position
        # the two forcing rows alternate between "now" and "next" (no copy per step)
        par = self._par
        m = self._m_swap if par else self._m
        if not self._begun:  # the movement begins at max(t, t0), inside or at the start
            if t < self.t0:  # of this step (still at rest: par == 0)
                if self._filter:
                    self._advance_goal_filter(self._matrix(self.t0 - t))
                m = self._matrix(t_next - self.t0)
            self._set_scale(buf[2] if self._filter else buf[nx])
            self._forcing_at(max(t, self.t0), self._f_now)
            self._begun = True
        c = self._coupling if coupling is None else coupling
        if c is not None:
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
        self._forcing_at(t_next, self._f_next)
        src, dst = self._blocks[par]
        np.dot(m, src, out=dst)
        self._f_now, self._f_next = self._f_next, self._f_now
        par ^= 1
        self._par = par
        self.position = self._views[par]
        self.velocity = self._vviews[par]
        self.time = t_next
        return self.position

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


def _integration_nodes(grid: np.ndarray, t0: float, h_max: float
                       ) -> tuple[np.ndarray, np.ndarray | slice | None]:
    """Integration nodes for output times ``grid`` (all ``>= t0``) and each one's index.

    The nodes run from ``t0`` to ``grid[-1]``, hold every time of ``grid`` and are at most
    ``h_max`` apart (up to one part in 1000). A grid that is already that fine, starting at
    most ``h_max`` after ``t0``, is used as it is, ``t0`` prepended (the fast path; the
    index is None when the grid starts at ``t0``). Otherwise a uniform grid is refined
    uniformly and the stretch from ``t0`` to ``grid[0]`` filled with steps of the same size
    (the first one, from ``t0``, shorter), so the recurrence stays one filter pass; a
    non-uniform grid has each interval split into equal steps.
    """
    m = grid.shape[0]
    gap = float(grid[0]) - t0
    d = np.diff(grid)
    fine = h_max * (1.0 + 1e-3)
    if gap <= fine and (m == 1 or float(d.max()) <= fine):
        if gap > 0:
            return np.concatenate(([t0], grid)), slice(1, None)
        return grid, None
    if m == 1:
        h, uniform = h_max, True
    else:
        h = float(grid[-1] - grid[0]) / (m - 1)
        uniform = float(np.max(np.abs(d - h))) <= 1e-9 * h + 1e-13 * float(np.abs(grid).max())
    if uniform:
        r = max(math.ceil(h / h_max - 1e-3), 1)
        hs = h / r
        body = float(grid[0]) + hs * np.arange((m - 1) * r + 1)
        body[::r] = grid
        out = np.arange(0, (m - 1) * r + 1, r)
    else:
        nsub = np.maximum(np.ceil(d / h_max - 1e-3).astype(int), 1)
        ends = np.cumsum(nsub)
        steps = np.repeat(d / nsub, nsub)
        k = np.arange(ends[-1]) - np.repeat(ends - nsub, nsub)
        body = np.append(np.repeat(grid[:-1], nsub) + steps * k, grid[-1])
        body[ends] = grid[1:]
        out = np.concatenate(([0], ends))
        hs = min(h_max, float(d[0]))
    if gap <= 0:
        return body, out
    j = max(math.ceil(gap / hs - 1e-3), 1)
    pre = np.concatenate(([t0], float(grid[0]) - hs * np.arange(j - 1, 0, -1)))
    return np.concatenate((pre, body)), out + pre.shape[0]


def _swap_forcing_columns(m: np.ndarray, nx: int) -> np.ndarray:
    """The step matrix for the odd block ``[g0, f_a (next), f_b (now), C, x]``."""
    return np.ascontiguousarray(np.concatenate(
        [m[:, nx:nx + 1], m[:, nx + 2:nx + 3], m[:, nx + 1:nx + 2], m[:, nx + 3:], m[:, :nx]],
        axis=1))


def _count(x: object, name: str) -> int:
    if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < 1:
        raise InvalidParameterError(f"{name} must be a positive integer; got {x!r}")
    return int(x)


def _samples(x: npt.ArrayLike, name: str, shape: tuple[int | None, ...], n: int) -> np.ndarray:
    a = np.asarray(x, dtype=float) if not isinstance(x, np.ndarray) else x.astype(float)
    if a.ndim == len(shape) - 1 and n == 1:
        a = a[..., None]
    return as_matrix(a, name, shape)


def _gradient_matrix(t: np.ndarray) -> scipy.sparse.csr_matrix:
    """Sparse (P, P) matrix of ``numpy.gradient(., t, edge_order=2)`` (second order)."""
    p = t.shape[0]
    h = np.diff(t)
    hl, hr = h[:-1], h[1:]
    rows = np.repeat(np.arange(p), 3)
    cols = np.empty((p, 3), dtype=int)
    vals = np.empty((p, 3))
    cols[1:-1] = np.arange(p - 2)[:, None] + np.arange(3)
    vals[1:-1, 0] = -hr / (hl * (hl + hr))
    vals[1:-1, 1] = (hr - hl) / (hl * hr)
    vals[1:-1, 2] = hl / (hr * (hl + hr))
    d1, d2 = h[0], h[1]
    cols[0] = [0, 1, 2]
    vals[0] = [-(2 * d1 + d2) / (d1 * (d1 + d2)), (d1 + d2) / (d1 * d2), -d1 / (d2 * (d1 + d2))]
    d1, d2 = h[-2], h[-1]
    cols[-1] = [p - 3, p - 2, p - 1]
    vals[-1] = [d2 / (d1 * (d1 + d2)), -(d2 + d1) / (d1 * d2), (2 * d2 + d1) / (d2 * (d1 + d2))]
    return scipy.sparse.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(p, p))


def _lstsq_operator(x: np.ndarray) -> np.ndarray:
    """``pinv(x)``, shape (N, P): Cholesky of the normal equations when well conditioned."""
    c, w, info = scipy.linalg.lapack.dposv(x.T @ x, np.ascontiguousarray(x.T))
    if info == 0:
        d = np.abs(np.diag(c))
        if d.min() > 1e-5 * d.max():  # cond(x) below ~1e5: the normal equations lose nothing
            return w
    return np.linalg.pinv(x)


def _estimate_period(t: np.ndarray, y: np.ndarray) -> float:
    """Period of demonstrations (B, P, n): the dominant frequency of the windowed spectrum.

    Used when the demonstration spans at least two periods (found by the spectral peak lying
    above two cycles per record); otherwise it is taken to span exactly one period.
    """
    span = float(t[-1] - t[0])
    p = t.shape[0]
    dt = span / (p - 1)
    x = (y - y.mean(axis=1, keepdims=True)) * np.hanning(p)[None, :, None]
    if not np.any(x):
        raise InvalidParameterError("y is constant; cannot estimate the period (pass period=)")
    nfft = 16 * int(2 ** math.ceil(math.log2(p)))
    power = (np.abs(np.fft.rfft(x, n=nfft, axis=1)) ** 2).sum(axis=(0, 2))
    freqs = np.fft.rfftfreq(nfft, dt)
    k = int(np.argmax(power[1:])) + 1
    if 0 < k < power.shape[0] - 1 and freqs[k] * span >= 2.0:
        lp = np.log(power[k - 1:k + 2] + 1e-300)
        d = lp[0] - 2 * lp[1] + lp[2]
        off = 0.5 * (lp[0] - lp[2]) / d if d < 0 else 0.0
        return 1.0 / ((k + off) * (freqs[1] - freqs[0]))
    closes = np.allclose(y[:, 0], y[:, -1], atol=1e-6 * max(1.0, float(np.abs(y).max())))
    return span if closes else span + dt
