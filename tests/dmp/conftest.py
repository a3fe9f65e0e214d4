import numpy as np
import pytest


def min_jerk(t, a, b, duration=1.0, t_start=0.0):
    """Independent closed form of the minimum-jerk submovement and its derivatives."""
    a, b = np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))
    u = np.clip((np.asarray(t, float) - t_start) / duration, 0.0, 1.0)[:, None]
    p = a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)
    v = (b - a) * (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    acc = (b - a) * (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return p, v, acc


@pytest.fixture
def paper_demo():
    t = np.linspace(0.0, 1.0, 100)
    y, dy, ddy = min_jerk(t, [0.0, 0.0], [1.0, 1.0])
    return t, y, dy, ddy
