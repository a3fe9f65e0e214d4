r"""Co-activation and blending of ProMPs: products of Gaussians with activation weights.

Co-activating ProMPs with constant activations ``alpha_i`` is the product of their weight
distributions raised to the activations (Paraschos et al. 2018, Sec. 2.4):

.. math:: \Sigma^{-1} = \sum_i \alpha_i \Sigma_i^{-1}, \qquad
          \mu = \Sigma \sum_i \alpha_i \Sigma_i^{-1} \mu_i .

Blending with activations that change in time is the same product taken at each time on the
position distributions, ``N(y | mu_i(t), Sigma_i(t))^{alpha_i(t)}``, which in general is no
longer a ProMP of the same basis; :func:`blend` returns it on a time grid.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_times, readonly
from ..errors import InvalidParameterError, ShapeError
from ..trajectory import SampledTrajectory
from .promp import ProMP

__all__ = ["coactivate", "blend", "TrajectoryDistribution"]


def _same_family(promps: Sequence[ProMP]) -> None:
    if len(promps) < 2 or not all(isinstance(p, ProMP) for p in promps):
        raise InvalidParameterError("give at least two ProMPs")
    a = promps[0]
    for i, b in enumerate(promps[1:], 1):
        if (b.n_dims, b.basis.n_basis, b.basis.width, b.basis.offset) != (
                a.n_dims, a.basis.n_basis, a.basis.width, a.basis.offset):
            raise ShapeError(f"promps[{i}] = {b!r} does not share the basis of promps[0] = {a!r}")


def _activations(alpha: npt.ArrayLike, n: int) -> np.ndarray:
    a = np.asarray(alpha, dtype=float)
    if a.shape != (n,) or not np.all(np.isfinite(a)) or np.any(a < 0) or a.sum() <= 0:
        raise InvalidParameterError(
            f"activations must be {n} finite values >= 0, not all zero; got {a.tolist()}")
    return a


def _inv(c: np.ndarray) -> np.ndarray:
    return np.linalg.pinv(c, hermitian=True)


def coactivate(promps: Sequence[ProMP], activations: npt.ArrayLike | None = None) -> ProMP:
    """The product of the ProMPs' weight distributions with constant activations.

    Parameters
    ----------
    promps : sequence of ProMP
        At least two, with the same dimensions and basis.
    activations : array_like, shape (len(promps),), optional
        ``alpha_i >= 0``, not all zero; ones by default (both tasks at once).

    Returns
    -------
    ProMP
        With the first ProMP's duration; the noise is the activation-weighted mean.
    """
    _same_family(promps)
    a = _activations(np.ones(len(promps)) if activations is None else activations, len(promps))
    P = sum(ai * _inv(p.weight_covariance) for ai, p in zip(a, promps))
    b = sum(ai * _inv(p.weight_covariance) @ p.weight_mean for ai, p in zip(a, promps))
    cov = _inv(np.asarray(P))
    noise = sum(ai * p.noise for ai, p in zip(a, promps)) / a.sum()
    return promps[0]._replace(mean=cov @ b, covariance=0.5 * (cov + cov.T), noise=noise)


@dataclass(frozen=True, eq=False, init=False)
class TrajectoryDistribution:
    """Gaussian positions on a time grid: mean (m, D) and covariance (m, D, D).

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing times [s].
    mean : array_like, shape (m, D)
    covariance : array_like, shape (m, D, D)
    """

    times: np.ndarray
    mean: np.ndarray
    covariance: np.ndarray

    def __init__(self, times: npt.ArrayLike, mean: npt.ArrayLike,
                 covariance: npt.ArrayLike) -> None:
        t = as_times(times, "times", min_len=2)
        mu = np.asarray(mean, dtype=float)
        cov = np.asarray(covariance, dtype=float)
        if mu.ndim != 2 or mu.shape[0] != t.shape[0] or cov.shape != (*mu.shape, mu.shape[1]):
            raise ShapeError(f"mean must be (m, D) and covariance (m, D, D) for m = "
                             f"{t.shape[0]}; got {mu.shape} and {cov.shape}")
        for key, v in (("times", t), ("mean", mu), ("covariance", cov)):
            object.__setattr__(self, key, readonly(np.array(v)))

    @property
    def std(self) -> np.ndarray:
        """Standard deviation per dimension, shape (m, D)."""
        return np.sqrt(np.maximum(np.diagonal(self.covariance, axis1=1, axis2=2), 0.0))

    def trajectory(self) -> SampledTrajectory:
        """The mean as a trajectory (derivatives by finite differences)."""
        return SampledTrajectory(self.times, self.mean)


def blend(promps: Sequence[ProMP], times: npt.ArrayLike,
          activations: Callable[[np.ndarray], npt.ArrayLike] | npt.ArrayLike,
          *, noise: bool = True) -> TrajectoryDistribution:
    """Blend ProMPs with time-varying activations: a product of Gaussians at each time.

    Parameters
    ----------
    promps : sequence of ProMP
        With the same number of dimensions (the bases may differ).
    times : array_like, shape (m,)
        Strictly increasing times [s].
    activations : callable or array_like, shape (m, len(promps))
        ``alpha_i(t) >= 0`` with a positive sum at every time, or a function of the times
        returning that array (e.g. a sigmoid hand-over from one to the other).
    noise : bool
        Include each ProMP's observation noise, which keeps the per-time covariances
        invertible where a ProMP's demonstrations agree exactly.
    """
    if len(promps) < 2 or len({p.n_dims for p in promps}) != 1:
        raise InvalidParameterError("give at least two ProMPs of the same dimension")
    ts = as_times(times, "times", min_len=2)
    A = np.asarray(activations(ts) if callable(activations) else activations, dtype=float)
    if A.shape != (ts.shape[0], len(promps)):
        raise ShapeError(f"activations must have shape ({ts.shape[0]}, {len(promps)}); "
                         f"got {A.shape}")
    for row in A:
        _activations(row, len(promps))
    D = promps[0].n_dims
    P = np.zeros((ts.shape[0], D, D))
    b = np.zeros((ts.shape[0], D))
    for i, p in enumerate(promps):
        prec = np.linalg.pinv(p.covariance(ts, noise=noise), hermitian=True)
        P += A[:, i, None, None] * prec
        b += A[:, i, None] * np.einsum("mde,me->md", prec, p.mean(ts))
    cov = np.linalg.pinv(P, hermitian=True)
    return TrajectoryDistribution(ts, np.einsum("mde,me->md", cov, b), cov)
