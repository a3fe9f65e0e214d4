"""The native engine's entry for :meth:`primitives.Simulation.run` and for :func:`run`.

Kept apart from the package's ``__init__`` (whose :func:`run` falls back to ``Simulation``), so
that ``Simulation.run(engine="native")`` imports no module that imports the simulation loop.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ..actions import Action
    from ..robots.library import RobotArm
    from ..simulation.record import Record
    from ._program import Push


class NativeFallbackWarning(UserWarning):
    """A run asked for the native path went through the Python path; the message says why."""


def available() -> bool:
    """True when numba is installed (the native path can compile)."""
    return _numba_found()


@functools.cache
def _numba_found() -> bool:
    import importlib.util

    return importlib.util.find_spec("numba") is not None


def _native(arm: RobotArm, acts: Sequence[Action], steps: int, q0: np.ndarray, dq0: np.ndarray,
            frames: tuple[str, ...], threads: int, vmax: float,
            pushes: Sequence[Sequence[Push]] | None = None,
            final: list[np.ndarray] | None = None) -> tuple[list[Record] | None, str]:
    """The records of a native run, or None and the reason it cannot run natively.

    ``pushes`` holds one sequence of :class:`~primitives.native._program.Push` per action;
    ``final`` receives the episodes' end states (see :func:`~._runner.execute`).
    """
    if not available():
        return None, "numba is not installed (pip install primitives[native])"
    m = arm.mj_model
    if m.nq != m.nv:
        return None, "the native path supports hinge and slide joints only"
    from ._program import Unsupported, translate
    from ._runner import CallbackBusy, execute

    times = np.arange(steps) * float(m.opt.timestep)
    limits = np.asarray(arm.model.torque_limits, dtype=float)
    try:
        programs = [translate(a, m, times, limits, () if pushes is None else pushes[e])
                    for e, a in enumerate(acts)]
        return execute(arm, programs, steps, q0, dq0, frames, threads, vmax, final), ""
    except (Unsupported, CallbackBusy) as exc:
        return None, str(exc)
