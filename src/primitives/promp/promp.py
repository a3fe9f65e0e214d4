r"""The ProMP value: a Gaussian distribution over trajectories (Paraschos et al. 2013, 2018).

A trajectory of ``D`` dimensions is ``y_d(t) = b(t/T)^T w_d``, with the basis ``b`` of
:mod:`~primitives.promp.basis` and one weight vector per dimension, stacked as
``w = [w_1; ...; w_D]``. The weights are Gaussian, ``w ~ N(mu_w, Sigma_w)``, so at any times the
positions (and velocities) are Gaussian too:

.. math::

   y(t) \sim \mathcal N\left(\Psi(t)\,\mu_w,\; \Psi(t)\,\Sigma_w\,\Psi(t)^T\right),
   \qquad \Psi(t) = I_D \otimes b(t / T)^T,

with the cross-covariance between dimensions in the off-diagonal blocks of ``Sigma_w``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .._io import atomic_savez, load_npz
from .._validation import as_matrix, as_vector, positive, readonly
from ..errors import FileFormatError, InvalidParameterError, PrimitivesError, ShapeError
from .basis import Basis
from .mean import ProMPMean

__all__ = ["ProMP"]

_KIND, _VERSION = "primitives.ProMP", 1


def _times(t: npt.ArrayLike) -> tuple[np.ndarray, bool]:
    ta = np.asarray(t, dtype=float)
    if ta.ndim > 1:
        raise ShapeError(f"t must be a scalar or a 1-D array of times; got shape {ta.shape}")
    if not np.all(np.isfinite(ta)):
        raise InvalidParameterError("t must be finite")
    return np.atleast_1d(ta), ta.ndim == 0


@dataclass(frozen=True, eq=False, init=False)
class ProMP:
    """A probabilistic movement primitive: a Gaussian over the weights of a basis.

    Parameters
    ----------
    n_dims : int
        Number of dimensions ``D`` of the trajectory.
    n_basis : int
        Number of Gaussian basis functions per dimension (20 by default).
    width : float
        Basis width in units of the centre spacing (see :class:`~primitives.promp.Basis`).
    offset : {"none", "constant", "ramp"}
        Extra basis functions (a free constant, or a constant and a ramp).
    duration : float
        ``T`` [s]: the phase is ``t / T``; fitting sets it to the demonstrations' mean duration.
    mean : array_like, shape (D * size,), optional
        ``mu_w``, zeros by default (an unfitted prior).
    covariance : array_like, shape (D * size, D * size), optional
        ``Sigma_w``, symmetric positive semi-definite; the identity by default.
    noise : array_like, shape (D,), optional
        Observation noise variance per dimension [unit^2] (the fit's residual), zeros by
        default; added to the covariance only when asked (``noise=True``).

    Use :meth:`fit` to learn one from demonstrations: ``ProMP(n_dims=2).fit(demos)``.
    """

    basis: Basis
    n_dims: int
    duration: float
    weight_mean: np.ndarray
    weight_covariance: np.ndarray
    noise: np.ndarray

    def __init__(self, n_dims: int, n_basis: int = 20, *, width: float = 1.5,
                 offset: str = "none", duration: float = 1.0,
                 mean: npt.ArrayLike | None = None, covariance: npt.ArrayLike | None = None,
                 noise: npt.ArrayLike | None = None) -> None:
        if isinstance(n_dims, bool) or not isinstance(n_dims, int | np.integer) or n_dims < 1:
            raise InvalidParameterError(f"n_dims must be a positive integer; got {n_dims!r}")
        basis = Basis(n_basis, width, offset)
        n = int(n_dims) * basis.size
        mu = np.zeros(n) if mean is None else as_vector(mean, "mean", n)
        cov = np.eye(n) if covariance is None else as_matrix(covariance, "covariance", (n, n))
        if not np.allclose(cov, cov.T, rtol=1e-9, atol=1e-12 * max(1.0, np.abs(cov).max())):
            raise InvalidParameterError("covariance must be symmetric")
        low = float(np.linalg.eigvalsh(0.5 * (cov + cov.T))[0])
        if low < -1e-9 * max(float(np.abs(cov).max()), 1e-300):
            raise InvalidParameterError(
                f"covariance must be positive semi-definite; its smallest eigenvalue is {low:.3g}")
        nz = np.zeros(n_dims) if noise is None else as_vector(noise, "noise", int(n_dims))
        if np.any(nz < 0):
            raise InvalidParameterError(f"noise variances must be >= 0; got {nz.tolist()}")
        for key, value in (("basis", basis), ("n_dims", int(n_dims)),
                           ("duration", positive(duration, "duration")),
                           ("weight_mean", readonly(np.array(mu))),
                           ("weight_covariance", readonly(0.5 * (cov + cov.T))),
                           ("noise", readonly(np.array(nz)))):
            object.__setattr__(self, key, value)

    def _replace(self, **changes: Any) -> ProMP:
        # A trusted copy with some fields changed (results of our own fit, conditioning,
        # blending): only what changed is converted and made read-only, nothing is
        # re-validated, which keeps conditioning well under a millisecond.
        out = object.__new__(ProMP)
        fields = {"basis": self.basis, "n_dims": self.n_dims, "duration": self.duration,
                  "weight_mean": self.weight_mean, "weight_covariance": self.weight_covariance,
                  "noise": self.noise}
        names = {"mean": "weight_mean", "covariance": "weight_covariance"}
        for key, value in changes.items():
            name = names.get(key, key)
            if isinstance(value, np.ndarray) or name in ("weight_mean", "noise",
                                                         "weight_covariance"):
                value = readonly(np.array(value, dtype=float))
            fields[name] = value
        for key, value in fields.items():
            object.__setattr__(out, key, value)
        return out

    @property
    def n_basis(self) -> int:
        """Number of Gaussian basis functions per dimension."""
        return self.basis.n_basis

    # --- the distribution at given times -------------------------------------------------
    def features(self, t: npt.ArrayLike, order: int = 0) -> np.ndarray:
        """``d^order b(t/T) / dt^order``, shape (m, size), for times ``t`` [s] of shape (m,)."""
        ts, _ = _times(t)
        return self.basis.features(ts / self.duration, order) / self.duration**order

    def mean(self, t: npt.ArrayLike, order: int = 0) -> np.ndarray:
        """Mean position (``order=1``: velocity, 2: acceleration) at ``t`` [s].

        Returns shape (D,) for a scalar ``t``, (m, D) for ``m`` times.
        """
        ts, scalar = _times(t)
        out = self.features(ts, order) @ self.weight_mean.reshape(self.n_dims, -1).T
        return out[0] if scalar else out

    def covariance(self, t: npt.ArrayLike, order: int = 0, *, noise: bool = False
                   ) -> np.ndarray:
        """Covariance between the dimensions at ``t`` [s], shape (D, D) or (m, D, D).

        ``order`` 1 gives the velocities' covariance. With ``noise`` the observation noise of
        the fit is added (the distribution of a new recording rather than of the movement).
        """
        ts, scalar = _times(t)
        F = self.features(ts, order)
        S4 = self.weight_covariance.reshape(self.n_dims, F.shape[1], self.n_dims, F.shape[1])
        out = np.einsum("ms,dset,mt->mde", F, S4, F, optimize=True)
        if noise and order == 0:
            out = out + np.diag(self.noise)
        return out[0] if scalar else out

    def std(self, t: npt.ArrayLike, order: int = 0, *, noise: bool = False) -> np.ndarray:
        """Standard deviation of each dimension at ``t`` [s], shape (D,) or (m, D)."""
        c = self.covariance(t, order, noise=noise)
        return np.sqrt(np.maximum(np.diagonal(c, axis1=-2, axis2=-1), 0.0))

    def velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Mean velocity at ``t`` [s], shape (D,) or (m, D)."""
        return self.mean(t, 1)

    def mean_trajectory(self) -> ProMPMean:
        """The mean as a :class:`~primitives.trajectory.Trajectory` (e.g. a virtual one)."""
        return ProMPMean(self)

    # --- sampling, time scaling ----------------------------------------------------------
    def sample_weights(self, n: int, seed: int | np.random.Generator | None = None
                       ) -> np.ndarray:
        """``n`` weight vectors drawn from ``N(mu_w, Sigma_w)``, shape (n, D * size)."""
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise InvalidParameterError(f"n must be a positive integer; got {n!r}")
        if not (seed is None or isinstance(seed, np.random.Generator)
                or (isinstance(seed, int | np.integer) and not isinstance(seed, bool))):
            raise InvalidParameterError(
                f"seed must be None, an integer or a numpy Generator; got {seed!r}")
        rng = np.random.default_rng(seed)
        lam, V = np.linalg.eigh(self.weight_covariance)
        root = V * np.sqrt(np.maximum(lam, 0.0))
        return self.weight_mean + rng.standard_normal((int(n), lam.shape[0])) @ root.T

    def sample(self, n: int, times: npt.ArrayLike, seed: int | np.random.Generator | None = None
               ) -> np.ndarray:
        """``n`` trajectories drawn from the distribution, on ``times`` [s].

        Returns
        -------
        ndarray, shape (n, m, D)
        """
        F = self.features(times)
        W = self.sample_weights(n, seed).reshape(int(n), self.n_dims, -1)
        return np.einsum("ms,kds->kmd", F, W)

    def with_duration(self, duration: float) -> ProMP:
        """The same distribution over the phase, played out in ``duration`` [s]."""
        return self._replace(duration=positive(duration, "duration"))

    # --- learning and conditioning (defined in fit.py / condition.py) --------------------
    def fit(self, demos: Any, **options: Any) -> ProMP:
        """A ProMP with this basis learnt from demonstrations.

        Each demonstration is fitted on its own phase by ridge regression; the weights' sample
        mean and regularised covariance are the distribution (see :doc:`/concepts/promp`).

        Parameters
        ----------
        demos : sequence of Demonstration or (t, y) pairs
            ``t`` shape (m_k,) [s], ``y`` shape (m_k, D): each its own duration and irregular
            time stamps.
        method : {"ridge", "em"}
            Sample statistics of the per-demonstration fits (default), or refined by
            expectation-maximisation (sensor noise is not counted as variability).
        ridge : float
            Relative ridge (1e-8 by default), >= 0.
        regularization : float
            Relative diagonal added to the weight covariance (1e-6 by default), >= 0.
        iterations, tol : int, float
            EM only: the most iterations (30) and the relative change of the mean weights that
            stops them (1e-6).

        Returns
        -------
        ProMP
            Its duration is the demonstrations' mean duration and its noise the residual
            variance per dimension.
        """
        from .fit import fit

        return fit(self, demos, **options)

    def condition(self, t: npt.ArrayLike, position: npt.ArrayLike | None = None,
                  velocity: npt.ArrayLike | None = None, std: npt.ArrayLike = 1e-6,
                  velocity_std: npt.ArrayLike | None = None) -> ProMP:
        """The ProMP conditioned on positions and/or velocities at one or several times.

        Closed-form Gaussian conditioning of the weights (see :doc:`/concepts/promp`).

        Parameters
        ----------
        t : float or array_like, shape (k,)
            The via-point times [s]; outside ``[0, duration]`` the distribution is held, so a
            position there constrains the end (or start) position.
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
            The posterior, with the same basis, duration and noise.

        Warns
        -----
        ConditioningWarning
            The observations' prior covariance is nearly singular (condition number above
            :data:`~primitives.promp.CONDITION_LIMIT`), or the result misses a via-point by
            more than :data:`~primitives.promp.MISS_LIMIT` times its ``std``: where the
            demonstrations agree exactly the prior is nearly certain.
        """
        from .condition import condition

        return condition(self, t, position, velocity, std, velocity_std)

    # --- files ---------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write to an ``.npz`` file atomically (no pickle); read back with :meth:`load`."""
        atomic_savez(path, _KIND, _VERSION,
                     {"mean": self.weight_mean, "covariance": self.weight_covariance,
                      "noise": self.noise},
                     {"n_dims": self.n_dims, "n_basis": self.basis.n_basis,
                      "width": self.basis.width, "offset": self.basis.offset,
                      "duration": self.duration})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ProMP:
        """Read a file written by :meth:`save`.

        Raises
        ------
        FileFormatError
            Not a ProMP file, truncated, another version, or inconsistent contents.
        """
        arrays, meta = load_npz(path, _KIND, _VERSION)
        try:
            return cls(int(meta["n_dims"]), int(meta["n_basis"]), width=float(meta["width"]),
                       offset=str(meta["offset"]), duration=float(meta["duration"]),
                       mean=arrays["mean"], covariance=arrays["covariance"],
                       noise=arrays["noise"])
        except (KeyError, TypeError, ValueError, PrimitivesError) as exc:
            raise FileFormatError(f"{os.fspath(path)} holds an invalid ProMP ({exc})") from exc

    def __repr__(self) -> str:
        return (f"ProMP(n_dims={self.n_dims}, n_basis={self.basis.n_basis}, "
                f"duration={self.duration:g}, offset={self.basis.offset!r})")
