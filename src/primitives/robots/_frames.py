"""Shared parts of the two backends: the state, its per-update cache, the description."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .._validation import as_vector
from ..errors import UnknownNameError


class StateCache:
    """Holds the current state (read-only copies) and a dict of values computed for it."""

    def __init__(self, dof: int) -> None:
        self.dof = dof
        self.q = np.zeros(dof)
        self.dq = np.zeros(dof)
        self.q.setflags(write=False)
        self.dq.setflags(write=False)
        self.values: dict[object, np.ndarray] = {}

    def set(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        q = as_vector(q, "q", self.dof)
        dq = as_vector(dq, "dq", self.dof)
        q.setflags(write=False)
        dq.setflags(write=False)
        self.q, self.dq = q, dq
        self.values.clear()


    def set_unchecked(self, q: np.ndarray, dq: np.ndarray) -> None:
        """Copy a state known to be valid (from the simulator) without validating it."""
        q = q.copy()
        dq = dq.copy()
        q.setflags(write=False)
        dq.setflags(write=False)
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
    ``_torque_limits`` and ``_state`` (a :class:`StateCache`).
    """

    _n: int
    _names: tuple[str, ...]
    _frames: dict[str, int]
    _torque_limits: np.ndarray
    _state: StateCache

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
