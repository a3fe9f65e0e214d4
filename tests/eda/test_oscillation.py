"""Oscillations and Fourier series: derivatives, periodicity, the paper's circles, fitting."""

from __future__ import annotations

import numpy as np
import pytest

from primitives.eda import FourierSeries, Oscillation, Submovement
from primitives.errors import InvalidParameterError, ShapeError


def _central(f, t: np.ndarray, h: float = 1e-5) -> np.ndarray:
    return (f(t + h) - f(t - h)) / (2 * h)


TRAJECTORIES = {
    "sinusoid": Oscillation(amplitude=[0.1, 0.3], frequency=np.pi, phase=[0.2, -1.0],
                            offset=[0.5, 0.5]),
    "mixed-frequencies": Oscillation(amplitude=1.0, frequency=[1.0, 2.5, 7.0]),
    "circle-3d": Oscillation.circle([0.3, 0.0, 0.5], 0.1, 2.0,
                                    axes=[[0, 1, 0], [0, 0, 1]]),
    "fourier": FourierSeries(2.0, cosines=[[1.0, 0.0], [0.2, 0.3]],
                             sines=[[0.0, 1.0], [-0.1, 0.05]], offset=[1.0, -1.0]),
}


@pytest.mark.parametrize("name", TRAJECTORIES)
def test_derivatives_match_finite_differences(name: str) -> None:
    tr = TRAJECTORIES[name]
    t = np.linspace(0, 4, 201)
    np.testing.assert_allclose(tr.velocity(t), _central(tr.position, t), atol=1e-8)
    np.testing.assert_allclose(tr.acceleration(t), _central(tr.velocity, t), atol=1e-7)


def test_example5_joint_sinusoid() -> None:
    osc = Oscillation(amplitude=[0.1, 0.3], frequency=np.pi, offset=[0.5, 0.5])
    t = np.linspace(0, 10, 1001)
    expected = [0.5, 0.5] + np.outer(np.sin(np.pi * t), [0.1, 0.3])
    np.testing.assert_allclose(osc.position(t), expected, atol=1e-15)
    np.testing.assert_allclose(osc.velocity(0.0), np.pi * np.array([0.1, 0.3]))
    np.testing.assert_allclose(osc.period, 2.0)


def test_example5_task_circle_starts_at_the_top_counter_clockwise() -> None:
    c = np.array([0.0, np.sqrt(2)])
    circ = Oscillation.circle(c, 0.5, np.pi, phase=np.pi / 2)
    t = np.linspace(0, 4, 401)
    expected = c + 0.5 * np.column_stack([-np.sin(np.pi * t), np.cos(np.pi * t)])
    np.testing.assert_allclose(circ.position(t), expected, atol=1e-15)
    np.testing.assert_allclose(circ.velocity(0.0), [-0.5 * np.pi, 0.0], atol=1e-15)
    # counter-clockwise: positive angular momentum about the centre
    r, v = circ.position(t) - c, circ.velocity(t)
    assert np.all(r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0] > 0)


def test_example6_circle_plus_submovements() -> None:
    t = np.linspace(0, 12, 1201)
    p0 = (Oscillation.circle([0, 0], 0.3, np.pi)
          + Submovement(start=[-0.47, 0.90], goal=[0.53, 0.90], duration=1.0, t0=3.5)
          + Submovement(start=0, goal=[-1, 0], duration=1.0, t0=8.5))
    expected = 0.3 * np.column_stack([np.cos(np.pi * t), np.sin(np.pi * t)])
    expected += [-0.47, 0.90]
    u1 = np.clip(t - 3.5, 0, 1)[:, None]
    u2 = np.clip(t - 8.5, 0, 1)[:, None]
    expected += (10 * u1**3 - 15 * u1**4 + 6 * u1**5) * [1.0, 0.0]
    expected += (10 * u2**3 - 15 * u2**4 + 6 * u2**5) * [-1.0, 0.0]
    np.testing.assert_allclose(p0.position(t), expected, atol=1e-13)


def test_clockwise_by_swapping_axes() -> None:
    circ = Oscillation.circle([0, 0], 1.0, 1.0, axes=[[0, 1], [1, 0]])
    t = np.linspace(0, 6, 61)
    r, v = circ.position(t), circ.velocity(t)
    assert np.all(r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0] < 0)


def test_oscillations_are_periodic() -> None:
    for tr in (TRAJECTORIES["sinusoid"], TRAJECTORIES["fourier"]):
        T = float(np.max(tr.period))
        t = np.linspace(0, 3, 31)
        np.testing.assert_allclose(tr.position(t + T), tr.position(t), atol=1e-12)


def test_fourier_fit_recovers_a_periodic_shape() -> None:
    w = np.pi
    t = np.linspace(0, 2, 100, endpoint=False)
    shape = np.column_stack([np.sin(w * t) + 0.3 * np.cos(3 * w * t), np.abs(np.sin(w * t))])
    fit = FourierSeries.fit(t, shape, w, n_harmonics=12)
    np.testing.assert_allclose(fit.position(t)[:, 0], shape[:, 0], atol=1e-12)
    assert np.abs(fit.position(t)[:, 1] - shape[:, 1]).max() < 0.05  # |sin| has a kink: slow decay
    assert np.abs(fit.position(t)[:, 1] - shape[:, 1]).mean() < 0.01
    assert fit.n_dims == 2 and "12 harmonics" in repr(fit)


def test_bad_inputs_name_the_argument() -> None:
    with pytest.raises(InvalidParameterError, match="frequency"):
        Oscillation(amplitude=1.0, frequency=0.0)
    with pytest.raises(InvalidParameterError, match="amplitude"):
        Oscillation(amplitude=[1.0, np.nan], frequency=1.0)
    with pytest.raises(ShapeError, match="matching shapes"):
        Oscillation(amplitude=[1.0, 2.0], frequency=[1.0, 2.0, 3.0])
    with pytest.raises(InvalidParameterError, match="radius"):
        Oscillation.circle([0, 0], -1.0, 1.0)
    with pytest.raises(InvalidParameterError, match="axes"):
        Oscillation.circle([0, 0, 0], 1.0, 1.0, axes=[[1, 0, 0], [1, 0, 0]])
    with pytest.raises(ShapeError, match="sines"):
        FourierSeries(1.0, cosines=[[1.0, 0.0]], sines=[[1.0]])
