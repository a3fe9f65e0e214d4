import numpy as np
import pytest

from primitives.errors import InvalidParameterError, ShapeError
from primitives.promp import ProMP, blend, coactivate


def _promp(seed, D=2, K=6):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((D * K, D * K))
    return ProMP(D, K, mean=rng.standard_normal(D * K),
                 covariance=0.2 * A @ A.T / (D * K) + 1e-2 * np.eye(D * K), noise=[1e-4, 1e-4])


def test_coactivation_is_the_product_of_the_gaussians():
    a, b = _promp(0), _promp(1)
    c = coactivate([a, b])
    # the product N(mu_a, S_a) N(mu_b, S_b) in its update form (a Kalman step with H = I)
    Sa, Sb = a.weight_covariance, b.weight_covariance
    G = Sa @ np.linalg.inv(Sa + Sb)
    assert np.allclose(c.weight_mean, a.weight_mean + G @ (b.weight_mean - a.weight_mean))
    assert np.allclose(c.weight_covariance, Sa - G @ Sa, atol=1e-10)


def test_activation_weights_temper_each_factor():
    a, b = _promp(0), _promp(1)
    c = coactivate([a, b], activations=[1.0, 1e-12])
    assert np.allclose(c.weight_mean, a.weight_mean, atol=1e-6)
    half = coactivate([a, a], activations=[0.5, 0.5])
    assert np.allclose(half.weight_covariance, a.weight_covariance)


def test_blend_hands_over_from_one_to_the_other():
    a, b = _promp(2), _promp(3)
    t = np.linspace(0, 1, 41)

    def sigmoid(t):
        s = 1 / (1 + np.exp(-(t - 0.5) / 0.03))
        return np.column_stack([1 - s, s])

    d = blend([a, b], t, sigmoid)
    assert np.allclose(d.mean[:3], a.mean(t[:3]), atol=1e-3)
    assert np.allclose(d.mean[-3:], b.mean(t[-3:]), atol=1e-3)
    # in between, the product at each time: precision-weighted mean of the two
    i = 20
    Pa = np.linalg.inv(a.covariance(t[i], noise=True))
    Pb = np.linalg.inv(b.covariance(t[i], noise=True))
    w = sigmoid(t[i:i + 1])[0]
    C = np.linalg.inv(w[0] * Pa + w[1] * Pb)
    assert np.allclose(d.mean[i], C @ (w[0] * Pa @ a.mean(t[i]) + w[1] * Pb @ b.mean(t[i])))
    assert np.allclose(d.covariance[i], C)
    assert d.trajectory().n_dims == 2 and d.std.shape == (41, 2)


def test_bad_combinations():
    a = _promp(0)
    with pytest.raises(InvalidParameterError, match="at least two"):
        coactivate([a])
    with pytest.raises(ShapeError, match="does not share the basis"):
        coactivate([a, ProMP(2, 7)])
    with pytest.raises(InvalidParameterError, match="not all zero"):
        coactivate([a, a], activations=[0, 0])
    with pytest.raises(ShapeError, match="activations must have shape"):
        blend([a, a], [0, 1], np.ones((3, 2)))
