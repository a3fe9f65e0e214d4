"""Coupling terms added to the transformation system at run time: obstacle avoidance."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_matrix, as_vector, positive, readonly
from ..errors import InvalidParameterError, ShapeError

__all__ = ["ObstacleCoupling", "rotation_about"]

#: Tolerance for accepting a fixed ``rotation`` (``max |R R^T - I|``), as for quaternion DMPs.
ROTATION_TOL = 1e-6


def rotation_about(axis: npt.ArrayLike, angle: float) -> np.ndarray:
    r"""Rodrigues' formula ``I + sin(a) [r] + (1 - cos(a)) [r]^2`` for a unit ``axis``, (3, 3)."""
    r = np.asarray(axis, dtype=float)
    k = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


@dataclass(frozen=True, eq=False, init=False)
class ObstacleCoupling:
    r"""Hoffmann et al.'s obstacle-avoidance coupling term (the paper's equation 13).

    .. math::

        C = \gamma R \dot p \, \theta \, e^{-\beta \theta}, \qquad
        \theta = \arccos \frac{(o - p)^T \dot p}{\|o - p\| \|\dot p\|}

    with ``R`` the rotation by ``sign * 90`` degrees about ``r = (o - p) x dp`` (Rodrigues'
    formula in 3-D; in the plane ``R = sign * [[0, -s], [s, 0]]`` with ``s`` the sign of the
    z component of ``r``). With ``sign=+1`` the term turns the velocity away from the obstacle.

    The variant used for the paper's figure (:doc:`/paper_setups`, example 4) drops the
    ``theta`` factor and uses a fixed rotation: ``ObstacleCoupling(o, 300, 3, theta_factor=False,
    rotation=[[0, 1], [-1, 0]])``.

    Well defined everywhere: ``C = 0`` at zero velocity and at ``p = o``; when the velocity
    points straight at the obstacle (``theta = 0``, axis undefined) the paper's form gives 0
    and the fixed-rotation form needs no axis. Without the ``theta`` factor and without a
    fixed rotation, the axis there is taken perpendicular to the velocity and to the world
    axis least aligned with it (a deterministic choice).

    Parameters
    ----------
    obstacle : array_like, shape (2,) or (3,), [m]
        Obstacle point ``o``.
    gamma : float, [s]
        Amplitude ``gamma``. ``C`` enters ``tau^2 d^2p/dt^2 = alpha_z beta_z (g - p) -
        alpha_z tau dp/dt + f + C``, so it is a length [m] (an acceleration times ``tau^2``);
        ``R`` and ``theta`` are dimensionless and ``dp`` is in m/s, so ``gamma`` is in
        seconds.
    beta : float, [1/rad]
        Decay rate ``beta``.
    theta_factor : bool
        Include the factor ``theta`` (the paper's form) or not (the figures' variant).
    rotation : array_like, shape (d, d), optional
        A fixed rotation (orthonormal, determinant +1, to ``1e-6``) used instead of the
        ``+-90`` degree rotation about ``r``.
    sign : {+1, -1}
        ``+90`` or ``-90`` degrees about ``r``.
    """

    obstacle: np.ndarray
    gamma: float = 1000.0
    beta: float = 20.0 / math.pi
    theta_factor: bool = True
    rotation: np.ndarray | None = None
    sign: int = 1

    def __init__(self, obstacle: npt.ArrayLike, gamma: float = 1000.0,
                 beta: float = 20.0 / math.pi, theta_factor: bool = True,
                 rotation: npt.ArrayLike | None = None, sign: int = 1) -> None:
        o = as_vector(obstacle, "obstacle")
        if o.shape[0] not in (2, 3):
            raise ShapeError(f"obstacle must have shape (2,) or (3,); got {o.shape}")
        object.__setattr__(self, "obstacle", readonly(o.copy()))
        object.__setattr__(self, "gamma", positive(gamma, "gamma", allow_zero=True))
        object.__setattr__(self, "beta", positive(beta, "beta", allow_zero=True))
        object.__setattr__(self, "theta_factor", theta_factor)
        object.__setattr__(self, "rotation", None)
        object.__setattr__(self, "sign", sign)
        if self.sign not in (1, -1):
            raise InvalidParameterError(f"sign must be +1 or -1; got {self.sign!r}")
        if rotation is not None:
            r = as_matrix(rotation, "rotation", (o.shape[0], o.shape[0]))
            err = float(np.abs(r @ r.T - np.eye(r.shape[0])).max())
            det = float(np.linalg.det(r))
            if err > ROTATION_TOL or det < 0.0:
                raise InvalidParameterError(
                    f"rotation must be a rotation matrix (orthonormal, det +1): "
                    f"|R R^T - I| = {err:.3g}, det = {det:.6g}")
            object.__setattr__(self, "rotation", readonly(r.copy()))

    @property
    def n_dims(self) -> int:
        """2 (planar) or 3 (spatial)."""
        return int(self.obstacle.shape[0])

    def __call__(self, t: float, p: npt.ArrayLike, dp: npt.ArrayLike) -> np.ndarray:
        """Coupling term at position ``p`` [m] and velocity ``dp`` [m/s], shape (d,) [m].

        Raises
        ------
        ShapeError, InvalidParameterError
            ``p`` or ``dp`` of the wrong shape, or not finite.
        """
        p = np.asarray(p, dtype=float)
        v = np.asarray(dp, dtype=float)
        if p.shape != (self.n_dims,) or v.shape != (self.n_dims,):
            raise ShapeError(
                f"p and dp must have shape ({self.n_dims},); got {p.shape} and {v.shape}"
            )
        d = self.obstacle - p
        nd, nv = math.sqrt(float(d @ d)), math.sqrt(float(v @ v))
        if not (math.isfinite(nd) and math.isfinite(nv)):  # NaN would pass min/max below
            for name, a in (("p", p), ("dp", v)):
                if not np.all(np.isfinite(a)):
                    raise InvalidParameterError(f"{name} must be finite; got {a.tolist()}")
        if nd == 0.0 or nv == 0.0:
            return np.zeros(self.n_dims)
        cos = min(1.0, max(-1.0, float(d @ v) / (nd * nv)))
        theta = math.acos(cos)
        amp = self.gamma * math.exp(-self.beta * theta)
        if self.theta_factor:
            amp *= theta
            if amp == 0.0:
                return np.zeros(self.n_dims)
        return amp * (self._rotate(d, v, nv) if self.rotation is None else self.rotation @ v)

    def _rotate(self, d: np.ndarray, v: np.ndarray, nv: float) -> np.ndarray:
        sgn = float(self.sign)
        if self.n_dims == 2:
            rz = d[0] * v[1] - d[1] * v[0]
            s = 1.0 if rz >= 0.0 else -1.0  # collinear: any side; turns left by convention
            return sgn * s * np.array([-v[1], v[0]])
        r = np.cross(d, v)
        nr = math.sqrt(float(r @ r))
        if nr <= 1e-12 * float(np.linalg.norm(d)) * nv:
            e = np.zeros(3)
            e[int(np.argmin(np.abs(v)))] = 1.0
            r = np.cross(v, e)
            nr = math.sqrt(float(r @ r))
        return rotation_about(r / nr, sgn * math.pi / 2) @ v

    def __repr__(self) -> str:
        form = "paper" if self.theta_factor and self.rotation is None else "variant"
        return (f"ObstacleCoupling(obstacle={self.obstacle.tolist()}, gamma={self.gamma:g}, "
                f"beta={self.beta:g}, {form})")
