"""Rotation maths in one place: quaternions, rotation matrices, rotation vectors, SO(3) log/exp.

Conventions (as MuJoCo and mink): quaternions are ``(w, x, y, z)``, scalar first;
``scipy.spatial.transform`` uses ``(x, y, z, w)`` and is only used inside. A rotation
matrix ``R`` maps a frame's axes to world axes; a quaternion ``q`` is the same rotation as
``R(q)``; angular velocities are in world axes, ``dq/dt = 1/2 omega * q`` (quaternion product),
``dR/dt = [omega]_x R``. A rotation vector ``r = theta * axis`` has ``theta`` in [0, pi] when it
comes from a logarithm.

The public functions follow pytransform3d's ``<to>_from_<from>`` names. The private kernels
(``_qmul``, ``_log2``, ``_exp_half``, ...) are vectorised over leading axes and used by the
quaternion DMP's fit and rollout.

**Why some kernels are written out.** ``scipy.spatial.transform.Rotation`` is used where
it is as fast for our shapes (batches of matrices to quaternions in a fit); one 3x3 per control
tick is not such a shape. Measured (Python 3.11, 1 BLAS thread, one rotation): logarithm
hand-written 4.1 us, ``Rotation.from_matrix(R).as_rotvec()`` 44 us, Pinocchio ``log3``
0.37 us; exponential 6.7 us, 11.7 us, 0.19 us. Pinocchio would be fastest, but the families
(``dmp``, ``eda``, ``promp``), which use these functions, must not depend on a backend, so the
per-tick kernels stay in NumPy.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ._validation import as_matrix
from .errors import InvalidParameterError, ShapeError

__all__ = [
    "ROTATION_TOL",
    "hat",
    "as_rotation",
    "rotation_from_rotvec",
    "rotvec_from_rotation",
    "rotation_from_quaternion",
    "quaternion_from_rotation",
    "quaternion_from_rotvec",
    "rotvec_from_quaternion",
]

#: Tolerances for accepting a rotation matrix (``|R R^T - I|``) or a quaternion (``||q| - 1|``).
ROTATION_TOL = 1e-6


# --- quaternion algebra (vectorised over leading axes, w x y z) ---------------------------------
def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def _conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _log2(p: np.ndarray) -> np.ndarray:
    """``2 log(p)`` of unit quaternions, shape (..., 3): the rotation vector, no sign flip."""
    v = p[..., 1:]
    n = np.sqrt((v * v).sum(axis=-1))
    w = p[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(n > 1e-9, 2.0 * np.arctan2(n, w) / np.where(n > 1e-9, n, 1.0),
                     2.0 / w * (1.0 - n * n / (3.0 * w * w)))
    return k[..., None] * v


def _exp_half(r: np.ndarray) -> np.ndarray:
    """The unit quaternion ``exp(r / 2)`` of rotation vectors ``r``, shape (..., 4)."""
    a = np.sqrt((r * r).sum(axis=-1))
    half = 0.5 * a
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(a > 1e-9, np.sin(half) / np.where(a > 1e-9, a, 1.0), 0.5 - a * a / 48.0)
    return np.concatenate([np.cos(half)[..., None], k[..., None] * r], axis=-1)


def quaternion_from_rotvec(rotvec: npt.ArrayLike) -> np.ndarray:
    """Unit quaternions ``(w, x, y, z)`` of rotation vectors: ``exp(r / 2)``.

    Parameters
    ----------
    rotvec : array_like, shape (3,) or (m, 3), [rad]

    Returns
    -------
    ndarray, shape (4,) or (m, 4)
    """
    r = np.asarray(rotvec, dtype=float)
    if r.shape[-1:] != (3,) or r.ndim not in (1, 2):
        raise ShapeError(f"rotvec must have shape (3,) or (m, 3); got shape {r.shape}")
    return _exp_half(r)


def rotvec_from_quaternion(q: npt.ArrayLike) -> np.ndarray:
    """Rotation vectors ``theta * axis`` (``theta`` in [0, pi]) of quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array_like, shape (4,) or (m, 4)
        Unit quaternions (normalised here); ``q`` and ``-q`` give the same rotation vector.

    Returns
    -------
    ndarray, shape (3,) or (m, 3), [rad]
    """
    a = np.asarray(q, dtype=float)
    if a.shape[-1:] != (4,) or a.ndim not in (1, 2):
        raise ShapeError(f"q must have shape (4,) or (m, 4); got shape {a.shape}")
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    a = a * np.where(a[..., :1] < 0.0, -1.0, 1.0)  # w >= 0: the shorter way round
    return _log2(a)


def rotation_from_quaternion(q: npt.ArrayLike) -> np.ndarray:
    """Rotation matrices of unit quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array_like, shape (4,) or (m, 4)
        Unit quaternions (normalised here).

    Returns
    -------
    ndarray, shape (3, 3) or (m, 3, 3)
    """
    a = np.asarray(q, dtype=float)
    if a.shape[-1:] != (4,) or a.ndim not in (1, 2):
        raise ShapeError(f"q must have shape (4,) or (m, 4); got shape {a.shape}")
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    w, x, y, z = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    R = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                  2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                  2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)
    return R.reshape(a.shape[:-1] + (3, 3))


def quaternion_from_rotation(R: npt.ArrayLike) -> np.ndarray:
    """Unit quaternions ``(w, x, y, z)`` with ``w >= 0`` of rotation matrices.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (m, 3, 3)
        Rotation matrices (orthonormal, determinant +1; checked).

    Returns
    -------
    ndarray, shape (4,) or (m, 4)
    """
    a = np.asarray(R, dtype=float)
    single = a.ndim == 2
    q = _quaternions(a[None] if single else a, "R", single=single)
    q = q * np.where(q[:, :1] < 0.0, -1.0, 1.0)
    return q[0] if single else q


def _quaternions(x: npt.ArrayLike, name: str, n: int | None = None, *, single: bool = False
                 ) -> np.ndarray:
    """Validate (P, 3, 3) rotations or (P, 4) quaternions; return (P, 4) unit quaternions."""
    try:
        a = np.array(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be numeric; got {x!r}") from exc
    p = "P" if n is None else str(n)
    want = f"({p}, 3, 3) rotation matrices or ({p}, 4) quaternions (w, x, y, z)"
    if a.ndim == 3 and a.shape[1:] == (3, 3) and (n is None or a.shape[0] == n):
        a = as_matrix(a, name, (None, 3, 3))
        err = np.abs(a @ np.swapaxes(a, 1, 2) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(a) if a.shape[0] else np.zeros(0)
        bad = np.flatnonzero((err > ROTATION_TOL) | (det < 0.0))
        if bad.size:
            where = "" if single else f"[{bad[0]}]"
            raise InvalidParameterError(
                f"{name}{where} is not a rotation matrix (orthonormal, det +1): "
                f"|R R^T - I| = {err[bad[0]]:.3g}, det = {det[bad[0]]:.6g}")
        from scipy.spatial.transform import Rotation  # scipy.spatial: ~0.7 s cold, on first use

        xyzw = Rotation.from_matrix(a).as_quat()
        return np.ascontiguousarray(xyzw[:, [3, 0, 1, 2]])
    if a.ndim == 2 and a.shape[1] == 4 and (n is None or a.shape[0] == n):
        a = as_matrix(a, name, (None, 4))
        norm = np.linalg.norm(a, axis=1)
        bad = np.flatnonzero(np.abs(norm - 1.0) > ROTATION_TOL)
        if bad.size:
            where = "" if single else f"[{bad[0]}]"
            raise InvalidParameterError(
                f"{name}{where} is not a unit quaternion: norm {norm[bad[0]]:.9g}")
        return a / norm[:, None]
    raise ShapeError(f"{name} must have shape {want}; got shape {a.shape}")


def _orientation(x: npt.ArrayLike, name: str) -> np.ndarray:
    """One orientation, (3, 3) rotation or (4,) quaternion, as a unit quaternion (4,)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be numeric; got {x!r}") from exc
    if a.shape in ((3, 3), (4,)):
        return _quaternions(a[None], name, single=True)[0]
    raise ShapeError(f"{name} must be a (3, 3) rotation matrix or a (4,) quaternion (w, x, y, z); "
                     f"got shape {a.shape}")


def _continuous(q: np.ndarray) -> np.ndarray:
    """Flip signs so that consecutive quaternions lie in the same hemisphere (q . q_prev >= 0)."""
    if q.shape[0] < 2:
        return q
    flip = np.where((q[1:] * q[:-1]).sum(axis=1) < 0.0, -1.0, 1.0)
    sign = np.concatenate(([1.0], np.cumprod(flip)))
    return q * sign[:, None]


def _align(q: np.ndarray, ref: np.ndarray, positive_side: bool = True) -> np.ndarray:
    """``q`` or ``-q``, whichever has ``q . ref >= 0`` (``<= 0`` if not ``positive_side``)."""
    d = float(q @ ref)
    return -q if (d < 0.0) == positive_side and d != 0.0 else q


def _minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking the unit vector ``a`` to the unit vector ``b``, (3, 3)."""
    v = np.cross(a, b)
    c = float(a @ b)
    if c > -1.0 + 1e-12:
        V = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
        return np.eye(3) + V + (V @ V) / (1.0 + c)
    axis = np.cross(a, np.eye(3)[int(np.argmin(np.abs(a)))])
    axis /= np.linalg.norm(axis)
    return 2.0 * np.outer(axis, axis) - np.eye(3)  # half turn about an axis normal to a



# --- rotation matrices and rotation vectors (SO(3) exp and log, one rotation) ---------------
def hat(w: npt.ArrayLike) -> np.ndarray:
    """The skew-symmetric matrix ``[w]_x`` of a 3-vector, shape (3, 3): ``[w]_x v = w x v``."""
    w = np.asarray(w, dtype=float)
    if w.shape != (3,):
        raise ShapeError(f"w must have shape (3,); got shape {w.shape}")
    return _hat(w)


def _hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rotation_from_rotvec(rotvec: npt.ArrayLike) -> np.ndarray:
    """Return the SO(3) exponential: rotation by ``|rotvec|`` [rad] about it, shape (3, 3)."""
    w = np.asarray(rotvec, dtype=float)
    theta = float(np.sqrt(w @ w))
    W = _hat(w)
    if theta < 1e-8:  # Taylor expansion to second order
        return np.eye(3) + W + 0.5 * (W @ W)
    return np.eye(3) + (np.sin(theta) / theta) * W + ((1.0 - np.cos(theta)) / theta**2) * (W @ W)


def rotvec_from_rotation(R: np.ndarray) -> np.ndarray:
    """Return the SO(3) logarithm, the rotation vector ``theta * axis`` with ``theta`` in [0, pi].

    Accurate near the identity and near a half turn (where ``sin theta`` vanishes and the axis
    is read from the symmetric part instead). ``R`` is not checked: this is the per-tick kernel
    of the rotational impedance (validate once with :func:`as_rotation`).
    """
    cos = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    v = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])  # sin(th) axis
    sin = float(np.sqrt(v @ v))
    theta = float(np.arctan2(sin, cos))
    if theta < 1e-6:
        return v * (1.0 + theta * theta / 6.0)
    if theta < np.pi - 1e-4:
        return v * (theta / sin)
    # Near pi: R + I = 2 cos^2(th/2) I + ... ; use the column of the symmetric part with the
    # largest diagonal, then fix the sign of the axis with the antisymmetric part.
    S = 0.5 * (R + R.T) - cos * np.eye(3)  # = (1 - cos) a a^T
    i = int(np.argmax(np.diag(S)))
    axis = S[:, i] / np.sqrt(max(S[i, i], 1e-300))
    axis /= np.linalg.norm(axis)
    if axis @ v < 0.0:
        axis = -axis
    return theta * axis


def as_rotation(R: npt.ArrayLike, name: str) -> np.ndarray:
    """Check a rotation matrix (orthonormal, determinant +1) and return it as a float array."""
    a = as_matrix(R, name, (3, 3))
    if not np.allclose(a @ a.T, np.eye(3), atol=1e-6) or np.linalg.det(a) < 0.0:
        raise InvalidParameterError(f"{name} must be a rotation matrix (orthonormal, det +1)")
    return a
