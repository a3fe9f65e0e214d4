r"""Oscillations: periodic virtual trajectories (sinusoids, circles, Fourier series).

.. math:: x_{0,i}(t) = c_i + A_i \sin(\omega_i t + \varphi_i)

A circle in a plane is two such sinusoids a quarter period apart (:meth:`Oscillation.circle`);
a general periodic shape is a truncated Fourier series (:class:`FourierSeries`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import (
    as_matrix,
    as_real_array,
    as_times,
    as_vector,
    integer,
    positive,
    readonly,
    real,
)
from ..errors import InvalidParameterError, ShapeError
from ..trajectory import Trajectory
from ._format import fmt as _fmt

__all__ = ["Oscillation", "FourierSeries"]



#: Largest angular frequency accepted [rad/s]: ``frequency * t`` stays far from overflow.
MAX_FREQUENCY = 1e100


def _frequency(x: object) -> float:
    w = positive(x, "frequency")
    if w > MAX_FREQUENCY:
        raise InvalidParameterError(
            f"frequency must be at most {MAX_FREQUENCY:g} rad/s; got {w:g}")
    return w


def _broadcast(values: dict[str, npt.ArrayLike]) -> dict[str, np.ndarray]:
    arrays = {k: np.atleast_1d(as_real_array(v, k)) for k, v in values.items()}
    for k, a in arrays.items():
        if a.ndim != 1:
            raise ShapeError(f"{k} must be a scalar or have shape (n,); got shape {a.shape}")
    try:
        n = np.broadcast_shapes(*(a.shape for a in arrays.values()))[0]
    except ValueError:
        shapes = {k: a.shape for k, a in arrays.items()}
        raise ShapeError(f"oscillation parameters must have matching shapes; got {shapes}"
                         ) from None
    return {k: readonly(as_vector(np.broadcast_to(a, (n,)).copy(), k)) for k, a in arrays.items()}


@dataclass(frozen=True, eq=False, init=False)
class Oscillation(Trajectory):
    """A sinusoid per dimension: ``offset + amplitude * sin(frequency * t + phase)``.

    Scalars broadcast to the common dimension ``n`` of the array arguments.

    Parameters
    ----------
    amplitude : float or array_like, shape (n,)
        Amplitude ``A`` (position units).
    frequency : float or array_like, shape (n,)
        Angular frequency ``omega`` [rad/s], positive.
    phase : float or array_like, shape (n,)
        Phase ``phi`` [rad] at ``t = 0``.
    offset : float or array_like, shape (n,)
        Centre ``c`` of the oscillation.

    Raises
    ------
    ShapeError, InvalidParameterError
        Mismatched shapes, non-finite values, a non-positive frequency.

    Examples
    --------
    The joint-space rhythm of the paper's example 5:

    >>> osc = Oscillation(amplitude=[0.1, 0.3], frequency=np.pi, offset=[0.5, 0.5])
    >>> osc.position(0.5).round(3).tolist()
    [0.6, 0.8]
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray
    offset: np.ndarray

    def __init__(self, amplitude: npt.ArrayLike, frequency: npt.ArrayLike,
                 phase: npt.ArrayLike = 0.0, offset: npt.ArrayLike = 0.0) -> None:
        arrays = _broadcast({"amplitude": amplitude, "frequency": frequency,
                             "phase": phase, "offset": offset})
        f = arrays["frequency"]
        if np.any(f <= 0.0) or np.any(f > MAX_FREQUENCY):
            raise InvalidParameterError(
                f"frequency must be positive and at most {MAX_FREQUENCY:g} [rad/s]; "
                f"got {f.tolist()}")
        for k, a in arrays.items():
            object.__setattr__(self, k, a)

    @classmethod
    def circle(cls, center: npt.ArrayLike, radius: float, frequency: float, phase: float = 0.0,
               *, axes: npt.ArrayLike | None = None) -> Oscillation:
        r"""Return a constant-speed circle, counter-clockwise from ``axes[0]`` to ``axes[1]``.

        .. math:: p_0(t) = c + r\,(u \cos(\omega t + \varphi) + v \sin(\omega t + \varphi))

        The paper's Eq. (circular trajectory) is ``phase = 0``: it starts at ``c + r u``. The
        task-space circle of example 5, ``(0, sqrt 2) + 0.5 (-sin pi t, cos pi t)``, starts at
        the top: ``phase = pi / 2``.

        Parameters
        ----------
        center : array_like, shape (n,)
            Centre ``c``, ``n >= 2``.
        radius : float
            Radius ``r`` > 0.
        frequency : float
            Angular frequency ``omega`` [rad/s] > 0; the period is ``2 pi / omega``.
        phase : float
            Angle [rad] at ``t = 0``, measured from ``u`` towards ``v``.
        axes : array_like, shape (2, n), optional
            Orthonormal ``u`` and ``v`` spanning the plane; the first two coordinate axes by
            default. Swap them to run clockwise.
        """
        c = as_vector(center, "center")
        if c.shape[0] < 2:
            raise ShapeError(f"center must have at least 2 dimensions; got shape {c.shape}")
        r = positive(radius, "radius")
        if axes is None:
            uv = np.eye(2, c.shape[0])
        else:
            uv = as_matrix(axes, "axes", (2, c.shape[0]))
            if not np.allclose(uv @ uv.T, np.eye(2), atol=1e-9):
                raise InvalidParameterError("axes must be two orthonormal vectors")
        u, v = uv
        # per coordinate: r (u cos th + v sin th) = A sin(th + phi), A = r |(u, v)|,
        # phi = atan2(u, v)
        return cls(amplitude=r * np.hypot(u, v), frequency=_frequency(frequency),
                   phase=np.arctan2(u, v) + real(phase, "phase"), offset=c)

    @property
    def n_dims(self) -> int:
        """Number of dimensions ``n``."""
        return int(self.amplitude.shape[0])

    @property
    def period(self) -> np.ndarray:
        """Period ``2 pi / omega`` [s] per dimension, shape (n,)."""
        return 2.0 * np.pi / self.frequency

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        arg = np.multiply.outer(t, self.frequency) + self.phase
        w, A = self.frequency, self.amplitude
        if order == 0:
            return self.offset + A * np.sin(arg)
        if order == 1:
            return A * w * np.cos(arg)
        return -A * w * w * np.sin(arg)

    def __repr__(self) -> str:
        return (f"Oscillation(amplitude={_fmt(self.amplitude)}, frequency={_fmt(self.frequency)}, "
                f"phase={_fmt(self.phase)}, offset={_fmt(self.offset)})")


@dataclass(frozen=True, eq=False, init=False)
class FourierSeries(Trajectory):
    r"""A general periodic trajectory: a truncated Fourier series of fundamental ``frequency``.

    .. math:: x_0(t) = c + \sum_{k=1}^{K} a_k \cos(k \omega t) + b_k \sin(k \omega t)

    Parameters
    ----------
    frequency : float
        Fundamental angular frequency ``omega`` [rad/s] > 0.
    cosines, sines : array_like, shape (K, n)
        Coefficients ``a_k`` and ``b_k`` (a 1-D array is one dimension).
    offset : float or array_like, shape (n,)
        Mean value ``c``.
    """

    frequency: float
    cosines: np.ndarray
    sines: np.ndarray
    offset: np.ndarray

    def __init__(self, frequency: float, cosines: npt.ArrayLike, sines: npt.ArrayLike,
                 offset: npt.ArrayLike = 0.0) -> None:
        # Stored: read-only float arrays, cosines and sines (K, n), offset (n,).
        object.__setattr__(self, "frequency", _frequency(frequency))
        a = as_real_array(cosines, "cosines")
        a = a[:, None] if a.ndim == 1 else a
        a = as_matrix(a, "cosines", (None, None))
        b = as_real_array(sines, "sines")
        b = as_matrix(b[:, None] if b.ndim == 1 else b, "sines", a.shape)
        if a.shape[0] < 1:
            raise InvalidParameterError("a FourierSeries needs at least one harmonic")
        c = as_vector(offset, "offset", a.shape[1], broadcast=True)
        for k, v in (("cosines", a), ("sines", b), ("offset", c)):
            object.__setattr__(self, k, readonly(np.array(v)))

    @classmethod
    def fit(cls, times: npt.ArrayLike, positions: npt.ArrayLike, frequency: float,
            n_harmonics: int) -> FourierSeries:
        """Least-squares fit of ``n_harmonics`` harmonics to samples of one (or more) periods.

        Parameters
        ----------
        times : array_like, shape (m,)
            Sample times [s].
        positions : array_like, shape (m, n) or (m,)
            Samples.
        frequency : float
            Fundamental angular frequency [rad/s].
        n_harmonics : int
            Number ``K`` of harmonics; ``m >= 2 K + 1`` samples are needed.
        """
        t = as_times(times, "times", strictly_increasing=False)
        y = as_real_array(positions, "positions")
        y = as_matrix(y[:, None] if y.ndim == 1 else y, "positions", (t.shape[0], None))
        w = _frequency(frequency)
        K = integer(n_harmonics, "n_harmonics")
        if K < 1 or t.shape[0] < 2 * K + 1:
            raise InvalidParameterError(
                f"n_harmonics must be >= 1 with at least 2 n_harmonics + 1 samples; "
                f"got {n_harmonics!r} harmonics and {t.shape[0]} samples")
        arg = np.multiply.outer(t, w * np.arange(1, K + 1))
        design = np.hstack([np.ones((t.shape[0], 1)), np.cos(arg), np.sin(arg)])
        coef = np.linalg.lstsq(design, y, rcond=None)[0]
        return cls(w, coef[1:K + 1], coef[K + 1:], coef[0])

    @property
    def n_dims(self) -> int:
        """Number of dimensions ``n``."""
        return int(self.cosines.shape[1])

    @property
    def period(self) -> float:
        """Period ``2 pi / omega`` [s]."""
        return 2.0 * np.pi / self.frequency

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        kw = self.frequency * np.arange(1, self.cosines.shape[0] + 1)
        arg = np.multiply.outer(t, kw)
        c, s = np.cos(arg), np.sin(arg)
        # d/dt of (a cos + b sin) = kw (-a sin + b cos); second derivative = -kw^2 (a cos + b sin)
        if order == 0:
            return self.offset + c @ self.cosines + s @ self.sines
        if order == 1:
            return (s * -kw) @ self.cosines + (c * kw) @ self.sines
        return (c * -kw**2) @ self.cosines + (s * -kw**2) @ self.sines

    def __repr__(self) -> str:
        return (f"FourierSeries(frequency={self.frequency:g}, {self.cosines.shape[0]} harmonics, "
                f"{self.n_dims} dims, offset={_fmt(self.offset)})")
