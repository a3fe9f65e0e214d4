"""A learning task: a robot, a policy, a cost, a duration, an initial state, disturbances.

:meth:`Task.evaluate` runs one parameter vector through the real simulation, once per
disturbance draw, and averages the cost. Draws are named by integer keys, so the same key gives
the same disturbance wherever the episode runs: the optimiser gives every sample of one update
the same keys (common random numbers) and the executors never change a result.

A task travels to worker processes as plain data: the robot by its name (each process loads it
once, :func:`primitives.robots.load` caches the model), the rest as it is. Each thread that runs
episodes of a task keeps one :class:`~primitives.Simulation` of its robot and runs every episode
without a payload or pushes on it (a run starts from MuJoCo's reset data and the state given, so
the record is the record of a fresh simulation, bit for bit).
"""

from __future__ import annotations

import copy
import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, nonnegative, positive, readonly
from ..actions import Action, BoundAction
from ..errors import InvalidParameterError, PrimitivesError, UnknownNameError
from ..robots.protocol import Robot

if TYPE_CHECKING:  # pragma: no cover
    from ..robots.library import RobotArm
    from ..simulation import Record, Simulation

__all__ = ["Task", "Disturbance", "Episode"]

Cost = Callable[["Record"], Any]


@dataclass(frozen=True)
class Disturbance:
    """What the world does differently in every episode (drawn per key).

    Parameters
    ----------
    force : float
        Standard deviation [N] of each world component of a random force pulse on ``frame``.
    pulses : int
        Number of force pulses per episode.
    pulse_duration : float
        Length of each pulse [s].
    window : (float, float), optional
        Interval [s] in which pulses start; the whole episode when omitted.
    sensor_noise : float
        Standard deviation [rad, rad/s] of white noise on the joint positions and velocities the
        controller reads (the simulated arm moves with its true state).
    payload : float
        Largest extra mass [kg] at ``frame`` (uniform in ``[0, payload]``) that the simulated
        arm carries. A controller on ``control_model="pinocchio"`` does not know it (its model
        is the arm's); one on ``"mujoco"`` reads the simulated model, the payload included.
    frame : str
        Where forces push and the payload sits (a MuJoCo site or body).
    """

    force: float = 0.0
    pulses: int = 1
    pulse_duration: float = 0.1
    window: tuple[float, float] | None = None
    sensor_noise: float = 0.0
    payload: float = 0.0
    frame: str = "ee"

    def __post_init__(self) -> None:
        for name in ("force", "sensor_noise", "payload"):
            nonnegative(getattr(self, name), name)
        positive(self.pulse_duration, "pulse_duration")
        if not isinstance(self.pulses, int) or self.pulses < 0:
            raise InvalidParameterError(
                f"pulses must be a non-negative integer; got {self.pulses!r}")

    def draw(self, key: int, duration: float, n_steps: int, dof: int) -> dict[str, Any]:
        """The disturbance of draw ``key`` for an episode of ``n_steps`` ticks."""
        rng = np.random.default_rng([0x5EED, int(key)])
        lo, hi = self.window if self.window is not None else (0.0, duration)
        starts = rng.uniform(lo, hi, self.pulses)
        forces = rng.normal(0.0, self.force, (self.pulses, 3)) if self.force else \
            np.zeros((self.pulses, 3))
        noise = rng.normal(0.0, self.sensor_noise, (n_steps, 2, dof)) if self.sensor_noise \
            else None
        return {"starts": starts, "forces": forces, "noise": noise,
                "payload": float(rng.uniform(0.0, self.payload)) if self.payload else 0.0}


@dataclass(frozen=True)
class Episode:
    """The outcome of one evaluation: the cost, its per-tick part, or why it failed."""

    cost: float
    steps: np.ndarray | None = None
    error: str | None = None


class _Noisy(Action):
    # The controller reads q + n_q, dq + n_dq: re-update the robot's cache with the noisy state.
    def __init__(self, inner: Action, noise: np.ndarray) -> None:
        self.inner, self.noise = inner, noise

    def torque(self, robot: Robot, t: float) -> np.ndarray:  # pragma: no cover - bound only
        raise NotImplementedError

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        from ..robots.mujoco_model import MujocoModel

        # A MuJoCo control model computes in the simulation's own data: setting the noisy state
        # there would move the simulated arm too. The controller reads a model of its own.
        reader = MujocoModel(robot._m) if isinstance(robot, MujocoModel) else robot
        return _BoundNoisy(self.inner.bind(reader, times), robot, reader, self.noise)


class _BoundNoisy(BoundAction):
    def __init__(self, inner: BoundAction, robot: Robot, reader: Robot,
                 noise: np.ndarray) -> None:
        self.inner, self.robot, self.reader, self.noise = inner, robot, reader, noise
        self.signals = inner.signals

    def torque(self, k: int, t: float) -> np.ndarray:
        r = self.robot  # the true state of this tick
        self.reader.update(r.q + self.noise[k, 0], r.dq + self.noise[k, 1])
        return self.inner.torque(k, t)


def _frame_check(arm: RobotArm, frame: str) -> tuple[str, int]:
    """The frame's ``(kind, id)``, refused at the boundary unless it is a site or a body."""
    from ..robots.mujoco_model import site_or_body

    return site_or_body(arm.mj_model, frame)


def _with_payload(arm: RobotArm, frame: str, mass: float) -> RobotArm:
    """The arm with a point mass at ``frame`` in its MuJoCo model only (a copy).

    ``frame`` is a site, or a body (the mass then sits at the body's origin).
    """
    import mujoco

    from ..robots.library import with_mujoco_model

    m = copy.copy(arm.mj_model)
    kind, i = _frame_check(arm, frame)
    if kind == "site":
        b, r = int(m.site_bodyid[i]), m.site_pos[i].copy()
    else:
        b, r = i, np.zeros(3)
    m0, c0 = float(m.body_mass[b]), m.body_ipos[b].copy()
    flat = np.zeros(9)
    mujoco.mju_quat2Mat(flat, m.body_iquat[b])
    R = flat.reshape(3, 3)
    inertia = R @ np.diag(m.body_inertia[b]) @ R.T  # about the old centre of mass, body axes
    m1 = m0 + mass
    c1 = (m0 * c0 + mass * r) / m1
    for mm, p in ((m0, c0 - c1), (mass, r - c1)):  # parallel axes to the new centre
        inertia = inertia + mm * (p @ p * np.eye(3) - np.outer(p, p))
    w, V = np.linalg.eigh(inertia)
    if np.linalg.det(V) < 0:
        V[:, 0] *= -1
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, V.ravel())
    m.body_mass[b], m.body_ipos[b], m.body_inertia[b], m.body_iquat[b] = m1, c1, w, q
    mujoco.mj_setConst(m, mujoco.MjData(m))  # the constants derived from the masses, anew
    return with_mujoco_model(arm, m)


def _pulse(sim: Simulation, site: str, force: np.ndarray, t0: float, t1: float) -> None:
    push = getattr(sim, "push", None)
    if callable(push):
        push(site, force=force, t0=t0, t1=t1)
        return
    import mujoco

    m, d = sim.mj_model, sim.mj_data
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site)
    b = int(m.site_bodyid[sid])

    def on(s: Simulation) -> None:  # the force at the site: a moment about the body's centre
        d.xfrc_applied[b, :3] = force
        d.xfrc_applied[b, 3:] = np.cross(d.site_xpos[sid] - d.xipos[b], force)

    def off(s: Simulation) -> None:
        d.xfrc_applied[b] = 0.0

    dt = float(m.opt.timestep)
    sim.at(t0, t1, action=on)
    sim.at(t1 + dt, action=off)


class Task:
    """What is learned, and how well a parameter vector does.

    Parameters
    ----------
    robot : RobotArm
        The arm. One from :func:`primitives.robots.load` travels to workers by its name
        (each worker loads it once); any other (your own, or a loaded one with an edited
        MuJoCo model) travels whole, so workers simulate the same arm.
    policy : ImpedancePolicy
        Maps parameters to the controller (``with_parameters``, ``action``).
    cost : callable
        ``cost(record) -> float`` or an array of per-tick costs of shape (m,) (whose sum is the
        episode's cost; PI^2 uses them per time step).
    duration : float
        Length of an episode [s].
    q, dq : array_like, shape (n,), optional
        Initial state; the arm's home posture at rest by default.
    disturbance : Disturbance, optional
        Random external loads, sensor noise, payload; none by default.
    repeats : int
        Draws per evaluation (their costs are averaged); 1 without a disturbance.
    control_model : {"pinocchio", "mujoco"}
        Which backend the controller reads (see :class:`~primitives.Simulation`).
    engine : {"python", "native"}
        ``"native"`` runs episodes through :func:`primitives.native.run` (the control tick
        compiled into MuJoCo's step), pushes included; its records equal the Python path's to
        rounding, disturbances included (pushes, sensor noise, a payload). An episode it cannot
        take (an action without a compiled form, numba missing) runs on the Python path with a
        :class:`~primitives.native.NativeFallbackWarning` that says why.
    """

    def __init__(self, robot: RobotArm, policy: Any, cost: Cost, duration: float,
                 q: npt.ArrayLike | None = None, dq: npt.ArrayLike | None = None, *,
                 disturbance: Disturbance | None = None, repeats: int = 1,
                 control_model: str = "pinocchio", engine: str = "python") -> None:
        from ..robots.library import RobotArm

        if not isinstance(robot, RobotArm):
            raise InvalidParameterError(
                f"robot must be a RobotArm (primitives.robots.load, from_urdf); got {robot!r}")
        for name in ("parameters", "with_parameters", "action"):
            if not hasattr(policy, name):
                raise InvalidParameterError(f"policy must have .{name} (an ImpedancePolicy)")
        if not callable(cost):
            raise InvalidParameterError("cost must be a callable cost(record) -> float")
        if disturbance is not None and not isinstance(disturbance, Disturbance):
            raise InvalidParameterError(f"disturbance must be a Disturbance; got {disturbance!r}")
        if disturbance is not None and (disturbance.force > 0 or disturbance.payload > 0):
            _frame_check(robot, disturbance.frame)  # here, not as every episode's error
        _frame_check(robot, "ee")  # every episode records the hand
        frame = getattr(policy, "frame", None)
        if isinstance(frame, str) and frame not in robot.frames:
            raise UnknownNameError("policy frame", frame, robot.frames)
        if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
            raise InvalidParameterError(f"repeats must be a positive integer; got {repeats!r}")
        if control_model not in ("pinocchio", "mujoco"):
            raise InvalidParameterError(
                f"control_model must be 'pinocchio' or 'mujoco'; got {control_model!r}")
        if engine not in ("python", "native"):
            raise InvalidParameterError(f"engine must be 'python' or 'native'; got {engine!r}")
        self.robot, self.policy, self.cost, self.engine = robot, policy, cost, engine
        self.duration = positive(duration, "duration")
        if disturbance is not None and disturbance.force > 0 and disturbance.window is not None \
                and disturbance.window[0] >= self.duration:
            raise InvalidParameterError(
                f"the disturbance's window {disturbance.window} starts after the episode "
                f"({self.duration:g} s): no pulse would act")
        n = robot.dof
        self.q = readonly(robot.home.copy() if q is None else as_vector(q, "q", n))
        self.dq = readonly(np.zeros(n) if dq is None else as_vector(dq, "dq", n))
        self.disturbance, self.control_model = disturbance, control_model
        self.repeats = repeats if disturbance is not None else 1
        dt = float(robot.mj_model.opt.timestep)
        self.times = readonly(np.arange(int(round(self.duration / dt))) * dt)
        self._local = threading.local()  # this thread's simulation of the robot

    # --- travel to workers: a loaded robot by name, any other whole ---------------------
    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        del state["_local"]  # the robot pickles itself (RobotArm.__reduce__)
        state.pop("_pinocchio_reason", None)  # worked out again where needed: the bytes stay
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        from ..robots.library import load

        state = dict(state)
        if isinstance(state["robot"], str):  # a task pickled when only names travelled
            state["robot"] = load(state["robot"])
        state.setdefault("engine", "python")  # a task pickled before engines existed
        state["_local"] = threading.local()
        self.__dict__.update(state)

    def _simulation(self) -> Simulation:
        """The simulation of the undisturbed robot kept by the calling thread (made once)."""
        sim: Simulation | None = getattr(self._local, "sim", None)
        if sim is None:
            sim = self.robot.simulation(control_model=self.control_model, progress=False)
            self._local.sim = sim
        return sim

    # --- episodes -------------------------------------------------------------------------
    def rollout(self, theta: npt.ArrayLike, key: int | None = None) -> Record:
        """Simulate the policy at ``theta`` under disturbance draw ``key`` (none: undisturbed)."""
        policy = self.policy.with_parameters(theta)
        action = policy.action(self.times)
        arm = self.robot
        draw = None
        if self.disturbance is not None and key is not None:
            draw = self.disturbance.draw(key, self.duration, len(self.times), arm.dof)
            if draw["payload"] > 0.0:
                arm = _with_payload(arm, self.disturbance.frame, draw["payload"])
        pulses = [] if draw is None else [  # (start [s], force [N]) of the pushes
            (float(t0), f) for t0, f in zip(draw["starts"], draw["forces"]) if np.any(f)]
        if self.engine == "native":
            rec = self._native(arm, action, draw, pulses)
            if rec is not None:
                return rec
        if draw is not None and draw["noise"] is not None:
            action = _Noisy(action, draw["noise"])
        if arm is self.robot and not pulses:  # nothing of this draw stays in the simulation
            sim = self._simulation()
        else:
            sim = arm.simulation(control_model=self.control_model, progress=False)
        dist = self.disturbance
        for t0, f in pulses:
            assert dist is not None
            _pulse(sim, dist.frame, f, t0, t0 + dist.pulse_duration)
        return sim.run(action, self.duration, q=self.q, dq=self.dq)

    def _native(self, arm: RobotArm, action: Action, draw: dict[str, Any] | None,
                pulses: list[tuple[float, np.ndarray]]) -> Record | None:
        """The native engine's record, or None after warning why this episode cannot take it."""
        import warnings

        from ..native._engine import NativeFallbackWarning, _native
        from ..native._program import Push
        from ..simulation.checks import step_count

        if self.control_model == "pinocchio":
            if "_pinocchio_reason" not in self.__dict__:  # once per task (and per worker)
                from ..native._engine import pinocchio_reason

                self._pinocchio_reason = pinocchio_reason(self.robot)
            if self._pinocchio_reason is not None:
                warnings.warn(f"running on the Python path: {self._pinocchio_reason}",
                              NativeFallbackWarning, stacklevel=3)
                return None
        pushes: list[Push] = []
        noise, controller = None, None
        if draw is not None:
            dist = self.disturbance
            assert dist is not None
            noise = draw["noise"]
            if draw["payload"] > 0.0 and self.control_model == "pinocchio":
                controller = self.robot.mj_model  # the controller does not know the payload
            pushes = [Push(dist.frame, f, t0, t0 + dist.pulse_duration) for t0, f in pulses]
        dt = float(arm.mj_model.opt.timestep)
        records, reason = _native(arm, [action], step_count(self.duration, dt), self.q[None],
                                  self.dq[None], ("ee",), threads=1, vmax=1e4, pushes=[pushes],
                                  noise=[noise], controller=controller)
        if records is not None:
            return records[0]
        warnings.warn(f"running on the Python path: {reason}", NativeFallbackWarning,
                      stacklevel=3)
        return None

    def episode(self, theta: npt.ArrayLike, key: int | None = None) -> Episode:
        """One rollout's cost; a rollout that raises or diverges costs ``inf`` (with why)."""
        try:
            run = self.rollout(theta, key)
            c = np.asarray(self.cost(run), dtype=float)
        except PrimitivesError as exc:
            return Episode(math.inf, None, f"{type(exc).__name__}: {exc}")
        except Exception as exc:  # noqa: BLE001 - a user's cost function: report, do not stop
            return Episode(math.inf, None, f"{type(exc).__name__}: {exc}")
        if c.ndim == 1 and c.shape[0] != run.t.shape[0]:
            return Episode(math.inf, None, f"the cost returned {c.shape[0]} per-tick values for "
                           f"an episode of {run.t.shape[0]} ticks (one per tick, or one number)")
        steps = c if c.ndim == 1 else None
        total = float(c.sum()) if c.ndim == 1 else float(c) if c.ndim == 0 else math.nan
        if c.ndim > 1 or not math.isfinite(total):
            return Episode(math.inf, None, f"the cost is not a finite number or per-tick array "
                           f"(shape {c.shape}, total {total})")
        return Episode(total, steps)

    def evaluate(self, theta: npt.ArrayLike, keys: Sequence[int] | None = None) -> Episode:
        """The mean episode over the draws ``keys`` (one undisturbed episode without any)."""
        keys = [None] if not keys or self.disturbance is None else list(keys)  # type: ignore[list-item]
        eps = [self.episode(theta, k) for k in keys]
        bad = [e for e in eps if e.error is not None]
        if bad:
            return Episode(math.inf, None, bad[0].error)
        parts = [e.steps for e in eps if e.steps is not None]
        steps = np.mean(parts, axis=0) if len(parts) == len(eps) else None
        return Episode(float(np.mean([e.cost for e in eps])), steps)

    def __repr__(self) -> str:
        engine = "" if self.engine == "python" else f", engine={self.engine!r}"
        return (f"Task({self.robot.name!r}, {self.policy!r}, duration={self.duration:g}, "
                f"repeats={self.repeats}{engine})")
