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
from scipy.spatial.transform import Rotation

from .._io import atomic_savez, load_npz
from .._validation import as_matrix, as_times, as_vector, positive, readonly
from ..errors import FileFormatError, InvalidParameterError, ShapeError
from ..orientation import OrientationTrajectory
from ._base import DMPBase
from .canonical_system import CanonicalSystem
from .dmp import DMP, DMPRollout, _count, _lstsq_operator
from .forcing_term import ForcingTerm
from .transformation_system import TransformationSystem

__all__ = [
    "QuaternionDMP",
    "QuaternionRollout",
    "PoseDMP",
    "PoseRollout",
    "quaternion_from_rotation",
    "rotation_from_quaternion",
    "QUATERNION_FORMAT_VERSION",
]

FORMAT_NAME = "primitives.dmp.quaternion"
QUATERNION_FORMAT_VERSION = 1
Scaling = Literal["similarity", "none"]
SCALINGS = ("similarity", "none")
Method = Literal["lstsq", "lwr"]

#: Tolerances for accepting a rotation matrix (``|R R^T - I|``) or a quaternion (``||q| - 1|``).
ROTATION_TOL = 1e-6
#: The demonstration's rotation from start to goal counts as zero below this angle [rad].
DEGENERATE_ANGLE = 1e-10
#: Integration step limit, as a fraction of ``tau`` (RK4; output grids finer than this are
#: integrated on the grid itself).
MAX_STEP = 1.0 / 400.0


# --- quaternion algebra (vectorised over leading axes, w x y z) ---------------------------------
def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def _conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _log2(p: np.ndarray) -> np.ndarray:
    """``2 log(p)`` of unit quaternions, shape (..., 3): the rotation vector, no sign flip."""
    v = p[..., 1:]
    n = np.sqrt((v * v).sum(axis=-1))
    w = p[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(n > 1e-9, 2.0 * np.arctan2(n, w) / np.where(n > 1e-9, n, 1.0),
                     2.0 / w * (1.0 - n * n / (3.0 * w * w)))
    return k[..., None] * v


def _exp_half(r: np.ndarray) -> np.ndarray:
    """The unit quaternion ``exp(r / 2)`` of rotation vectors ``r``, shape (..., 4)."""
    a = np.sqrt((r * r).sum(axis=-1))
    half = 0.5 * a
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(a > 1e-9, np.sin(half) / np.where(a > 1e-9, a, 1.0), 0.5 - a * a / 48.0)
    return np.concatenate([np.cos(half)[..., None], k[..., None] * r], axis=-1)


def rotation_from_quaternion(q: npt.ArrayLike) -> np.ndarray:
    """Rotation matrices of unit quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array_like, shape (4,) or (m, 4)
        Unit quaternions (normalised here).

    Returns
    -------
    ndarray, shape (3, 3) or (m, 3, 3)
    """
    a = np.asarray(q, dtype=float)
    if a.shape[-1:] != (4,) or a.ndim not in (1, 2):
        raise ShapeError(f"q must have shape (4,) or (m, 4); got shape {a.shape}")
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    w, x, y, z = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    R = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                  2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                  2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)
    return R.reshape(a.shape[:-1] + (3, 3))


def quaternion_from_rotation(R: npt.ArrayLike) -> np.ndarray:
    """Unit quaternions ``(w, x, y, z)`` with ``w >= 0`` of rotation matrices.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (m, 3, 3)
        Rotation matrices (orthonormal, determinant +1; checked).

    Returns
    -------
    ndarray, shape (4,) or (m, 4)
    """
    a = np.asarray(R, dtype=float)
    single = a.ndim == 2
    q = _quaternions(a[None] if single else a, "R", single=single)
    q = q * np.where(q[:, :1] < 0.0, -1.0, 1.0)
    return q[0] if single else q


def _quaternions(x: npt.ArrayLike, name: str, n: int | None = None, *, single: bool = False
                 ) -> np.ndarray:
    """Validate (P, 3, 3) rotations or (P, 4) quaternions; return (P, 4) unit quaternions."""
    try:
        a = np.array(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be numeric; got {x!r}") from exc
    p = "P" if n is None else str(n)
    want = f"({p}, 3, 3) rotation matrices or ({p}, 4) quaternions (w, x, y, z)"
    if a.ndim == 3 and a.shape[1:] == (3, 3) and (n is None or a.shape[0] == n):
        a = as_matrix(a, name, (None, 3, 3))
        err = np.abs(a @ np.swapaxes(a, 1, 2) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(a) if a.shape[0] else np.zeros(0)
        bad = np.flatnonzero((err > ROTATION_TOL) | (det < 0.0))
        if bad.size:
            where = "" if single else f"[{bad[0]}]"
            raise InvalidParameterError(
                f"{name}{where} is not a rotation matrix (orthonormal, det +1): "
                f"|R R^T - I| = {err[bad[0]]:.3g}, det = {det[bad[0]]:.6g}")
        xyzw = Rotation.from_matrix(a).as_quat()
        return np.ascontiguousarray(xyzw[:, [3, 0, 1, 2]])
    if a.ndim == 2 and a.shape[1] == 4 and (n is None or a.shape[0] == n):
        a = as_matrix(a, name, (None, 4))
        norm = np.linalg.norm(a, axis=1)
        bad = np.flatnonzero(np.abs(norm - 1.0) > ROTATION_TOL)
        if bad.size:
            where = "" if single else f"[{bad[0]}]"
            raise InvalidParameterError(
                f"{name}{where} is not a unit quaternion: norm {norm[bad[0]]:.9g}")
        return a / norm[:, None]
    raise ShapeError(f"{name} must have shape {want}; got shape {a.shape}")


def _orientation(x: npt.ArrayLike, name: str) -> np.ndarray:
    """One orientation, (3, 3) rotation or (4,) quaternion, as a unit quaternion (4,)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be numeric; got {x!r}") from exc
    if a.shape in ((3, 3), (4,)):
        return _quaternions(a[None], name, single=True)[0]
    raise ShapeError(f"{name} must be a (3, 3) rotation matrix or a (4,) quaternion (w, x, y, z); "
                     f"got shape {a.shape}")


def _continuous(q: np.ndarray) -> np.ndarray:
    """Flip signs so that consecutive quaternions lie in the same hemisphere (q . q_prev >= 0)."""
    if q.shape[0] < 2:
        return q
    flip = np.where((q[1:] * q[:-1]).sum(axis=1) < 0.0, -1.0, 1.0)
    sign = np.concatenate(([1.0], np.cumprod(flip)))
    return q * sign[:, None]


def _align(q: np.ndarray, ref: np.ndarray, positive_side: bool = True) -> np.ndarray:
    """``q`` or ``-q``, whichever has ``q . ref >= 0`` (``<= 0`` if not ``positive_side``)."""
    d = float(q @ ref)
    return -q if (d < 0.0) == positive_side and d != 0.0 else q


def _minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking the unit vector ``a`` to the unit vector ``b``, (3, 3)."""
    v = np.cross(a, b)
    c = float(a @ b)
    if c > -1.0 + 1e-12:
        V = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
        return np.eye(3) + V + (V @ V) / (1.0 + c)
    axis = np.cross(a, np.eye(3)[int(np.argmin(np.abs(a)))])
    axis /= np.linalg.norm(axis)
    return 2.0 * np.outer(axis, axis) - np.eye(3)  # half turn about an axis normal to a


# --- the rollout -----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class QuaternionRollout(OrientationTrajectory):
    """An orientation trajectory generated by a :class:`QuaternionDMP`, sampled on a grid.

    At a grid time the stored samples are returned exactly. Between samples the rotation is
    ``exp(r(u)/2) * q_i``, with ``r`` the cubic Hermite interpolant of the rotation vector
    from sample ``i`` to ``i + 1`` and the angular velocities at both ends; the angular
    velocity is a cubic Hermite of velocities and accelerations, the acceleration linear.
    Outside the grid the orientation is held at the nearest end, velocity and acceleration
    are zero (as :class:`~primitives.trajectory.SampledTrajectory`).

    Parameters
    ----------
    times : array_like, shape (m,), [s]
        Strictly increasing sample times.
    quaternions : array_like, shape (m, 4)
        Unit quaternions ``(w, x, y, z)``, sign-continuous (no jumps between ``q`` and ``-q``).
    angular_velocities, angular_accelerations : array_like, shape (m, 3), [rad/s, rad/s^2]
        In world axes.
    phases : array_like, shape (m,), optional
        Canonical-system phase ``s``.
    goals : array_like, shape (m, 4), optional
        Goal orientation ``g(t)`` the system was attracted to.
    forcing : array_like, shape (m, 3), optional
        Forcing term ``f`` at ``times`` [rad].
    """

    times: np.ndarray
    quaternions: np.ndarray
    angular_velocities: np.ndarray
    angular_accelerations: np.ndarray
    phases: np.ndarray | None = None
    goals: np.ndarray | None = None
    forcing: np.ndarray | None = None

    def __post_init__(self) -> None:
        t = as_times(self.times, "times", min_len=2)
        m = t.shape[0]
        q = _quaternions(self.quaternions, "quaternions", m)
        vals: dict[str, np.ndarray | None] = {
            "times": t, "quaternions": q,
            "angular_velocities": as_matrix(self.angular_velocities, "angular_velocities", (m, 3)),
            "angular_accelerations": as_matrix(self.angular_accelerations,
                                               "angular_accelerations", (m, 3)),
            "phases": None if self.phases is None else as_vector(self.phases, "phases", m),
            "goals": None if self.goals is None else _quaternions(self.goals, "goals", m),
            "forcing": None if self.forcing is None else as_matrix(self.forcing, "forcing", (m, 3)),
        }
        for k, v in vals.items():
            object.__setattr__(self, k, None if v is None else readonly(np.array(v)))

    @classmethod
    def _own(cls, **arrays: np.ndarray) -> QuaternionRollout:
        """Wrap arrays this module just computed (no copies, no re-validation)."""
        obj = object.__new__(cls)
        for k, a in arrays.items():
            object.__setattr__(obj, k, readonly(a))
        return obj

    def _index(self, t: npt.ArrayLike) -> tuple[np.ndarray, bool]:
        ta = np.asarray(t, dtype=float)
        if ta.ndim > 1:
            raise ShapeError(f"t must be a scalar or a 1-D array of times; got shape {ta.shape}")
        if not np.all(np.isfinite(ta)):
            raise InvalidParameterError("t must be finite")
        return np.atleast_1d(ta), ta.ndim == 0

    def _quat(self, t: np.ndarray) -> np.ndarray:
        ts, q, w = self.times, self.quaternions, self.angular_velocities
        i = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, ts.shape[0] - 2)
        h = ts[i + 1] - ts[i]
        u = np.clip((t - ts[i]) / h, 0.0, 1.0)
        r1 = _log2(_qmul(q[i + 1], _conj(q[i])))
        uu = u[:, None]
        hh = h[:, None]
        r = (uu**3 - 2 * uu**2 + uu) * hh * w[i] + (-2 * uu**3 + 3 * uu**2) * r1 \
            + (uu**3 - uu**2) * hh * w[i + 1]
        out = _qmul(_exp_half(r), q[i])
        out /= np.linalg.norm(out, axis=1, keepdims=True)
        exact = u >= 1.0
        out[exact] = q[i[exact] + 1]
        out[u <= 0.0] = q[i[u <= 0.0]]
        return out

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotations (m, 3, 3) and angular velocities (m, 3) at the times ``t`` (shape (m,))."""
        return rotation_from_quaternion(self._quat(t)), self.angular_velocity(t)

    def quaternion(self, t: npt.ArrayLike) -> np.ndarray:
        """Unit quaternion ``(w, x, y, z)`` at ``t`` [s]: shape (4,), or (m, 4) for m times."""
        ta, scalar = self._index(t)
        out = self._quat(ta)
        return out[0] if scalar else out

    def rotation(self, t: npt.ArrayLike) -> np.ndarray:
        """Rotation matrix (frame to world) at ``t`` [s]: shape (3, 3), or (m, 3, 3)."""
        ta, scalar = self._index(t)
        out = rotation_from_quaternion(self._quat(ta))
        return out[0] if scalar else out

    def angular_velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Angular velocity in world axes [rad/s] at ``t``: shape (3,), or (m, 3)."""
        ta, scalar = self._index(t)
        ts, w, a = self.times, self.angular_velocities, self.angular_accelerations
        i = np.clip(np.searchsorted(ts, ta, side="right") - 1, 0, ts.shape[0] - 2)
        h = (ts[i + 1] - ts[i])[:, None]
        u = np.clip((ta - ts[i]) / h[:, 0], 0.0, 1.0)[:, None]
        out = (2 * u**3 - 3 * u**2 + 1) * w[i] + (u**3 - 2 * u**2 + u) * h * a[i] \
            + (-2 * u**3 + 3 * u**2) * w[i + 1] + (u**3 - u**2) * h * a[i + 1]
        out[(ta < ts[0]) | (ta > ts[-1])] = 0.0
        return out[0] if scalar else out

    def angular_acceleration(self, t: npt.ArrayLike) -> np.ndarray:
        """Angular acceleration in world axes [rad/s^2] at ``t``: shape (3,), or (m, 3)."""
        ta, scalar = self._index(t)
        ts, a = self.times, self.angular_accelerations
        out = np.stack([np.interp(ta, ts, a[:, j]) for j in range(3)], axis=1)
        out[(ta < ts[0]) | (ta > ts[-1])] = 0.0
        return out[0] if scalar else out

    def __repr__(self) -> str:
        return (f"QuaternionRollout({self.times.shape[0]} samples, "
                f"t in [{self.times[0]:g}, {self.times[-1]:g}] s)")


# --- the quaternion DMP --------------------------------------------------------------------
@dataclass(frozen=True, eq=False, init=False)
class QuaternionDMP(DMPBase):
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
    start_orientation, goal_orientation : array_like, shape (4,) or (3, 3), optional
        The demonstration's start and goal (identity by default); the rollout's defaults.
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
    start_orientation: np.ndarray
    goal_orientation: np.ndarray
    scaling: str = "similarity"
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)
    _FIELDS: ClassVar[tuple[str, ...]] = (
        "canonical", "forcing_term", "transformation", "weights", "tau", "start_orientation",
        "goal_orientation", "scaling")

    def __init__(self, canonical: CanonicalSystem, forcing_term: ForcingTerm,
                 transformation: TransformationSystem, weights: npt.ArrayLike,
                 tau: float = 1.0, start_orientation: npt.ArrayLike | None = None,
                 goal_orientation: npt.ArrayLike | None = None, scaling: str = "similarity",
                 _cache: dict[Any, Any] | None = None) -> None:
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
        q0 = ident if start_orientation is None else _orientation(
            start_orientation, "start_orientation")
        g = ident if goal_orientation is None else _orientation(
            goal_orientation, "goal_orientation")
        for k, v in (("weights", w), ("start_orientation", q0), ("goal_orientation", g)):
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
        key = (method, tau, ts0.tobytes())
        op = self._cache.get(key)
        if op is None:
            if method == "lstsq":
                op = _lstsq_operator(self.forcing_term.design_matrix(s))
            else:
                psi = self.forcing_term.basis(s)
                den = (psi * (s * s)[:, None]).sum(axis=0)
                op = np.divide((psi * s[:, None]).T, den[:, None],
                               out=np.zeros((self.n_basis, p)), where=den[:, None] > 0)
            if len(self._cache) >= 8:
                self._cache.clear()
            self._cache[key] = op
        weights = np.ascontiguousarray((op @ f).T)
        return self._copy_with(weights=weights, tau=tau, start_orientation=q0,
                             goal_orientation=g)

    # --- generation -----------------------------------------------------------------------
    def _scale_matrix(self, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
        if self.scaling == "none":
            return np.eye(3)
        e_demo = _log2(_qmul(self.goal_orientation, _conj(self.start_orientation)))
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
        q0 = self.start_orientation if start is None else _orientation(start, "start")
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
            g0 = self.goal_orientation
        else:
            g_in = self.goal_orientation if goal is None else _orientation(goal, "goal")
            demo_side = float(self.goal_orientation @ self.start_orientation) >= 0.0
            g0 = _align(g_in, q0, demo_side)
        sw_t, sw_g = _goal_changes(goal_changes, g0)
        goal_fn = _GoalFunction(g0, sw_t, sw_g, ag, tau_)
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
            brk = [b for b in brk if t0 <= b <= ts[-1]]
            nodes = np.unique(np.concatenate([ts[k0:], brk]))
            h = np.diff(nodes)
            nsub = np.maximum(np.ceil(h / (MAX_STEP * tau_) - 1e-9).astype(int), 1)
            a = np.repeat(nodes[:-1], nsub)
            hs = np.repeat(h / nsub, nsub)
            a = a + hs * (np.arange(a.shape[0]) - np.repeat(np.cumsum(nsub) - nsub, nsub))
            b = a + hs
            mid = a + 0.5 * hs
            on = (mid >= t0) & (mid <= t_end_f)
            seg = goal_fn.segments(mid)
            stage_t = np.stack([a, mid, b], axis=1)
            fs = forcing(stage_t.ravel(), np.repeat(on, 3)).reshape(-1, 3, 3)
            gs = goal_fn(stage_t.ravel(), np.repeat(seg, 3)).reshape(-1, 3, 4)
            # the output samples are the ends of the substeps that land on grid times
            ends = np.cumsum(nsub)  # substep index (1-based) ending at nodes[1:]
            node_of_grid = np.searchsorted(nodes, ts[k0:])
            out_step = np.concatenate(([0], ends))[node_of_grid]
            states = _integrate(q0, v0 * tau_, hs, fs, gs, self.alpha_z,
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
        data = {
            "weights": self.weights,
            "centers": self.forcing_term.centers,
            "widths": self.forcing_term.widths,
            "alpha_z": np.array(self.alpha_z),
            "beta_z": np.array(self.beta_z),
            "alpha_s": np.array(self.alpha_s),
            "tau": np.array(self.tau),
            "start_orientation": self.start_orientation,
            "goal_orientation": self.goal_orientation,
            "scaling": np.array(self.scaling),
        }
        return atomic_savez(path, FORMAT_NAME, QUATERNION_FORMAT_VERSION, data)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> QuaternionDMP:
        """Read a quaternion DMP written by :meth:`save`; bit-for-bit the same values.

        Raises
        ------
        FileFormatError
            Not a quaternion DMP file, truncated or corrupt, or another format version.
        """
        d, _ = load_npz(path, FORMAT_NAME, QUATERNION_FORMAT_VERSION)
        try:
            cs = CanonicalSystem("discrete", float(d["alpha_s"]))
            ft = ForcingTerm("discrete", d["centers"], d["widths"])
            ts = TransformationSystem(float(d["alpha_z"]), float(d["beta_z"]))
            obj = cls(cs, ft, ts, d["weights"], float(d["tau"]), scaling=str(d["scaling"]))
            # the stored quaternions verbatim (validation would renormalise them)
            for k in ("start_orientation", "goal_orientation"):
                v = as_vector(d[k], k, 4)
                if abs(float(np.linalg.norm(v)) - 1.0) > ROTATION_TOL:
                    raise InvalidParameterError(f"{k} is not a unit quaternion")
                object.__setattr__(obj, k, readonly(np.array(v)))
            return obj
        except (KeyError, TypeError, ValueError) as exc:  # missing, malformed (e.g. a
            # scalar of shape (2,): TypeError) or invalid (InvalidParameterError) fields
            raise FileFormatError(
                f"{os.fspath(path)!r} is not a valid quaternion DMP file: {exc}") from exc

    def __repr__(self) -> str:
        return (f"QuaternionDMP.discrete(n_basis={self.n_basis}, alpha_z={self.alpha_z:g}, "
                f"beta_z={self.beta_z:g}, alpha_s={self.alpha_s:g}, tau={self.tau:g})")


def _goal_changes(changes: Sequence[tuple[float, npt.ArrayLike]], g0: np.ndarray
                  ) -> tuple[tuple[float, ...], tuple[np.ndarray, ...]]:
    try:
        items = list(changes)
    except TypeError as exc:
        raise InvalidParameterError(
            f"goal_changes must be a sequence of (time, orientation); got {changes!r}") from exc
    times: list[float] = []
    goals: list[np.ndarray] = []
    prev = g0
    for i, item in enumerate(items):
        if not isinstance(item, tuple | list) or len(item) != 2:
            raise InvalidParameterError(
                f"goal_changes[{i}] must be a (time, orientation) pair; got {item!r}")
        try:
            ti = float(item[0])
        except (TypeError, ValueError) as exc:
            raise InvalidParameterError(
                f"goal_changes[{i}] time must be a real number; got {item[0]!r}") from exc
        if not math.isfinite(ti) or (times and ti <= times[-1]):
            raise InvalidParameterError(
                f"goal_changes times must be finite and strictly increasing; got {ti!r} "
                f"at goal_changes[{i}]")
        gi = _align(_orientation(item[1], f"goal_changes[{i}] orientation"), prev)
        times.append(ti)
        goals.append(gi)
        prev = gi
    return tuple(times), tuple(goals)


class _GoalFunction:
    """Piecewise goal ``g(t)``: constant, jumps, or the geodesic first-order filter."""

    def __init__(self, g0: np.ndarray, times: tuple[float, ...], goals: tuple[np.ndarray, ...],
                 alpha_g: float | None, tau: float) -> None:
        self.times = np.array(times, dtype=float)
        self.targets = np.array((g0,) + goals)
        self.alpha_g, self.tau = alpha_g, tau
        # v_i = log(g(t_i^-) * conj(G_i)): the filter's offset at the start of segment i
        self.offsets = np.zeros((len(times) + 1, 4))
        self.offsets[:, 0] = 1.0
        if alpha_g is not None:
            for i in range(1, len(times) + 1):
                if i == 1:
                    before = g0
                else:
                    before = self(np.array([times[i - 1]]), np.array([i - 1]))[0]
                # the target's sign nearest the filtered goal, so g(t) stays continuous
                self.targets[i] = _align(self.targets[i], before)
                self.offsets[i] = _qmul(before, _conj(self.targets[i]))

    def segment(self, t: float) -> int:
        return int(np.searchsorted(self.times, t, side="right"))

    def segments(self, t: np.ndarray) -> np.ndarray:
        return np.searchsorted(self.times, t, side="right")

    def __call__(self, t: np.ndarray, seg: np.ndarray) -> np.ndarray:
        g = self.targets[seg]
        if self.alpha_g is None or not self.times.shape[0]:
            return g.copy()
        start = np.concatenate(([-np.inf], self.times))[seg]
        c = np.where(seg > 0, np.exp(-self.alpha_g * np.maximum(t - start, 0.0) / self.tau), 0.0)
        r = _log2(self.offsets[seg]) * c[:, None]
        return _qmul(_exp_half(r), g)


def _integrate(q0: np.ndarray, eta0: np.ndarray, hs: np.ndarray, fs: np.ndarray, gs: np.ndarray,
               az: float, k: float, tau: float) -> np.ndarray:
    """RK4 on ``(q, eta)`` over the substeps ``hs``; returns the states (J + 1, 7)."""
    out = np.empty((hs.shape[0] + 1, 7))
    qw, qx, qy, qz = (float(v) for v in q0)
    ex, ey, ez = (float(v) for v in eta0)
    out[0] = (qw, qx, qy, qz, ex, ey, ez)
    inv = 1.0 / tau
    atan2, sqrt = math.atan2, math.sqrt

    def deriv(qw: float, qx: float, qy: float, qz: float, ex: float, ey: float, ez: float,
              g: Any, f: Any) -> tuple[float, ...]:
        gw, gx, gy, gz = g
        # p = g * conj(q)
        pw = gw * qw + gx * qx + gy * qy + gz * qz
        px = qw * gx - gw * qx - (gy * qz - gz * qy)
        py = qw * gy - gw * qy - (gz * qx - gx * qz)
        pz = qw * gz - gw * qz - (gx * qy - gy * qx)
        n = sqrt(px * px + py * py + pz * pz)
        c = 2.0 * atan2(n, pw) / n if n > 1e-9 else 2.0 / pw
        dex = (k * c * px - az * ex + f[0]) * inv
        dey = (k * c * py - az * ey + f[1]) * inv
        dez = (k * c * pz - az * ez + f[2]) * inv
        # dq = 1/2 (0, eta) * q / tau
        hw = -0.5 * inv
        h = 0.5 * inv
        dqw = hw * (ex * qx + ey * qy + ez * qz)
        dqx = h * (qw * ex + ey * qz - ez * qy)
        dqy = h * (qw * ey + ez * qx - ex * qz)
        dqz = h * (qw * ez + ex * qy - ey * qx)
        return dqw, dqx, dqy, dqz, dex, dey, dez

    fl, gl = fs.tolist(), gs.tolist()
    for j, dt in enumerate(hs.tolist()):
        fj, gj = fl[j], gl[j]
        d = 0.5 * dt
        k1 = deriv(qw, qx, qy, qz, ex, ey, ez, gj[0], fj[0])
        k2 = deriv(qw + d * k1[0], qx + d * k1[1], qy + d * k1[2], qz + d * k1[3],
                   ex + d * k1[4], ey + d * k1[5], ez + d * k1[6], gj[1], fj[1])
        k3 = deriv(qw + d * k2[0], qx + d * k2[1], qy + d * k2[2], qz + d * k2[3],
                   ex + d * k2[4], ey + d * k2[5], ez + d * k2[6], gj[1], fj[1])
        k4 = deriv(qw + dt * k3[0], qx + dt * k3[1], qy + dt * k3[2], qz + dt * k3[3],
                   ex + dt * k3[4], ey + dt * k3[5], ez + dt * k3[6], gj[2], fj[2])
        s = dt / 6.0
        qw += s * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0])
        qx += s * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1])
        qy += s * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
        qz += s * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3])
        ex += s * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4])
        ey += s * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5])
        ez += s * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6])
        nq = 1.0 / sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        qw, qx, qy, qz = qw * nq, qx * nq, qy * nq, qz * nq
        out[j + 1] = (qw, qx, qy, qz, ex, ey, ez)
    return out


# --- persistence helpers (same file conventions as DMP.save) ---------------------------------




# --- pose: position and orientation on one phase --------------------------------------------
@dataclass(frozen=True, eq=False)
class PoseRollout:
    """A pose rollout: position and orientation rollouts on one time grid and one phase.

    Attributes
    ----------
    position : DMPRollout
        Positions, velocities, accelerations, shape (m, 3).
    orientation : QuaternionRollout
        Quaternions (m, 4), angular velocities and accelerations (m, 3).
    """

    position: DMPRollout
    orientation: QuaternionRollout

    @property
    def times(self) -> np.ndarray:
        """The common time grid, shape (m,) [s]."""
        return self.position.times

    @property
    def phases(self) -> np.ndarray:
        """The common phase ``s``, shape (m,)."""
        return self.position.phases  # type: ignore[return-value]

    def pose(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) or (m, 3) [m] and rotation (3, 3) or (m, 3, 3) at ``t`` [s]."""
        return self.position.position(t), self.orientation.rotation(t)

    def __repr__(self) -> str:
        t = self.times
        return f"PoseRollout({t.shape[0]} samples, t in [{t[0]:g}, {t[-1]:g}] s)"


@dataclass(frozen=True, eq=False)
class PoseDMP:
    """A position DMP and a quaternion DMP driven by ONE canonical system.

    Both share the canonical-system object (the orientation DMP's is replaced by the position
    DMP's, which must have the same ``alpha_s``), one ``tau`` and, in :meth:`rollout`, one
    ``t0``: position and orientation run on one time base, so temporal scaling stretches both
    together and ``rollout(...).position.phases`` equals ``.orientation.phases`` bit for bit.

    Parameters
    ----------
    position : DMP
        A discrete 3-D position DMP.
    orientation : QuaternionDMP
        The orientation DMP (same ``alpha_s`` and ``tau``).
    """

    position: DMP
    orientation: QuaternionDMP

    def __post_init__(self) -> None:
        if not isinstance(self.position, DMP) or self.position.kind != "discrete" \
                or self.position.n_dims != 3:
            raise InvalidParameterError(
                f"position must be a discrete 3-D DMP; got {self.position!r}")
        if not isinstance(self.orientation, QuaternionDMP):
            raise InvalidParameterError(
                f"orientation must be a QuaternionDMP; got {self.orientation!r}")
        if self.position.alpha_s != self.orientation.alpha_s:
            raise InvalidParameterError(
                "position and orientation must share one canonical system; alpha_s is "
                f"{self.position.alpha_s!r} and {self.orientation.alpha_s!r}")
        if self.position.tau != self.orientation.tau:
            raise InvalidParameterError(
                "position and orientation must share one time constant; tau is "
                f"{self.position.tau!r} and {self.orientation.tau!r}")
        if self.orientation.canonical is not self.position.canonical:
            object.__setattr__(self, "orientation",
                               self.orientation._copy_with(canonical=self.position.canonical))

    @classmethod
    def discrete(cls, n_basis: int = 50, alpha_z: float = 10.0, beta_z: float | None = None,
                 alpha_s: float = 1.0, *, tau: float = 1.0,
                 scaling: Scaling = "similarity") -> PoseDMP:
        """Position and orientation DMPs with the same basis, gains and phase, zero weights."""
        pos = DMP.discrete(3, n_basis, alpha_z, beta_z, alpha_s, tau=tau)
        ori = QuaternionDMP(pos.canonical, pos.forcing_term, pos.transformation,
                            np.zeros((3, pos.n_basis)), pos.tau, scaling=scaling)
        return cls(pos, ori)

    @property
    def canonical(self) -> CanonicalSystem:
        """The one canonical system of both DMPs."""
        return self.position.canonical

    @property
    def tau(self) -> float:
        """The common time constant [s]."""
        return self.position.tau

    def fit(self, t: npt.ArrayLike, positions: npt.ArrayLike, orientations: npt.ArrayLike,
            velocities: npt.ArrayLike | None = None,
            accelerations: npt.ArrayLike | None = None,
            angular_velocities: npt.ArrayLike | None = None,
            angular_accelerations: npt.ArrayLike | None = None, *,
            method: Method = "lstsq") -> PoseDMP:
        """Fit both DMPs to one pose demonstration sampled at ``t`` (one ``tau``).

        Parameters
        ----------
        t : array_like, shape (P,), [s]
            Sample times.
        positions : array_like, shape (P, 3), [m]
            Demonstrated positions; ``velocities``, ``accelerations`` optional, as :meth:`DMP.fit`.
        orientations : array_like, shape (P, 3, 3) or (P, 4)
            Demonstrated orientations; angular velocities and accelerations optional, as
            :meth:`QuaternionDMP.fit`.
        method : {"lstsq", "lwr"}
            Regression, for both.
        """
        pos = self.position.fit(t, positions, velocities, accelerations, method=method)
        ori = self.orientation.fit(t, orientations, angular_velocities, angular_accelerations,
                                   method=method)
        return PoseDMP(pos, ori)

    def rollout(self, times: npt.ArrayLike, *, start_position: npt.ArrayLike | None = None,
                goal_position: npt.ArrayLike | None = None,
                start_orientation: npt.ArrayLike | None = None,
                goal_orientation: npt.ArrayLike | None = None, tau: float | None = None,
                t0: float = 0.0, forcing_window: bool = True) -> PoseRollout:
        """Roll out position and orientation on one phase (one ``tau``, one ``t0``).

        Parameters are those of :meth:`DMP.rollout` and :meth:`QuaternionDMP.rollout`
        (orientations as (4,) quaternions or (3, 3) rotations); the defaults are the
        demonstration's.
        """
        tau_ = self.tau if tau is None else positive(tau, "tau")
        pos = self.position.rollout(times, start=start_position, goal=goal_position, tau=tau_,
                                    t0=t0, forcing_window=forcing_window)
        ori = self.orientation.rollout(pos.times, start=start_orientation,
                                       goal=goal_orientation, tau=tau_, t0=t0,
                                       forcing_window=forcing_window)
        return PoseRollout(pos, ori)

    def __repr__(self) -> str:
        return f"PoseDMP({self.position!r}, {self.orientation!r})"
