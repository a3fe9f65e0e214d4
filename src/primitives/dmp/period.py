"""Period of rhythmic demonstrations, for fitting a rhythmic DMP without a given period."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidParameterError

__all__ = ["estimate_period"]


def estimate_period(t: np.ndarray, y: np.ndarray) -> float:
    """Period of demonstrations (B, P, n): the dominant frequency of the windowed spectrum.

    Used when the demonstration spans at least two periods (found by the spectral peak lying
    above two cycles per record); otherwise it is taken to span exactly one period.
    """
    span = float(t[-1] - t[0])
    p = t.shape[0]
    dt = span / (p - 1)
    x = (y - y.mean(axis=1, keepdims=True)) * np.hanning(p)[None, :, None]
    if not np.any(x):
        raise InvalidParameterError("y is constant; cannot estimate the period (pass period=)")
    nfft = 16 * int(2 ** math.ceil(math.log2(p)))
    power = (np.abs(np.fft.rfft(x, n=nfft, axis=1)) ** 2).sum(axis=(0, 2))
    freqs = np.fft.rfftfreq(nfft, dt)
    k = int(np.argmax(power[1:])) + 1
    if 0 < k < power.shape[0] - 1 and freqs[k] * span >= 2.0:
        lp = np.log(power[k - 1:k + 2] + 1e-300)
        d = lp[0] - 2 * lp[1] + lp[2]
        off = 0.5 * (lp[0] - lp[2]) / d if d < 0 else 0.0
        return 1.0 / ((k + off) * (freqs[1] - freqs[0]))
    closes = np.allclose(y[:, 0], y[:, -1], atol=1e-6 * max(1.0, float(np.abs(y).max())))
    return span if closes else span + dt
