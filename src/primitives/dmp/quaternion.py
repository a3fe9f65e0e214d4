r"""Orientation DMPs: a unit-quaternion DMP, and a pose DMP sharing one phase with a position DMP.

Quaternions are ``(w, x, y, z)`` (scalar first) throughout; :mod:`scipy.spatial.transform`
uses ``(x, y, z, w)`` and is only used internally. A quaternion ``q`` maps frame to world like
the rotation matrix ``R(q)``, and angular velocities are in world axes:
``dq/dt = 1/2 omega * q`` (quaternion product), ``dR/dt = [omega]_x R``.

The quaternion DMP (Ude et al. 2014, Koutras & Doulgeri 2020):

.. math::

    \tau \dot\eta = \alpha_z (\beta_z\, 2 \log(g * \bar q) - \eta) + f(s), \qquad
    \tau \dot q = \tfrac12 \eta * q, \qquad \eta = \tau \omega,

driven by the same :class:`~primitives.dmp.CanonicalSystem` phase ``s`` as a position
:class:`~primitives.dmp.DMP`. :class:`PoseDMP` couples the two on one canonical system (one
object, one ``tau``, one ``t0``), so position and orientation share one time base.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
import numpy.typing as npt

from .._deprecation import renamed_keyword
from .._validation import as_matrix, as_times, as_vector, positive, readonly
from ..errors import InvalidParameterError
from ..rotations import (
    _align,
    _conj,
    _continuous,
    _log2,
    _minimal_rotation,
    _orientation,
    _qmul,
    _quaternions,
)
from ._base import DMPBase, _count
from ._renamed import OldQuaternionDemoNames
from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .persistence import QUATERNION_FORMAT_VERSION, load_quaternion_dmp, save_quaternion_dmp
from .quaternion_integration import (
    MAX_STEP,
    GoalFunction,
    integrate,
    parse_goal_changes,
    substeps,
)
from .quaternion_rollout import QuaternionRollout
from .quaternion_runner import QuaternionRunner, start_quaternion
from .regression import Method, cached_operator
from .transformation_system import TransformationSystem

__all__ = ["QuaternionDMP", "QUATERNION_FORMAT_VERSION"]

Scaling = Literal["similarity", "none"]
SCALINGS = ("similarity", "none")
#: The demonstration's rotation from start to goal counts as zero below this angle [rad].
DEGENERATE_ANGLE = 1e-10


@dataclass(frozen=True, eq=False, init=False)
class QuaternionDMP(DMPBase, OldQuaternionDemoNames):
    r"""A discrete unit-quaternion DMP: an orientation attractor shaped by a learned forcing term.

    .. math::

        \tau \dot s = -\alpha_s s, \qquad
        \tau \dot\eta = \alpha_z (\beta_z\, 2 \log(g * \bar q) - \eta) + S f(s), \qquad
        \tau \dot q = \tfrac12 \eta * q,

        f(s) = \frac{\sum_i w_i \phi_i(s)}{\sum_i \phi_i(s)}\, s \quad [\mathrm{rad}]

    with quaternions ``(w, x, y, z)``, ``eta = tau omega`` (world-axis angular velocity) and
    ``2 log(g * q̄)`` the rotation vector from ``q`` to the goal ``g`` (not sign-flipped: the
    state lives on the unit sphere of quaternions and moves continuously).

    **Spatial scaling** (``scaling="similarity"``, the default; Koutras & Doulgeri): with
    ``e0 = 2 log(g * q̄0)`` the rotation from start to goal, ``S = (|e0'| / |e0|) R(e0 -> e0')``
    maps the demonstration's ``e0`` onto the new one (``R`` the smallest rotation between their
    directions). It is the identity for the demonstrated start and goal, frame independent, and
    never divides by a component (Ude's diagonal ``diag(e0)`` does). A demonstration that ends
    where it started (``|e0| <= 1e-10`` rad) has ``S = I``: its learned shape is replayed in
    absolute units. ``scaling="none"`` always uses ``S = I``.

    **Signs.** ``q`` and ``-q`` are the same rotation. Demonstrations are made sign-continuous
    from their first sample; in a rollout the goal's sign is chosen so that the rotation from
    the start to the goal turns the same way round as in the demonstration (the shorter way,
    unless the demonstration itself turned more than half a turn), and each goal change takes
    the sign nearest to the goal before it.

    Build with :meth:`discrete`, learn with :meth:`fit` (returns a new DMP), generate with
    :meth:`rollout`; couple with a position DMP through :class:`PoseDMP`. Immutable.

    Parameters
    ----------
    canonical : CanonicalSystem
        The (discrete) phase.
    forcing_term : ForcingTerm
        Gaussian basis functions.
    transformation : TransformationSystem
        Gains ``alpha_z, beta_z``.
    weights : array_like, shape (3, N), [rad]
        Weights of the forcing term, one row per world axis.
    tau : float, [s]
        Time constant (the demonstration's duration after :meth:`fit`).
    demo_start, demo_goal : array_like, shape (4,) or (3, 3), optional
        The demonstration's start and goal (identity by default); the rollout's defaults.
        (Before 0.2: ``start_orientation``, ``goal_orientation``; the old keywords and
        attributes still work, with a DeprecationWarning.)
    scaling : {"similarity", "none"}
        Spatial scaling of the forcing term for new starts and goals.

    References
    ----------
    A. Ude, B. Nemec, T. Petric, J. Morimoto, "Orientation in Cartesian space dynamic movement
    primitives", ICRA 2014. F. Koutras, Z. Doulgeri, "A correct formulation for the orientation
    dynamic movement primitives for robot control in the Cartesian space", CoRL 2020.
    """

    canonical: CanonicalSystem
    forcing_term: ForcingTerm
    transformation: TransformationSystem
    weights: np.ndarray
    tau: float
    demo_start: np.ndarray
    demo_goal: np.ndarray
    scaling: str = "similarity"
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)
    _FIELDS: ClassVar[tuple[str, ...]] = (
        "canonical", "forcing_term", "transformation", "weights", "tau", "demo_start",
        "demo_goal", "scaling")

    def __init__(self, canonical: CanonicalSystem, forcing_term: ForcingTerm,
                 transformation: TransformationSystem, weights: npt.ArrayLike,
                 tau: float = 1.0, demo_start: npt.ArrayLike | None = None,
                 demo_goal: npt.ArrayLike | None = None, scaling: str = "similarity",
                 _cache: dict[Any, Any] | None = None, *,
                 start_orientation: npt.ArrayLike | None = None,
                 goal_orientation: npt.ArrayLike | None = None) -> None:
        # Stored: read-only arrays, quaternions (w, x, y, z), identity by default.
        object.__setattr__(self, "canonical", canonical)
        object.__setattr__(self, "forcing_term", forcing_term)
        object.__setattr__(self, "transformation", transformation)
        object.__setattr__(self, "scaling", scaling)
        object.__setattr__(self, "_cache", {} if _cache is None else _cache)
        if not isinstance(self.canonical, CanonicalSystem) or self.canonical.kind != "discrete":
            raise InvalidParameterError(
                f"canonical must be a discrete CanonicalSystem; got {self.canonical!r}")
        if not isinstance(self.forcing_term, ForcingTerm) or self.forcing_term.kind != "discrete":
            raise InvalidParameterError(
                "forcing_term must be a discrete (Gaussian) ForcingTerm; "
                f"got {self.forcing_term!r}")
        if not isinstance(self.transformation, TransformationSystem):
            raise InvalidParameterError(
                f"transformation must be a TransformationSystem; got {self.transformation!r}")
        if self.scaling not in SCALINGS:
            raise InvalidParameterError(
                f"scaling must be one of {list(SCALINGS)}; got {self.scaling!r}")
        w = as_matrix(weights, "weights", (3, self.forcing_term.n_basis))
        ident = np.array([1.0, 0.0, 0.0, 0.0])
        q0_in, q0_name = renamed_keyword("QuaternionDMP", "demo_start", demo_start,
                                         "start_orientation", start_orientation)
        g_in, g_name = renamed_keyword("QuaternionDMP", "demo_goal", demo_goal,
                                       "goal_orientation", goal_orientation)
        q0 = ident if q0_in is None else _orientation(q0_in, q0_name)
        g = ident if g_in is None else _orientation(g_in, g_name)
        for k, v in (("weights", w), ("demo_start", q0), ("demo_goal", g)):
            object.__setattr__(self, k, readonly(np.array(v)))
        object.__setattr__(self, "tau", positive(tau, "tau"))

    @classmethod
    def discrete(cls, n_basis: int = 50, alpha_z: float = 10.0, beta_z: float | None = None,
                 alpha_s: float = 1.0, *, centers: npt.ArrayLike | None = None,
                 widths: npt.ArrayLike | None = None, tau: float = 1.0,
                 scaling: Scaling = "similarity") -> QuaternionDMP:
        """A quaternion DMP with zero weights (a pure orientation attractor).

        Parameters
        ----------
        n_basis : int
            Number of Gaussian basis functions ``N``.
        alpha_z, beta_z : float
            Gains; ``beta_z = alpha_z / 4`` (critically damped) when omitted.
        alpha_s : float
            Decay rate of the phase.
        centers, widths : array_like, shape (N,), optional
            Override the paper's centres and widths (as :meth:`DMP.discrete`).
        tau : float, [s]
            Time constant (replaced by the demonstration's duration in :meth:`fit`).
        scaling : {"similarity", "none"}
            Spatial scaling of the forcing term (see the class notes).
        """
        n = _count(n_basis, "n_basis")
        cs = CanonicalSystem.discrete(alpha_s)
        ft = ForcingTerm.gaussian(n, cs.alpha_s, centers, widths)
        return cls(cs, ft, TransformationSystem(alpha_z, beta_z), np.zeros((3, ft.n_basis)),
                   tau, scaling=scaling)

    # --- properties -----------------------------------------------------------------------
    # --- learning -------------------------------------------------------------------------
    def fit(self, t: npt.ArrayLike, orientations: npt.ArrayLike,
            angular_velocities: npt.ArrayLike | None = None,
            angular_accelerations: npt.ArrayLike | None = None, *,
            method: Method = "lstsq") -> QuaternionDMP:
        r"""Imitation learning from one orientation demonstration; returns a new, fitted DMP.

        ``tau = t[-1] - t[0]``, start ``q[0]``, goal ``q[-1]`` (of the sign-continuous
        sequence), and the weights regress
        ``f_target = tau^2 domega/dt - alpha_z (beta_z 2 log(g * q̄) - tau omega)``.

        Parameters
        ----------
        t : array_like, shape (P,), [s]
            Strictly increasing sample times (``P >= 3``).
        orientations : array_like, shape (P, 3, 3) or (P, 4)
            Rotation matrices (frame to world) or unit quaternions ``(w, x, y, z)``; signs may
            jump (they are made continuous).
        angular_velocities, angular_accelerations : array_like, shape (P, 3), optional
            World-axis angular velocity [rad/s] and acceleration [rad/s^2]. Numerically
            differentiated (second order) when omitted: ``omega = 2 dq/dt * q̄``.
        method : {"lstsq", "lwr"}
            Least squares over all basis functions (needs ``P >= N``), or locally weighted
            regression (as :meth:`DMP.fit`).

        Raises
        ------
        InvalidParameterError, ShapeError
            NaN or infinite samples, matrices that are not rotations, quaternions that are not
            unit, too few samples, time stamps not increasing, shapes that do not match.
        """
        if method not in ("lstsq", "lwr"):
            raise InvalidParameterError(f"method must be one of ['lstsq', 'lwr']; got {method!r}")
        ts = as_times(t, "t", min_len=3)
        p = ts.shape[0]
        if method == "lstsq" and p < self.n_basis:
            raise InvalidParameterError(
                f"orientations needs at least n_basis = {self.n_basis} samples for "
                f"method='lstsq'; got {p} (use fewer basis functions or method='lwr')")
        q = _continuous(_quaternions(orientations, "orientations", p))
        if angular_velocities is None:
            dq = np.gradient(q, ts, axis=0, edge_order=2)
            w = 2.0 * _qmul(dq, _conj(q))[:, 1:]
        else:
            w = as_matrix(angular_velocities, "angular_velocities", (p, 3))
        dw = np.gradient(w, ts, axis=0, edge_order=2) if angular_accelerations is None \
            else as_matrix(angular_accelerations, "angular_accelerations", (p, 3))
        ts0 = ts - ts[0]
        tau = float(ts0[-1])
        q0, g = q[0], q[-1]
        e = _log2(_qmul(np.broadcast_to(g, q.shape), _conj(q)))
        az, k = self.alpha_z, self.transformation.stiffness
        f = tau * tau * dw - (k * e - az * tau * w)
        s = self.canonical.phase(ts0, tau)
        op = cached_operator(self._cache, (method, tau, ts0.tobytes()), method,
                             self.forcing_term, s, s)
        weights = np.ascontiguousarray((op @ f).T)
        return self._copy_with(weights=weights, tau=tau, demo_start=q0, demo_goal=g)

    # --- generation -----------------------------------------------------------------------
    def _scale_matrix(self, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
        if self.scaling == "none":
            return np.eye(3)
        e_demo = _log2(_qmul(self.demo_goal, _conj(self.demo_start)))
        nd = float(np.linalg.norm(e_demo))
        if nd <= DEGENERATE_ANGLE:
            return np.eye(3)
        e_new = _log2(_qmul(goal, _conj(start)))
        nn = float(np.linalg.norm(e_new))
        if nn <= DEGENERATE_ANGLE * 1e-2:
            return np.zeros((3, 3))
        if np.array_equal(e_new, e_demo):
            return np.eye(3)
        return (nn / nd) * _minimal_rotation(e_demo / nd, e_new / nn)

    def rollout(self, times: npt.ArrayLike, *, start: npt.ArrayLike | None = None,
                goal: npt.ArrayLike | None = None, tau: float | None = None, t0: float = 0.0,
                start_velocity: npt.ArrayLike | None = None,
                goal_changes: Sequence[tuple[float, npt.ArrayLike]] = (),
                alpha_g: float | None = None, forcing_window: bool = True) -> QuaternionRollout:
        r"""Generate the orientation movement on a time grid (temporal, spatial scaling, new goals).

        Same timing convention as :meth:`DMP.rollout`: the orientation rests at ``start``
        until ``t0``, then runs from ``(start, start_velocity)``; the forcing term is switched
        off outside ``[t0, t0 + tau]`` unless ``forcing_window=False``.

        Parameters
        ----------
        times : array_like, shape (m,), [s]
            Strictly increasing output times (m >= 2).
        start, goal : array_like, shape (4,) or (3, 3), optional
            Start and goal orientation (quaternion ``(w, x, y, z)`` or rotation matrix); the
            demonstration's by default. The spatial scale ``S`` is taken once, from the start
            and the goal at ``t0``.
        tau : float, optional, [s]
            Time constant; larger is slower. The fitted one by default.
        t0 : float, [s]
            Start time of the movement.
        start_velocity : array_like, shape (3,), optional, [rad/s]
            World-axis angular velocity at ``t0`` (zero by default).
        goal_changes : sequence of (float, orientation)
            Goal switches ``(time [s], new goal)`` at strictly increasing times.
        alpha_g : float, optional
            With a value, each goal change is filtered along the geodesic,
            ``g(t) = exp(c(t) log(g_prev * Ḡ)) * G`` with ``c = exp(-alpha_g (t - t_i)/tau)``
            (the orientation analogue of :class:`FirstOrderGoal`); without, goals jump.
        forcing_window : bool
            Switch the forcing term off after ``t0 + tau``.

        Returns
        -------
        QuaternionRollout
            Quaternions, angular velocities and accelerations (world axes), phases, goals and
            forcing at ``times``.

        Notes
        -----
        Integrated by classical Runge-Kutta (4th order) on the quaternion and ``eta``, with the
        quaternion renormalised after every step (unit norm to round-off), steps split at
        ``t0``, ``t0 + tau`` and the goal changes, and at most ``tau / 400`` long.
        """
        ts = as_times(times, "times", min_len=2)
        q0 = self.demo_start if start is None else _orientation(start, "start")
        tau_ = self.tau if tau is None else positive(tau, "tau")
        t0 = float(t0)
        if not math.isfinite(t0):
            raise InvalidParameterError(f"t0 must be finite; got {t0!r}")
        if not isinstance(forcing_window, bool):
            raise InvalidParameterError(
                f"forcing_window must be True or False; got {forcing_window!r}")
        v0 = np.zeros(3) if start_velocity is None else as_vector(
            start_velocity, "start_velocity", 3)
        ag = None if alpha_g is None else positive(alpha_g, "alpha_g")
        # goals: sign of the first as in the demonstration, later ones nearest their predecessor
        if goal is None and start is None:
            g0 = self.demo_goal
        else:
            g_in = self.demo_goal if goal is None else _orientation(goal, "goal")
            demo_side = float(self.demo_goal @ self.demo_start) >= 0.0
            g0 = _align(g_in, q0, demo_side)
        sw_t, sw_g = parse_goal_changes(goal_changes, g0)
        goal_fn = GoalFunction(g0, sw_t, sw_g, ag, tau_)
        g_ref = goal_fn(np.array([t0]), np.array([goal_fn.segment(t0)]))[0]
        S = self._scale_matrix(q0, g_ref)
        wz = np.empty((self.n_basis, 4))
        wz[:, :3] = (S @ self.weights).T
        wz[:, 3] = 1.0
        t_end_f = t0 + tau_ if forcing_window else math.inf

        def forcing(tt: np.ndarray, on: np.ndarray) -> np.ndarray:
            out = np.zeros((tt.shape[0], 3))
            if np.any(on):
                s = self.canonical.phase(tt[on], tau_, t0)
                out[on] = self.forcing_term.evaluate_fast(s, wz)
            return out

        m = ts.shape[0]
        quat = np.empty((m, 4))
        omega = np.zeros((m, 3))
        domega = np.zeros((m, 3))
        k0 = int(np.searchsorted(ts, t0, side="left"))
        quat[:k0] = q0
        phases = self.canonical.phase(ts, tau_, t0)
        seg_grid = goal_fn.segments(ts)
        goals = goal_fn(ts, seg_grid)
        frc = forcing(ts, (ts >= t0) & (ts <= t_end_f))
        if k0 < m:
            # integration nodes: the grid from t0 on, t0 itself and every breakpoint
            brk = [t0] + ([t_end_f] if forcing_window else []) + list(sw_t)
            a, hs, out_step = substeps(ts[k0:], [b for b in brk if t0 <= b <= ts[-1]],
                                       MAX_STEP * tau_)
            b = a + hs
            mid = a + 0.5 * hs
            on = (mid >= t0) & (mid <= t_end_f)
            seg = goal_fn.segments(mid)
            stage_t = np.stack([a, mid, b], axis=1)
            fs = forcing(stage_t.ravel(), np.repeat(on, 3)).reshape(-1, 3, 3)
            gs = goal_fn(stage_t.ravel(), np.repeat(seg, 3)).reshape(-1, 3, 4)
            states = integrate(q0, v0 * tau_, hs, fs, gs, self.alpha_z,
                               self.transformation.stiffness, tau_)
            quat[k0:] = states[out_step, :4]
            omega[k0:] = states[out_step, 4:] / tau_
            e = _log2(_qmul(goals[k0:], _conj(quat[k0:])))
            eta = omega[k0:] * tau_
            domega[k0:] = (self.transformation.stiffness * e - self.alpha_z * eta
                           + frc[k0:]) / (tau_ * tau_)
        if not np.all(np.isfinite(quat)) or not np.all(np.isfinite(omega)):
            raise InvalidParameterError("the rollout diverged; check the gains and tau")
        return QuaternionRollout._own(times=ts.copy(), quaternions=quat,
                                      angular_velocities=omega, angular_accelerations=domega,
                                      phases=phases, goals=goals, forcing=frc)

    # --- persistence ----------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the DMP to a plain, versioned ``.npz`` file, atomically (as :meth:`DMP.save`).

        Holds weights, centres, widths, gains, tau, start and goal quaternions and the
        scaling mode; no pickles. Returns the path written (exactly ``path``).
        """
        return save_quaternion_dmp(self, path)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> QuaternionDMP:
        """Read a quaternion DMP written by :meth:`save`; bit-for-bit the same values.

        Raises
        ------
        FileFormatError
            Not a quaternion DMP file, truncated or corrupt, or another format version.
        """
        return load_quaternion_dmp(cls, path)

    def __repr__(self) -> str:
        return (f"QuaternionDMP.discrete(n_basis={self.n_basis}, alpha_z={self.alpha_z:g}, "
                f"beta_z={self.beta_z:g}, alpha_s={self.alpha_s:g}, tau={self.tau:g})")

    def start(self, *, start: npt.ArrayLike | None = None, goal: npt.ArrayLike | None = None,
              tau: float | None = None, t0: float = 0.0, time: float = 0.0,
              velocity: npt.ArrayLike | None = None,
              forcing_window: bool = True) -> QuaternionRunner:
        """Begin an online run: a mutable :class:`QuaternionRunner` that you step.

        Arguments as ``primitives.dmp.quaternion_runner.start_quaternion``.
        """
        return start_quaternion(self, start=start, goal=goal, tau=tau, t0=t0, time=time,
                                velocity=velocity, forcing_window=forcing_window)
