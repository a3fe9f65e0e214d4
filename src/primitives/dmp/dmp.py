"""The DMP: discrete and rhythmic Dynamic Movement Primitives, their parameters and facade.

A :class:`DMP` is an immutable value. Its methods are the public face of the rooms beside it:
learning in :mod:`~primitives.dmp._learning` (which calls :mod:`~primitives.dmp.regression`
and :mod:`~primitives.dmp.period`), the batch
rollout in :mod:`~primitives.dmp.rollout`, the online run in :mod:`~primitives.dmp.runner`,
files in :mod:`~primitives.dmp.persistence`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from .._deprecation import renamed_keyword
from .._validation import as_matrix, as_times, as_vector, positive, readonly, unchecked
from ..errors import InvalidParameterError, ShapeError
from ..trajectory import Trajectory
from . import _learning
from ._base import Coupling, DMPBase, GoalFilter, _count, discrete_parts
from ._renamed import OldDemoNames
from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .goal import GoalSchedule, online_goal
from .rollout import DMPRollout, forcing_on, rollout_dmp, rollout_online
from .runner import DMPRunner
from .transformation_system import TransformationSystem

__all__ = ["DMP", "DMPRollout", "DMPRunner"]


@dataclass(frozen=True, eq=False, init=False)
class DMP(DMPBase, OldDemoNames):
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
    demo_start, demo_goal : array_like, shape (n,)
        Start and goal (rhythmic: centre of the oscillation) of the demonstration; the
        defaults of :meth:`rollout` and :meth:`start`. (Before 0.2: ``start_position``,
        ``goal_position``; the old keywords and attributes still work, with a
        DeprecationWarning.)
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
    demo_start: np.ndarray
    demo_goal: np.ndarray
    amplitude: np.ndarray
    scaled: np.ndarray
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False, init=False)
    _FIELDS: ClassVar[tuple[str, ...]] = (
        "canonical", "forcing_term", "transformation", "weights", "tau", "demo_start",
        "demo_goal", "amplitude", "scaled")

    def __init__(self, canonical: CanonicalSystem, forcing_term: ForcingTerm,
                 transformation: TransformationSystem, weights: npt.ArrayLike,
                 tau: float = 1.0, demo_start: npt.ArrayLike | None = None,
                 demo_goal: npt.ArrayLike | None = None,
                 amplitude: npt.ArrayLike | None = None,
                 scaled: npt.ArrayLike | None = None, *,
                 start_position: npt.ArrayLike | None = None,
                 goal_position: npt.ArrayLike | None = None) -> None:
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
        y0, y0_name = renamed_keyword("DMP", "demo_start", demo_start, "start_position",
                                      start_position)
        g, g_name = renamed_keyword("DMP", "demo_goal", demo_goal, "goal_position",
                                    goal_position)
        vals = {
            "weights": w,
            "demo_start": z if y0 is None else as_vector(y0, y0_name, n),
            "demo_goal": z if g is None else as_vector(g, g_name, n),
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
        n = _count(n_dims, "n_dims")  # validated first, as before
        parts = discrete_parts(n_basis, alpha_z, beta_z, alpha_s, centers, widths)
        return cls._zero(*parts, n, positive(tau, "tau"))

    @classmethod
    def _zero(cls, canonical: CanonicalSystem, forcing_term: ForcingTerm,
              transformation: TransformationSystem, n: int, tau: float) -> DMP:
        """``cls(canonical, forcing_term, transformation, zeros, tau)``, validating nothing."""
        values = zip(cls._FIELDS, (canonical, forcing_term, transformation,
                                   np.zeros((n, forcing_term.n_basis)), tau, np.zeros(n),
                                   np.zeros(n), np.ones(n), np.ones(n, dtype=bool)))
        return unchecked(cls, {**dict(values), "_cache": {}})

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

    # --- learning (dmp/_learning.py) -----------------------------------------------------
    fit_report = property(_learning.fit_report)
    fit = _learning.fit
    fit_batch = _learning.fit_batch
    fit_many = _learning.fit_many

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
        return forcing_on(self, ta, st, as_vector(gl, "goal", self.n_dims), tau_, float(t0),
                          amp, forcing_window)

    def _resolve(self, start: Any, goal: Any, tau: Any, amplitude: Any
                 ) -> tuple[np.ndarray, Any, float, np.ndarray]:
        n = self.n_dims
        st = self.demo_start if start is None else as_vector(start, "start", n, broadcast=True)
        gl = self.demo_goal if goal is None else goal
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
        nodes, and the recurrence runs over all dimensions at once (blocked matrix products).
        A goal schedule is held over each step, its jumps (and ``t0 + tau``) are nodes: exact.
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
            return rollout_online(self, ts, st, gl, tau_, t0, v0, goal_filter, amp, coupling,
                                  forcing_window)
        return rollout_dmp(self, ts, st, gl, tau_, t0, v0, goal_filter, amp, forcing_window)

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
        sch, goal_filter = online_goal(gl, goal_filter, tau_, self.n_dims)
        t0 = float(t0)
        time = float(time)
        if not (np.isfinite(t0) and np.isfinite(time)):
            raise InvalidParameterError("t0 and time must be finite")
        return DMPRunner(self, st, v0, sch, tau_, t0, time, goal_filter, amp, coupling,
                         forcing_window)

    # --- persistence ----------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the DMP to a plain, versioned ``.npz`` file, atomically.

        Only numeric and string arrays (no pickles); written to a temporary file beside
        ``path`` and moved over it, so an interrupted save leaves any previous file intact.

        Returns
        -------
        Path
            The path written (exactly ``path``; no suffix is added).
        """
        from .persistence import save_dmp  # files (and primitives._io) on first use
        return save_dmp(self, path)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> DMP:
        """Read a DMP written by :meth:`save`; bit-for-bit the same values.

        Raises
        ------
        FileFormatError
            Not a DMP file, truncated or corrupt, or written with another format version.
        """
        from .persistence import load_dmp
        return load_dmp(cls, path)

    def __repr__(self) -> str:
        return (f"DMP.{self.kind}(n_dims={self.n_dims}, n_basis={self.n_basis}, "
                f"alpha_z={self.alpha_z:g}, beta_z={self.beta_z:g}, tau={self.tau:g})")

