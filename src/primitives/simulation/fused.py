"""A bound sum of the library's own impedances as one tick function that reads MuJoCo directly.

A bound :class:`~primitives.Superposition` asks each term for its force or torque, and each term
asks the robot for the frame's position and Jacobian: a dozen Python calls and a fresh
read-only Jacobian per tick, for what is a few small matrix-vector products. When every term of
the bound action is one the library knows (task and joint impedances, damping, repellers,
rotational impedances, gravity compensation, torque limits, in any weighted sum) and the robot
is the simulation's own (:class:`~primitives.simulation.views.SimulatedRobot`), :func:`fuse`
generates one straight-line function ``torque(k, t)`` instead (its source is its ``__doc__``):

- each frame's Jacobian is computed once per tick by ``mj_jacSite`` (``mj_jacBody``) into a
  buffer of the function's own, shared by every term on that frame;
- positions, rotations, ``q`` and ``dq`` are read from MuJoCo's data (views that stay valid);
- gravity comes from the robot's cheaper backend (:meth:`SimulatedRobot.gravity_call`).

The arithmetic is the bound terms' own, operation for operation and in the same order as the
bound sum's (forces on a frame added first, one ``J^T`` product per frame, then the joint-space
torques term by term), so the torques are those of ``bound.torque`` bit for bit. Nothing a user
can see reads the robot during a fused tick, so the loop gives the robot its state only when
something may look (scripted events, the end of the run).

Anything else (a term of the user's, a frame only Pinocchio has, a robot that is not the
simulation's) is not fused: :func:`fuse` returns None and the run calls ``bound.torque``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from ..actions import BoundAction, _BoundSum
from ..eda.impedance import (
    _BoundGravity,
    _BoundJointDamping,
    _BoundJointImpedance,
    _BoundRotationalImpedance,
    _BoundTaskImpedance,
)
from ..eda.limits import _BoundTorqueLimit
from ..eda.orientation import rotvec_from_rotation
from ..eda.repeller import _S_SAFE, _BoundRepeller, repeller_scale

if TYPE_CHECKING:  # pragma: no cover
    from .views import SimulatedRobot

__all__ = ["fuse"]

Tick = Callable[[int, float], np.ndarray]


class _Unfusable(Exception):
    """Internal: a part of the bound action has no fused form."""


class _Frames:
    """Per frame: the Jacobian buffer and its refresh, the position and rotation views."""

    def __init__(self, robot: SimulatedRobot, model: mujoco.MjModel, data: mujoco.MjData
                 ) -> None:
        self.robot, self.m, self.d = robot, model, data
        self.n = model.nv
        self.jacobians: dict[str, tuple[np.ndarray, tuple[Callable[..., None], int]]] = {}
        self.angular: set[str] = set()  # frames whose angular rows a term reads

    def _index(self, frame: str) -> int:
        i = self.robot._frames.get(frame)
        if i is None or frame in self.robot._pin_frames:
            raise _Unfusable(frame)  # unknown (the unfused run raises its error) or Pinocchio's
        return i

    def position(self, frame: str) -> np.ndarray:
        i = self._index(frame)
        return self.d.site_xpos[i] if i >= 0 else self.d.xpos[-1 - i]

    def rotation(self, frame: str) -> np.ndarray:
        i = self._index(frame)
        return (self.d.site_xmat[i] if i >= 0 else self.d.xmat[-1 - i]).reshape(3, 3)

    def jacobian(self, frame: str) -> np.ndarray:
        """The frame's (6, n) buffer, filled once per tick (see :meth:`calls`)."""
        if frame not in self.jacobians:
            i = self._index(frame)
            J = np.zeros((6, self.n))
            call = ((mujoco.mj_jacSite, i) if i >= 0 else (mujoco.mj_jacBody, -1 - i))
            self.jacobians[frame] = (J, call)
        return self.jacobians[frame][0]

    def calls(self) -> tuple[tuple[Callable[..., None], tuple[object, ...]], ...]:
        """``(function, arguments)`` that fill the Jacobian buffers: one MuJoCo call each.

        The angular rows only where a term reads them; elsewhere they stay zero, and a force
        whose moment is zero maps through them to zero either way (the same torque).
        """
        return tuple((f, (self.m, self.d, J[:3], J[3:] if frame in self.angular else None, i))
                     for frame, (J, (f, i)) in self.jacobians.items())


# --- task-space forces, (6,) each: the bound terms' force() ------------------------------------
def _rotational(b: _BoundRotationalImpedance, fr: _Frames) -> Tick:
    R, J, dq = fr.rotation(b.frame), fr.jacobian(b.frame), fr.d.qvel
    fr.angular.add(b.frame)
    Jr = J[3:]
    R0, Bw0, K, B = b.R0, b.Bw0, b.K, b.B
    out = np.zeros(6)

    def force(k: int, t: float) -> np.ndarray:
        e = rotvec_from_rotation(R0[k].dot(R.T))
        out[3:] = K.dot(e) + Bw0[k] - B.dot(Jr.dot(dq))
        return out
    return force


#: terms whose force is a function of its own (the others' are written inline)
_FORCES: dict[type, Callable[..., Tick]] = {_BoundRotationalImpedance: _rotational}
_TASK = (_BoundTaskImpedance, _BoundRepeller, *_FORCES)


def _limit(b: _BoundTorqueLimit, fr: _Frames) -> Tick:
    # _BoundTorqueLimit.torque
    if b.inner.signals:  # the wrapped action reports signals of its own: not a fused one
        raise _Unfusable("signals")
    inner, lo, hi = _function(b.inner, fr), b.lo, b.hi
    signals, clip = b.signals, np.clip

    def limited(k: int, t: float) -> np.ndarray:
        tau = inner(k, t)
        out = clip(tau, lo, hi)
        signals["saturated"] = bool((out != tau).any())
        return out
    return limited


class _Source:
    """The straight-line source of one tick function and the objects its names stand for."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.names: dict[str, object] = {}

    def name(self, value: object, prefix: str = "v") -> str:
        key = f"{prefix}{len(self.names)}"
        self.names[key] = value
        return key

    def function(self, doc: str) -> Tick:
        code = "def tick(k, t):\n" + "".join(f"    {line}\n" for line in self.lines)
        exec(compile(code, f"<fused: {doc}>", "exec"), self.names)  # noqa: S102
        tick: Tick = self.names["tick"]  # type: ignore[assignment]
        tick.__doc__ = code  # the generated source, for whoever debugs
        return tick


def _force_expr(b: BoundAction, fr: _Frames, src: _Source) -> str:
    """An expression for the term's (6,) force, after the statements it adds to ``src``."""
    if type(b) is _BoundTaskImpedance:  # _BoundTaskImpedance.force
        assert isinstance(b, _BoundTaskImpedance)
        x = np.zeros(9)
        p, J, dq = (src.name(fr.position(b.frame), "p"), src.name(fr.jacobian(b.frame), "J"),
                    src.name(fr.d.qvel, "dq"))
        xp, xv, xn = src.name(x[:3], "x"), src.name(x[3:], "x"), src.name(x, "x")
        src.lines += [f"{xp}[:] = {p}", f"{J}.dot({dq}, out={xv})"]
        return f"{src.name(b.F0, 'F')}[k] - {src.name(b.G, 'G')}.dot({xn})"
    if type(b) is _BoundRepeller:  # _BoundRepeller.force, its locals suffixed with a number
        assert isinstance(b, _BoundRepeller)
        i = len(src.names)
        p, o, out = (src.name(fr.position(b.frame), "p"), src.name(b.o, "o"),
                     src.name(np.zeros(6), "out"))
        gain, half_n, eps2 = src.name(b.k, "k"), src.name(b.half_n, "n"), src.name(b.eps2, "e")
        src.names.update(inf=math.inf, S_SAFE=_S_SAFE, repeller_scale=repeller_scale)
        dx, dy, dz, d2, r2, s = (f"{v}_{i}" for v in ("dx", "dy", "dz", "d2", "r2", "s"))
        src.lines += [
            f"px_{i}, py_{i}, pz_{i} = {p}.tolist()",
            f"ox_{i}, oy_{i}, oz_{i} = {o}[k]",
            f"{dx}, {dy}, {dz} = px_{i} - ox_{i}, py_{i} - oy_{i}, pz_{i} - oz_{i}",
            f"{d2} = {dx} * {dx} + {dy} * {dy} + {dz} * {dz}",
            f"{r2} = {d2} + {eps2}",
            "try:",
            f"    {s} = {gain} * {r2}**-{half_n} if {d2} > 0.0 else 0.0",
            "except (OverflowError, ZeroDivisionError):",
            f"    {s} = inf",
            f"if {s} > S_SAFE:",
            f"    {s} = repeller_scale({gain}, {half_n}, {r2}, {d2})",
            f"{out}[0], {out}[1], {out}[2] = {s} * {dx}, {s} * {dy}, {s} * {dz}",
        ]
        return out
    if type(b) in _FORCES:
        return f"{src.name(_FORCES[type(b)](b, fr), 'force')}(k, t)"
    raise _Unfusable(type(b).__name__)


def _torque_expr(b: BoundAction, fr: _Frames, src: _Source) -> str:
    """An expression for the term's (n,) torque, after the statements it adds to ``src``."""
    kind, d = type(b), fr.d
    if kind is _BoundJointImpedance:  # _BoundJointImpedance.torque
        assert isinstance(b, _BoundJointImpedance)
        q, dq = src.name(d.qpos, "q"), src.name(d.qvel, "dq")
        return (f"{src.name(b.f0, 'f')}[k] - {src.name(b.K, 'K')}.dot({q}) "
                f"- {src.name(b.B, 'B')}.dot({dq})")
    if kind is _BoundJointDamping:  # _BoundJointDamping.torque
        assert isinstance(b, _BoundJointDamping)
        return f"{src.name(b.minus_B, 'B')}.dot({src.name(d.qvel, 'dq')})"
    if kind is _BoundGravity:  # the robot's gravity(), from the same backend and call
        gravity, args = fr.robot.gravity_call()
        return f"{src.name(gravity, 'G')}({', '.join(src.name(a, 'a') for a in args)})"
    if kind in _TASK:  # a task-space term on its own: BoundTaskAction.torque
        J = src.name(fr.jacobian(b.frame), "J")  # type: ignore[attr-defined]
        return f"{J}.T @ ({_force_expr(b, fr, src)})"
    if kind is _BoundTorqueLimit:
        assert isinstance(b, _BoundTorqueLimit)
        return f"{src.name(_limit(b, fr), 'limit')}(k, t)"
    if kind is _BoundSum:
        return f"{src.name(_function(b, fr), 'total')}(k, t)"
    raise _Unfusable(kind.__name__)


def _sum_lines(b: _BoundSum, fr: _Frames, src: _Source) -> None:
    # _BoundSum.torque unrolled: the same operations on the same operands in the same order
    # (see its comments for the arithmetic), without its loops, tests and calls
    if b._sources:
        raise _Unfusable("signals")
    tau = False
    for frame, members in b.groups:
        for i, (w, m) in enumerate(members):
            x = _force_expr(m, fr, src)
            if w != 1.0:
                x = f"{src.name(w, 'w')} * ({x})"
            src.lines.append(f"f = {x}" if i == 0 else f"f = f + ({x})")
        J = src.name(fr.jacobian(frame), "J")
        src.lines.append(f"tau = tau + f.dot({J})" if tau else f"tau = f.dot({J})")
        tau = True
    for w, bj in b.joint:
        x = _torque_expr(bj, fr, src)
        if not tau:
            src.lines.append(f"tau = {src.name(w, 'w')} * ({x})")
            tau = True
        else:
            src.lines.append(f"tau += {x}" if w == 1.0 else f"tau += {src.name(w, 'w')} * ({x})")
    src.lines.append("return tau" if tau else f"return {src.name(np.zeros, 'zeros')}({fr.n})")


def _function(b: BoundAction, fr: _Frames, jacobians: bool = False) -> Tick:
    """One generated function for the bound action (first filling the Jacobians if asked)."""
    src = _Source()
    if type(b) is _BoundSum:
        assert isinstance(b, _BoundSum)
        _sum_lines(b, fr, src)
    else:
        src.lines.append(f"return {_torque_expr(b, fr, src)}")
    if jacobians:  # every frame's Jacobian first, once per tick
        src.lines[:0] = [f"{src.name(f, 'jac')}({', '.join(src.name(a, 'a') for a in args)})"
                         for f, args in fr.calls()]
    return src.function(type(b).__name__)


def fuse(bound: BoundAction, robot: SimulatedRobot, model: mujoco.MjModel,
         data: mujoco.MjData) -> Tick | None:
    """``torque(k, t)`` equal to ``bound.torque`` bit for bit, or None if it cannot be fused.

    The function reads the simulation's data after ``mj_step1`` (not the robot), and refreshes
    every Jacobian it needs once per call.
    """
    try:
        return _function(bound, _Frames(robot, model, data), jacobians=True)
    except _Unfusable:
        return None
