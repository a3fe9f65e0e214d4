r"""Variable impedance: a task-space spring-damper whose gains follow schedules in time.

A gain schedule ``K(t)`` is either a :class:`Schedule` (a normalised Gaussian basis expansion
with bounds, what a learner adjusts) or any trajectory of gains (``n_dims`` 1: isotropic, 3:
diagonal, 9: a full matrix, row-major). The damping is either given the same way or follows from
a damping ratio ``zeta``:

* with a ``mass`` ``m`` [kg]: ``B(t) = 2 zeta sqrt(m K(t))`` (matrix square root for a full K);
* without one, from the robot's task-space inertia
  ``Lambda = (J_v M^{-1} J_v^T)^+`` (pseudo-inverse: a planar arm has no inertia along z), as
  ``B(t) = 2 zeta sqrt(k(t)) Lambda^{1/2}``; this needs an isotropic stiffness ``k(t) I``.
  ``Lambda^{1/2}`` is re-evaluated every ``inertia_every`` ticks (10 by default: over 10 ms
  the inertia of an arm moving at 1 rad/s changes by about 1 %, and the decomposition costs
  more than the rest of the tick).

The gains are checked on the run's tick grid when the impedance is bound: positive (definite)
at every tick, or an error names the first bad time. Every tick the bound impedance reports its
current gains as the signals ``"stiffness"`` and ``"damping"``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._cache import BoundedCache
from .._validation import as_vector, positive, readonly
from ..actions import BoundTaskAction, TaskSpaceAction
from ..errors import InvalidParameterError, ShapeError
from ..robots.protocol import Robot
from ..trajectory import Trajectory, as_trajectory
from .impedance import check_frame

__all__ = ["Schedule", "VariableTaskImpedance", "gain_samples"]

# The normalised basis of recent (schedule span, tick grid) pairs: a learning loop evaluates
# schedules with new weights on the same grid every episode (see Schedule.activations).
_ACTIVATIONS: BoundedCache[np.ndarray] = BoundedCache(8, 16 * 2**20)


@dataclass(frozen=True, eq=False, init=False)
class Schedule:
    r"""A bounded gain schedule: normalised Gaussian basis functions of time.

    .. math:: K(t) = \frac{\sum_i \phi_i(t) w_i}{\sum_i \phi_i(t)}, \qquad
              \phi_i(t) = \exp\left(-\tfrac12 \left(\frac{t - c_i}{\sigma}\right)^2\right)

    with ``N`` centres ``c_i`` evenly spread over ``[t0, t0 + duration]``, ``sigma`` half their
    spacing, and the time clamped to that span (the gain is held before and after it). ``K(t)``
    is a convex combination of the weights, so weights within ``bounds`` keep the gain within
    ``bounds`` at every time: weights outside are clipped to them.

    Parameters
    ----------
    n_basis : int
        Number of basis functions ``N``.
    value : float
        Initial value of every weight (a constant schedule), in the gain's unit (e.g. [N/m]).
    bounds : (float, float), optional
        ``(lower, upper)``, ``0 < lower <= upper`` (upper may be ``inf``); ``(0, inf)`` without
        the lower end when omitted, in which case weights must be positive.
    weights : array_like, shape (N,), optional
        The weights (instead of ``value``).
    t0, duration : float, [s]
        The span of the basis. An :class:`~primitives.learn.ImpedancePolicy` sets it to its
        movement's span.
    """

    weights: np.ndarray
    bounds: tuple[float, float]
    t0: float
    duration: float

    def __init__(self, n_basis: int = 8, value: float = 1.0,
                 bounds: tuple[float, float] | None = None, *,
                 weights: npt.ArrayLike | None = None, t0: float = 0.0,
                 duration: float = 1.0) -> None:
        if isinstance(n_basis, bool) or not isinstance(n_basis, int | np.integer) or n_basis < 1:
            raise InvalidParameterError(f"n_basis must be a positive integer; got {n_basis!r}")
        if bounds is None:
            lo, hi = 0.0, math.inf
        else:
            try:
                lo, hi = (float(b) for b in bounds)
            except (TypeError, ValueError):
                raise InvalidParameterError(
                    f"bounds must be a pair (lower, upper); got {bounds!r}") from None
            if not (0.0 < lo <= hi) or math.isnan(hi):
                raise InvalidParameterError(
                    f"bounds must satisfy 0 < lower <= upper; got {bounds!r}")
        w = np.full(int(n_basis), positive(value, "value")) if weights is None \
            else as_vector(weights, "weights", int(n_basis))
        w = np.clip(w, lo, hi)
        if np.any(w <= 0.0):
            raise InvalidParameterError(
                f"weights must be positive (give bounds to clip them); got minimum {w.min():g}")
        object.__setattr__(self, "weights", readonly(w))
        object.__setattr__(self, "bounds", (lo, hi))
        object.__setattr__(self, "t0", float(t0))
        object.__setattr__(self, "duration", positive(duration, "duration"))
        if not math.isfinite(self.t0):
            raise InvalidParameterError(f"t0 must be finite; got {t0!r}")

    @property
    def n_basis(self) -> int:
        """Number of basis functions ``N``."""
        return int(self.weights.shape[0])

    def activations(self, t: npt.ArrayLike) -> np.ndarray:
        """Normalised basis values ``phi_i(t) / sum_j phi_j(t)``, shape (m, N); rows sum to 1.

        Read-only. They depend on the span and the times, not on the weights: those of grids
        of 256 times or more are kept for the process (the last 8 grids, 16 MB at most), so a
        learning loop that evaluates new weights on the same tick grid skips the exponentials.
        """
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        if ta.shape[0] < 256 or ta.ndim != 1:
            return readonly(self._activations(ta))
        tb = ta.tobytes()
        key = (self.n_basis, self.t0, self.duration, tb)
        hit = _ACTIVATIONS.get(key)  # schedules may be evaluated in several threads at once
        if hit is not None:
            return hit
        out = readonly(self._activations(ta))
        _ACTIVATIONS.put(key, out, out.nbytes + len(tb))
        return out

    def _activations(self, ta: np.ndarray) -> np.ndarray:
        n = self.n_basis
        if n == 1:
            return np.ones((ta.shape[0], 1))
        c = self.t0 + self.duration * np.linspace(0.0, 1.0, n)
        sigma = 0.5 * self.duration / (n - 1)
        u = (np.clip(ta, c[0], c[-1])[:, None] - c[None, :]) / sigma
        e = -0.5 * u * u
        phi = np.exp(e - e.max(axis=1, keepdims=True))  # the largest is 1: never 0 / 0
        return phi / phi.sum(axis=1, keepdims=True)

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """The gain ``K(t)``: shape (m,) for ``m`` times, a 0-d array for a scalar ``t``."""
        out = self.activations(t) @ self.weights
        return out.reshape(np.shape(t))

    def with_weights(self, weights: npt.ArrayLike) -> Schedule:
        """The same schedule with new weights (clipped to the bounds)."""
        return Schedule(self.n_basis, bounds=self._bounds_arg(), weights=weights, t0=self.t0,
                        duration=self.duration)

    def spanning(self, t0: float, duration: float) -> Schedule:
        """The same weights over another span ``[t0, t0 + duration]`` [s]."""
        return Schedule(self.n_basis, bounds=self._bounds_arg(), weights=self.weights, t0=t0,
                        duration=duration)

    def _bounds_arg(self) -> tuple[float, float] | None:
        return None if self.bounds[0] == 0.0 else self.bounds

    def __repr__(self) -> str:
        w = ", ".join(f"{x:.4g}" for x in self.weights)
        return (f"Schedule(weights=[{w}], bounds=({self.bounds[0]:g}, {self.bounds[1]:g}), "
                f"t0={self.t0:g}, duration={self.duration:g})")


def _check_gain_source(x: object, name: str) -> float | Schedule | Trajectory:
    if isinstance(x, Schedule | Trajectory):
        if isinstance(x, Trajectory) and x.n_dims not in (1, 3, 9):
            raise ShapeError(f"{name} as a trajectory must have 1, 3 or 9 dimensions (isotropic, "
                             f"diagonal, full 3 x 3); got {x.n_dims}")
        return x
    if isinstance(x, int | float | np.floating | np.integer) and not isinstance(x, bool):
        return positive(x, name, allow_zero=name == "damping")
    raise InvalidParameterError(
        f"{name} must be a number, a Schedule or a Trajectory of gains; got {type(x).__name__}")


def gain_samples(source: float | Schedule | Trajectory, times: np.ndarray, name: str,
                 *, definite: bool = True) -> np.ndarray:
    """A gain on a tick grid: shape (m,) (isotropic), (m, 3) (diagonal) or (m, 3, 3).

    Raises
    ------
    InvalidParameterError
        The gain is not positive (definite) (``definite=False``: semi-definite) at some tick;
        the message names the first such time.
    """
    if isinstance(source, Schedule):
        g = source(times)
    elif isinstance(source, Trajectory):
        g = source.position(times)
        g = g[:, 0] if g.shape[1] == 1 else g if g.shape[1] == 3 else g.reshape(-1, 3, 3)
    else:
        g = np.full(times.shape[0], float(source))
    if g.ndim == 3:
        asym = np.abs(g - g.transpose(0, 2, 1)).max(axis=(1, 2))
        smallest = np.linalg.eigvalsh(0.5 * (g + g.transpose(0, 2, 1)))[:, 0]
        bad = (asym > 1e-9 * np.abs(g).max(axis=(1, 2))) | ~(smallest > 0 if definite
                                                             else smallest >= 0)
    else:
        bad = ~(g > 0) if definite else ~(g >= 0)
        bad = bad if g.ndim == 1 else bad.any(axis=1)
    if np.any(bad) or not np.all(np.isfinite(g)):
        k = int(np.argmax(bad | ~np.isfinite(g.reshape(g.shape[0], -1)).any(axis=1)))
        kind = "positive definite" if definite else "positive semi-definite"
        raise InvalidParameterError(
            f"{name} must be finite and {kind} at every tick; it is not at t = {times[k]:.4f} s "
            f"(value {g[k]})")
    return readonly(np.asarray(g, dtype=float))


def _inertia_sqrt(robot: Robot, frame: str) -> np.ndarray:
    """``Lambda^{1/2}`` at the robot's state (pseudo-inverse on the reachable directions)."""
    Jv = robot.jacobian(frame)[:3]
    A = Jv.dot(np.linalg.solve(robot.mass_matrix(), Jv.T))
    # LAPACK's dsyevd directly: numpy's eigh costs several times more on a 3 x 3 matrix
    # (imported here: importing primitives.eda stays free of scipy.linalg)
    from scipy.linalg.lapack import dsyevd

    w, V, _ = dsyevd(A)
    tol = 1e-10 * max(float(w[-1]), 1e-300)
    s = 1.0 / np.sqrt(np.maximum(w, tol))
    s[w <= tol] = 0.0
    return (V * s).dot(V.T)  # type: ignore[no-any-return]


def _as_matrices(g: np.ndarray) -> np.ndarray:
    """(m,), (m, 3) or (m, 3, 3) gains as (m, 3, 3) matrices."""
    if g.ndim == 1:
        return g[:, None, None] * np.eye(3)
    if g.ndim == 2:
        return g[:, :, None] * np.eye(3)
    return g


@dataclass(frozen=True, eq=False, init=False)
class VariableTaskImpedance(TaskSpaceAction):
    r"""Translational task-space impedance with gains that vary in time.

    .. math:: \tau = J_v(q)^T \left[K(t) (p_0(t) - p) + B(t) (\dot p_0(t) - J_v(q) \dot q)\right]

    Parameters
    ----------
    stiffness : float, Schedule or Trajectory
        ``K(t)`` [N/m]: a constant, a :class:`Schedule`, or a trajectory of gains (1, 3 or 9
        dimensions: isotropic, diagonal or full), positive (definite) at every tick.
    virtual : Trajectory or array_like, shape (3,)
        The virtual position ``p0(t)`` [m], world coordinates.
    damping : float, Schedule or Trajectory, optional
        ``B(t)`` [N s/m], positive semi-definite at every tick; if omitted it follows from
        ``damping_ratio``.
    damping_ratio : float
        ``zeta`` (1: critical damping), used when ``damping`` is omitted.
    mass : float, optional
        ``m`` [kg] for ``B = 2 zeta sqrt(m K)``; if omitted the robot's task-space inertia is
        used (isotropic stiffness only).
    inertia_every : int
        Ticks between evaluations of the task-space inertia (1: every tick).
    frame : str
        The frame the impedance acts on.
    """

    stiffness: float | Schedule | Trajectory
    virtual: Trajectory
    damping: float | Schedule | Trajectory | None
    damping_ratio: float
    mass: float | None
    frame: str
    inertia_every: int

    def __init__(self, stiffness: float | Schedule | Trajectory,
                 virtual: Trajectory | Sequence[float] | np.ndarray, *,
                 damping: float | Schedule | Trajectory | None = None,
                 damping_ratio: float = 1.0, mass: float | None = None,
                 frame: str = "ee", inertia_every: int = 10) -> None:
        object.__setattr__(self, "stiffness", _check_gain_source(stiffness, "stiffness"))
        object.__setattr__(self, "virtual", as_trajectory(virtual, "virtual", 3))
        object.__setattr__(self, "damping",
                           None if damping is None else _check_gain_source(damping, "damping"))
        object.__setattr__(self, "damping_ratio",
                           positive(damping_ratio, "damping_ratio", allow_zero=True))
        object.__setattr__(self, "mass", None if mass is None else positive(mass, "mass"))
        if not isinstance(frame, str):
            raise InvalidParameterError(f"frame must be a frame name; got {frame!r}")
        object.__setattr__(self, "frame", frame)
        if isinstance(inertia_every, bool) or not isinstance(inertia_every, int) \
                or inertia_every < 1:
            raise InvalidParameterError(
                f"inertia_every must be a positive integer; got {inertia_every!r}")
        object.__setattr__(self, "inertia_every", inertia_every)
        if damping is None and mass is None and isinstance(stiffness, Trajectory) \
                and stiffness.n_dims != 1:
            raise InvalidParameterError(
                "damping from the task-space inertia needs an isotropic stiffness; give "
                "damping= or mass=")

    def gains(self, times: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray | None]:
        """Stiffness and (unless it comes from the inertia) damping on a grid of times [s]."""
        ts = np.atleast_1d(np.asarray(times, dtype=float))
        K = gain_samples(self.stiffness, ts, "stiffness")
        if self.damping is not None:
            return K, gain_samples(self.damping, ts, "damping", definite=False)
        if self.mass is None:
            return K, None
        c = 2.0 * self.damping_ratio
        if K.ndim < 3:
            return K, readonly(c * np.sqrt(self.mass * K))
        w, V = np.linalg.eigh(self.mass * K)
        return K, readonly(c * np.einsum("kij,kj,klj->kil", V, np.sqrt(w), V))

    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Force [N] (and zero moment) on the frame, shape (6,), world axes."""
        check_frame(robot, self.frame)
        K, B = self.gains([float(t)])
        Km = _as_matrices(K)[0]
        if B is None:
            B0 = 2.0 * self.damping_ratio * np.sqrt(float(K[0])) * _inertia_sqrt(robot, self.frame)
        else:
            B0 = _as_matrices(B)[0]
        dp = self.virtual.position(t) - robot.frame_position(self.frame)
        dv = self.virtual.velocity(t) - robot.jacobian(self.frame)[:3] @ robot.dq
        return np.concatenate([Km @ dp + B0 @ dv, np.zeros(3)])

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Sample the virtual trajectory and the gains on the tick grid (checked there)."""
        check_frame(robot, self.frame)
        return _BoundVariable(self, robot, times)

    def __repr__(self) -> str:
        d = f"damping={self.damping!r}" if self.damping is not None else \
            f"damping_ratio={self.damping_ratio:g}" + \
            ("" if self.mass is None else f", mass={self.mass:g}")
        return (f"VariableTaskImpedance(stiffness={self.stiffness!r}, virtual={self.virtual!r}, "
                f"{d}, frame={self.frame!r})")


class _BoundVariable(BoundTaskAction):
    def __init__(self, z: VariableTaskImpedance, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.frame = robot, z.frame
        s = z.virtual.sample(times)
        self.x0, self.v0 = s.positions, s.velocities
        K, B = z.gains(times)
        self.K_signal = K
        self.K = _as_matrices(K)
        if B is None:
            self.c = 2.0 * z.damping_ratio * np.sqrt(K)
            B0 = np.zeros((3, 3))
            self.B: np.ndarray | None = None
        else:
            self.B = _as_matrices(B)
            B0 = B[0]
        self.B_signal = B
        self.signals = {"stiffness": K[0], "damping": B0}
        self._out = np.zeros(6)
        self._Bk = np.zeros((3, 3))
        self._every = z.inertia_every
        self._sqrt = np.zeros((3, 3))

    def current_damping(self, k: int) -> np.ndarray:
        """``B`` at tick ``k``, shape (3, 3) [N s/m]."""
        if self.B is not None:
            return self.B[k]
        if k % self._every == 0:
            self._sqrt = _inertia_sqrt(self.robot, self.frame)
        np.multiply(self.c[k], self._sqrt, out=self._Bk)
        return self._Bk

    def force(self, k: int, t: float) -> np.ndarray:
        r, f = self.robot, self.frame
        dp = self.x0[k] - r.frame_position(f)
        dv = self.v0[k] - r.jacobian(f)[:3].dot(r.dq)
        B = self.current_damping(k)
        self._out[:3] = self.K[k].dot(dp) + B.dot(dv)
        sig = self.signals
        sig["stiffness"] = self.K_signal[k]
        sig["damping"] = B if self.B_signal is None else self.B_signal[k]
        return self._out
