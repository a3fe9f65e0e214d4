"""A ProMP from recorded human demonstrations (the LASA handwriting data set)."""

import numpy as np
import pytest

from primitives.demonstrations import lasa, stack
from primitives.promp import ProMP


@pytest.mark.parametrize("shape", ["CShape", "Angle", "Sshape"])
def test_mean_and_spread_follow_the_recordings(shape):
    demos = lasa(shape)
    p = ProMP(2, 25).fit(demos)
    s, Y = stack(demos, 200)  # the recordings on a common phase grid (numpy interpolation)
    t = s * p.duration
    extent = np.ptp(Y.reshape(-1, 2), axis=0).max()
    assert np.abs(p.mean(t) - Y.mean(axis=0)).max() < 0.02 * extent
    std = Y.std(axis=0, ddof=1)
    assert np.abs(p.std(t) - std).max() < 0.05 * extent + 0.2 * std.max()
    # all recordings end at the origin: the distribution knows it
    assert np.linalg.norm(p.mean(p.duration)) < 0.01 * extent
    assert p.std(p.duration).max() < 0.02 * extent < p.std(0.0).max()
    # a new start, and the rest of the distribution follows it
    start = Y[:, 0].mean(axis=0) + 2 * Y[:, 0].std(axis=0, ddof=1)
    new = p.condition(0.0, position=start, std=1e-4)
    assert np.allclose(new.mean(0.0), start, atol=1e-3 * extent)
    assert np.linalg.norm(new.mean(p.duration)) < 0.02 * extent
