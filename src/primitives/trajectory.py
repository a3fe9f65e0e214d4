"""Trajectories: position, velocity and acceleration at any time, closed under ``+``.

A :class:`Trajectory` is what an impedance follows (a virtual trajectory) and what a tracking
controller tracks (a desired trajectory). Submovements, oscillations, DMP rollouts and constants
are all trajectories, so they add up: ``sub1 + sub2 + osc``.

Conventions: times in seconds; ``position(t)`` returns shape ``(n,)`` for a scalar ``t`` and
``(m, n)`` for an array of ``m`` times; velocity and acceleration likewise.
"""

from __future__ import annotations

import abc
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ._algebra import Superposable, flatten, sum_repr, sum_terms
from ._validation import as_matrix, as_real_array, as_times, as_vector, readonly
from .errors import InvalidParameterError, ShapeError

__all__ = ["Trajectory", "TrajectorySum", "SampledTrajectory", "Constant"]


class Trajectory(Superposable, abc.ABC):
    """A smooth map from time to position, with its first two derivatives.

    Subclasses implement :meth:`_evaluate` on 1-D time arrays; the public methods handle scalar
    times and validation. Trajectories superpose: ``a + b``, ``2.0 * a``, ``sum([a, b, c])``
    give a :class:`~primitives.trajectory.TrajectorySum` whose position, velocity and
    acceleration are the sums.
    """

    @property
    @abc.abstractmethod
    def n_dims(self) -> int:
        """Number of dimensions ``n`` of the position."""

    @abc.abstractmethod
    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        """Derivative of order 0, 1 or 2 at the times ``t`` (shape (m,)), as shape (m, n)."""

    def _call(self, t: npt.ArrayLike, order: int) -> np.ndarray:
        ta = t if type(t) is float else as_real_array(t, "t", finite=False)
        if np.ndim(ta) > 1:
            raise ShapeError(
                f"t must be a scalar or a 1-D array of times; got shape {np.shape(ta)}")
        if not np.all(np.isfinite(ta)):
            raise InvalidParameterError(f"t must be finite; got {ta!r}")
        ta = np.asarray(ta, dtype=float)
        out = self._evaluate(np.atleast_1d(ta), order)
        return out[0] if ta.ndim == 0 else out

    def position(self, t: npt.ArrayLike) -> np.ndarray:
        """Position at ``t`` [s]: shape (n,) for scalar ``t``, (m, n) for ``m`` times."""
        return self._call(t, 0)

    def velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Velocity at ``t`` [s]: shape (n,) or (m, n)."""
        return self._call(t, 1)

    def acceleration(self, t: npt.ArrayLike) -> np.ndarray:
        """Acceleration at ``t`` [s]: shape (n,) or (m, n)."""
        return self._call(t, 2)

    def sample(self, times: npt.ArrayLike) -> SampledTrajectory:
        """Evaluate once on a time grid; the result looks values up by index in a run."""
        ts = as_times(times, "times")
        return SampledTrajectory(
            ts, self._evaluate(ts, 0), self._evaluate(ts, 1), self._evaluate(ts, 2)
        )


@dataclass(frozen=True, eq=False)
class TrajectorySum(Trajectory):
    """Weighted sum of trajectories: position, velocity and acceleration add up.

    Parameters
    ----------
    terms : sequence of Trajectory
        The summands, all of the same dimension.
    weights : sequence of float, optional
        One weight per term; ones by default.
    """

    terms: tuple[Trajectory, ...]
    weights: tuple[float, ...] = field(default=())

    def __post_init__(self) -> None:
        terms, weights = sum_terms(self.terms, self.weights, Trajectory)
        if not terms:
            raise InvalidParameterError("a TrajectorySum needs at least one term")
        dims = {tr.n_dims for tr in terms}
        if len(dims) != 1:
            raise ShapeError(
                f"trajectories of different dimensions cannot be added: {[t.n_dims for t in terms]}"
            )
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "weights", weights)

    @classmethod
    def of(cls, *items: Trajectory) -> TrajectorySum:
        """Sum of the items, flattening nested sums."""
        return cls(*flatten(cls, [(1.0, item) for item in items]))

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return self.terms[0].n_dims

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        out = self.weights[0] * self.terms[0]._evaluate(t, order)
        for w, term in zip(self.weights[1:], self.terms[1:]):
            out = out + w * term._evaluate(t, order)
        return out

    def __iter__(self) -> Iterator[Trajectory]:
        return iter(self.terms)

    def __len__(self) -> int:
        return len(self.terms)

    def __repr__(self) -> str:
        return sum_repr(self.terms, self.weights)


def _reshaped(x: npt.ArrayLike, name: str, shape: tuple[int, ...]) -> np.ndarray:
    a = as_real_array(x, name)
    if a.size != int(np.prod(shape)):
        raise ShapeError(f"{name} must have shape {shape}; got shape {a.shape}")
    return a.reshape(shape)


@dataclass(frozen=True, eq=False, init=False)
class SampledTrajectory(Trajectory):
    """A trajectory given by samples on a time grid (a DMP rollout, a recording).

    Between samples the position is a cubic Hermite interpolant of position and velocity, the
    velocity one of velocity and acceleration, and the acceleration is linear. At a grid time the
    stored samples are returned exactly. Outside the grid the position is held at the nearest
    end and velocity and acceleration are zero.

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing sample times [s].
    positions, velocities, accelerations : array_like, shape (m, n)
        Samples; velocities and accelerations default to finite differences.

    All four are stored as read-only float arrays, velocities and accelerations always present.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray

    def __init__(self, times: npt.ArrayLike, positions: npt.ArrayLike,
                 velocities: npt.ArrayLike | None = None,
                 accelerations: npt.ArrayLike | None = None) -> None:
        t = as_times(times, "times", min_len=2)
        p = as_real_array(positions, "positions")
        if p.ndim == 1:
            p = p[:, None]
        p = as_matrix(p, "positions", (t.shape[0], None))
        v = (np.gradient(p, t, axis=0) if velocities is None
             else as_matrix(_reshaped(velocities, "velocities", p.shape), "velocities", p.shape))
        a = (np.gradient(v, t, axis=0) if accelerations is None
             else as_matrix(_reshaped(accelerations, "accelerations", p.shape), "accelerations",
                            p.shape))
        for name, arr in (("times", t), ("positions", p), ("velocities", v), ("accelerations", a)):
            object.__setattr__(self, name, readonly(np.array(arr, dtype=float)))

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return int(self.positions.shape[1])

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        ts = self.times
        y0 = (self.positions, self.velocities, self.accelerations)[order]
        if order == 2:
            out = np.empty((t.shape[0], y0.shape[1]))
            for j in range(y0.shape[1]):
                out[:, j] = np.interp(t, ts, y0[:, j])
        else:
            y1 = (self.velocities, self.accelerations)[order]
            i = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, ts.shape[0] - 2)
            h = ts[i + 1] - ts[i]
            u = np.clip((t - ts[i]) / h, 0.0, 1.0)[:, None]
            h = h[:, None]
            h00 = 2 * u**3 - 3 * u**2 + 1
            h10 = u**3 - 2 * u**2 + u
            h01 = -2 * u**3 + 3 * u**2
            h11 = u**3 - u**2
            out = h00 * y0[i] + h10 * h * y1[i] + h01 * y0[i + 1] + h11 * h * y1[i + 1]
        outside = (t < ts[0]) | (t > ts[-1])
        if np.any(outside):
            if order == 0:
                out[t < ts[0]] = y0[0]
                out[t > ts[-1]] = y0[-1]
            else:
                out[outside] = 0.0
        return out

    def sample(self, times: npt.ArrayLike) -> SampledTrajectory:
        """Return self when ``times`` is this grid, else evaluate on ``times``."""
        ts = as_real_array(times, "times", finite=False)
        if ts.shape == self.times.shape and np.array_equal(ts, self.times):
            return self
        return super().sample(ts)

    def __repr__(self) -> str:
        return (f"SampledTrajectory({self.times.shape[0]} samples, {self.n_dims} dims, "
                f"t in [{self.times[0]:g}, {self.times[-1]:g}] s)")


@dataclass(frozen=True, eq=False)
class Constant(Trajectory):
    """A constant position (a posture): zero velocity and acceleration.

    Parameters
    ----------
    value : array_like, shape (n,)
        The position.
    """

    value: np.ndarray

    def __post_init__(self) -> None:
        v = np.atleast_1d(as_real_array(self.value, "value"))
        if v.ndim != 1 or v.shape[0] == 0:
            raise ShapeError(
                f"value must be a number or shape (n,) with n >= 1; got shape {v.shape}")
        object.__setattr__(self, "value", readonly(as_vector(v, "value")))

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return int(self.value.shape[0])

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        if order == 0:
            return np.broadcast_to(self.value, (t.shape[0], self.n_dims)).copy()
        return np.zeros((t.shape[0], self.n_dims))

    def __repr__(self) -> str:
        return f"Constant({np.array2string(self.value, precision=4, separator=', ')})"


def as_trajectory(x: Trajectory | Sequence[float] | np.ndarray, name: str,
                  n: int | None = None) -> Trajectory:
    """Accept a trajectory or a constant position, and check its dimension."""
    if isinstance(x, Trajectory):
        tr = x
    else:
        a = np.atleast_1d(as_real_array(x, name))
        if a.ndim != 1 or a.shape[0] == 0:
            want = f"({n},)" if n is not None else "(n,) with n >= 1"
            raise ShapeError(f"{name} must be a Trajectory or a position of shape {want}; "
                             f"got shape {a.shape}")
        tr = Constant(a)
    if n is not None and tr.n_dims != n:
        raise ShapeError(f"{name} must have {n} dimensions; got {tr.n_dims}")
    return tr


Trajectory._KIND = Trajectory
Trajectory._SUM = TrajectorySum
