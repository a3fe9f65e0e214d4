"""Helpers of the control tests: closed-form minimum-jerk references and the tick grid.

The references are built here in closed form (not from `primitives.eda`), so the controllers
are checked against an independent truth.
"""

from __future__ import annotations

import numpy as np

from primitives.trajectory import SampledTrajectory

DT = 1e-3
Q_INIT = np.array([np.pi / 12, 5 * np.pi / 6])


def minimum_jerk(start, goal, t0: float, duration: float, times: np.ndarray) -> SampledTrajectory:
    """a + (b - a)(10 u^3 - 15 u^4 + 6 u^5), u = (t - t0)/D, held before and after."""
    a, b = np.asarray(start, float), np.asarray(goal, float)
    u = np.clip((times - t0) / duration, 0.0, 1.0)[:, None]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    dds = (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return SampledTrajectory(times, a + (b - a) * s, (b - a) * ds, (b - a) * dds)


def ticks(duration: float) -> np.ndarray:
    """The simulation's tick grid."""
    return np.arange(int(round(duration / DT))) * DT
