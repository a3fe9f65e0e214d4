"""The native closed loop: an impedance sum compiled into MuJoCo's control callback.

:func:`run` and :func:`run_batch` simulate like :meth:`primitives.Simulation.run`, but the
whole control tick runs in compiled code inside ``mj_step`` and the episodes run through
``mujoco.rollout`` (several threads for a batch, one ``MjData`` each). The callback reads
MuJoCo's own kinematics (``mj_jacSite``, ``mj_jacBody``, the subtree centres of mass for gravity),
so a native record equals the Python path run with ``control_model="mujoco"`` to rounding
(1e-12 and better on the bundled arms); the Python path's default Pinocchio model agrees with
MuJoCo to about 1e-14 on these arms, so it is matched as closely.

Compiled: :class:`~primitives.eda.JointImpedance`, :class:`~primitives.eda.TaskImpedance`,
:class:`~primitives.eda.JointDamping`, :class:`~primitives.eda.Repeller`,
:class:`~primitives.eda.GravityCompensation`, their weighted sums, and a
:class:`~primitives.eda.TorqueLimit` around them; virtual trajectories of any kind are sampled on
the tick grid first. Anything else (another action, numba not installed, a control callback
already installed by someone else) runs on the Python path instead, with a
:class:`NativeFallbackWarning` that says why; never silently.

numba is an optional dependency (``pip install primitives[native]``), imported and the callback
compiled on the first native run (about a second), never at import.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive
from ._engine import NativeFallbackWarning, _native, available, model_reason

if TYPE_CHECKING:  # pragma: no cover
    from ..actions import Action
    from ..robots.library import RobotArm
    from ..simulation import Record

__all__ = ["run", "run_batch", "available", "unsupported_reason", "NativeFallbackWarning"]


def unsupported_reason(arm: RobotArm, action: Action) -> str | None:
    """Why ``action`` cannot run natively on ``arm`` (None when it can).

    Raises
    ------
    InvalidParameterError
        As a simulation of ``arm`` would, on either engine: its MuJoCo model has actuators
        that are not one plain torque motor per joint, or is one the library refuses to
        simulate (:func:`~primitives.robots.check_simulable`). Without numba
        the reason is that, and the model is not looked at.
    """
    from ..robots.mujoco_model import actuator_limits
    from ._program import Unsupported, translate

    if not available():
        return "numba is not installed (pip install primitives[native])"
    m = arm.mj_model
    reason = model_reason(m)
    if reason is not None:
        return reason
    try:
        translate(action, m, np.arange(2) * m.opt.timestep, actuator_limits(m))
    except Unsupported as exc:
        return str(exc)
    return None


def _steps(arm: RobotArm, duration: float) -> int:
    from ..errors import InvalidParameterError

    dt = float(arm.mj_model.opt.timestep)
    from ..simulation.checks import step_count

    steps = step_count(positive(duration, "duration"), dt)
    if steps < 2:
        raise InvalidParameterError(
            f"duration must be at least two physics steps ({2 * dt:g} s); got {duration!r}")
    return steps


def _states(arm: RobotArm, x: npt.ArrayLike | None, name: str, count: int,
            default: np.ndarray) -> np.ndarray:
    n = arm.mj_model.nv
    if x is None:
        return np.tile(default, (count, 1))
    a = np.asarray(x, dtype=float)
    if a.ndim == 2:
        from ..errors import ShapeError

        if a.shape[0] != count:
            raise ShapeError(f"{name} has {a.shape[0]} rows for {count} actions")
        return np.array([as_vector(r, name, n) for r in a])
    return np.tile(as_vector(a, name, n), (count, 1))


def run_batch(arm: RobotArm, actions: Sequence[Action], duration: float,
              q: npt.ArrayLike | None = None, dq: npt.ArrayLike | None = None, *,
              frames: Iterable[str] = ("ee",), threads: int = 2,
              max_velocity: float = 1e4) -> list[Record]:
    """Simulate one episode per action, natively, on ``threads`` threads; records in order.

    Parameters
    ----------
    arm : RobotArm
        The robot (from :func:`primitives.robots.load`).
    actions : sequence of Action
        One action per episode (each as :meth:`primitives.Simulation.run` would take it).
    duration : float
        Length of every episode [s].
    q, dq : array_like, shape (n,) or (len(actions), n), optional
        Initial states, shared or one per episode; the arm's home posture at rest by default.
    frames : iterable of str
        MuJoCo sites or bodies whose positions and rotations are recorded.
    threads : int
        Threads of the rollout pool (one ``MjData`` each); the episodes are shared among them.
    max_velocity : float
        A joint speed above this [rad/s] counts as divergence.

    Returns
    -------
    list of Record
        The same arrays as :meth:`primitives.Simulation.run` records; ``meta["engine"]`` is
        ``"native"`` (``"python"`` after a fallback).

    Raises
    ------
    SimulationDiverged, ControllerError
        For the first episode that diverged or produced a non-finite torque; ``.record`` is its
        record up to the error and ``.records`` all episodes' records.

    Warns
    -----
    NativeFallbackWarning
        When an action cannot be compiled; the batch then runs on the Python path.
    """
    from ..actions import as_action

    acts = [as_action(a) for a in actions]
    frames = tuple(frames)
    steps = _steps(arm, duration)
    q0 = _states(arm, q, "q", len(acts), np.asarray(arm.home, dtype=float))
    dq0 = _states(arm, dq, "dq", len(acts), np.zeros(arm.mj_model.nv))
    vmax = positive(max_velocity, "max_velocity")
    if not acts:
        return []
    records, reason = _native(arm, acts, steps, q0, dq0, frames, threads, vmax)
    if records is not None:
        return records
    warnings.warn(f"running on the Python path: {reason}", NativeFallbackWarning, stacklevel=2)
    return [_python(arm, a, duration, q0[e], dq0[e], frames, vmax) for e, a in enumerate(acts)]


def run(arm: RobotArm, action: Action, duration: float, q: npt.ArrayLike | None = None,
        dq: npt.ArrayLike | None = None, *, frames: Iterable[str] = ("ee",),
        max_velocity: float = 1e4) -> Record:
    """Simulate one episode natively; the record equals :meth:`Simulation.run`'s.

    Parameters are those of :func:`run_batch` for one action (``q``, ``dq`` shape (n,)); the
    episode runs on the calling thread. Raises and warns as :func:`run_batch`.
    """
    from ..actions import as_action

    act = as_action(action)
    frames_ = tuple(frames)
    steps = _steps(arm, duration)
    q0 = _states(arm, q, "q", 1, np.asarray(arm.home, dtype=float))
    dq0 = _states(arm, dq, "dq", 1, np.zeros(arm.mj_model.nv))
    vmax = positive(max_velocity, "max_velocity")
    records, reason = _native(arm, [act], steps, q0, dq0, frames_, 1, vmax)
    if records is not None:
        return records[0]
    warnings.warn(f"running on the Python path: {reason}", NativeFallbackWarning, stacklevel=2)
    return _python(arm, act, duration, q0[0], dq0[0], frames_, vmax)


def _python(arm: RobotArm, action: Action, duration: float, q: npt.ArrayLike | None,
            dq: npt.ArrayLike | None, frames: tuple[str, ...], max_velocity: float) -> Record:
    from ..simulation import Simulation

    sim = Simulation(arm, control_model="mujoco", max_velocity=max_velocity)
    return sim.run(action, duration, q, dq, frames=frames)  # meta["engine"]: "python"
