"""The period estimate of rhythmic demonstrations, against the periods they were made with."""

import warnings

import numpy as np
import pytest

from primitives.dmp import DMP, PeriodWarning

T = 1.7


def _fit_period(t, y):
    with warnings.catch_warnings():
        warnings.simplefilter("error", PeriodWarning)
        return 2 * np.pi * DMP.rhythmic(1, 20).fit(t, y[:, None]).tau


def test_two_cycles_with_a_harmonic():
    t = np.linspace(0, 2 * T, 200)
    y = np.sin(2 * np.pi * t / T) + 0.4 * np.sin(4 * np.pi * t / T + 0.3)
    assert _fit_period(t, y) == pytest.approx(T, rel=1e-6)  # was 2.6 % off


@pytest.mark.parametrize("cycles", [1, 2, 5])
def test_a_pure_sine_sampled_without_its_end_point(cycles):
    t = np.arange(0, cycles * T, T / 100)
    assert _fit_period(t, np.sin(2 * np.pi * t / T)) == pytest.approx(T, rel=1e-6)


def test_a_dominant_harmonic_is_not_taken_for_the_fundamental():
    t = np.linspace(0, 4 * T, 400)
    y = 0.3 * np.sin(2 * np.pi * t / T) + np.sin(4 * np.pi * t / T)
    assert _fit_period(t, y) == pytest.approx(T, rel=1e-6)


def test_after_ten_periods_the_rollout_is_in_phase():
    t = np.arange(0, 2 * T, T / 100)
    dmp = DMP.rhythmic(1, 50).fit(t, np.sin(2 * np.pi * t / T)[:, None])
    times = np.arange(0, 12 * T, T / 200)
    r = dmp.rollout(times)
    late = times > 10 * T
    ref = np.sin(2 * np.pi * times[late] / T)
    assert np.corrcoef(r.positions[late, 0], ref)[0, 1] > 0.99  # was in antiphase


def test_an_uncertain_record_warns_and_asks_for_the_period():
    t = np.linspace(0, 1.25 * T, 125)
    with pytest.warns(PeriodWarning, match="period="):
        DMP.rhythmic(1, 20).fit(t, np.sin(2 * np.pi * t / T)[:, None])
    rng = np.random.default_rng(0)
    t = np.linspace(0, 3 * T, 300)
    y = np.sin(2 * np.pi * t / T) + 0.3 * rng.normal(size=300)
    with pytest.warns(PeriodWarning, match="not periodic"):
        DMP.rhythmic(1, 20).fit(t, y[:, None])
    with warnings.catch_warnings():
        warnings.simplefilter("error", PeriodWarning)
        DMP.rhythmic(1, 20).fit(t, y[:, None], period=T)  # a given period: no warning
