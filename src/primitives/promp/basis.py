r"""The ProMP basis: normalised Gaussians on the phase, optionally with a constant and a ramp.

.. math::

   b_i(s) = \frac{g_i(s)}{\sum_j g_j(s)}, \qquad
   g_i(s) = \exp\left(-\frac{(s - c_i)^2}{2 h}\right), \qquad s = t / T \in [0, 1],

with centres ``c_i`` evenly spaced on [0, 1] and width ``h`` = (spacing * ``width``)^2
(Paraschos et al. 2013, Sec. 2.2; 2018, Eq. 2). The derivatives with respect to the phase
are exact (no finite differences).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import positive
from ..errors import InvalidParameterError

__all__ = ["Basis", "OFFSETS"]

OFFSETS = ("none", "constant", "ramp")


@dataclass(frozen=True, eq=False)
class Basis:
    """Normalised Gaussian basis functions of the phase ``s`` in [0, 1].

    Parameters
    ----------
    n_basis : int
        Number of Gaussians ``K`` (>= 2).
    width : float
        Standard deviation of each Gaussian in units of the centre spacing (1.5 by default:
        wide enough that the normalised sum follows slopes without ripples).
    offset : {"none", "constant", "ramp"}
        Extra functions appended to the Gaussians: nothing, a constant 1 (a free offset), or a
        constant and the ramp ``s`` (a free offset and slope). They are not normalised.
    """

    n_basis: int
    width: float = 1.5
    offset: str = "none"

    def __post_init__(self) -> None:
        if (isinstance(self.n_basis, bool) or not isinstance(self.n_basis, int | np.integer)
                or self.n_basis < 2):
            raise InvalidParameterError(f"n_basis must be an integer >= 2; got {self.n_basis!r}")
        object.__setattr__(self, "n_basis", int(self.n_basis))
        object.__setattr__(self, "width", positive(self.width, "width"))
        if self.offset not in OFFSETS:
            raise InvalidParameterError(
                f"offset must be one of {list(OFFSETS)}; got {self.offset!r}")

    @property
    def size(self) -> int:
        """Number of functions per dimension: ``n_basis`` plus 0, 1 or 2 offset terms."""
        return self.n_basis + OFFSETS.index(self.offset)

    @property
    def centers(self) -> np.ndarray:
        """Centres ``c_i`` on [0, 1], shape (n_basis,)."""
        return np.linspace(0.0, 1.0, self.n_basis)

    @property
    def h(self) -> float:
        """The Gaussians' variance ``h`` in the phase."""
        return (self.width / (self.n_basis - 1)) ** 2

    def features(self, s: np.ndarray, order: int = 0) -> np.ndarray:
        """The basis or its ``order``-th derivative with respect to ``s``.

        Parameters
        ----------
        s : ndarray, shape (m,)
            Phases; outside [0, 1] the basis is held at the end (derivatives zero there).
        order : {0, 1, 2}

        Returns
        -------
        ndarray, shape (m, size)
        """
        s = np.asarray(s, dtype=float)
        inside = (s >= 0.0) & (s <= 1.0)
        sc = np.clip(s, 0.0, 1.0)
        h = self.h
        d = sc[:, None] - self.centers[None, :]
        # subtracting the smallest exponent avoids underflow of every g far from all centres
        e = -0.5 * d * d / h
        g = np.exp(e - e.max(axis=1, keepdims=True))
        S = g.sum(axis=1, keepdims=True)
        b = g / S
        if order == 0:
            out = b
        else:
            g1 = -d / h * g
            S1 = g1.sum(axis=1, keepdims=True)
            b1 = g1 / S - b * S1 / S
            if order == 1:
                out = b1
            elif order == 2:
                g2 = (d * d / h**2 - 1.0 / h) * g
                S2 = g2.sum(axis=1, keepdims=True)
                # differentiate b1 = (g1 - b S1) / S
                out = (g2 - b1 * S1 - b * S2) / S - b1 * S1 / S
            else:
                raise InvalidParameterError(f"order must be 0, 1 or 2; got {order!r}")
            out = np.where(inside[:, None], out, 0.0)
        extra = OFFSETS.index(self.offset)
        if extra:
            cols = [np.ones_like(sc) if order == 0 else np.zeros_like(sc)]
            if extra == 2:
                ramp = sc if order == 0 else (inside * 1.0 if order == 1 else np.zeros_like(sc))
                cols.append(ramp)
            out = np.column_stack([out, *cols])
        return out

    def __repr__(self) -> str:
        return f"Basis(n_basis={self.n_basis}, width={self.width:g}, offset={self.offset!r})"
