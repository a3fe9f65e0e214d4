"""Repeller: the paper's barrier where it is finite, and finite everywhere else too."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.eda import Repeller
from primitives.eda.repeller import MAX_FORCE

ARM = pm.robots.load("planar2")


def _tip(q: list[float]) -> np.ndarray:
    ARM.model.update(q, [0.0, 0.0])
    return np.array(ARM.model.frame_position("ee"))


@pytest.mark.parametrize("n", [1, 2, 6, 7.5])
def test_matches_the_closed_form_away_from_the_obstacle(n: float) -> None:
    p = _tip([0.3, 0.4])
    o = p + [0.05, -0.12, 0.0]
    k, eps = 0.3, 1e-3
    d = p - o
    want = k * d / (d @ d + eps**2) ** (n / 2)        # written out, not taken from the library
    z = Repeller(o, k=k, n=n, epsilon=eps)
    np.testing.assert_allclose(z.force(ARM.model, 0.0)[:3], want, rtol=1e-13)
    bound = z.bind(ARM.model, np.array([0.0, 1e-3]))
    np.testing.assert_allclose(bound.force(0, 0.0)[:3], want, rtol=1e-13)


@pytest.mark.parametrize("n", [6, 60, 200, 1e6])
@pytest.mark.parametrize("epsilon", [1e-3, 0.0])
# the tip is about 1 m from the origin: 1e-15 m is the smallest offset that survives p + offset
@pytest.mark.parametrize("offset", [0.0, 1e-15, 1e-12, 1e-4, 1e-2])
def test_finite_everywhere_even_for_a_large_n_next_to_the_obstacle(n: float, epsilon: float,
                                                                    offset: float) -> None:
    p = _tip([0.3, 0.4])
    z = Repeller(p + [offset, 0.0, 0.0], k=10.0, n=n, epsilon=epsilon)
    f = z.force(ARM.model, 0.0)
    fb = z.bind(ARM.model, np.array([0.0, 1e-3])).force(0, 0.0)
    assert np.all(np.isfinite(f)) and np.all(np.isfinite(fb))
    assert np.linalg.norm(f) <= MAX_FORCE * (1 + 1e-12)
    np.testing.assert_allclose(fb, f, rtol=1e-12)
    if offset > 0.0:
        assert f[0] < 0.0            # pushes the tip away from the obstacle (at +x)
    else:
        np.testing.assert_array_equal(f, 0.0)   # no direction at the obstacle itself


def test_the_cap_only_acts_where_the_closed_form_exceeds_it() -> None:
    p = _tip([0.3, 0.4])
    d = 1e-3
    for n, capped in ((6, False), (40, True)):
        z = Repeller(p + [d, 0.0, 0.0], k=1.0, n=n, epsilon=0.0)
        magnitude = np.linalg.norm(z.force(ARM.model, 0.0))
        closed = d ** (1 - n)                          # k d / d^n
        if capped:
            assert closed > MAX_FORCE and magnitude == pytest.approx(MAX_FORCE, rel=1e-12)
        else:
            assert magnitude == pytest.approx(closed, rel=1e-12)
