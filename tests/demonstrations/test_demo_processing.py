import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives.demonstrations import Demonstration, resample, speed, stack, trim_rest
from primitives.errors import InvalidParameterError


def _min_jerk(s):
    s = np.clip(s, 0.0, 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def test_linear_resampling_is_exact_on_a_line(rng):
    t = np.sort(rng.uniform(0, 2, 40))
    d = resample((t, 3.0 * t - 1.0), n_samples=11)
    assert np.allclose(d.times, np.linspace(t[0], t[-1], 11))
    assert np.allclose(d.positions[:, 0], 3.0 * d.times - 1.0)


def test_cubic_resampling_follows_a_smooth_curve(rng):
    t = np.sort(np.concatenate([[0, 2 * np.pi], rng.uniform(0, 2 * np.pi, 200)]))
    d = resample((t, np.sin(t)), np.linspace(0.5, 6.0, 50), method="cubic")
    assert np.abs(d.positions[:, 0] - np.sin(d.times)).max() < 1e-4


def test_resample_rejects_unknown_method():
    with pytest.raises(InvalidParameterError, match="method must be one of"):
        resample(([0, 1], [0, 1]), method="quintic")


def test_speed_survives_noise(rng):
    t = np.linspace(0, 1, 1001)
    y = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)])  # speed 2 pi exactly
    ts, s = speed((t, y + 1e-3 * rng.standard_normal(y.shape)))
    inner = (ts > 0.05) & (ts < 0.95)
    assert np.allclose(s[inner], 2 * np.pi, rtol=0.03)


@pytest.mark.parametrize("noise", [0.0, 1e-3, 5e-3])
def test_trim_rest_finds_the_movement(rng, noise):
    t = np.sort(rng.uniform(0, 2.5, 500))
    t[0], t[-1] = 0.0, 2.5
    y = np.column_stack([_min_jerk(t - 0.5), 2.0 * _min_jerk(t - 0.5)])  # moves on [0.5, 1.5]
    d = trim_rest((t, y + noise * rng.standard_normal(y.shape)), threshold=0.05)
    # min-jerk speed is 30 s^2 (1-s)^2 E / T: the 5 % threshold is crossed ~26 ms in; the
    # smoothing window (5 % of 2.5 s) may move the estimate by up to half of its 125 ms
    assert 0.5 - 0.0625 <= d.times[0] < 0.56
    assert 1.44 < d.times[-1] <= 1.5 + 0.0625
    assert set(d.times) <= set(t)  # original samples


def test_trim_rest_with_margin_keeps_some_rest():
    t = np.linspace(0, 2, 401)
    d = trim_rest((t, _min_jerk(t - 0.5)), margin=0.1)
    assert 0.4 <= d.times[0] < 0.46


def test_trim_rest_of_a_still_recording_is_an_error(rng):
    t = np.linspace(0, 1, 100)
    with pytest.raises(InvalidParameterError, match="never moves"):
        trim_rest((t, np.zeros(100)))


def test_stack_on_a_common_phase_grid(rng):
    demos = []
    for T in (1.0, 2.0, 0.5):
        t = np.sort(np.concatenate([[0, T], rng.uniform(0, T, 300)]))
        demos.append(Demonstration(t, _min_jerk(t / T)))
    s, Y = stack(demos, n_samples=21)
    assert Y.shape == (3, 21, 1)
    for k in range(3):
        assert np.abs(Y[k, :, 0] - _min_jerk(s)).max() < 1e-3


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 10_000), m=st.integers(8, 400), noise=st.floats(0.0, 0.05),
       rest=st.floats(0.0, 1.0), scale=st.sampled_from([1e-3, 1.0, 1e3]))
def test_trim_and_resample_stay_finite_and_inside(seed, m, noise, rest, scale):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 1 + 2 * rest, m))
    t = np.unique(t)
    if t.size < 8:
        return
    y = scale * np.column_stack([_min_jerk(t - rest), np.sin(3 * t)])
    y = y + scale * noise * rng.standard_normal(y.shape)
    d = trim_rest((t, y))
    assert t[0] <= d.times[0] < d.times[-1] <= t[-1]
    assert np.all(np.isfinite(d.positions)) and d.n_samples >= 2
    r = resample(d, n_samples=50, method="cubic")
    assert np.all(np.isfinite(r.positions)) and r.n_samples == 50
