"""Shared parts of the backends: the state, its per-update cache, the description.

Every backend caches what it computes for the current state in one :class:`Values` table, a
dict whose missing entries are computed on first read (``__missing__``). A quantity is read as
``self._values["J", frame]`` or ``self._values["M"]``: a hit costs one dict look-up, a miss
calls the backend's ``_compute(key)`` once; :meth:`StateCache.set` empties the table.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Hashable
from typing import Any

import numpy as np
import numpy.typing as npt

from .._validation import as_vector
from ..errors import UnknownNameError


class Values(dict):  # type: ignore[type-arg]
    """Values computed for one state; a missing key is computed by ``compute(key)`` and kept."""

    __slots__ = ("compute",)

    def __init__(self, compute: Callable[[Hashable], Any]) -> None:
        super().__init__()
        self.compute = compute

    def __missing__(self, key: Hashable) -> Any:
        value = self[key] = self.compute(key)
        return value


def readonly_result(a: np.ndarray) -> np.ndarray:
    """Mark a cached result read-only: every caller of this tick shares it."""
    a.setflags(write=False)
    return a


class StateCache:
    """The current state (read-only arrays) and the :class:`Values` computed for it."""

    def __init__(self, dof: int, compute: Callable[[Hashable], Any]) -> None:
        self.dof = dof
        self.q = readonly_result(np.zeros(dof))
        self.dq = readonly_result(np.zeros(dof))
        self.values = Values(compute)

    def set(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        """Validate and copy a state given by a caller."""
        q = as_vector(q, "q", self.dof)
        dq = as_vector(dq, "dq", self.dof)
        self.adopt(readonly_result(q), readonly_result(dq))

    def set_unchecked(self, q: np.ndarray, dq: np.ndarray) -> None:
        """Copy a state known to be valid (from the simulator) without validating it."""
        self.adopt(readonly_result(q.copy()), readonly_result(dq.copy()))

    def adopt(self, q: np.ndarray, dq: np.ndarray) -> None:
        """Take read-only arrays that nobody changes afterwards (a simulation's record rows)."""
        self.q, self.dq = q, dq
        self.values.clear()


def check_frame(frame: str, frames: dict[str, int]) -> int:
    """Index of ``frame``, or an error listing the frames that exist."""
    try:
        return frames[frame]
    except (KeyError, TypeError):
        raise UnknownNameError("frame", str(frame), frames) from None


class BackendBase:
    """The description and state properties both backends share.

    Subclasses set ``_n`` (dof), ``_names`` (joint names), ``_frames`` (name -> id),
    ``_torque_limits``, ``_state`` (a :class:`StateCache`) and ``_values`` (its table).
    State-free queries (forward kinematics at a given ``q``) compute in a scratch buffer under
    ``_scratch_lock``, so threads sharing one model do not interleave in it.
    """

    _n: int
    _names: tuple[str, ...]
    _frames: dict[str, int]
    _torque_limits: np.ndarray
    _state: StateCache
    _values: Values
    _scratch_lock: threading.Lock

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self._n

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in the order of ``q``."""
        return self._names

    @property
    def frames(self) -> tuple[str, ...]:
        """Frame names accepted by the frame queries."""
        return tuple(self._frames)

    @property
    def torque_limits(self) -> np.ndarray:
        """Actuator limits, shape (n,) [N m] (``inf`` when unlimited)."""
        return self._torque_limits

    @property
    def q(self) -> np.ndarray:
        """Current joint positions, shape (n,), read-only."""
        return self._state.q

    @property
    def dq(self) -> np.ndarray:
        """Current joint velocities, shape (n,), read-only."""
        return self._state.dq

    def _compute(self, key: Hashable) -> Any:
        """Compute one entry of the table: ``(kind, frame)`` or a plain name."""
        if isinstance(key, tuple):
            kind, frame = key
            return self._per_frame[kind](self, frame)  # type: ignore[attr-defined]
        return self._whole[key](self)  # type: ignore[attr-defined]
