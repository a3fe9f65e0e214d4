"""`Simulation`: the MuJoCo loop that applies a controller's torque at every physics step.

One control tick::

    scripted events for this step's time
    mj_step1                      MuJoCo brings positions and velocities up to date
    record q, dq, frames          one block copy into the run's buffer
    robot sees the state          the recorded row itself (read-only); what the controller
                                  read last tick is computed ahead (see views.py)
    pushes                        external forces on frames, for this step
    tau = controller.torque(k, t) the state read is the state at the start of the step
    ctrl = tau; mj_step2          integrate one step
    MuJoCo's warning counters     all compared with zero (one bytes comparison)
    record tau                    the torque MuJoCo applied (after its limits)

Joint speeds are checked on the buffer in blocks of 256 steps (and at every stop): a block with
a speed above ``max_velocity`` ends the record at its first offending row, exactly where a check
at every step would have ended it.

Every simulation owns its MuJoCo data and its control model's state (the compiled models are
shared read-only), so simulations of one robot may run in several threads at once.
"""

from __future__ import annotations

import operator
import os
import sys
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
import numpy.typing as npt

from .._validation import as_name, as_vector, positive, readonly
from ..actions import Action, as_action
from ..errors import InvalidParameterError, UnknownNameError
from ..robots.mujoco_model import check_simulable, torque_motors
from . import checks
from .events import Event, Push
from .record import Record
from .run import _Loop

if TYPE_CHECKING:  # pragma: no cover
    from ..robots.library import RobotArm
    from ..robots.protocol import Robot

__all__ = ["Simulation"]

class Simulation:
    """A MuJoCo simulation of a :class:`~primitives.robots.RobotArm` driven by a controller.

    Parameters
    ----------
    arm : RobotArm
        The robot (from :func:`primitives.robots.load`).
    control_model : {"auto", "pinocchio", "mujoco"}
        Which backend the controller reads. ``"auto"`` (default) reads what MuJoCo computed for
        the step (frame poses, Jacobians, mass matrix, bias forces: no second kinematics pass)
        and takes gravity, the Coriolis matrix and the frames MuJoCo lacks from Pinocchio, each
        from the backend that computes it more cheaply; ``"pinocchio"`` computes everything in
        a Pinocchio model of the arm; ``"mujoco"`` everything in MuJoCo. The backends agree to
        rounding (a test checks every quantity). For an arm whose models were not loaded
        together, ``"auto"`` first checks that they describe the same arm (mass matrix, gravity
        and every frame both name, at two configurations) and refuses a pair that does not: choose
        ``"mujoco"`` or ``"pinocchio"`` (a controller's model error on purpose) then.
    max_velocity : float
        A joint speed above this [rad/s] counts as divergence.
    progress : bool, optional
        Show a progress bar; by default only when standard error is a terminal.
    """

    def __init__(self, arm: RobotArm, *, control_model: str = "auto",
                 max_velocity: float = 1e4, progress: bool | None = None) -> None:
        from .views import SimulatedRobot

        self.arm = arm
        self.mj_model = arm.mj_model
        self.mj_data = mujoco.MjData(self.mj_model)
        if control_model not in ("auto", "pinocchio", "mujoco"):
            raise InvalidParameterError(
                f"control_model must be 'auto', 'pinocchio' or 'mujoco'; got {control_model!r}")
        self.control_model = control_model
        # its own state: never the arm's model, which other simulations and threads share
        self.robot: Robot
        if control_model == "pinocchio":
            self.robot = arm.model.fresh()
        else:
            self.robot = SimulatedRobot(self.mj_model, self.mj_data,
                                        arm.model.fresh() if control_model == "auto" else None)
        self.max_velocity = positive(max_velocity, "max_velocity")
        self.progress = progress
        self._events: list[tuple[float, float, Event]] = []
        self._pushes: list[Push] = []
        self._actuators()
        if control_model == "auto":
            from ..robots.library import disagreement

            gap = disagreement(arm, self.mj_data)  # in the simulation's data, then reset
            mujoco.mj_resetData(self.mj_model, self.mj_data)
            if gap is not None:
                raise InvalidParameterError(
                    "control_model='auto' computes with the Pinocchio and MuJoCo models of "
                    f"{arm.name!r} together, but they describe different arms ({gap}); choose "
                    "control_model='mujoco' (the simulated arm's own dynamics) or 'pinocchio' "
                    "(the controller's own model, e.g. to study a model error)")

    def _actuators(self) -> None:
        m = self.mj_model
        check_simulable(m)  # RK4, actuation off, gravity compensated by MuJoCo: refused
        # ctrl[a] drives dof actuator_dof[a]; the controller's tau is indexed by dof.
        dof, scale = torque_motors(m)  # and the torque per unit control
        self._actuator_dof = dof
        self._ctrl_scale = None if np.all(scale == 1.0) else scale
        self._identity = bool(np.array_equal(dof, np.arange(m.nv)))
        # can MuJoCo apply anything but the request? then the request is recorded as well
        self._limited = bool(np.any(m.actuator_ctrllimited) or np.any(m.actuator_forcelimited)
                             or np.any(m.jnt_actfrclimited) or self._ctrl_scale is not None)

    # --- scripted events and pushes -------------------------------------------------------------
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
        self._events.append((t0, t1, action))
        return self

    def push(self, frame: str, force: npt.ArrayLike, t0: float, t1: float, *,
             torque: npt.ArrayLike = (0.0, 0.0, 0.0)) -> Simulation:
        """Push on a frame with a force in world axes over ``[t0, t1)``; returns the simulation.

        The force acts at the frame's origin (a site, or a body's origin), through MuJoCo's
        ``xfrc_applied`` on the body it is fixed in; the controller is not told. Every run of
        this simulation applies it and records it as the signal ``"push_force"`` (shape (m, 3),
        the sum of all pushes) and, if a moment is given, ``"push_torque"``.

        Parameters
        ----------
        frame : str
            A MuJoCo site or body of the arm (e.g. ``"ee"``).
        force : array_like, shape (3,)
            Force [N], world axes.
        t0, t1 : float
            Start and end of the push [s], ``0 <= t0 < t1``.
        torque : array_like, shape (3,)
            An additional moment [N m], world axes.
        """
        kind, i = self._frame_id(frame, "frame")[1]
        m, d = self.mj_model, self.mj_data
        body = int(m.site_bodyid[i]) if kind == "site" else i
        if body == 0:
            raise InvalidParameterError(f"frame {frame!r} is fixed in the world: nothing to push")
        point = d.site_xpos[i] if kind == "site" else d.xpos[i]
        a = positive(t0, "t0", allow_zero=True)
        b = positive(t1, "t1")
        if b <= a:
            raise InvalidParameterError(f"t1 ({b}) must be after t0 ({a})")
        self._pushes.append(Push(frame, body, point, readonly(as_vector(force, "force", 3)),
                                 readonly(as_vector(torque, "torque", 3)), a, b))
        return self

    def move_body(self, name: str, dx: npt.ArrayLike) -> None:
        """Move a mocap body (such as example 3's ``"box"``) by ``dx`` [m], shape (3,)."""
        m = self.mj_model
        as_name(name, "name", "body")
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        mocaps = [m.body(i).name for i in range(m.nbody) if m.body_mocapid[i] >= 0]
        if bid < 0 or m.body_mocapid[bid] < 0:
            raise UnknownNameError("movable (mocap) body", name, mocaps)
        self.mj_data.mocap_pos[m.body_mocapid[bid]] += as_vector(dx, "dx", 3)

    # --- the run --------------------------------------------------------------------------------
    def run(self, controller: Action | Callable[[Robot, float], np.ndarray], duration: float,
            q: npt.ArrayLike | None = None, dq: npt.ArrayLike | None = None, *,
            frames: Iterable[str] = ("ee",), record_every: int = 1,
            engine: str = "python") -> Record:
        """Simulate for ``duration`` seconds from ``(q, dq)`` and return the record.

        Parameters
        ----------
        controller : Action or callable
            ``tau = controller(robot, t)``; an :class:`~primitives.Action` is bound to the run's
            tick grid first. A torque may be any array-like of ``n`` real numbers.
        duration : float
            Length of the run [s].
        q, dq : array_like, shape (n,), optional
            Initial state; the arm's home posture at rest by default. States MuJoCo would reset
            (``|q| > 1e10``) or joint speeds above ``max_velocity`` are refused.
        frames : str or iterable of str
            MuJoCo sites or bodies whose positions and rotations are recorded (``()``: none).
        record_every : int
            Keep every ``record_every``-th step in the record (1: all); the run itself still
            steps, checks and controls at every physics step.
        engine : {"python", "native"}
            ``"native"`` runs the control tick compiled inside MuJoCo's step
            (:func:`primitives.native.run`; needs numba, the ``native`` extra): for sums of
            joint and task impedances (constant or variable), damping, repellers and gravity
            compensation, in a torque limit or not, and this simulation's pushes. It computes
            from MuJoCo's own kinematics, so its record equals this run's with
            ``control_model="mujoco"`` to rounding (``meta["engine"]`` is ``"native"``), and
            the ``"pinocchio"`` run's wherever the arm's two models agree (an arm whose
            Pinocchio model differs on purpose runs here); the
            simulation's data is left at the run's end state, as here. A run it cannot take
            (another controller, scripted events, ``record_every > 1``, numba missing) runs
            here instead, with a
            :class:`~primitives.native.NativeFallbackWarning` that says why.

        Raises
        ------
        InvalidParameterError
            Bad arguments, or a record that would not fit in the available memory (the message
            gives the size and how to record less).
        SimulationDiverged
            Non-finite or absurd state, or MuJoCo reported a warning (it resets or alters the
            state silently). ``.time``, ``.q``, ``.dq`` give the last good state and
            ``.record`` the run up to it.
        ControllerError
            The controller raised, returned a torque that is not ``n`` finite real numbers (or
            one MuJoCo refuses), or its signals changed shape or number (``.record`` as above).
        SingularityError
            A controller asked for an exact inverse at a singularity (``.record`` as above).
        """
        m, d = self.mj_model, self.mj_data
        n = m.nv
        dt = float(m.opt.timestep)
        duration = positive(duration, "duration")
        steps = checks.step_count(duration, dt)
        if steps < 2:
            raise InvalidParameterError(
                f"duration must be at least two physics steps ({2 * dt:g} s); got {duration!r}")
        every = _positive_int(record_every, "record_every")
        q0 = self.arm.home if q is None else as_vector(q, "q", n)
        dq0 = np.zeros(n) if dq is None else as_vector(dq, "dq", n)
        checks.check_initial_state(q0, dq0, self.max_velocity)
        if engine not in ("python", "native"):
            raise InvalidParameterError(f"engine must be 'python' or 'native'; got {engine!r}")
        action = as_action(controller)
        frame_ids = [self._frame_id(f, "frames")
                     for f in ((frames,) if isinstance(frames, str) else frames)]
        if engine == "native":
            record = self._run_native(action, steps, q0, dq0, tuple(f for f, _ in frame_ids),
                                      every)
            if record is not None:
                return record
        rows = (steps - 1) // every + 1
        width = 2 * n + 12 * len(frame_ids)
        checks.check_memory(steps, rows, width + 2 * n, duration)

        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = q0, dq0
        mujoco.mj_forward(m, d)
        self.robot.update(q0, dq0)
        try:
            times = np.arange(steps) * dt
            bound = action.bind(self.robot, times)
            buf = np.empty((rows, width))  # q | dq | per frame: position, rotation (row-major)
            tau_rows = np.empty((rows, n))
            req_rows = np.empty((rows, n)) if self._limited else None
        except MemoryError:
            raise checks.memory_error(duration, steps) from None
        loop = _Loop(self, bound, frame_ids, times, buf, tau_rows, req_rows, every)
        return loop.run()

    def _run_native(self, action: Action, steps: int, q0: np.ndarray, dq0: np.ndarray,
                    frames: tuple[str, ...], every: int) -> Record | None:
        """The native engine's record, or None after warning why this run cannot take it."""
        import warnings

        from ..native._engine import NativeFallbackWarning, _native
        from ..native._program import Push as NativePush

        if self.control_model == "pinocchio" and not hasattr(self, "_pinocchio_reason"):
            from ..native._engine import pinocchio_reason

            self._pinocchio_reason = pinocchio_reason(self.arm)  # once per simulation
        if self._events:
            reason = "scripted events run on the Python path only"
        elif every != 1:
            reason = "the native engine records every step (record_every=1)"
        elif self.control_model == "pinocchio" and self._pinocchio_reason is not None:
            reason = self._pinocchio_reason
        else:
            pushes = [NativePush(p.frame, p.force, p.t0, p.t1, p.torque) for p in self._pushes]
            final: list[np.ndarray] = []
            records, reason = _native(self.arm, [action], steps, q0[None], dq0[None], frames,
                                      1, self.max_velocity, [pushes], final)
            if records is not None:  # the data at the end state, as the Python loop leaves it
                m, d = self.mj_model, self.mj_data
                mujoco.mj_resetData(m, d)
                mujoco.mj_setState(m, d, final[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
                mujoco.mj_forward(m, d)  # poses and the rest derived from it, not left zero
                d.time = (steps - 1) * float(m.opt.timestep)  # the loop's clock: t_k, then + dt
                d.time += float(m.opt.timestep)
                asked = records[0].signals.get("tau_requested", records[0].tau)  # as written
                ctrl = np.asarray(asked[-1])[self._actuator_dof]
                d.ctrl[:] = ctrl if self._ctrl_scale is None else ctrl / self._ctrl_scale
                return records[0]
        warnings.warn(f"running on the Python path: {reason}", NativeFallbackWarning,
                      stacklevel=3)
        return None

    # --- helpers --------------------------------------------------------------------------------
    def _frame_id(self, name: str, argument: str) -> tuple[str, tuple[str, int]]:
        from ..robots.mujoco_model import site_or_body

        return name, site_or_body(self.mj_model, name, argument)

    def _progress(self, steps: int) -> Any:
        show = self.progress
        if show is None:
            show = sys.stderr.isatty() and "PYTEST_CURRENT_TEST" not in os.environ
        if not show:
            return None
        from tqdm.auto import tqdm

        return tqdm(total=steps, unit="step", leave=False, desc=self.arm.name)

    def __repr__(self) -> str:
        return f"Simulation({self.arm.name!r}, control_model={self.control_model!r})"


def _positive_int(x: object, name: str) -> int:
    try:
        v = operator.index(x)  # type: ignore[arg-type]
    except TypeError:
        raise InvalidParameterError(f"{name} must be a positive integer; got {x!r}") from None
    if v < 1:
        raise InvalidParameterError(f"{name} must be a positive integer; got {v}")
    return v

