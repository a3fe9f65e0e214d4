"""The registry of the paper's examples: (name, variant) -> a function that runs it."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import UnknownNameError
from ..simulation import Record

__all__ = ["PaperRun", "Example", "EXAMPLES", "example", "register", "run", "summarize"]


@dataclass(frozen=True, eq=False)
class PaperRun:
    """One variant of one example: the run record and the trajectory the controller followed.

    Attributes
    ----------
    example, variant : str
        Names, as in ``primitives list``.
    record : Record
        The simulation record (possibly stopped early: ``record.stopped``).
    space : {"joint", "task"}
        Where the movement was planned.
    reference : ndarray, shape (m, n) or (m, 3)
        The trajectory the controller follows, on ``record.t``: the desired trajectory of a
        DMP, the virtual trajectory of an EDA (``q_ref`` in joint space, ``p_ref`` in task
        space, world coordinates with z = 0 for the planar arms).
    goal : ndarray or None
        The final goal in the same space, if the movement has one.
    extra : dict of str to ndarray
        Further per-tick data saved with the run (``lam``, ``energy``, ``R_ref``, ...).
    """

    example: str
    variant: str
    record: Record
    space: str
    reference: np.ndarray
    goal: np.ndarray | None = None
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def actual(self) -> np.ndarray:
        """What the robot did, in the space of the reference: ``q`` or ``p``."""
        return self.record.q if self.space == "joint" else self.record.p

    @property
    def approach(self) -> str:
        """``"dmp"`` or ``"eda"``."""
        return self.variant.split("-")[0]

    def arrays(self) -> dict[str, np.ndarray]:
        """What the run's ``.npz`` holds: t, q, dq, tau, p, R, q_ref or p_ref, and extras."""
        r = self.record
        out = {
            "t": r.t,
            "q": r.q,
            "dq": r.dq,
            "tau": r.tau,
            "p": r.p,
            "R": r.R,
            ("q_ref" if self.space == "joint" else "p_ref"): self.reference,
        }
        out.update(self.extra)
        return out

    def metrics(self) -> dict[str, Any]:
        """Figures of merit: tracking error, final error, time to goal, energy, lambda, stop."""
        actual, ref, t = self.actual, self.reference, self.record.t
        err = np.linalg.norm(actual - ref[: len(actual)], axis=1) if len(actual) else np.zeros(0)
        out: dict[str, Any] = {
            "example": self.example,
            "variant": self.variant,
            "space": self.space,
            "duration": float(t[-1] + self.record.meta.get("dt", 0.0)) if len(t) else 0.0,
            "max_tracking_error": float(err.max()) if len(err) else None,
            "final_error": None,
            "time_to_goal": None,
            "peak_energy": None,
            "min_lambda": None,
            "stopped": self.record.stopped,
        }
        if self.goal is not None and len(actual):
            dist = np.linalg.norm(actual - self.goal, axis=1)
            out["final_error"] = float(dist[-1])
            inside = np.flatnonzero(dist < 0.01)
            out["time_to_goal"] = float(t[inside[0]]) if len(inside) else None
        if "energy" in self.extra:
            out["peak_energy"] = float(np.nanmax(self.extra["energy"]))
        if "lam" in self.extra:
            out["min_lambda"] = float(np.nanmin(self.extra["lam"]))
        return out


@dataclass(frozen=True)
class Example:
    """An example of the paper: its variants and the module that defines them."""

    name: str
    title: str
    module: str
    variants: tuple[str, ...]
    descriptions: tuple[str, ...]

    def run(self, variant: str) -> PaperRun:
        """Run one variant."""
        if variant not in self.variants:
            raise UnknownNameError(f"variant of {self.name!r}", variant, self.variants)
        mod = importlib.import_module(f".{self.module}", __package__)
        fn: Callable[[], PaperRun] = getattr(mod, "run_" + variant.replace("-", "_"))
        return fn()


EXAMPLES: dict[str, Example] = {}


def register(name: str, title: str, module: str, variants: dict[str, str]) -> None:
    """Add an example (called from this package's ``__init__``, without importing ``module``)."""
    EXAMPLES[name] = Example(name, title, module, tuple(variants), tuple(variants.values()))


def example(name: str) -> Example:
    """The example called ``name``; the error lists the valid names."""
    if name not in EXAMPLES:
        raise UnknownNameError("example", name, EXAMPLES)
    return EXAMPLES[name]


def run(name: str, variant: str) -> PaperRun:
    """Run one variant of one example, e.g. ``run("joint-discrete", "eda")``."""
    return example(name).run(variant)


def summarize(runs: list[PaperRun]) -> list[dict[str, Any]]:
    """The metrics of each run, in order."""
    return [r.metrics() for r in runs]
