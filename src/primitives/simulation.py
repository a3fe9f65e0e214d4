"""`Simulation`: the MuJoCo loop that applies a controller's torque at every physics step.

One control tick (see DESIGN.md)::

    scripted events for this step's time
    mj_step1                      MuJoCo brings positions and velocities up to date
    robot.update(q, dq)           the control model (Pinocchio by default) sees the state
    tau = controller.torque(k, t) the state read is the state at the start of the step
    record t, q, dq, tau, frames, signals
    ctrl = tau; mj_step2          integrate one step

The result is a :class:`Record`, which saves to and loads from ``.npz`` without loss.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
import numpy.typing as npt

from ._io import atomic_savez, load_npz
from ._validation import as_vector, positive, readonly
from .actions import Action, as_action
from .errors import (
    ControllerError,
    InvalidParameterError,
    PrimitivesError,
    SimulationDiverged,
    UnknownNameError,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from .robots.library import RobotArm
    from .robots.protocol import Robot

__all__ = ["Simulation", "Record"]

_RECORD_VERSION = 1


@dataclass(frozen=True, eq=False)
class Record:
    """What happened in a run, sampled at every physics step.

    Row ``k`` holds the state at the start of step ``k`` and the torque applied during it.

    Attributes
    ----------
    t : ndarray, shape (m,)
        Times [s].
    q, dq : ndarray, shape (m, n)
        Joint positions [rad] and velocities [rad/s].
    tau : ndarray, shape (m, n)
        Torques commanded by the controller [N m] (before MuJoCo's actuator limits).
    frames : dict of str to ndarray, shape (m, 3)
        World positions of the recorded frames [m].
    rotations : dict of str to ndarray, shape (m, 3, 3)
        Their rotation matrices (frame to world).
    signals : dict of str to ndarray, shape (m,) or (m, ...)
        What the controller reported every tick (e.g. ``"lambda"``, ``"energy"``, ``"q_ref"``).
    meta : dict
        Robot name, time step, and ``stopped`` (None, or why the run stopped early).
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    frames: Mapping[str, np.ndarray] = field(default_factory=dict)
    rotations: Mapping[str, np.ndarray] = field(default_factory=dict)
    signals: Mapping[str, np.ndarray] = field(default_factory=dict)
    meta: Mapping[str, Any] = field(default_factory=dict)

    @property
    def p(self) -> np.ndarray:
        """End-effector (frame ``"ee"``) positions, shape (m, 3) [m]."""
        return self._frame("ee", self.frames)

    @property
    def R(self) -> np.ndarray:
        """End-effector rotation matrices, shape (m, 3, 3)."""
        return self._frame("ee", self.rotations)

    @property
    def stopped(self) -> str | None:
        """None for a run that went the full duration, else the reason it stopped."""
        return self.meta.get("stopped")

    def __post_init__(self) -> None:
        # a frozen record: its tables cannot be rebound, nor their entries replaced
        for name in ("frames", "rotations", "signals", "meta"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    def _frame(self, name: str, table: Mapping[str, np.ndarray]) -> np.ndarray:
        if name not in table:
            raise UnknownNameError("recorded frame", name, table)
        return table[name]

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the record to ``path`` (``.npz``), atomically. Returns the path written."""
        arrays: dict[str, np.ndarray] = {"t": self.t, "q": self.q, "dq": self.dq, "tau": self.tau}
        if "ee" in self.frames:
            arrays["p"] = self.frames["ee"]
        if "ee" in self.rotations:
            arrays["R"] = self.rotations["ee"]
        for k, v in self.frames.items():
            arrays[f"frame:{k}"] = v
        for k, v in self.rotations.items():
            arrays[f"rotation:{k}"] = v
        for k, v in self.signals.items():
            arrays[f"signal:{k}"] = v
            if k not in arrays and k not in ("format", "version", "meta"):
                arrays[k] = v  # plain names too, for readers that do not know our layout
        return atomic_savez(path, "primitives.Record", _RECORD_VERSION, arrays, dict(self.meta))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Record:
        """Read a record written by :meth:`save`."""
        arrays, meta = load_npz(path, "primitives.Record", _RECORD_VERSION)
        def group(prefix: str) -> dict[str, np.ndarray]:
            return {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)}
        try:
            return cls(arrays["t"], arrays["q"], arrays["dq"], arrays["tau"], group("frame:"),
                       group("rotation:"), group("signal:"), meta)
        except KeyError as exc:
            from .errors import FileFormatError

            raise FileFormatError(f"{path} lacks the array {exc}") from exc

    def plot(self, *, reference: npt.ArrayLike | None = None, ax: Any = None) -> Figure:
        """Plot the run; see :func:`primitives.plotting.plot_record`. Returns the figure."""
        from .plotting import plot_record

        return plot_record(self, reference=reference, ax=ax)


class _Events:
    def __init__(self) -> None:
        self.items: list[tuple[float, float, Callable[[Simulation], object]]] = []


class Simulation:
    """A MuJoCo simulation of a :class:`~primitives.robots.RobotArm` driven by a controller.

    Parameters
    ----------
    arm : RobotArm
        The robot (from :func:`primitives.robots.load`).
    control_model : {"pinocchio", "mujoco"}
        Which backend the controller reads. ``"pinocchio"`` (default) updates the arm's
        Pinocchio model every tick; ``"mujoco"`` reads MuJoCo's own computation of the step
        (no second kinematics pass, so it is the faster choice).
    max_velocity : float
        A joint speed above this [rad/s] counts as divergence.
    progress : bool, optional
        Show a progress bar; by default only when standard error is a terminal.
    """

    def __init__(self, arm: RobotArm, *, control_model: str = "pinocchio",
                 max_velocity: float = 1e4, progress: bool | None = None) -> None:
        from .robots.mujoco_model import MujocoModel

        self.arm = arm
        self.mj_model = arm.mj_model
        self.mj_data = mujoco.MjData(self.mj_model)
        if control_model not in ("pinocchio", "mujoco"):
            raise InvalidParameterError(
                f"control_model must be 'pinocchio' or 'mujoco'; got {control_model!r}")
        self.control_model = control_model
        self._mujoco_view = MujocoModel(self.mj_model, self.mj_data)
        self.robot: Robot = arm.model if control_model == "pinocchio" else self._mujoco_view
        self.max_velocity = positive(max_velocity, "max_velocity")
        self.progress = progress
        self._events = _Events()
        m = self.mj_model
        # ctrl[a] drives dof actuator_dof[a]; the controller's tau is indexed by dof.
        self._actuator_dof = np.array([m.jnt_dofadr[m.actuator_trnid[a, 0]] for a in range(m.nu)],
                                      dtype=int)
        if sorted(self._actuator_dof.tolist()) != list(range(m.nv)):
            raise InvalidParameterError("every joint needs exactly one torque motor")

    # --- scripted events ----------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Current simulation time [s]."""
        return float(self.mj_data.time)

    def at(self, t_start: float, t_end: float | None = None,
           action: Callable[[Simulation], object] | None = None) -> Simulation:
        """Call ``action(sim)`` at every physics step whose time lies in ``[t_start, t_end]``.

        With ``t_end`` omitted the action runs once, at the first step at or after ``t_start``.
        Returns the simulation, so calls chain.
        """
        if action is None and callable(t_end):
            action, t_end = t_end, None  # sim.at(1.0, fn)
        if not callable(action):
            raise InvalidParameterError("action must be a callable action(sim)")
        t0 = positive(t_start, "t_start", allow_zero=True)
        t1 = t0 if t_end is None else positive(t_end, "t_end", allow_zero=True)
        if t1 < t0:
            raise InvalidParameterError(f"t_end ({t1}) must not be before t_start ({t0})")
        self._events.items.append((t0, t1, action))
        return self

    def move_body(self, name: str, dx: npt.ArrayLike) -> None:
        """Move a mocap body (such as example 3's ``"box"``) by ``dx`` [m], shape (3,)."""
        m = self.mj_model
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        mocaps = [m.body(i).name for i in range(m.nbody) if m.body_mocapid[i] >= 0]
        if bid < 0 or m.body_mocapid[bid] < 0:
            raise UnknownNameError("movable (mocap) body", name, mocaps)
        self.mj_data.mocap_pos[m.body_mocapid[bid]] += as_vector(dx, "dx", 3)

    # --- the run --------------------------------------------------------------------------------
    def run(self, controller: Action | Callable[[Robot, float], np.ndarray], duration: float,
            q: npt.ArrayLike | None = None, dq: npt.ArrayLike | None = None, *,
            frames: Iterable[str] = ("ee",)) -> Record:
        """Simulate for ``duration`` seconds from ``(q, dq)`` and return the record.

        Parameters
        ----------
        controller : Action or callable
            ``tau = controller(robot, t)``; an :class:`~primitives.Action` is bound to the run's
            tick grid first.
        duration : float
            Length of the run [s].
        q, dq : array_like, shape (n,), optional
            Initial state; the arm's home posture at rest by default.
        frames : iterable of str
            MuJoCo sites or bodies whose positions and rotations are recorded.

        Raises
        ------
        SimulationDiverged
            Non-finite or absurd state, or MuJoCo reported an unstable simulation. ``.time``,
            ``.q``, ``.dq`` give the last good state and ``.record`` the run up to it.
        ControllerError
            The controller raised or returned a bad torque (``.record`` as above).
        SingularityError
            A controller asked for an exact inverse at a singularity (``.record`` as above).
        """
        m, d = self.mj_model, self.mj_data
        n = m.nv
        dt = float(m.opt.timestep)
        steps = int(round(positive(duration, "duration") / dt))
        if steps < 2:
            raise InvalidParameterError(
                f"duration must be at least two physics steps ({2 * dt:g} s); got {duration!r}")
        q0 = self.arm.home if q is None else as_vector(q, "q", n)
        dq0 = np.zeros(n) if dq is None else as_vector(dq, "dq", n)
        action = as_action(controller)
        frame_ids = [self._frame_id(f) for f in frames]

        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = q0, dq0
        mujoco.mj_forward(m, d)
        times = np.arange(steps) * dt
        bound = action.bind(self.robot, times)

        T = np.empty(steps)
        Q, DQ, TAU = np.empty((steps, n)), np.empty((steps, n)), np.empty((steps, n))
        P = {name: np.empty((steps, 3)) for name, _ in frame_ids}
        ROT = {name: np.empty((steps, 3, 3)) for name, _ in frame_ids}
        S: dict[str, np.ndarray] = {}
        events = sorted(self._events.items, key=lambda e: e[0])
        update = self._update_robot
        ctrl_index = self._actuator_dof
        identity = bool(np.array_equal(ctrl_index, np.arange(n)))
        # (positions, flat rotations, MuJoCo's position and matrix arrays, index) per frame
        recorders = [(P[name], ROT[name].reshape(steps, 9),
                      d.site_xpos if kind == "site" else d.xpos,
                      d.site_xmat if kind == "site" else d.xmat, i)
                     for name, (kind, i) in frame_ids]
        warn0 = self._warnings()
        warning = d.warning
        bad_acc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        n_bad = warning[bad_acc].number
        vmax2 = self.max_velocity**2
        bar = self._progress(steps)
        k = 0

        def stop(exc: PrimitivesError, reason: str) -> PrimitivesError:
            rec = self._record(T, Q, DQ, TAU, P, ROT, S, k, reason)
            exc.record = rec  # type: ignore[attr-defined]
            return exc

        try:
            for k in range(steps):
                t = times[k]
                d.time = t
                for t0, t1, ev in events:
                    if t0 - 0.5 * dt <= t <= t1 + 0.5 * dt:
                        ev(self)
                mujoco.mj_step1(m, d)
                update()
                try:
                    tau = bound.torque(k, t)
                except PrimitivesError as exc:
                    raise stop(exc, f"{type(exc).__name__} at t = {t:.3f} s: {exc}") from None
                except Exception as exc:
                    err: PrimitivesError = ControllerError(
                        f"the controller raised at t = {t:.4f} s: {exc!r}",
                        time=t, q=d.qpos, dq=d.qvel)
                    raise stop(err, str(err)) from exc
                # one dot product checks finiteness (NaN and inf propagate into it)
                if tau.shape != (n,) or not math.isfinite(tau.dot(tau)):
                    err = ControllerError(
                        f"the controller returned tau of shape {tau.shape} with values {tau} "
                        f"at t = {t:.4f} s; expected {n} finite torques", time=t, q=d.qpos,
                        dq=d.qvel)
                    raise stop(err, str(err))
                T[k] = t
                Q[k], DQ[k], TAU[k] = d.qpos, d.qvel, tau
                for p_rows, r_rows, pos, mat, i in recorders:
                    p_rows[k] = pos[i]
                    r_rows[k] = mat[i]
                sig = bound.signals
                if sig:
                    if not S:
                        S.update({key: np.full((steps, *np.shape(v)), np.nan)
                                  for key, v in sig.items()})
                    for key, v in sig.items():
                        S[key][k] = v
                d.ctrl[:] = tau if identity else tau[ctrl_index]
                mujoco.mj_step2(m, d)
                v = d.qvel
                # "not <" also catches NaN; MuJoCo itself only warns (and resets the state).
                if not v.dot(v) < vmax2 or warning[bad_acc].number != n_bad:
                    err = SimulationDiverged(
                        f"the simulation diverged at t = {t + dt:.4f} s "
                        f"(max |dq| = {np.abs(d.qvel).max():.3g} rad/s, MuJoCo warnings: "
                        f"{self._warning_names(warn0)}); last good state q = {Q[k]}, dq = {DQ[k]}",
                        time=t, q=Q[k], dq=DQ[k])
                    k += 1
                    raise stop(err, str(err))
                if bar is not None and k % 100 == 0:
                    bar.update(100)
        finally:
            if bar is not None:
                bar.close()
        return self._record(T, Q, DQ, TAU, P, ROT, S, steps, None)

    # --- helpers --------------------------------------------------------------------------------
    def _update_robot(self) -> None:
        if self.control_model == "pinocchio":
            # MuJoCo's state is finite here (checked every step): skip the validation.
            self.robot._state.set_unchecked(self.mj_data.qpos, self.mj_data.qvel)  # type: ignore[attr-defined]
        else:
            self._mujoco_view.synced()

    def _frame_id(self, name: str) -> tuple[str, tuple[str, int]]:
        m = self.mj_model
        sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, name)
        if sid >= 0:
            return name, ("site", sid)
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        if bid >= 0:
            return name, ("body", bid)
        names = [m.site(i).name for i in range(m.nsite)] + [m.body(i).name for i in range(m.nbody)]
        raise UnknownNameError("frame", name, [x for x in names if x])

    def _warnings(self) -> tuple[int, ...]:
        return tuple(int(w.number) for w in self.mj_data.warning)

    def _warning_names(self, before: tuple[int, ...]) -> list[str]:
        now = self._warnings()
        return [mujoco.mjtWarning(i).name for i, (a, b) in enumerate(zip(before, now)) if b != a]

    def _progress(self, steps: int) -> Any:
        show = self.progress
        if show is None:
            show = sys.stderr.isatty() and "PYTEST_CURRENT_TEST" not in os.environ
        if not show:
            return None
        from tqdm.auto import tqdm

        return tqdm(total=steps, unit="step", leave=False, desc=self.arm.name)

    def _record(self, T: np.ndarray, Q: np.ndarray, DQ: np.ndarray, TAU: np.ndarray,
                P: dict[str, np.ndarray], ROT: dict[str, np.ndarray], S: dict[str, np.ndarray],
                k: int, stopped: str | None) -> Record:
        cut = slice(0, k)
        meta = {"robot": self.arm.name, "dt": float(self.mj_model.opt.timestep),
                "control_model": self.control_model, "stopped": stopped}
        return Record(
            readonly(T[cut].copy()), readonly(Q[cut].copy()), readonly(DQ[cut].copy()),
            readonly(TAU[cut].copy()),
            {n: readonly(v[cut].copy()) for n, v in P.items()},
            {n: readonly(v[cut].copy()) for n, v in ROT.items()},
            {n: readonly(v[cut].copy()) for n, v in S.items()}, meta)

    def __repr__(self) -> str:
        return f"Simulation({self.arm.name!r}, control_model={self.control_model!r})"
