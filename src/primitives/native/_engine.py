"""The native engine's entry for :meth:`primitives.Simulation.run` and for :func:`run`.

Kept apart from the package's ``__init__`` (whose :func:`run` falls back to ``Simulation``), so
that ``Simulation.run(engine="native")`` imports no module that imports the simulation loop.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import TYPE_CHECKING

import mujoco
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


def model_reason(m: mujoco.MjModel) -> str | None:
    """Why the native path cannot simulate ``m`` (None when it can).

    Raises InvalidParameterError, as the Python path does, for actuators that are not one
    plain torque motor per joint and for models it refuses to simulate
    (:func:`~primitives.robots.check_simulable`).
    """
    from ..robots.mujoco_model import check_simulable, torque_motors

    check_simulable(m)
    torque_motors(m)  # hinge or slide joints, one plain motor each, or InvalidParameterError
    if any(x != 1.0 for x in m.actuator_gear[:, 0].tolist() + m.actuator_gainprm[:, 0].tolist()):
        return "the native path writes torques as controls: every motor needs a gear and gain of 1"
    return None


def pinocchio_reason(arm: RobotArm) -> str | None:
    """Why a controller on ``control_model="pinocchio"`` cannot run natively on ``arm``.

    The native engine computes with MuJoCo's model; that is the Pinocchio controller's only
    where the arm's two models describe one arm (always, for an arm from ``load``). Otherwise
    (a controller's model error on purpose, say) the run stays on the Python path.
    """
    from ..robots.library import disagreement

    why = disagreement(arm)
    if why is None:
        return None
    return (f"the native engine computes with the MuJoCo model, and this arm's Pinocchio model, "
            f"which control_model='pinocchio' computes with, differs from it ({why})")


def _native(arm: RobotArm, acts: Sequence[Action], steps: int, q0: np.ndarray, dq0: np.ndarray,
            frames: tuple[str, ...], threads: int, vmax: float,
            pushes: Sequence[Sequence[Push]] | None = None,
            final: list[np.ndarray] | None = None,
            noise: Sequence[np.ndarray | None] | None = None,
            controller: mujoco.MjModel | None = None) -> tuple[list[Record] | None, str]:
    """The records of a native run, or None and the reason it cannot run natively.

    ``pushes`` holds one sequence of :class:`~primitives.native._program.Push` per action,
    ``noise`` one array of shape (steps, 2, n) or None per action (added to the q and dq the
    controller reads); ``controller`` is the model the controller computes with when it is not
    the simulated one (same joints and bodies, other masses: a payload it does not know);
    ``final`` receives the episodes' end states (see :func:`~._runner.execute`).
    """
    if not available():
        return None, "numba is not installed (pip install primitives[native])"
    m = arm.mj_model
    reason = model_reason(m)
    if reason is not None:
        return None, reason
    from ..robots.mujoco_model import actuator_limits
    from ._program import Unsupported, translate
    from ._runner import CallbackBusy, execute

    times = np.arange(steps) * float(m.opt.timestep)
    limits = actuator_limits(m)  # as the Python path's MuJoCo model reads them
    try:
        cm = m if controller is None else controller
        own = cm is not m
        if own and (cm.nv != m.nv or cm.nbody != m.nbody):
            return None, "the controller's model has other joints or bodies than the simulated one"
        programs = [translate(a, cm, times, limits, () if pushes is None else pushes[e],
                              None if noise is None else noise[e], own)
                    for e, a in enumerate(acts)]
        return execute(arm, programs, steps, q0, dq0, frames, threads, vmax, final,
                       cm if own else None), ""
    except (Unsupported, CallbackBusy) as exc:
        return None, str(exc)
