"""Forcing term of a DMP: normalised Gaussian or von Mises basis functions (paper Eqs. 2-3)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive, readonly
from ..errors import InvalidParameterError, ShapeError

__all__ = ["ForcingTerm", "default_centers", "default_widths"]

Kind = Literal["discrete", "rhythmic"]
#: Basis values of blocks of phases: ``(rows, basis indices, values (rows, indices))``.
Blocks = list[tuple[slice, np.ndarray, np.ndarray]]

#: Basis exponents are clipped here: exp(-300) ~ 5e-131 is zero next to the largest basis
#: value (1 after factoring it out) and keeps subnormal floats, 100x slower, out of the maths.
EXPONENT_FLOOR = -300.0


def default_centers(kind: Kind, n_basis: int, alpha_s: float = 1.0) -> np.ndarray:
    """The paper's centres: ``exp(-alpha_s (i-1)/(N-1))`` or ``2 pi (i-1)/N``, shape (N,)."""
    i = np.arange(n_basis, dtype=float)
    if kind == "discrete":
        return np.exp(-alpha_s * i / max(n_basis - 1, 1))
    return 2.0 * math.pi * i / n_basis


def default_widths(kind: Kind, centers: np.ndarray) -> np.ndarray:
    """The paper's widths: ``1/(c_{i+1}-c_i)^2`` with ``h_N = h_{N-1}``, or ``h_i = N``."""
    n = centers.shape[0]
    if kind == "rhythmic":
        return np.full(n, float(n))
    if n == 1:
        return np.ones(1)
    gaps = np.abs(np.diff(centers))
    with np.errstate(divide="ignore", over="ignore"):
        h = 1.0 / gaps**2
    if not np.all(np.isfinite(h)):
        raise InvalidParameterError(
            f"the default widths 1/(c_(i+1) - c_i)^2 overflow: {n} centres "
            f"exp(-alpha_s (i-1)/(N-1)) come closer than floating point resolves (smallest gap "
            f"{gaps.min():.3g}); use a smaller alpha_s or fewer basis functions, or give widths"
        )
    return np.append(h, h[-1])


@dataclass(frozen=True, eq=False, init=False)
class ForcingTerm:
    r"""Normalised radial basis functions of the phase, weighted per dimension.

    .. math::

        f_j(s) = \frac{\sum_i w_{ji} \phi_i(s)}{\sum_i \phi_i(s)} \, a_j(s), \qquad
        \phi_i(s) = \begin{cases} \exp(-h_i (s - c_i)^2) & \text{discrete (Gaussian)} \\
                                  \exp(h_i (\cos(s - c_i) - 1)) & \text{rhythmic (von Mises)}
                    \end{cases}

    with ``a_j = s (g_j - y_{0,j})`` (discrete) or ``a_j = r_j`` (rhythmic). The normalisation
    is computed with the largest exponent factored out, so it never divides 0 by 0 however far
    ``s`` is from every centre.

    Parameters
    ----------
    kind : {"discrete", "rhythmic"}
        Gaussian (discrete) or von Mises (rhythmic) basis.
    centers : array_like, shape (N,)
        Centres ``c_i`` (in phase units).
    widths : array_like, shape (N,)
        Positive widths ``h_i``.

    References
    ----------
    Paper, Eqs. (2)-(3) and the caption of Figure 4 (default centres and widths).
    """

    kind: Kind
    centers: np.ndarray
    widths: np.ndarray

    def __init__(self, kind: Kind, centers: npt.ArrayLike, widths: npt.ArrayLike) -> None:
        # Stored: read-only float arrays of shape (N,), the widths broadcast.
        object.__setattr__(self, "kind", kind)
        if self.kind not in ("discrete", "rhythmic"):
            raise InvalidParameterError(
                f"kind must be one of ['discrete', 'rhythmic']; got {self.kind!r}"
            )
        c = as_vector(centers, "centers")
        if c.shape[0] < 1:
            raise InvalidParameterError("centers needs at least one basis function")
        h = as_vector(widths, "widths", c.shape[0], broadcast=True)
        if np.any(h <= 0):
            raise InvalidParameterError(f"widths must be positive; got minimum {h.min()!r}")
        object.__setattr__(self, "centers", readonly(c.copy()))
        object.__setattr__(self, "widths", readonly(h.copy()))

    @classmethod
    def gaussian(cls, n_basis: int = 50, alpha_s: float = 1.0,
                 centers: npt.ArrayLike | None = None,
                 widths: npt.ArrayLike | None = None) -> ForcingTerm:
        """Gaussian basis with the paper's default centres and widths (each overridable)."""
        n = _count(n_basis)
        c = default_centers("discrete", n, positive(alpha_s, "alpha_s")) if centers is None \
            else as_vector(centers, "centers", n)
        h = default_widths("discrete", c) if widths is None else widths
        return cls("discrete", c, h)

    @classmethod
    def von_mises(cls, n_basis: int = 50, centers: npt.ArrayLike | None = None,
                  widths: npt.ArrayLike | float | None = None) -> ForcingTerm:
        """Von Mises basis with the paper's defaults ``c_i = 2 pi (i-1)/N``, ``h_i = N``."""
        n = _count(n_basis)
        c = default_centers("rhythmic", n) if centers is None else as_vector(centers, "centers", n)
        h = default_widths("rhythmic", c) if widths is None else widths
        return cls("rhythmic", c, h)

    @property
    def n_basis(self) -> int:
        """Number of basis functions ``N``."""
        return int(self.centers.shape[0])

    def _exponents(self, s: np.ndarray) -> np.ndarray:
        d = s[:, None] - self.centers
        e = -self.widths * d * d if self.kind == "discrete" else self.widths * (np.cos(d) - 1.0)
        return e

    def basis(self, s: npt.ArrayLike) -> np.ndarray:
        """Unnormalised basis values ``phi_i(s)``, shape (m, N) for ``m`` phases."""
        e = self._exponents(np.atleast_1d(np.asarray(s, dtype=float)))
        # below exp(-300) a basis value is numerically zero next to the others; clipping keeps
        # subnormal numbers (100x slower arithmetic) out of the regression
        return np.exp(np.maximum(e, EXPONENT_FLOOR, out=e), out=e)

    def normalized_basis(self, s: npt.ArrayLike) -> np.ndarray:
        """``phi_i(s) / sum_k phi_k(s)``, shape (m, N); rows sum to one."""
        e = self._exponents(np.atleast_1d(np.asarray(s, dtype=float)))
        e -= e.max(axis=1, keepdims=True)
        np.maximum(e, EXPONENT_FLOOR, out=e)
        np.exp(e, out=e)
        e /= e.sum(axis=1, keepdims=True)
        return e

    def design_matrix(self, s: npt.ArrayLike) -> np.ndarray:
        """Regressors of the weights, shape (m, N): the normalised basis, times ``s`` if discrete.

        The forcing term of dimension ``j`` is ``design_matrix(s) @ w_j * scale_j``, with
        ``scale_j = g_j - y0_j`` (discrete) or ``r_j`` (rhythmic).
        """
        s = np.atleast_1d(np.asarray(s, dtype=float))
        x = self.normalized_basis(s)
        if self.kind == "discrete":
            x *= s[:, None]
        return x

    def __call__(self, s: npt.ArrayLike, weights: npt.ArrayLike,
                 scale: npt.ArrayLike = 1.0) -> np.ndarray:
        """Forcing term at the phases ``s``.

        Parameters
        ----------
        s : array_like, shape (m,)
            Phases.
        weights : array_like, shape (n, N)
            One row of weights per dimension.
        scale : float or array_like, shape (n,)
            ``g - y0`` (discrete) or the amplitude ``r`` (rhythmic), per dimension.

        Returns
        -------
        f : ndarray, shape (m, n)
        """
        w = np.asarray(weights, dtype=float)
        if w.ndim != 2 or w.shape[1] != self.n_basis:
            raise ShapeError(f"weights must have shape (n, {self.n_basis}); got {w.shape}")
        return self.design_matrix(s) @ w.T * np.asarray(scale, dtype=float)

    def evaluate_fast(self, s: np.ndarray, weights_with_ones: np.ndarray,
                      blocks: Blocks | None = None, out: np.ndarray | None = None
                      ) -> np.ndarray:
        """Forcing on many phases with matrix products and one exp (internal, for rollouts).

        ``weights_with_ones`` is ``[[w * scale]; [1, ..., 1]]`` transposed, shape (N, n + 1);
        returns shape (m, n), written into ``out`` when given. ``blocks`` are
        :meth:`exponentials` of ``s`` (computed here when None; the result is the same bit
        for bit).
        """
        m = s.shape[0]
        n = weights_with_ones.shape[1] - 1
        if out is None:
            out = np.empty((m, n))
        for sl, idx, e in self.exponentials(s) if blocks is None else blocks:
            num = e @ weights_with_ones[idx]
            den = num[:, -1]
            if self.kind == "discrete":
                sd = s[sl] / den
                # column by column up to 6 columns: a broadcast over the strided columns is
                # slower there (1500 rows: 3.4 against 15 us at 2, 15 against 17 at 6; at 7
                # and 8 the broadcast wins, 17 against 19 and 22 against 23 us)
                if n <= 6:
                    for j in range(n):
                        np.multiply(num[:, j], sd, out=out[sl, j])
                else:
                    np.multiply(num[:, :-1], sd[:, None], out=out[sl])
            else:
                np.divide(num[:, :-1], den[:, None], out=out[sl])
        return out

    def exponentials(self, s: np.ndarray) -> Blocks:
        """The basis values of :meth:`evaluate_fast` at the phases ``s`` (internal).

        A list of ``(rows, basis indices, values)``: the largest exponent of each row is
        factored out (estimated from the nearest centres), so no row underflows to 0/0. For
        Gaussian bases the phases are processed in blocks, each with only the basis functions
        whose exponent comes within 40 of the block's largest (the others are below 1e-17 of
        it: zero in doubles). They do not depend on the weights: a rollout keeps them for its
        grid (``primitives.dmp.rollout``).
        """
        m = s.shape[0]
        if self.kind == "rhythmic":
            idx = np.arange(self.n_basis)
            return [(slice(0, m), idx, self._exp_block(s, idx))]
        order = np.argsort(self.centers)
        cs, hs = self.centers[order], self.widths[order]
        reach = np.sqrt(40.0 / hs)
        lo_edge, hi_edge = cs - reach, cs + reach
        block = 512
        out = []
        for i in range(0, m, block):
            sb = s[i:i + block]
            smin, smax = float(sb.min()), float(sb.max())
            keep = (hi_edge >= smin) & (lo_edge <= smax)
            # always keep the neighbours of the range, so the normalisation never sees zero
            j0 = max(int(np.searchsorted(cs, smin)) - 1, 0)
            j1 = min(int(np.searchsorted(cs, smax)) + 1, cs.shape[0])
            keep[j0:j1] = True
            idx = order[keep]
            out.append((slice(i, i + sb.shape[0]), idx, self._exp_block(sb, idx)))
        return out

    def _exp_block(self, s: np.ndarray, idx: np.ndarray) -> np.ndarray:
        m = s.shape[0]
        c, h = self.centers[idx], self.widths[idx]
        feats = np.empty((m, 4))
        feats[:, 0] = 1.0
        if self.kind == "discrete":
            # -h (s - c)^2 = [1, s, s^2] @ [-h c^2, 2 h c, -h], minus a per-row shift
            coef = np.stack([-h * c * c, 2.0 * h * c, -h, np.ones(c.shape[0])])
            feats[:, 1] = s
            feats[:, 2] = s * s
            if c.shape[0] > 1:
                order = np.argsort(c)
                cs = c[order]
                j = np.clip(np.searchsorted(cs, s), 1, cs.shape[0] - 1)
                lo, hi = order[j - 1], order[j]
                shift = np.maximum(-h[lo] * (s - c[lo]) ** 2, -h[hi] * (s - c[hi]) ** 2)
            else:
                shift = -h[0] * (s - c[0]) ** 2
        else:
            coef = np.stack([-h, h * np.cos(c), h * np.sin(c), np.ones(c.shape[0])])
            feats[:, 1] = np.cos(s)
            feats[:, 2] = np.sin(s)
            shift = np.zeros(m)  # von Mises exponents are >= -2 h; fine unless h is huge
            if h.max() > 300.0:
                shift = (h * (np.cos(s[:, None] - c) - 1.0)).max(axis=1)
        feats[:, 3] = -shift
        e = feats @ coef
        np.maximum(e, EXPONENT_FLOOR, out=e)
        np.exp(e, out=e)
        return e

    def __repr__(self) -> str:
        name = "gaussian" if self.kind == "discrete" else "von_mises"
        return f"ForcingTerm.{name}(n_basis={self.n_basis})"


def _count(n_basis: object) -> int:
    if isinstance(n_basis, bool) or not isinstance(n_basis, int | np.integer) or n_basis < 1:
        raise InvalidParameterError(f"n_basis must be a positive integer; got {n_basis!r}")
    return int(n_basis)
