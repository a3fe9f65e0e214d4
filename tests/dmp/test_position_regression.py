"""Fitting from positions alone: noisy and irregular recordings against known ground truth."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives.dmp import DMP
from primitives.errors import FitWarning, InvalidParameterError


def minimum_jerk(t: np.ndarray, a: np.ndarray, b: np.ndarray, duration: float) -> np.ndarray:
    u = np.clip(t / duration, 0.0, 1.0)[:, None]
    return a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)


def reach_with_bump(t: np.ndarray) -> np.ndarray:
    """A 2 s reach at rest at both ends with a sideways bump: the ground truth."""
    bump = 0.1 * np.sin(np.pi * t / 2.0)[:, None] ** 2 * np.array([1.0, -1.0])
    return minimum_jerk(t, np.zeros(2), np.array([0.5, 0.3]), 2.0) + bump


def test_noisy_positions_at_200_hz_reproduce_the_truth_below_a_millimetre():
    # the case: 401 samples at 200 Hz, 1 mm noise, positions only, 40 basis
    rng = np.random.default_rng(0)
    t = np.arange(401) / 200.0
    truth = reach_with_bump(t)
    y = truth + 1e-3 * rng.standard_normal(truth.shape)
    dmp = DMP.discrete(2, n_basis=40, alpha_z=10.0, alpha_s=1.0).fit(t, y)
    rms = np.sqrt(np.mean(np.sum((dmp.rollout(t).position(t) - truth) ** 2, axis=1)))
    assert rms < 1e-3
    end = dmp.rollout(np.linspace(0, 5, 1001)).position(5.0)
    assert np.linalg.norm(end - truth[-1]) < 5e-3      # the goal is the noisy last sample
    assert dmp.fit_report.method == "positions" and dmp.fit_report.ok
    # differentiating the noise twice, as the paper's f_target fit does, is 10x worse
    old = DMP.discrete(2, n_basis=40, alpha_z=10.0, alpha_s=1.0).fit(t, y, method="lstsq")
    rms_old = np.sqrt(np.mean(np.sum((old.rollout(t).position(t) - truth) ** 2, axis=1)))
    assert rms_old > 10 * rms


def test_irregular_minimum_jerk_keeps_weights_bounded_and_reproduces_the_closed_form():
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 1, 100))
    t[0], t[-1] = 0.0, 1.0
    y = minimum_jerk(t, np.zeros(1), np.ones(1), 1.0)
    dmp = DMP.discrete(1, n_basis=90, alpha_z=10.0, alpha_s=1.0).fit(t, y)
    assert np.abs(dmp.weights).max() < 1e4              # the f_target fit: ~1e9
    tt = np.linspace(0, 1, 1001)
    err = dmp.rollout(tt).position(tt) - minimum_jerk(tt, np.zeros(1), np.ones(1), 1.0)
    assert np.abs(err).max() < 1e-3


def test_clean_uniform_demonstration_is_reproduced_to_micrometres():
    t = np.linspace(0, 1, 100)
    y = minimum_jerk(t, np.array([0.0, 1.0]), np.array([1.0, -0.5]), 1.0)
    dmp = DMP.discrete(2, n_basis=50).fit(t, y)
    assert np.abs(dmp.rollout(t).position(t) - y).max() < 1e-5
    # the report's residual is the reproduction error at the samples
    assert np.allclose(dmp.fit_report.residual,
                       np.sqrt(np.mean((dmp.rollout(t).position(t) - y) ** 2, axis=0)),
                       atol=1e-7)


def test_end_points_that_differ_by_noise_make_the_dimension_degenerate():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 1, 200)
    loop = 0.3 * np.sin(np.pi * t) ** 2                  # returns to its start
    y = np.column_stack([minimum_jerk(t, np.zeros(1), np.ones(1), 1.0)[:, 0], loop])
    y = y + 1e-3 * rng.standard_normal(y.shape)
    dmp = DMP.discrete(2).fit(t, y)
    assert dmp.scaled.tolist() == [True, False]
    # a new goal keeps the loop's size instead of scaling it by (new - old) / noise
    r = dmp.rollout(t, goal=[2.0, 0.05])
    assert abs(r.position(t)[:, 1].max() - 0.3) < 0.08


def test_large_residual_warns_and_is_reported():
    t = np.linspace(0, 1, 200)
    y = np.where(t < 0.5, 0.0, 1.0)[:, None] + np.sin(40 * t)[:, None]  # a jump, wiggles
    with pytest.warns(FitWarning, match="residual is large"):
        dmp = DMP.discrete(1, n_basis=5).fit(t, y)
    assert dmp.fit_report.relative[0] > 0.05 and not dmp.fit_report.ok


def test_ill_conditioned_f_target_fit_warns():
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 1, 100))
    t[0], t[-1] = 0.0, 1.0
    y = minimum_jerk(t, np.zeros(1), np.ones(1), 1.0)
    with pytest.warns(FitWarning, match="ill-conditioned"):
        dmp = DMP.discrete(1, n_basis=90, alpha_s=1.0).fit(t, y, method="lstsq")
    assert dmp.fit_report.condition > 1e12


def test_ridge_must_be_non_negative():
    t = np.linspace(0, 1, 60)
    with pytest.raises(InvalidParameterError, match="ridge"):
        DMP.discrete(1, n_basis=10).fit(t, t, ridge=-1.0)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n_basis=st.integers(3, 80),
       noise=st.sampled_from([0.0, 1e-4, 1e-2]), n=st.integers(80, 300))
def test_property_fits_from_positions_are_finite(seed, n_basis, noise, n):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, rng.uniform(0.2, 5.0), n))
    t = t[np.concatenate([[True], np.diff(t) > 1e-9])]
    a, b = rng.normal(size=2), rng.normal(size=2)
    y = minimum_jerk(t - t[0], a, b, t[-1] - t[0]) + noise * rng.standard_normal((t.size, 2))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        dmp = DMP.discrete(2, n_basis=min(n_basis, t.size)).fit(t, y)
    assert np.all(np.isfinite(dmp.weights))
    assert np.all(np.isfinite(dmp.rollout(np.linspace(0, 3 * dmp.tau, 300)).position(0.0)))
    # a warning exactly when the report says the fit is not to be trusted
    assert any(issubclass(w.category, FitWarning) for w in caught) == (not dmp.fit_report.ok)


def test_unscaled_forcing_keeps_absolute_units_as_movement_primitives():
    t = np.linspace(0, 2, 401)
    y = reach_with_bump(t)
    dmp = DMP.discrete(2, alpha_z=25.0, alpha_s=np.log(100)).fit(t, y, scale_forcing=False)
    assert not dmp.scaled.any()
    # the forcing term no longer depends on the goal, and the shape is still reproduced
    assert np.array_equal(dmp.forcing(t, goal=[3.0, -2.0]), dmp.forcing(t))
    assert np.abs(dmp.rollout(t).position(t) - y).max() < 1e-4
