"""SO(3) exponential and logarithm, and orientation trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from primitives.eda import (
    FixedOrientation,
    OrientationSubmovement,
    rotation_from_rotvec,
    rotvec_from_rotation,
)
from primitives.errors import InvalidParameterError


def _random_rotvecs(rng: np.random.Generator, n: int) -> np.ndarray:
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([rng.uniform(0, np.pi, n - 4), [0.0, 1e-9, np.pi - 1e-7, np.pi]])
    return axes * angles[:, None]


def test_exp_is_a_rotation_and_log_inverts_it(rng: np.random.Generator) -> None:
    for r in _random_rotvecs(rng, 200):
        R = rotation_from_rotvec(r)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        back = rotvec_from_rotation(R)
        if np.linalg.norm(r) > np.pi - 1e-6:  # at a half turn, r and -r are the same rotation
            np.testing.assert_allclose(rotation_from_rotvec(back), R, atol=1e-9)
        else:
            np.testing.assert_allclose(back, r, atol=1e-9)


def test_exp_matches_the_matrix_exponential(rng: np.random.Generator) -> None:
    from scipy.linalg import expm

    for r in _random_rotvecs(rng, 20):
        W = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        np.testing.assert_allclose(rotation_from_rotvec(r), expm(W), atol=1e-12)


def test_orientation_submovement_ends_and_angular_velocity(rng: np.random.Generator) -> None:
    Ra = rotation_from_rotvec([0.3, -0.2, 0.1])
    Rb = Ra @ rotation_from_rotvec([np.pi / 2, 0, 0])
    sub = OrientationSubmovement(Ra, Rb, duration=2.0, t0=2.0)
    np.testing.assert_allclose(sub.rotation(0.0), Ra, atol=1e-15)
    np.testing.assert_array_equal(sub.rotation(4.5), Rb)
    np.testing.assert_allclose(sub.angular_velocity([1.0, 4.5]), 0.0)
    # world angular velocity: R(t + h) R(t - h)^T = exp(2 h w)
    h = 1e-6
    for t in np.linspace(2.0, 4.0, 9):
        dR = sub.rotation(t + h) @ sub.rotation(t - h).T
        np.testing.assert_allclose(rotvec_from_rotation(dR) / (2 * h), sub.angular_velocity(t),
                                   atol=1e-6)
    # geodesic: the rotation angle to the start grows monotonically to 90 degrees
    t = np.linspace(2.0, 4.0, 41)
    angles = [np.linalg.norm(rotvec_from_rotation(Ra.T @ R)) for R in sub.rotation(t)]
    assert np.all(np.diff(angles) >= -1e-12) and angles[-1] == pytest.approx(np.pi / 2)


def test_bad_rotations_are_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="rotation_matrix"):
        FixedOrientation(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(InvalidParameterError, match="goal"):
        OrientationSubmovement(np.eye(3), 2 * np.eye(3), duration=1.0)
    with pytest.raises(InvalidParameterError, match="duration"):
        OrientationSubmovement(np.eye(3), np.eye(3), duration=0.0)
