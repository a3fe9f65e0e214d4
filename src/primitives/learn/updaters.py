r"""Updaters: from the costs of one update's samples to the next search distribution.

Every updater is seeded: the samples of update ``u`` are drawn from
``numpy.random.default_rng([seed, u])`` (CMA-ES: from one generator seeded with ``seed``), so a
run is a pure function of the seed and the costs, and it can be replayed from saved costs.

**PI^BB** (Stulp and Sigaud 2012): samples ``theta_k = m + sigma * eps_k``, and

.. math:: w_k = \frac{\exp(-h\, \hat c_k)}{\sum_l \exp(-h\, \hat c_l)}, \quad
          \hat c_k = \frac{c_k - \min_l c_l}{\max_l c_l - \min_l c_l}, \quad
          m \leftarrow \sum_k w_k \theta_k, \quad \sigma \leftarrow \gamma \sigma

with ``h = 10`` and the exploration decay ``gamma = 0.95`` per update.

**PI^2** (Theodorou et al. 2010, as Buchli et al. 2011 use it): with per-time-step costs
``r_{k,i}`` the cost-to-go ``S_{k,i} = sum_{j >= i} r_{k,j}`` is normalised per time step as
above, giving weights ``P_{k,i}``; the update of parameter ``j`` averages the per-step updates
``sum_k P_{k,i} eps_{k,j}`` over time, weighted by the number of steps to go and by the
parameter's activation ``g_{i,j}`` (its basis function at step ``i``):

.. math:: \delta\theta_j = \frac{\sum_i (T - i)\, g_{i,j} \sum_k P_{k,i}\, \sigma_j\epsilon_{k,j}}
                                {\sum_i (T - i)\, g_{i,j}}

**CMA-ES** (Hansen): the ``cma`` package, with population ``samples``, the initial standard
deviations as ``CMA_stds``, the bounds through its own bound handling. ``cma`` reads seed 0 as
"seed from the clock", so it gets ``seed + 1``; its normal draws come from our generator.

A sample whose cost is ``inf`` (a failed rollout) gets weight 0; a sample beyond the bounds is
clipped to them before it is evaluated.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InvalidParameterError, UnknownNameError

__all__ = ["Updater", "PIBB", "PI2", "CMAES", "make_updater", "reward_weights"]


def reward_weights(costs: np.ndarray, h: float) -> np.ndarray:
    """``exp(-h (c - min) / (max - min))``, normalised over axis 0; ``inf`` costs weigh 0."""
    c = np.asarray(costs, dtype=float)
    finite = np.isfinite(c)
    big = np.where(finite, c, -np.inf).max(axis=0)
    small = np.where(finite, c, np.inf).min(axis=0)
    span = np.where(big > small, big - small, 1.0)
    x = np.where(finite, (np.where(finite, c, 0.0) - np.where(np.isfinite(small), small, 0.0))
                 / span, np.inf)
    w = np.exp(-h * x)
    total = w.sum(axis=0)
    return np.where(total > 0, w / np.where(total > 0, total, 1.0), 1.0 / c.shape[0])


class Updater(abc.ABC):
    """A search distribution: ``ask()`` for samples, ``tell(samples, costs)`` their costs."""

    OPTIONS: Mapping[str, Any] = {}

    def __init__(self, mean: np.ndarray, sigma: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, samples: int, seed: int, **options: Any) -> None:
        unknown = sorted(set(options) - set(self.OPTIONS))
        if unknown:
            raise InvalidParameterError(
                f"unknown option(s) {unknown} for {type(self).__name__}; valid: "
                f"{sorted(self.OPTIONS)}")
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2:
            raise InvalidParameterError(f"samples must be an integer >= 2; got {samples!r}")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise InvalidParameterError(f"seed must be a non-negative integer; got {seed!r}")
        self.options = {**self.OPTIONS, **options}
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.mean = np.clip(np.asarray(mean, float), self.lower, self.upper)
        self.sigma = np.asarray(sigma, float) * np.ones_like(self.mean)
        self.samples, self.seed, self.update = samples, seed, 0

    @abc.abstractmethod
    def ask(self) -> np.ndarray:
        """The samples of this update, shape (samples, d), within the bounds."""

    @abc.abstractmethod
    def tell(self, samples: np.ndarray, costs: np.ndarray,
             step_costs: np.ndarray | None = None) -> None:
        """Update the distribution from the costs (shape (samples,)) of :meth:`ask`'s samples."""


class PIBB(Updater):
    """PI^BB: reward-weighted averaging of the samples, decaying exploration."""

    OPTIONS: Mapping[str, Any] = {"h": 10.0, "decay": 0.95}

    def ask(self) -> np.ndarray:
        """``mean + sigma * eps``, ``eps ~ N(0, I)`` from ``default_rng([seed, update])``."""
        rng = np.random.default_rng([self.seed, self.update])
        eps = rng.standard_normal((self.samples, self.mean.shape[0]))
        return np.clip(self.mean + eps * self.sigma, self.lower, self.upper)

    def tell(self, samples: np.ndarray, costs: np.ndarray,
             step_costs: np.ndarray | None = None) -> None:
        """Reward-weighted average of the samples; exploration times ``decay``."""
        w = reward_weights(np.asarray(costs, float), float(self.options["h"]))
        if np.any(np.isfinite(costs)):
            self.mean = w @ np.asarray(samples, float)
        self.sigma = self.sigma * float(self.options["decay"])
        self.update += 1


class PI2(PIBB):
    """PI^2 with per-time-step costs, time-averaged by the parameters' activations.

    Parameters
    ----------
    activations : ndarray, shape (T, d)
        ``g_{i,j}`` on the time steps of the per-step costs (option, required).
    """

    OPTIONS: Mapping[str, Any] = {"h": 10.0, "decay": 0.95, "activations": None}

    def tell(self, samples: np.ndarray, costs: np.ndarray,
             step_costs: np.ndarray | None = None) -> None:
        """The PI^2 update from the per-step costs (shape (samples, T)); else PI^BB's."""
        g = self.options["activations"]
        X = np.asarray(samples, float)
        if step_costs is None or g is None or not np.all(np.isfinite(costs)):
            super().tell(X, costs)  # terminal cost only (or failures): the black-box update
            return
        r = np.asarray(step_costs, float)  # (K, T)
        S = np.cumsum(r[:, ::-1], axis=1)[:, ::-1]  # cost-to-go
        P = reward_weights(S, float(self.options["h"]))  # (K, T), normalised over samples
        eps = X - self.mean
        per_step = P.T @ eps  # (T, d)
        T = r.shape[1]
        weight = (T - np.arange(T))[:, None] * np.asarray(g, float)  # (T, d)
        total = weight.sum(axis=0)
        step = np.where(total > 0, (weight * per_step).sum(axis=0) / np.where(
            total > 0, total, 1.0), 0.0)
        self.mean = np.clip(self.mean + step, self.lower, self.upper)
        self.sigma = self.sigma * float(self.options["decay"])
        self.update += 1


class CMAES(Updater):
    """CMA-ES through the ``cma`` package (options: ``cma_options``, a dict passed on)."""

    OPTIONS: Mapping[str, Any] = {"cma_options": None}

    def __init__(self, *args: Any, **options: Any) -> None:
        super().__init__(*args, **options)
        import cma

        rng = np.random.default_rng(self.seed)
        lo = [None if not math.isfinite(x) else float(x) for x in self.lower]
        hi = [None if not math.isfinite(x) else float(x) for x in self.upper]
        opts = {"popsize": self.samples, "CMA_stds": self.sigma.tolist(),
                "seed": self.seed + 1,  # cma: 0 means "from the clock"
                "randn": lambda lam, n: rng.standard_normal((lam, n)),
                "bounds": [lo if any(v is not None for v in lo) else None,
                           hi if any(v is not None for v in hi) else None],
                "verbose": -9, "verb_log": 0, "verb_disp": 0, "maxiter": 10**9,
                "tolfun": 0.0, "tolx": 0.0, "tolfunhist": 0.0, "tolstagnation": 10**9,
                "tolflatfitness": 10**9}
        extra = self.options["cma_options"] or {}
        bad = sorted(set(extra) - set(cma.CMAOptions()))
        if bad:
            raise InvalidParameterError(f"unknown cma option(s) {bad}")
        opts.update(extra)
        self._es = cma.CMAEvolutionStrategy(self.mean.tolist(), 1.0, opts)

    def ask(self) -> np.ndarray:
        """CMA-ES's samples, clipped to the bounds."""
        return np.clip(np.array(self._es.ask()), self.lower, self.upper)

    def tell(self, samples: np.ndarray, costs: np.ndarray,
             step_costs: np.ndarray | None = None) -> None:
        """Tell cma the costs (a failed sample ranks last)."""
        c = np.asarray(costs, float)
        finite = np.isfinite(c)
        worst = c[finite].max() if finite.any() else 0.0
        # cma ranks the solutions; a failed one ranks last
        c = np.where(finite, c, worst + 1.0 + abs(worst))
        self._es.tell(list(np.asarray(samples, float)), c.tolist())
        self.mean = np.clip(np.asarray(self._es.result.xfavorite, float), self.lower, self.upper)
        self.sigma = np.asarray(self._es.stds, float) * np.ones_like(self.mean)
        self.update += 1


METHODS = {"pibb": PIBB, "pi2": PI2, "cma": CMAES}


def make_updater(method: str, mean: np.ndarray, sigma: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, samples: int, seed: int, options: Mapping[str, Any]
                 ) -> Updater:
    """The updater called ``method`` (``"pibb"``, ``"pi2"``, ``"cma"``)."""
    if method not in METHODS:
        raise UnknownNameError("method", method, METHODS)
    return METHODS[method](mean, sigma, lower, upper, samples, seed, **dict(options))
