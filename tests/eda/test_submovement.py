"""Submovements: the minimum-jerk formula, derivatives, unimodal speed, sums and bad input."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.eda import BetaProfile, Submovement
from primitives.errors import InvalidParameterError, ShapeError, UnknownNameError

PROFILES = ["minimum_jerk", "minimum_snap", "skewed", BetaProfile(3.0, 2.0)]


def _central(f, t: np.ndarray, h: float = 1e-5) -> np.ndarray:
    return (f(t + h) - f(t - h)) / (2 * h)


def test_minimum_jerk_matches_the_setup_formula() -> None:
    a, b, ts, D = np.array([0.2, -1.0]), np.array([1.0, 0.5]), 0.3, 1.7
    sub = Submovement(start=a, goal=b, duration=D, t0=ts)
    t = np.linspace(-1, 3, 401)
    u = np.clip((t - ts) / D, 0, 1)[:, None]
    np.testing.assert_allclose(sub.position(t), a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5),
                               rtol=0, atol=1e-14)


def test_minimum_jerk_derivatives_are_its_polynomial_s_and_leave_the_input_alone() -> None:
    mj = pm.eda.PROFILES["minimum_jerk"]
    poly = np.polynomial.Polynomial([0, 0, 0, 10, -15, 6])
    u = np.linspace(0.0, 1.0, 1001)
    kept = u.copy()
    for order in range(3):
        np.testing.assert_allclose(mj.evaluate(u, order), poly.deriv(order)(u), rtol=0,
                                   atol=1e-12)
        for x in (0.3, np.float64(0.7), np.array(0.2)):  # scalars and 0-d arrays too
            assert np.isclose(mj.evaluate(x, order), poly.deriv(order)(float(x)), atol=1e-12)
    assert np.array_equal(u, kept)


def _formula(u, order):
    """Minimum jerk and its derivatives as written in the setup, evaluated plainly."""
    if order == 0:
        return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
    if order == 1:
        return 30.0 * u * u * (1.0 - u) ** 2
    return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)


def _same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_minimum_jerk_gives_the_formula_s_bits_for_any_input() -> None:
    mj = pm.eda.PROFILES["minimum_jerk"]
    rng = np.random.default_rng(3)
    edge = [0.0, -0.0, 1.0, 0.5, -0.25, 1.5, np.nan, np.inf, -np.inf, 5e-324, 1 - 2**-53]
    inputs = [np.concatenate([rng.random(500), edge]), np.array(edge, dtype=np.float32),
              np.arange(-2, 3), np.array([True, False]), 0.3, -0.0, 2, np.float64(0.7),
              np.float32(0.7), np.array(0.2)]
    with np.errstate(all="ignore"):
        for u in inputs:
            kept = np.array(u, copy=True)
            for order in range(3):
                got, want = mj.evaluate(u, order), _formula(u, order)
                assert _same_bits(got, want) and type(got) is type(want), (u, order)
            assert _same_bits(u, kept)  # the caller's array is left alone


@pytest.mark.parametrize("profile", PROFILES, ids=str)
def test_sampling_gives_the_plain_formula_s_bits(profile) -> None:
    prof = pm.eda.PROFILES[profile] if isinstance(profile, str) else profile
    sub = Submovement(start=[-0.0, 0.3, -1.0], goal=[1.0, 0.3, -2.5], duration=0.7, t0=0.0,
                      profile=prof)
    t = np.concatenate([[-0.0, -0.3, 0.0, 0.7, 0.7 + 1e-12], np.linspace(-0.5, 1.5, 997)])
    kept = t.copy()
    u = np.clip((t - sub.t0) / sub.duration, 0.0, 1.0)
    d = sub.goal - sub.start
    pos = sub.start[:, None] + d[:, None] * prof.evaluate(u, 0)[None, :]
    pos[:, t >= sub.t_end] = sub.goal[:, None]
    assert _same_bits(sub._rows(t, 0), pos)
    for order in (1, 2):
        s = prof.evaluate(u, order) / sub.duration**order
        s[(t <= sub.t0) | (t >= sub.t_end)] = 0.0
        assert _same_bits(sub._rows(t, order), d[:, None] * s[None, :])
    assert _same_bits(t, kept)


@pytest.mark.parametrize("profile", PROFILES, ids=str)
def test_derivatives_match_finite_differences(profile) -> None:
    sub = Submovement(start=[0.1, 2.0, -1.0], goal=[1.0, -0.5, 0.0], duration=0.8, t0=0.25,
                      profile=profile)
    t = np.linspace(0.0013, 1.5, 301)  # off the support's end points, where FD straddle a kink
    np.testing.assert_allclose(sub.velocity(t), _central(sub.position, t), atol=1e-7)
    np.testing.assert_allclose(sub.acceleration(t), _central(sub.velocity, t), atol=1e-5)


@pytest.mark.parametrize("profile", PROFILES, ids=str)
def test_speed_is_unimodal_with_finite_support(profile) -> None:
    sub = Submovement(start=0.0, goal=[2.0], duration=1.5, t0=0.5, profile=profile)
    t = np.linspace(0.0, 3.0, 3001)
    v = sub.velocity(t)[:, 0]
    outside = (t <= 0.5) | (t >= 2.0)
    assert np.all(v[outside] == 0.0)
    assert np.all(v[~outside] > 0.0)
    peak = int(np.argmax(v))
    assert np.all(np.diff(v[: peak + 1]) >= 0) and np.all(np.diff(v[peak:]) <= 0)
    # the position is held at both ends
    assert np.all(sub.position(t[t <= 0.5]) == 0.0) and np.all(sub.position(t[t >= 2.0]) == 2.0)
    # the integral of the speed is the displacement
    np.testing.assert_allclose(np.trapezoid(v, t), 2.0, rtol=1e-5)


def test_profiles_differ_in_shape() -> None:
    assert pm.eda.PROFILES["minimum_jerk"].peak == pytest.approx(0.5)
    assert pm.eda.PROFILES["minimum_snap"].peak == pytest.approx(0.5)
    assert pm.eda.PROFILES["skewed"].peak == pytest.approx(1 / 3)
    u = np.linspace(0, 1, 11)
    mj, beta22 = pm.eda.PROFILES["minimum_jerk"], BetaProfile(2, 2)
    np.testing.assert_allclose(mj.evaluate(u, 0), beta22.evaluate(u, 0), atol=1e-14)
    np.testing.assert_allclose(mj.evaluate(u, 2), beta22.evaluate(u, 2), atol=1e-12)


def test_example7_sum_ends_exactly_at_the_new_goal() -> None:
    p_i = np.array([0.0, 0.5176381, 0.0])
    g_old = p_i + [-0.7, 0.7, 0]
    g_new = g_old + [1.5, 0.5, 0]
    first = Submovement(start=p_i, goal=g_old, duration=1.0, t0=0.3)
    p0 = first + Submovement(start=0, goal=g_new - g_old, duration=1.0, t0=0.8)
    np.testing.assert_allclose(p0.position(5.0), g_new, rtol=0, atol=1e-15)
    np.testing.assert_allclose(p0.velocity([1.8, 3.0]), 0.0, atol=0)
    # the second submovement does not modify the first before it starts
    t = np.linspace(0, 0.8, 81)
    np.testing.assert_array_equal(p0.position(t), first.position(t))
    # superposition at the kinematic level: each derivative is the sum
    t = np.linspace(0, 3, 61)
    for order in ("position", "velocity", "acceleration"):
        parts = sum(getattr(s, order)(t) for s in p0)
        np.testing.assert_allclose(getattr(p0, order)(t), parts, atol=1e-15)


def test_start_broadcasts_and_displacement_is_accepted() -> None:
    a = Submovement(start=0, goal=[1.0, 2.0], duration=1.0)
    b = Submovement(start=[0.0, 0.0], displacement=[1.0, 2.0], duration=1.0)
    np.testing.assert_array_equal(a.start, [0.0, 0.0])
    np.testing.assert_array_equal(a.goal, b.goal)
    np.testing.assert_array_equal(b.displacement, [1.0, 2.0])
    assert a.t_end == 1.0 and a.n_dims == 2


def test_a_submovement_is_an_immutable_value() -> None:
    sub = Submovement(start=[0, 0], goal=[1, 1], duration=1.0)
    with pytest.raises(ValueError):
        sub.goal[0] = 3.0
    with pytest.raises(AttributeError):
        sub.duration = 2.0  # type: ignore[misc]
    assert repr(sub) == ("Submovement(start=[0, 0], goal=[1, 1], duration=1, t0=0, "
                         "profile=minimum_jerk)")


@pytest.mark.parametrize("duration", [0.0, -1.0, np.nan, np.inf])
def test_non_positive_or_non_finite_duration_is_an_error(duration: float) -> None:
    with pytest.raises(InvalidParameterError, match="duration"):
        Submovement(start=[0, 0], goal=[1, 1], duration=duration)


def test_bad_inputs_name_the_argument() -> None:
    with pytest.raises(InvalidParameterError, match="goal"):
        Submovement(start=[0, 0], goal=[1, np.nan], duration=1.0)
    with pytest.raises(InvalidParameterError, match="start"):
        Submovement(start=[np.nan, 0], goal=[1, 1], duration=1.0)
    with pytest.raises(ShapeError, match="start and goal"):
        Submovement(start=[0, 0, 0], goal=[1, 1], duration=1.0)
    with pytest.raises(InvalidParameterError, match="goal and displacement"):
        Submovement(start=[0, 0], goal=[1, 1], displacement=[1, 1], duration=1.0)
    with pytest.raises(InvalidParameterError, match="t0"):
        Submovement(start=[0, 0], goal=[1, 1], duration=1.0, t0=np.nan)
    with pytest.raises(UnknownNameError, match="minimum_jerk"):
        Submovement(start=[0, 0], goal=[1, 1], duration=1.0, profile="cubic")
    with pytest.raises(InvalidParameterError, match="a must be at least 1"):
        BetaProfile(0.5, 2.0)
    sub = Submovement(start=[0, 0], goal=[1, 1], duration=1.0)
    with pytest.raises(InvalidParameterError, match="t"):
        sub.position(np.nan)
