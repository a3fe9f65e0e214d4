"""Rotation maths in one place: quaternions, rotation matrices, rotation vectors, SO(3) log/exp.

Conventions (as MuJoCo and mink): quaternions are ``(w, x, y, z)``, scalar first;
:mod:`scipy.spatial.transform` uses ``(x, y, z, w)`` and is only used inside. A rotation
matrix ``R`` maps a frame's axes to world axes; a quaternion ``q`` is the same rotation as
``R(q)``; angular velocities are in world axes, ``dq/dt = 1/2 omega * q`` (quaternion product),
``dR/dt = [omega]_x R``. A rotation vector ``r = theta * axis`` has ``theta`` in [0, pi] when it
comes from a logarithm.

The public functions follow pytransform3d's ``<to>_from_<from>`` names. The private kernels
(``_qmul``, ``_log2``, ``_exp_half``, ...) are vectorised over leading axes and used by the
quaternion DMP; they stay written out because they are the inner loop of its fit and rollout.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ._validation import as_matrix
from .errors import InvalidParameterError, ShapeError

__all__ = [
    "ROTATION_TOL",
    "rotation_from_quaternion",
    "quaternion_from_rotation",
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

