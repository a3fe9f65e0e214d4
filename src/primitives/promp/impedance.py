r"""A task-space impedance whose stiffness follows a ProMP's variability.

Where the demonstrations agree the robot should hold the mean tightly; where they vary, the
variation was not important to the demonstrator and the robot may yield (the minimal
intervention principle). With the ProMP's positional covariance ``Sigma(t) = V diag(sigma_i^2)
V^T`` at each time, the stiffness has the same principal axes and the eigenvalues

.. math::

   k_i(t) = k_{min} + \frac{k_{max} - k_{min}}{1 + \sigma_i^2(t) / \sigma_{ref}^2},
   \qquad K(t) = V \operatorname{diag}(k_i) V^T,

so ``K(t)`` is symmetric positive definite with eigenvalues in ``[k_min, k_max]`` at every time
(``k_max`` where a direction does not vary, half-way at ``sigma = sigma_ref``). The damping is
``B(t) = 2 zeta sqrt(m K(t))`` (critical for ``zeta = 1`` on a point mass ``m``) and the force
follows the paper's task-space impedance,

.. math:: \tau = J_v^T \left[K(t) (\mu(t) - p) + B(t) (\dot\mu(t) - J_v \dot q)\right].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import positive, readonly, real
from ..actions import BoundTaskAction, TaskSpaceAction
from ..errors import InvalidParameterError, ShapeError, UnknownNameError
from ..robots.protocol import Robot
from .promp import ProMP

__all__ = ["VariabilityImpedance", "stiffness_from_covariance"]


def stiffness_from_covariance(covariance: npt.ArrayLike, stiffness: Sequence[float],
                              reference_std: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and its matrix square root from positional covariances.

    Parameters
    ----------
    covariance : array_like, shape (..., n, n)
        Symmetric positive semi-definite covariances [m^2].
    stiffness : (float, float)
        ``(k_min, k_max)`` [N/m], ``0 < k_min <= k_max``.
    reference_std : float
        ``sigma_ref`` [m], > 0.

    Returns
    -------
    K : ndarray, shape (..., n, n)
        Symmetric positive definite, eigenvalues in ``[k_min, k_max]`` [N/m].
    sqrt_K : ndarray, shape (..., n, n)
        Its symmetric square root.
    """
    k_min, k_max = _bounds(stiffness)
    s2 = positive(reference_std, "reference_std") ** 2
    lam, V = np.linalg.eigh(np.asarray(covariance, dtype=float))
    k = k_min + (k_max - k_min) / (1.0 + np.maximum(lam, 0.0) / s2)
    K = np.einsum("...ij,...j,...kj->...ik", V, k, V)
    R = np.einsum("...ij,...j,...kj->...ik", V, np.sqrt(k), V)
    return 0.5 * (K + np.swapaxes(K, -1, -2)), 0.5 * (R + np.swapaxes(R, -1, -2))


def _bounds(stiffness: Sequence[float]) -> tuple[float, float]:
    try:
        k_min, k_max = (float(x) for x in stiffness)
    except (TypeError, ValueError):
        raise InvalidParameterError(
            f"stiffness must be a pair (k_min, k_max) [N/m]; got {stiffness!r}") from None
    if not (np.isfinite(k_max) and 0.0 < k_min <= k_max):
        raise InvalidParameterError(
            f"stiffness must satisfy 0 < k_min <= k_max < inf; got ({k_min}, {k_max})")
    return k_min, k_max


@dataclass(frozen=True, eq=False, init=False)
class VariabilityImpedance(TaskSpaceAction):
    """Translational impedance to a ProMP's mean, stiff where its demonstrations agree.

    Parameters
    ----------
    promp : ProMP
        A 3-D ProMP of the frame's position [m], world coordinates.
    stiffness : (float, float)
        ``(k_min, k_max)`` [N/m], the bounds of the stiffness's eigenvalues.
    reference_std : float, optional
        ``sigma_ref`` [m]; by default the median of the ProMP's standard deviation (root mean of
        the three variances) over its duration, so half of the movement is stiffer than the mid
        value.
    damping_ratio : float
        ``zeta`` >= 0 (1 by default).
    mass : float
        ``m`` [kg] in the damping formula (1 by default).
    t0 : float
        Time [s] of the run at which the ProMP starts (its mean is held before and after).
    frame : str
        The frame the impedance acts on.

    Notes
    -----
    In a simulation run the impedance reports the signal ``"stiffness"``, ``K(t)`` of shape
    (3, 3), at every tick (``run.signals["stiffness"]`` has shape (m, 3, 3)).
    """

    promp: ProMP
    stiffness_bounds: tuple[float, float]
    reference_std: float
    damping_ratio: float
    mass: float
    t0: float
    frame: str

    def __init__(self, promp: ProMP, stiffness: Sequence[float] = (100.0, 1000.0), *,
                 reference_std: float | None = None, damping_ratio: float = 1.0,
                 mass: float = 1.0, t0: float = 0.0, frame: str = "ee") -> None:
        if not isinstance(promp, ProMP):
            raise InvalidParameterError(f"promp must be a ProMP; got {type(promp).__name__}")
        if promp.n_dims != 3:
            raise ShapeError(f"promp must have 3 dimensions (a position); got {promp.n_dims}")
        if reference_std is None:
            var = promp.covariance(np.linspace(0.0, promp.duration, 101))
            reference_std = max(float(np.median(np.sqrt(np.trace(var, axis1=1, axis2=2) / 3))),
                                1e-9)
        if not isinstance(frame, str):
            raise InvalidParameterError(f"frame must be a frame name; got {frame!r}")
        t0 = real(t0, "t0")
        for key, value in (("promp", promp), ("stiffness_bounds", _bounds(stiffness)),
                           ("reference_std", positive(reference_std, "reference_std")),
                           ("damping_ratio", positive(damping_ratio, "damping_ratio",
                                                      allow_zero=True)),
                           ("mass", positive(mass, "mass")), ("t0", float(t0)),
                           ("frame", frame)):
            object.__setattr__(self, key, value)

    def gains(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``K(t)`` [N/m] and ``B(t)`` [N s/m], each shape (3, 3) or (m, 3, 3)."""
        ta = np.asarray(t, dtype=float)
        K, R = stiffness_from_covariance(self.promp.covariance(ta - self.t0),
                                         self.stiffness_bounds, self.reference_std)
        return K, (2.0 * self.damping_ratio * np.sqrt(self.mass)) * R

    def stiffness(self, t: npt.ArrayLike) -> np.ndarray:
        """``K(t)`` [N/m], shape (3, 3) or (m, 3, 3)."""
        return self.gains(t)[0]

    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Force [N] (and zero moment) on the frame, shape (6,), world axes."""
        _check_frame(robot, self.frame)
        K, B = self.gains(t)
        p0, v0 = self.promp.mean(t - self.t0), self.promp.mean(t - self.t0, 1)
        v = robot.jacobian(self.frame)[:3] @ robot.dq
        return np.concatenate([K @ (p0 - robot.frame_position(self.frame)) + B @ (v0 - v),
                               np.zeros(3)])

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Evaluate the mean and the gains once on the tick grid."""
        _check_frame(robot, self.frame)
        return _BoundVariability(self, robot, np.asarray(times, dtype=float))

    def __repr__(self) -> str:
        lo, hi = self.stiffness_bounds
        return (f"VariabilityImpedance({self.promp!r}, stiffness=({lo:g}, {hi:g}), "
                f"reference_std={self.reference_std:.3g}, frame={self.frame!r})")


def _check_frame(robot: Robot, frame: str) -> None:
    if frame not in robot.frames:
        raise UnknownNameError("frame", frame, robot.frames)


class _BoundVariability(BoundTaskAction):
    # F = F0[k] - [K_k, B_k] [p; J_v dq] with F0[k] = K_k mu(t_k) + B_k dmu(t_k) on the grid.
    def __init__(self, z: VariabilityImpedance, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.frame = robot, z.frame
        K, B = z.gains(times)
        s = times - z.t0
        self.K = readonly(np.ascontiguousarray(K))
        self.F0 = np.zeros((times.shape[0], 6))
        self.F0[:, :3] = (np.einsum("mij,mj->mi", K, z.promp.mean(s))
                          + np.einsum("mij,mj->mi", B, z.promp.mean(s, 1)))
        self.G = np.zeros((times.shape[0], 6, 9))
        self.G[:, :3, :3], self.G[:, :3, 3:6] = K, B
        self._x = np.zeros(9)
        self.signals = {"stiffness": self.K[0]}

    def force(self, k: int, t: float) -> np.ndarray:
        r, f, x = self.robot, self.frame, self._x
        x[:3] = r.frame_position(f)
        r.jacobian(f).dot(r.dq, out=x[3:])
        self.signals["stiffness"] = self.K[k]
        return self.F0[k] - self.G[k].dot(x)
