"""Canonical system of a DMP: the phase s(t) that drives the forcing term (paper, equation 1)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from .._validation import positive
from ..errors import InvalidParameterError

__all__ = ["CanonicalSystem"]

Kind = Literal["discrete", "rhythmic"]
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, eq=False)
class CanonicalSystem:
    r"""The phase variable shared by every dimension of a DMP.

    .. math::

        \tau \dot s = -\alpha_s s \quad \text{(discrete)}, \qquad
        \tau \dot s = 1 \quad \text{(rhythmic, } s \bmod 2\pi)

    The discrete phase starts at ``s = 1`` at the movement start ``t0`` and decays to 0; before
    ``t0`` it is held at 1. The rhythmic phase is ``(t - t0) / tau mod 2 pi`` (and 0 before t0).

    Parameters
    ----------
    kind : {"discrete", "rhythmic"}
        The kind of movement.
    alpha_s : float
        Decay rate of the discrete phase [-]; ignored by the rhythmic system.

    References
    ----------
    Paper, Eq. (1) (canonical system) and its closed-form solutions.
    """

    kind: Kind = "discrete"
    alpha_s: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in ("discrete", "rhythmic"):
            raise InvalidParameterError(
                f"kind must be one of ['discrete', 'rhythmic']; got {self.kind!r}"
            )
        object.__setattr__(self, "alpha_s", positive(self.alpha_s, "alpha_s"))

    @classmethod
    def discrete(cls, alpha_s: float = 1.0) -> CanonicalSystem:
        """The exponentially decaying phase of a discrete movement."""
        return cls("discrete", alpha_s)

    @classmethod
    def rhythmic(cls) -> CanonicalSystem:
        """The linearly growing (mod 2 pi) phase of a rhythmic movement."""
        return cls("rhythmic", 1.0)

    def phase(self, t: npt.ArrayLike, tau: float = 1.0, t0: float = 0.0) -> np.ndarray:
        """Closed-form phase at the times ``t``.

        Parameters
        ----------
        t : float or array_like, shape (m,), [s]
            Times.
        tau : float, [s]
            Time constant (discrete: duration of the movement; rhythmic: period / (2 pi)).
        t0 : float, [s]
            Start of the movement.

        Returns
        -------
        s : ndarray, shape of ``t``
            The phase [-]: in (0, 1] (discrete) or [0, 2 pi) (rhythmic).
        """
        tau = positive(tau, "tau")
        elapsed = np.maximum(np.asarray(t, dtype=float) - float(t0), 0.0)
        if self.kind == "discrete":
            return np.exp(-self.alpha_s / tau * elapsed)
        return np.mod(elapsed / tau, TWO_PI)

    def step(self, s: float, dt: float, tau: float = 1.0) -> float:
        """Advance the phase by ``dt`` [s] exactly (the ODE is linear)."""
        if self.kind == "discrete":
            return s * math.exp(-self.alpha_s * dt / tau)
        return math.fmod(s + dt / tau, TWO_PI)

    def __repr__(self) -> str:
        if self.kind == "discrete":
            return f"CanonicalSystem.discrete(alpha_s={self.alpha_s:g})"
        return "CanonicalSystem.rhythmic()"
