"""Fixtures of the DMP tests."""

import numpy as np
import pytest
from dmp_support import min_jerk


@pytest.fixture
def paper_demo():
    t = np.linspace(0.0, 1.0, 100)
    y, dy, ddy = min_jerk(t, [0.0, 0.0], [1.0, 1.0])
    return t, y, dy, ddy
