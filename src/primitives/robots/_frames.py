"""Shared helpers of the two backends: state checks and the per-update cache."""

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
