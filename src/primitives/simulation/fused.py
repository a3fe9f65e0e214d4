"""A bound sum of the library's own impedances as one tick function that reads MuJoCo directly.

A bound :class:`~primitives.Superposition` asks each term for its force or torque, and each term
asks the robot for the frame's position and Jacobian: a dozen Python calls and a fresh
read-only Jacobian per tick, for what is a few small matrix-vector products. When every term of
the bound action is one the library knows (task and joint impedances, damping, repellers,
rotational impedances, gravity compensation, torque limits, in any weighted sum) and the robot
is the simulation's own (:class:`~primitives.simulation.views.SimulatedRobot`), :func:`fuse`
builds one function ``torque(k, t)`` instead:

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
            J = np.empty((6, self.n))
            call = ((mujoco.mj_jacSite, i) if i >= 0 else (mujoco.mj_jacBody, -1 - i))
            self.jacobians[frame] = (J, call)
        return self.jacobians[frame][0]

    def calls(self) -> tuple[tuple[Callable[..., None], tuple[object, ...]], ...]:
        """``(function, arguments)`` that fill the Jacobian buffers: one MuJoCo call each."""
        return tuple((f, (self.m, self.d, J[:3], J[3:], i))
                     for J, (f, i) in self.jacobians.values())


# --- task-space forces, (6,) each: the bound terms' force() ------------------------------------
def _task_impedance(b: _BoundTaskImpedance, fr: _Frames) -> Tick:
    p, J, dq = fr.position(b.frame), fr.jacobian(b.frame), fr.d.qvel
    F0, G = b.F0, b.G
    x = np.zeros(9)
    xp, xv = x[:3], x[3:]

    def force(k: int, t: float) -> np.ndarray:
        xp[:] = p
        J.dot(dq, out=xv)
        return F0[k] - G.dot(x)
    return force


def _repeller(b: _BoundRepeller, fr: _Frames) -> Tick:
    p = fr.position(b.frame)
    o, gain, half_n, eps2 = b.o, b.k, b.half_n, b.eps2
    out = np.zeros(6)
    inf = math.inf

    def force(k: int, t: float) -> np.ndarray:
        px, py, pz = p.tolist()
        ox, oy, oz = o[k]
        dx, dy, dz = px - ox, py - oy, pz - oz
        d2 = dx * dx + dy * dy + dz * dz
        r2 = d2 + eps2
        try:
            s = gain * r2**-half_n if d2 > 0.0 else 0.0
        except (OverflowError, ZeroDivisionError):
            s = inf
        if s > _S_SAFE:
            s = repeller_scale(gain, half_n, r2, d2)
        out[0], out[1], out[2] = s * dx, s * dy, s * dz
        return out
    return force


def _rotational(b: _BoundRotationalImpedance, fr: _Frames) -> Tick:
    R, J, dq = fr.rotation(b.frame), fr.jacobian(b.frame), fr.d.qvel
    Jr = J[3:]
    R0, Bw0, K, B = b.R0, b.Bw0, b.K, b.B
    out = np.zeros(6)

    def force(k: int, t: float) -> np.ndarray:
        e = rotvec_from_rotation(R0[k].dot(R.T))
        out[3:] = K.dot(e) + Bw0[k] - B.dot(Jr.dot(dq))
        return out
    return force


_FORCES: dict[type, Callable[..., Tick]] = {
    _BoundTaskImpedance: _task_impedance,
    _BoundRepeller: _repeller,
    _BoundRotationalImpedance: _rotational,
}


# --- joint torques, (n,) each: the bound terms' torque() ---------------------------------------
def _joint_impedance(b: _BoundJointImpedance, fr: _Frames) -> Tick:
    f0, K, B, q, dq = b.f0, b.K, b.B, fr.d.qpos, fr.d.qvel
    return lambda k, t: f0[k] - K.dot(q) - B.dot(dq)


def _joint_damping(b: _BoundJointDamping, fr: _Frames) -> Tick:
    minus_B, dq = b.minus_B, fr.d.qvel
    return lambda k, t: minus_B.dot(dq)


def _gravity(b: _BoundGravity, fr: _Frames) -> Tick:
    gravity, args = fr.robot.gravity_call()
    return lambda k, t: gravity(*args)


def _torque(b: BoundAction, fr: _Frames) -> Tick:
    kind = type(b)
    if kind in _TORQUES:
        return _TORQUES[kind](b, fr)
    if kind in _FORCES:  # a task-space term on its own: BoundTaskAction.torque
        force = _FORCES[kind](b, fr)
        J = fr.jacobian(b.frame)  # type: ignore[attr-defined]
        return lambda k, t: J.T @ force(k, t)
    raise _Unfusable(kind.__name__)


def _limit(b: _BoundTorqueLimit, fr: _Frames) -> Tick:
    inner, lo, hi = _torque(b.inner, fr), b.lo, b.hi
    if b.inner.signals:  # the wrapped action reports signals of its own: not a fused one
        raise _Unfusable("signals")
    signals, clip = b.signals, np.clip

    def limited(k: int, t: float) -> np.ndarray:
        tau = inner(k, t)
        out = clip(tau, lo, hi)
        signals["saturated"] = bool((out != tau).any())
        return out
    return limited


def _sum(b: _BoundSum, fr: _Frames) -> Tick:
    # _BoundSum.torque, with the terms' calls bound ahead (see its comments for the arithmetic)
    if b._sources:
        raise _Unfusable("signals")
    groups: list[tuple[np.ndarray, tuple[tuple[float, Tick], ...]]] = []
    for frame, members in b.groups:
        forces = []
        for w, m in members:
            if type(m) not in _FORCES:
                raise _Unfusable(type(m).__name__)
            forces.append((w, _FORCES[type(m)](m, fr)))
        groups.append((fr.jacobian(frame), tuple(forces)))
    joint = tuple((w, _torque(bj, fr)) for w, bj in b.joint)
    n = fr.n

    def total(k: int, t: float) -> np.ndarray:
        tau = None
        for J, forces in groups:
            f = None
            for w, force in forces:
                x = force(k, t)
                if w != 1.0:
                    x = w * x
                f = x if f is None else f + x
            x = f.dot(J)  # type: ignore[union-attr]
            tau = x if tau is None else tau + x
        for w, torque in joint:
            x = torque(k, t)
            if tau is None:
                tau = w * x
            else:
                tau += x if w == 1.0 else w * x
        return np.zeros(n) if tau is None else tau
    return total


_TORQUES: dict[type, Callable[..., Tick]] = {
    _BoundJointImpedance: _joint_impedance,
    _BoundJointDamping: _joint_damping,
    _BoundGravity: _gravity,
    _BoundTorqueLimit: _limit,
    _BoundSum: _sum,
}


def fuse(bound: BoundAction, robot: SimulatedRobot, model: mujoco.MjModel,
         data: mujoco.MjData) -> Tick | None:
    """``torque(k, t)`` equal to ``bound.torque`` bit for bit, or None if it cannot be fused.

    The function reads the simulation's data after ``mj_step1`` (not the robot), and refreshes
    every Jacobian it needs once per call.
    """
    frames = _Frames(robot, model, data)
    try:
        torque = _torque(bound, frames)
    except _Unfusable:
        return None
    calls = frames.calls()
    if not calls:
        return torque
    if len(calls) == 1:  # one frame (the usual case): its MuJoCo call inline
        ((jac, (m, d, Jp, Jr, i)),) = calls

        def tick1(k: int, t: float) -> np.ndarray:
            jac(m, d, Jp, Jr, i)
            return torque(k, t)
        return tick1

    def tick(k: int, t: float) -> np.ndarray:
        for jac, args in calls:
            jac(*args)
        return torque(k, t)
    return tick
