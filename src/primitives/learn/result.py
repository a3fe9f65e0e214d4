"""The record of a learning run: every rollout's cost, every update's parameters, the policy.

Saved as a self-describing ``.npz`` through :mod:`primitives._io` (atomic, no pickle). The file
holds what is needed to replay the updater exactly, so ``optimize(..., resume=path)`` continues
a killed run to the very numbers an uninterrupted run gives.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_savez, load_npz
from .._validation import readonly
from ..errors import FileFormatError

__all__ = ["LearningResult", "Failure"]

FORMAT = "primitives.learn.LearningResult"
VERSION = 1


@dataclass(frozen=True, eq=False)
class Failure:
    """A rollout that raised, diverged or gave no finite cost (its cost counts as ``inf``).

    ``sample`` is the index within the update, or -1 for the evaluation of the mean.
    """

    update: int
    sample: int
    parameters: np.ndarray
    message: str


@dataclass(frozen=True, eq=False)
class LearningResult:
    """What :func:`~primitives.learn.optimize` learned, update by update.

    Attributes
    ----------
    method : str
        ``"pibb"``, ``"pi2"`` or ``"cma"``.
    seed : int
        The seed of the run.
    costs : ndarray, shape (U + 1,)
        Cost of the distribution's mean before the first update and after each update,
        evaluated on a fixed set of disturbance draws (the learning curve).
    parameters : ndarray, shape (U + 1, d)
        The mean before the first update and after each.
    exploration : ndarray, shape (U + 1, d)
        Standard deviation of the search distribution per parameter, likewise.
    samples : ndarray, shape (U, K, d)
        The parameters of every rollout.
    rollout_costs : ndarray, shape (U, K)
        Their costs (``inf`` for a failed rollout).
    step_costs : ndarray, shape (U, K, T)
        PI^2's per-time-step costs (empty for the other methods).
    failures : tuple of Failure
        Every rollout that failed, with its parameters and the reason.
    options : dict
        The updater's options and the run's settings (JSON).
    policy : object or None
        The policy at the final mean (None when loaded without ``policy=``).
    complete : bool
        False for a checkpoint of an interrupted run.
    """

    method: str
    seed: int
    costs: np.ndarray
    parameters: np.ndarray
    exploration: np.ndarray
    samples: np.ndarray
    rollout_costs: np.ndarray
    step_costs: np.ndarray
    failures: tuple[Failure, ...] = ()
    options: dict[str, Any] = field(default_factory=dict)
    policy: Any = None
    complete: bool = True

    def __post_init__(self) -> None:
        for name in ("costs", "parameters", "exploration", "samples", "rollout_costs",
                     "step_costs"):
            object.__setattr__(self, name, readonly(np.array(getattr(self, name), dtype=float)))

    @property
    def updates(self) -> int:
        """Number of updates done."""
        return int(self.samples.shape[0])

    @property
    def best(self) -> np.ndarray:
        """The mean parameters with the lowest cost on the learning curve."""
        return self.parameters[int(np.argmin(self.costs))] if self.costs.size else \
            self.parameters[0]

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the result to ``path`` (``.npz``), atomically; returns the path."""
        arrays = {"costs": self.costs, "parameters": self.parameters,
                  "exploration": self.exploration, "samples": self.samples,
                  "rollout_costs": self.rollout_costs, "step_costs": self.step_costs,
                  "failure_parameters": np.array([f.parameters for f in self.failures])
                  .reshape(len(self.failures), self.parameters.shape[1])}
        meta = {"method": self.method, "seed": self.seed, "options": self.options,
                "complete": self.complete,
                "failures": [[f.update, f.sample, f.message] for f in self.failures]}
        return atomic_savez(path, FORMAT, VERSION, arrays, meta)

    @classmethod
    def load(cls, path: str | os.PathLike[str], policy: Any = None) -> LearningResult:
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : path-like
        policy : object, optional
            The task's policy; the result's ``policy`` is then that policy at the final mean.

        Raises
        ------
        FileFormatError
            Not a learning result, or damaged.
        """
        arrays, meta = load_npz(path, FORMAT, VERSION)
        try:
            fp = arrays["failure_parameters"]
            failures = tuple(Failure(int(u), int(k), readonly(fp[i].copy()), str(m))
                             for i, (u, k, m) in enumerate(meta["failures"]))
            params = arrays["parameters"]
            pol = None if policy is None or params.shape[0] == 0 else \
                policy.with_parameters(params[-1])
            return cls(str(meta["method"]), int(meta["seed"]), arrays["costs"], params,
                       arrays["exploration"], arrays["samples"], arrays["rollout_costs"],
                       arrays["step_costs"], failures, dict(meta["options"]), pol,
                       bool(meta["complete"]))
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise FileFormatError(f"{path} is a damaged learning result ({exc!r})") from exc

    def plot(self, ax: Any = None) -> Any:
        """The learning curve: cost of the mean against the update (matplotlib figure)."""
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(5, 3.5))
        else:
            fig = ax.figure
        u = np.arange(self.rollout_costs.shape[0])
        rc = np.where(np.isfinite(self.rollout_costs), self.rollout_costs, np.nan)
        if rc.size:
            ax.plot(np.repeat(u + 0.5, rc.shape[1]), rc.ravel(), ".", color="0.7", ms=3,
                    label="rollouts")
        ax.plot(np.arange(self.costs.shape[0]), self.costs, "-o", ms=3, label="mean")
        ax.set(xlabel="update", ylabel="cost", yscale="log", title=self.method)
        ax.legend(loc="best", fontsize="small")
        fig.tight_layout()
        return fig

    def __repr__(self) -> str:
        last = f"{self.costs[-1]:.4g}" if self.costs.size else "-"
        return (f"LearningResult(method={self.method!r}, updates={self.updates}, "
                f"cost {self.costs[0]:.4g} -> {last}, failures={len(self.failures)})"
                if self.costs.size else f"LearningResult(method={self.method!r}, updates=0)")
