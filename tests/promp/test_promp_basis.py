import numpy as np
import pytest

from primitives.errors import InvalidParameterError
from primitives.promp import Basis


@pytest.mark.parametrize("offset", ["none", "constant", "ramp"])
def test_derivatives_match_finite_differences(offset):
    b = Basis(12, width=1.3, offset=offset)
    s = np.linspace(0.02, 0.98, 37)
    h = 1e-5
    for order in (1, 2):
        fd = (b.features(s + h, order - 1) - b.features(s - h, order - 1)) / (2 * h)
        assert np.allclose(b.features(s, order), fd, rtol=1e-5, atol=1e-4 * order**3)


def test_gaussians_are_normalised_and_offsets_appended():
    s = np.linspace(0, 1, 50)
    assert np.allclose(Basis(8).features(s).sum(axis=1), 1.0)
    F = Basis(8, offset="ramp").features(s)
    assert F.shape == (50, 10) and np.allclose(F[:, 8], 1.0) and np.allclose(F[:, 9], s)


def test_outside_the_phase_range_it_holds():
    b = Basis(5)
    assert np.allclose(b.features(np.array([-0.5, 1.5])), b.features(np.array([0.0, 1.0])))
    assert np.all(b.features(np.array([-0.5, 1.5]), 1) == 0.0)


def test_far_from_all_centres_no_underflow():
    b = Basis(200, width=0.2)  # narrow Gaussians: exp underflows without the shift
    assert np.all(np.isfinite(b.features(np.linspace(0, 1, 1001))))


@pytest.mark.parametrize("kw, match", [({"n_basis": 1}, "n_basis"), ({"n_basis": 3.5}, "n_basis"),
                                       ({"n_basis": 5, "width": 0}, "width"),
                                       ({"n_basis": 5, "offset": "quadratic"}, "offset")])
def test_bad_basis(kw, match):
    with pytest.raises(InvalidParameterError, match=match):
        Basis(**kw)
