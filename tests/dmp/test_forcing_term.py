import math

import numpy as np
import pytest

from primitives.dmp import ForcingTerm
from primitives.errors import InvalidParameterError, ShapeError


def test_paper_default_centres_and_widths():
    ft = ForcingTerm.gaussian(50, alpha_s=1.0)
    i = np.arange(1, 51)
    c = np.exp(-(i - 1) / 49)
    assert np.allclose(ft.centers, c)
    h = 1 / np.diff(c) ** 2
    assert np.allclose(ft.widths[:-1], h) and ft.widths[-1] == ft.widths[-2]
    vm = ForcingTerm.von_mises(40)
    assert np.allclose(vm.centers, 2 * math.pi * np.arange(40) / 40)
    assert np.all(vm.widths == 40)
    assert np.all(ForcingTerm.von_mises(50, widths=125).widths == 125)


def test_normalised_basis_matches_definition_and_sums_to_one():
    ft = ForcingTerm.gaussian(10)
    s = np.linspace(0.2, 1.0, 7)
    phi = np.exp(-ft.widths * (s[:, None] - ft.centers) ** 2)
    assert np.allclose(ft.normalized_basis(s), phi / phi.sum(axis=1, keepdims=True))
    vm = ForcingTerm.von_mises(8, widths=3.0)
    s = np.linspace(0, 6, 5)
    phi = np.exp(3.0 * (np.cos(s[:, None] - vm.centers) - 1))
    assert np.allclose(vm.normalized_basis(s), phi / phi.sum(axis=1, keepdims=True))


def test_no_nan_far_from_every_centre():
    ft = ForcingTerm.gaussian(50)
    x = ft.design_matrix(np.array([1e-6, 5.0, -3.0]))
    assert np.all(np.isfinite(x))
    w = np.ones((2, 50))
    wz = np.vstack([w, np.ones((1, 50))]).T
    f = ft.evaluate_fast(np.array([1e-6, 0.5, 5.0]), wz)
    assert np.all(np.isfinite(f))


def test_forcing_of_constant_weights_is_weight_times_phase_times_scale():
    ft = ForcingTerm.gaussian(20)
    s = np.linspace(0.3, 1.0, 9)
    f = ft(s, np.full((2, 20), 3.0), scale=[2.0, -1.0])
    assert np.allclose(f, 3.0 * s[:, None] * [2.0, -1.0])


def test_bad_inputs():
    with pytest.raises(InvalidParameterError, match="n_basis"):
        ForcingTerm.gaussian(0)
    with pytest.raises(InvalidParameterError, match="widths"):
        ForcingTerm("discrete", [1.0, 0.5], [1.0, -1.0])
    with pytest.raises(ShapeError, match="weights"):
        ForcingTerm.gaussian(5)([0.5], np.ones((2, 4)))
