"""A recorded demonstration: time stamps and positions, each at its own pace.

A demonstration is what a motion tracker, a teleoperated arm or a tablet gives: samples at
irregular, strictly increasing times, one row of positions per sample, and possibly velocities
(and accelerations) measured alongside. Learners (``DMP.fit_many``, ``ProMP.fit``) take a list of
them, or of plain ``(t, y)`` pairs, through :func:`as_demonstrations`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .._validation import as_matrix, as_times, positive, readonly, real
from ..errors import InvalidParameterError, PrimitivesError, ShapeError

__all__ = ["Demonstration", "as_demonstrations", "DemonstrationLike"]


def _as_rows(x: npt.ArrayLike, name: str, m: int, n: int | None) -> np.ndarray:
    a = np.asarray(x, dtype=float) if not isinstance(x, np.ndarray) else x.astype(float)
    if a.ndim == 1:
        a = a[:, None]
    return as_matrix(a, name, (m, n))


@dataclass(frozen=True, eq=False, init=False)
class Demonstration:
    """One recorded movement: positions at strictly increasing (possibly irregular) times.

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing, finite time stamps [s], at least 2; they need not start at 0 nor
        be evenly spaced.
    positions : array_like, shape (m, n) or (m,)
        The recorded positions (a 1-D array is one dimension), finite.
    velocities, accelerations : array_like, shape (m, n), optional
        Measured derivatives, if the recording has them; learners estimate them otherwise.
    name : str
        A label used in messages and plots.

    Raises
    ------
    ShapeError
        Positions (or derivatives) do not have one row per time stamp.
    InvalidParameterError
        Times not strictly increasing, fewer than 2 samples, a non-finite value.

    Examples
    --------
    >>> import numpy as np
    >>> d = Demonstration([0.0, 0.1, 0.25, 0.4], [[0, 0], [1, 2], [2, 3], [3, 3]])
    >>> d.n_dims, d.duration
    (2, 0.4)
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray | None
    accelerations: np.ndarray | None
    name: str

    def __init__(self, times: npt.ArrayLike, positions: npt.ArrayLike,
                 velocities: npt.ArrayLike | None = None,
                 accelerations: npt.ArrayLike | None = None, name: str = "") -> None:
        t = as_times(times, "times", min_len=2)
        p = _as_rows(positions, "positions", t.shape[0], None)
        n = p.shape[1]
        v = None if velocities is None else _as_rows(velocities, "velocities", t.shape[0], n)
        a = (None if accelerations is None
             else _as_rows(accelerations, "accelerations", t.shape[0], n))
        for key, arr in (("times", t), ("positions", p), ("velocities", v),
                         ("accelerations", a)):
            object.__setattr__(self, key, None if arr is None else readonly(np.array(arr)))
        object.__setattr__(self, "name", "" if name is None else str(name))

    @property
    def n_dims(self) -> int:
        """Number of position dimensions ``n``."""
        return int(self.positions.shape[1])

    @property
    def n_samples(self) -> int:
        """Number of samples ``m``."""
        return int(self.times.shape[0])

    @property
    def start_time(self) -> float:
        """Time of the first sample [s]."""
        return float(self.times[0])

    @property
    def duration(self) -> float:
        """Time from the first to the last sample [s]."""
        return float(self.times[-1] - self.times[0])

    @property
    def phase(self) -> np.ndarray:
        """Normalised time ``(t - t_0) / duration`` in [0, 1], shape (m,)."""
        return readonly((self.times - self.times[0]) / self.duration)

    @property
    def start(self) -> np.ndarray:
        """First position, shape (n,)."""
        return self.positions[0]

    @property
    def goal(self) -> np.ndarray:
        """Last position, shape (n,)."""
        return self.positions[-1]

    def excursion(self) -> float:
        """Size of the movement: the diagonal of the box the positions span, same unit."""
        return float(np.linalg.norm(np.ptp(self.positions, axis=0)))

    def retimed(self, start_time: float = 0.0, duration: float | None = None) -> Demonstration:
        """The same movement starting at ``start_time`` [s] and lasting ``duration`` [s].

        Velocities and accelerations are scaled with the time (by ``1/c`` and ``1/c^2`` for a
        time stretch ``c``); ``retimed(0.0, 1.0)`` is the time-normalised demonstration.
        """
        d = self.duration if duration is None else positive(duration, "duration")
        start_time = real(start_time, "start_time")
        c = d / self.duration
        v = None if self.velocities is None else self.velocities / c
        a = None if self.accelerations is None else self.accelerations / c**2
        return Demonstration(start_time + self.phase * d, self.positions, v, a, self.name)

    def normalized(self) -> Demonstration:
        """The demonstration on normalised time: starting at 0 and lasting 1 s."""
        return self.retimed(0.0, 1.0)

    def select(self, keep: npt.ArrayLike | slice) -> Demonstration:
        """The samples that a boolean mask, an index array or a slice ``keep`` selects."""
        idx = keep if isinstance(keep, slice) else np.asarray(keep)
        if not isinstance(idx, slice) and idx.size == 0:
            idx = idx.astype(int)  # an empty selection: refused below as too few samples
        v = None if self.velocities is None else self.velocities[idx]
        a = None if self.accelerations is None else self.accelerations[idx]
        return Demonstration(self.times[idx], self.positions[idx], v, a, self.name)

    def __iter__(self) -> Any:
        """Unpack as ``t, y = demo``, like the ``(t, y)`` pairs it stands for."""
        return iter((self.times, self.positions))

    def __repr__(self) -> str:
        label = f"{self.name!r}, " if self.name else ""
        return (f"Demonstration({label}{self.n_samples} samples, {self.n_dims} dims, "
                f"t in [{self.times[0]:g}, {self.times[-1]:g}] s)")


DemonstrationLike = Demonstration | tuple[npt.ArrayLike, npt.ArrayLike]


def as_demonstrations(demos: Iterable[DemonstrationLike] | Demonstration, name: str = "demos",
                      n_dims: int | None = None, min_count: int = 1
                      ) -> tuple[Demonstration, ...]:
    """Validate demonstrations given as :class:`Demonstration` objects or ``(t, y)`` pairs.

    Parameters
    ----------
    demos : sequence of Demonstration or of (t, y) pairs, or one Demonstration
        ``t`` of shape (m_k,) [s] and ``y`` of shape (m_k, n) or (m_k,); each demonstration has
        its own number of samples, time stamps and duration.
    name : str
        The argument's name, for messages (``demos[2]: times must be strictly increasing``).
    n_dims : int, optional
        The required number of dimensions ``n``; all demonstrations must agree in any case.
    min_count : int
        The fewest demonstrations accepted.

    Returns
    -------
    tuple of Demonstration

    Raises
    ------
    InvalidParameterError, ShapeError
        Naming the demonstration (by index) and what is wrong with it.
    """
    if isinstance(demos, Demonstration):
        demos = [demos]
    if (isinstance(demos, np.ndarray | str | bytes | Mapping)
            or not isinstance(demos, Iterable)):
        raise InvalidParameterError(
            f"{name} must be a sequence of (t, y) pairs or Demonstrations; "
            f"got {type(demos).__name__}")
    out: list[Demonstration] = []
    for k, d in enumerate(demos):
        out.append(_one(d, f"{name}[{k}]"))
    if len(out) < min_count:
        raise InvalidParameterError(
            f"{name} needs at least {min_count} demonstration(s); got {len(out)}")
    dims = [d.n_dims for d in out]
    want = n_dims if n_dims is not None else (dims[0] if dims else None)
    for k, nk in enumerate(dims):
        if nk != want:
            raise ShapeError(f"{name}[{k}] has {nk} dimensions; expected {want} "
                             f"(dimensions of all: {dims})")
    return tuple(out)


def _one(d: object, where: str) -> Demonstration:
    if isinstance(d, Demonstration):
        return d
    if not isinstance(d, Sequence) or isinstance(d, str) or len(d) != 2:
        raise InvalidParameterError(
            f"{where} must be a Demonstration or a (t, y) pair; got {type(d).__name__}"
            + (f" of length {len(d)}" if isinstance(d, Sequence) else ""))
    try:
        return Demonstration(d[0], d[1])
    except PrimitivesError as exc:
        raise type(exc)(f"{where}: {exc}") from exc
