import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives.dmp import DMP, ObstacleCoupling, rotation_about
from primitives.errors import InvalidParameterError, ShapeError

finite = st.floats(-5, 5, allow_nan=False)


def test_paper_form_value_planar():
    c = ObstacleCoupling([0.0, 1.0], gamma=300.0, beta=3.0)
    p, v = np.array([0.1, 0.0]), np.array([0.0, 2.0])
    d = np.array([-0.1, 1.0])
    theta = math.acos(d @ v / (np.linalg.norm(d) * 2.0))
    # obstacle on the left of the motion: r = d x v points -z, +90 deg about -z turns right
    expect = 300.0 * theta * math.exp(-3.0 * theta) * np.array([2.0, 0.0])
    assert np.allclose(c(0.0, p, v), expect)


def test_rotation_pushes_away_from_the_obstacle_in_3d():
    c = ObstacleCoupling([1.0, 0.2, 0.0], gamma=10.0, beta=1.0)
    out = c(0.0, np.zeros(3), np.array([1.0, 0.0, 0.0]))
    assert out[1] < 0 and abs(out[2]) < 1e-12 and abs(out[0]) < 1e-12
    r = rotation_about([0, 0, 1], math.pi / 2)
    assert np.allclose(r @ [1, 0, 0], [0, 1, 0])


def test_variant_without_theta_and_fixed_rotation():
    rot = [[0.0, 1.0], [-1.0, 0.0]]
    c = ObstacleCoupling([-0.001, 1.1176381], 300.0, 3.0, theta_factor=False, rotation=rot)
    p, v = np.array([0.0, 0.6]), np.array([0.0, 1.0])
    d = c.obstacle - p
    theta = math.acos(d @ v / np.linalg.norm(d))
    assert np.allclose(c(0.0, p, v), 300.0 * math.exp(-3.0 * theta) * np.array([1.0, 0.0]))


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, min_size=3, max_size=3), st.lists(finite, min_size=3, max_size=3),
       st.booleans())
def test_always_finite(p, v, theta_factor):
    c = ObstacleCoupling([0.5, 0.5, 0.5], 100.0, 2.0, theta_factor=theta_factor)
    assert np.all(np.isfinite(c(0.0, np.array(p), np.array(v))))


@pytest.mark.parametrize("theta_factor", [True, False])
def test_finite_at_rest_and_heading_straight_at_the_obstacle(theta_factor):
    for dim in (2, 3):
        o = np.ones(dim)
        c = ObstacleCoupling(o, 100.0, 2.0, theta_factor=theta_factor)
        assert np.all(c(0.0, np.zeros(dim), np.zeros(dim)) == 0)
        head_on = c(0.0, np.zeros(dim), o * 2.0)
        assert np.all(np.isfinite(head_on))
        if theta_factor:
            assert np.allclose(head_on, 0.0, atol=1e-4)  # theta = 0 up to rounding
        assert np.all(c(0.0, o, o) == 0)


def test_bad_inputs():
    with pytest.raises(ShapeError, match="obstacle"):
        ObstacleCoupling([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(InvalidParameterError, match="gamma"):
        ObstacleCoupling([0.0, 0.0], gamma=-1.0)
    with pytest.raises(InvalidParameterError, match="sign"):
        ObstacleCoupling([0.0, 0.0], sign=2)


def test_dmp_rollout_goes_around_the_obstacle(paper_demo):
    t, y, dy, ddy = paper_demo
    p_i = np.array([0.0, 0.5176381])
    g = p_i + [0.0, 1.2]
    yd = p_i + (y - y[0]) * [0.0, 1.2]
    dmp = DMP.discrete(2).fit(t, yd, dy * [0, 1.2], ddy * [0, 1.2])
    o = np.array([-0.001, 1.1176381])
    c = ObstacleCoupling(o, 300.0, 3.0, theta_factor=False, rotation=[[0, 1], [-1, 0]])
    times = np.arange(0, 3, 1e-3)
    free = dmp.rollout(times, start=p_i, goal=g)
    avoid = dmp.rollout(times, start=p_i, goal=g, coupling=c)
    assert np.linalg.norm(free.positions - o, axis=1).min() < 0.01
    assert np.linalg.norm(avoid.positions - o, axis=1).min() > 0.05
    assert np.all(np.isfinite(avoid.positions))
    assert np.linalg.norm(avoid.positions[-1] - g) < 0.05


def test_non_finite_state_is_rejected_naming_it():
    # min/max swallowed NaN: p = (NaN, 0) gave a finite coupling term
    for c in (ObstacleCoupling([0.0, 1.0], 300.0, 3.0),
              ObstacleCoupling([0.0, 1.0], 300.0, 3.0, theta_factor=False,
                               rotation=[[0, 1], [-1, 0]]),
              ObstacleCoupling([0.0, 1.0, 0.5], 300.0, 3.0)):
        d = c.n_dims
        ok = np.zeros(d)
        v = np.eye(d)[1]
        for bad in (np.nan, np.inf, -np.inf):
            with pytest.raises(InvalidParameterError, match=r"^p must be finite"):
                c(0.0, np.r_[bad, ok[1:]], v)
            with pytest.raises(InvalidParameterError, match=r"^dp must be finite"):
                c(0.0, ok, np.r_[bad, v[1:]])
            with pytest.raises(InvalidParameterError, match=r"^p must be finite"):
                c(0.0, np.r_[bad, ok[1:]], ok)  # also with zero velocity
        assert np.all(np.isfinite(c(0.0, np.full(d, 0.3), v)))


def test_fixed_rotation_must_be_a_rotation():
    for rot in ([[1.0, 0.0], [0.0, 2.0]], [[1.0, 0.0], [0.0, -1.0]], [[0.0, 1.0], [1.0, 0.0]],
                np.diag([1.0, 1.0, -1.0]), 2 * np.eye(3)):
        with pytest.raises(InvalidParameterError, match="rotation must be a rotation"):
            ObstacleCoupling(np.zeros(len(rot)), rotation=rot)
    ObstacleCoupling([0.0, 0.0], rotation=[[0.0, 1.0], [-1.0, 0.0]])
    ObstacleCoupling(np.zeros(3), rotation=rotation_about([0.0, 0.6, 0.8], 1.2))
    ObstacleCoupling([0.0, 0.0], rotation=np.round(rotation_about([0, 0, 1], 0.3)[:2, :2], 8))
