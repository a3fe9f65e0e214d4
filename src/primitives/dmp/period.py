"""Period of rhythmic demonstrations, for fitting a rhythmic DMP without a given period.

The spectrum gives a first guess; it is refined by fitting a Fourier series of unknown
fundamental frequency by least squares (linear in the coefficients, a one-dimensional search in
the frequency), which is exact for a sampled periodic signal whatever its harmonics and however
many cycles it spans, whereas the spectral peak of a short record is broad and pulled by its
harmonics (2.6 % off for two cycles with a harmonic). Among periods that explain the data
equally well the shortest is the fundamental (a doubled period fits at least as well). A record
shorter than 1.5 estimated cycles is taken to be one period; when the data do not decide, a
warning asks for ``period=``.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import InvalidParameterError

__all__ = ["estimate_period", "PeriodWarning"]

#: Residual (relative to the variance) below which a Fourier fit explains the data.
FIT_TOL = 1e-2


class PeriodWarning(UserWarning):
    """The period of a rhythmic demonstration could not be estimated with confidence."""


def _residual(t: np.ndarray, y: np.ndarray, period: float, harmonics: int) -> float:
    """Relative least-squares residual of a Fourier series of ``period`` fitted to ``y``."""
    w = 2.0 * math.pi / period * t
    k = np.arange(1, harmonics + 1)
    x = np.concatenate([np.ones((t.shape[0], 1)), np.cos(np.outer(w, k)),
                        np.sin(np.outer(w, k))], axis=1)
    coef, *_ = np.linalg.lstsq(x, y, rcond=None)
    r = y - x @ coef
    return float((r * r).sum() / max((y * y).sum(), 1e-300))


def _refine(t: np.ndarray, y: np.ndarray, guess: float, harmonics: int) -> tuple[float, float]:
    """Golden-section search of the residual around ``guess`` (+-10 %): (period, residual)."""
    lo, hi = 0.9 * guess, 1.1 * guess
    ps = np.linspace(lo, hi, 41)  # bracket the minimum first (the residual has side lobes)
    rs = [_residual(t, y, p, harmonics) for p in ps]
    i = int(np.argmin(rs))
    a, b = ps[max(i - 1, 0)], ps[min(i + 1, ps.shape[0] - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = _residual(t, y, c, harmonics), _residual(t, y, d, harmonics)
    for _ in range(60):
        if abs(b - a) <= 1e-12 * guess:
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = _residual(t, y, c, harmonics)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = _residual(t, y, d, harmonics)
    p = 0.5 * (a + b)
    return p, _residual(t, y, p, harmonics)


def estimate_period(t: np.ndarray, y: np.ndarray) -> float:
    """Period [s] of demonstrations ``y`` (B, P, n) sampled at ``t`` (P,).

    Raises
    ------
    InvalidParameterError
        Constant demonstrations (no period to find).

    Warns
    -----
    PeriodWarning
        When the estimate is uncertain (the record is not periodic to the fit tolerance, or it
        spans between one and one and a half periods): pass ``period=`` to :meth:`DMP.fit`.
    """
    span = float(t[-1] - t[0])
    p = t.shape[0]
    dt = span / (p - 1)
    yc = y - y.mean(axis=1, keepdims=True)
    if not np.any(yc):
        raise InvalidParameterError("y is constant; cannot estimate the period (pass period=)")
    flat = np.moveaxis(yc, 1, 0).reshape(p, -1)  # (P, B n): one fit for every dimension
    ts = t - t[0]
    x = yc * np.hanning(p)[None, :, None]
    nfft = 16 * int(2 ** math.ceil(math.log2(p)))
    power = (np.abs(np.fft.rfft(x, n=nfft, axis=1)) ** 2).sum(axis=(0, 2))
    freqs = np.fft.rfftfreq(nfft, dt)
    k = int(np.argmax(power[1:])) + 1
    closes = np.allclose(y[:, 0], y[:, -1], atol=1e-6 * max(1.0, float(np.abs(y).max())))
    one = span if closes else span + dt  # the record as one period
    guess = 1.0 / float(freqs[k])
    if guess * 1.5 > span:  # fewer than 1.5 cycles in view: one period
        if guess * 1.1 < span and not closes:  # a closed record is one period as given
            warnings.warn(f"the demonstration spans {span / guess:.2f} periods by its spectrum; "
                          f"taken as one period of {one:.6g} s (pass period= to be sure)",
                          PeriodWarning, stacklevel=4)
        return one
    harmonics = max(1, min(8, int(guess / dt) // 4))
    best, res = _refine(ts, flat, guess, harmonics)
    # the spectral peak may be a harmonic: the fundamental is the longest period among
    # multiples of the peak's that fits markedly better (a true period's multiple fits alike)
    for m in (2, 3, 4):
        if best * m * 1.5 > span:
            break
        cand, rc = _refine(ts, flat, best * m, harmonics * m)
        if rc < 0.5 * res and rc <= FIT_TOL:
            best, res = cand, rc
    if res > FIT_TOL:
        warnings.warn(f"the demonstration is not periodic to {FIT_TOL:g} (relative residual "
                      f"{res:.2g} at the best period {best:.6g} s); pass period= to be sure",
                      PeriodWarning, stacklevel=4)
    return best
