"""The mean of a ProMP as a trajectory, so that an impedance can follow it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..trajectory import Trajectory

if TYPE_CHECKING:
    from .promp import ProMP

__all__ = ["ProMPMean"]


@dataclass(frozen=True, eq=False)
class ProMPMean(Trajectory):
    """The mean of a :class:`ProMP` as a trajectory: position, velocity and acceleration.

    Times run from 0 to the ProMP's duration; before and after, the position is held and the
    derivatives are zero.
    """

    promp: ProMP

    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return self.promp.n_dims

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        return self.promp.mean(t, order)

    def __repr__(self) -> str:
        return f"ProMPMean({self.promp!r})"
