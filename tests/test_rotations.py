"""primitives.rotations against SciPy's Rotation (an independent implementation)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import primitives as pm
from primitives import rotations as rot
from primitives.errors import InvalidParameterError, ShapeError

RNG = np.random.default_rng(12)
ROTVECS = np.concatenate([
    RNG.normal(size=(40, 3)),
    [[0.0, 0.0, 0.0], [1e-9, -2e-9, 0.0], [np.pi - 1e-7, 0.0, 0.0], [0.0, 0.0, np.pi]],
    np.pi * np.array([[1.0, 1.0, 0.0]]) / np.sqrt(2) * (1 - 1e-5),
])


def _wxyz(r: Rotation) -> np.ndarray:
    return r.as_quat()[..., [3, 0, 1, 2]]


@pytest.mark.parametrize("r", ROTVECS)
def test_exp_and_log_agree_with_scipy(r):
    R = rot.rotation_from_rotvec(r)
    np.testing.assert_allclose(R, Rotation.from_rotvec(r).as_matrix(), atol=1e-12)
    back = rot.rotvec_from_rotation(R)
    ref = Rotation.from_matrix(R).as_rotvec()
    theta = np.linalg.norm(ref)
    if theta < np.pi - 1e-6:  # at a half turn r and -r are the same rotation
        np.testing.assert_allclose(back, ref, atol=1e-9)
    np.testing.assert_allclose(rot.rotation_from_rotvec(back), R, atol=1e-9)


def test_quaternion_conversions_agree_with_scipy():
    r = Rotation.from_rotvec(ROTVECS)
    q = rot.quaternion_from_rotvec(ROTVECS)
    s = np.where(q[:, :1] * _wxyz(r)[:, :1] < 0, -1.0, 1.0)
    np.testing.assert_allclose(q, s * _wxyz(r), atol=1e-12)
    np.testing.assert_allclose(rot.rotation_from_quaternion(q), r.as_matrix(), atol=1e-12)
    qm = rot.quaternion_from_rotation(r.as_matrix())
    assert np.all(qm[:, 0] >= 0)
    np.testing.assert_allclose(np.abs(np.sum(qm * q, axis=1)), 1.0, atol=1e-12)
    small = np.linalg.norm(ROTVECS, axis=1) < np.pi - 1e-6
    np.testing.assert_allclose(rot.rotvec_from_quaternion(q)[small], ROTVECS[small], atol=1e-9)
    np.testing.assert_allclose(rot.rotvec_from_quaternion(-q)[small], ROTVECS[small], atol=1e-9)


def test_hat_is_the_cross_product():
    w, v = RNG.normal(size=3), RNG.normal(size=3)
    np.testing.assert_allclose(rot.hat(w) @ v, np.cross(w, v), atol=1e-15)
    with pytest.raises(ShapeError, match="w"):
        rot.hat([1.0, 2.0])


def test_bad_input_names_the_argument():
    with pytest.raises(InvalidParameterError, match="R"):
        rot.as_rotation(2 * np.eye(3), "R")
    with pytest.raises(ShapeError, match="rotvec"):
        rot.quaternion_from_rotvec(np.zeros(4))
    with pytest.raises(ShapeError, match="q"):
        rot.rotvec_from_quaternion(np.zeros(3))


def test_one_home_and_the_old_names_still_work():
    assert pm.rotations is rot
    assert pm.eda.rotation_from_rotvec is rot.rotation_from_rotvec
    assert pm.eda.rotvec_from_rotation is rot.rotvec_from_rotation
    assert pm.dmp.rotation_from_quaternion is rot.rotation_from_quaternion
    assert pm.dmp.quaternion_from_rotation is rot.quaternion_from_rotation
