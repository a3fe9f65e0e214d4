r"""Conditioning a ProMP on via-points: Gaussian conditioning in closed form.

Observing positions or velocities ``o = H w + e`` with ``e ~ N(0, R)`` (``H`` stacks the basis
rows of the constrained times, orders and dimensions) gives the posterior over the weights

.. math::

   \mu_w' = \mu_w + L\, S^{-1} (o - H \mu_w), \qquad
   \Sigma_w' = \Sigma_w - L\, S^{-1} L^T, \qquad L = \Sigma_w H^T,\; S = H \Sigma_w H^T + R

(Paraschos et al. 2018, Eq. 13-14). ``S`` is the prior covariance of the observations; when it
is nearly singular (two via-points at one instant with tiny ``std``, more constraints than the
basis can follow) the result is sensitive to rounding and a :class:`ConditioningWarning` says
so.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._validation import as_times
from ..errors import InvalidParameterError, ShapeError

if TYPE_CHECKING:
    from .promp import ProMP

__all__ = ["condition", "ConditioningWarning", "CONDITION_LIMIT", "MISS_LIMIT"]

CONDITION_LIMIT = 1e10
"""Condition number of ``S`` above which :func:`condition` warns."""

MISS_LIMIT = 10.0
"""How many of its ``std`` the conditioned mean may miss a via-point value by before
:func:`condition` warns (a prior with almost no variance there, as where all demonstrations
pass through the same point)."""


class ConditioningWarning(RuntimeWarning):
    """Conditioning a ProMP on via-points was numerically poor (nearly singular ``S``)."""


def _values(x: npt.ArrayLike, name: str, k: int, D: int) -> np.ndarray:
    a = np.array(x, dtype=float)
    if a.ndim == 1 and k == 1:
        a = a[None, :]
    if a.shape != (k, D):
        raise ShapeError(f"{name} must have shape ({D},) or ({k}, {D}) for {k} time(s); "
                         f"got shape {a.shape}")
    if np.any(np.isinf(a)):
        raise InvalidParameterError(f"{name} must be finite (NaN marks a free dimension)")
    return a


def _stds(x: npt.ArrayLike, name: str, k: int, D: int) -> np.ndarray:
    try:
        a = np.broadcast_to(np.asarray(x, dtype=float), (k, D))
    except ValueError:
        raise ShapeError(f"{name} must be a scalar, shape ({D},) or ({k}, {D}); "
                         f"got shape {np.shape(x)}") from None
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise InvalidParameterError(f"{name} must be finite and positive; got {np.asarray(x)}")
    return a


def condition(promp: ProMP, t: npt.ArrayLike, position: npt.ArrayLike | None = None,
              velocity: npt.ArrayLike | None = None, std: npt.ArrayLike = 1e-6,
              velocity_std: npt.ArrayLike | None = None) -> ProMP:
    """The ProMP conditioned on positions and/or velocities at one or several times.

    Parameters
    ----------
    promp : ProMP
    t : float or array_like, shape (k,)
        The via-point times [s] (any order, several at once). Outside ``[0, duration]`` the
        distribution is held (as :meth:`ProMP.mean` is): a position there constrains the end
        (or start) position, and a non-zero velocity there cannot be met (a warning says so).
    position : array_like, shape (D,) or (k, D), optional
        Desired positions; a NaN leaves that dimension free at that time.
    velocity : array_like, shape (D,) or (k, D), optional
        Desired velocities [unit/s]; NaN for free.
    std : float or array_like, broadcast to (k, D)
        Standard deviation of the position observations (how tightly to pass), > 0.
    velocity_std : float or array_like, optional
        Likewise for the velocities; ``std`` by default.

    Returns
    -------
    ProMP
        The posterior: same basis, duration and noise.

    Warns
    -----
    ConditioningWarning
        The observations' prior covariance ``S`` has a condition number above
        :data:`CONDITION_LIMIT`, or the result misses a via-point value by more than
        :data:`MISS_LIMIT` times its ``std`` (where the demonstrations agree exactly, the prior
        is nearly certain and a via-point there hardly moves the mean).
    """
    ts = np.atleast_1d(as_times(np.atleast_1d(np.asarray(t, dtype=float)), "t",
                                strictly_increasing=False))
    k, D = ts.shape[0], promp.n_dims
    if position is None and velocity is None:
        raise InvalidParameterError("give a position, a velocity or both to condition on")
    rows, obs, var = [], [], []
    for order, val, sd, name in ((0, position, std, "position"),
                                 (1, velocity, std if velocity_std is None else velocity_std,
                                  "velocity")):
        if val is None:
            continue
        v = _values(val, name, k, D)
        s = _stds(sd, "std" if order == 0 or velocity_std is None else "velocity_std", k, D)
        F = promp.features(ts, order)  # (k, K)
        nb = F.shape[1]
        for j in range(k):
            for d in range(D):
                if np.isnan(v[j, d]):
                    continue
                h = np.zeros(D * nb)
                h[d * nb:(d + 1) * nb] = F[j]
                rows.append(h)
                obs.append(v[j, d])
                var.append(s[j, d] ** 2)
    if not rows:
        raise InvalidParameterError("every via-point value is NaN: nothing to condition on")
    H = np.asarray(rows)
    mu, cov = promp.weight_mean, promp.weight_covariance
    L = cov @ H.T
    S = H @ L + np.diag(var)
    lam = np.linalg.eigvalsh(S)  # S is symmetric positive semi-definite
    c = lam[-1] / lam[0] if lam[0] > 0 else np.inf
    poor = not c < CONDITION_LIMIT
    if poor:
        warnings.warn(
            f"conditioning on {len(obs)} via-point value(s) is poorly conditioned "
            f"(condition number {c:.3g} > {CONDITION_LIMIT:g}): via-points too close together, "
            "too many for the basis, or std too small for the prior", ConditioningWarning,
            stacklevel=3)
    rhs = np.column_stack([np.asarray(obs) - H @ mu, L.T])
    try:
        X = np.linalg.solve(S, rhs)
    except np.linalg.LinAlgError:  # exactly singular: the least-squares (pseudo-inverse) answer
        X = np.linalg.lstsq(S, rhs, rcond=None)[0]
    if not np.all(np.isfinite(X)):
        X = np.linalg.lstsq(S, rhs, rcond=None)[0]
    new_mu = mu + L @ X[:, 0]
    new_cov = cov - L @ X[:, 1:]
    miss = np.abs(H @ new_mu - np.asarray(obs)) / np.sqrt(np.asarray(var))
    if not poor and miss.max() > MISS_LIMIT:  # one warning per call
        warnings.warn(
            f"the conditioned mean misses a via-point value by {miss.max():.3g} times its std: "
            "the prior (the demonstrations) leaves almost no variance there, so the via-point "
            "barely moves it; fit with a larger regularization or use a larger std",
            ConditioningWarning, stacklevel=3)
    return promp._replace(mean=new_mu, covariance=0.5 * (new_cov + new_cov.T))
