"""Translate an action into a program for the compiled callback, or say why it cannot be.

A program is three arrays: ``ops`` (rows of :data:`~primitives.native._kernel.OP_WIDTH` int64:
kind, frame kind, frame id, parameter offset, grid offset), ``params`` (float64 constants:
weights, gains) and ``grid`` (float64 values on the tick grid: ``K x0(t_k) + B dx0(t_k)``, the
obstacle positions). The order of operations follows the Python path's bound sum: task-space
forces on one frame are added first and mapped by one ``J^T`` product, frame by frame, then the
joint-space torques are added, term by term; a :class:`~primitives.eda.TorqueLimit` clips the
total last.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .._validation import as_name
from ..actions import Action, Superposition
from ..eda import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Repeller,
    TaskImpedance,
    TorqueLimit,
)
from ..errors import ShapeError, UnknownNameError
from ..trajectory import Trajectory
from . import _layout as K

SUPPORTED = (JointImpedance, TaskImpedance, JointDamping, Repeller, GravityCompensation,
             TorqueLimit)


class Unsupported(Exception):
    """The action (or a part of it) has no compiled form; the message says which part."""


@dataclass
class Program:
    """One episode's program (see the module docstring)."""

    ops: np.ndarray
    params: np.ndarray
    grid: np.ndarray
    saturation: bool  # the action reports the "saturated" signal


def frame_id(model: mujoco.MjModel, name: str) -> tuple[int, int]:
    """``(SITE or BODY, id)`` of a frame name, sites first (as the MuJoCo backend does)."""
    as_name(name, "frames", "frame")  # mj_name2id crashes on None
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if sid >= 0:
        return K.SITE, sid
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid >= 0:
        return K.BODY, bid
    names = [model.site(i).name for i in range(model.nsite)]
    names += [model.body(i).name for i in range(model.nbody)]
    raise UnknownNameError("frame", name, [x for x in names if x])


def _gain(g: np.ndarray, n: int, what: str) -> np.ndarray:
    g = np.asarray(g, dtype=float)
    if g.ndim == 0:
        return float(g) * np.eye(n)
    if g.shape != (n, n):
        raise ShapeError(f"{what} has shape {g.shape}; the robot has {n} joints")
    return g


class _Builder:
    def __init__(self, model: mujoco.MjModel, times: np.ndarray) -> None:
        self.m, self.times, self.n = model, times, model.nv
        self.ops: list[list[int]] = []
        self.params: list[np.ndarray] = []
        self.grid: list[np.ndarray] = []
        self.np_ = 0
        self.ng = 0

    def op(self, kind: int, frame: tuple[int, int] = (-1, -1), params: np.ndarray | None = None,
           grid: np.ndarray | None = None) -> None:
        po, go = self.np_, self.ng
        if params is not None:
            flat = np.ascontiguousarray(params, dtype=float).ravel()
            self.params.append(flat)
            self.np_ += flat.size
        if grid is not None:
            flat = np.ascontiguousarray(grid, dtype=float).ravel()
            self.grid.append(flat)
            self.ng += flat.size
        self.ops.append([kind, frame[0], frame[1], po, go, 0])

    def program(self, saturation: bool) -> Program:
        cat = lambda parts: np.concatenate(parts) if parts else np.zeros(1)  # noqa: E731
        return Program(np.array(self.ops, dtype=np.int64).reshape(-1, K.OP_WIDTH),
                       cat(self.params), cat(self.grid), saturation)


def _terms(action: Action) -> tuple[list[tuple[float, Action]], np.ndarray | None]:
    """Flatten to weighted terms and the top-level torque limits (None for no limit)."""
    limit = None
    if type(action) is TorqueLimit:
        limit, action = action, action.action
    if type(action) is Superposition:
        pairs = list(zip(action.weights, action.terms))
    else:
        pairs = [(1.0, action)]
    for _, term in pairs:
        if type(term) not in SUPPORTED or type(term) is TorqueLimit:
            where = "inside a sum or a limit" if type(term) is TorqueLimit else ""
            raise Unsupported(f"{type(term).__name__} {where}".strip() + " has no compiled form")
    return pairs, (None if limit is None else _limits(limit))


def _limits(limit: TorqueLimit) -> np.ndarray:
    return np.array([]) if limit.limits is None else np.asarray(limit.limits, dtype=float)


def translate(action: Action, model: mujoco.MjModel, times: np.ndarray,
              torque_limits: np.ndarray) -> Program:
    """Compile-ready arrays for ``action`` on ``model`` over the tick grid ``times``.

    Raises
    ------
    Unsupported
        A part of the action has no compiled form (the caller falls back to the Python path).
    ShapeError, UnknownNameError
        As the Python path's binding would (a gain of the wrong size, an unknown frame).
    """
    pairs, lim = _terms(action)
    b = _Builder(model, times)
    n = b.n
    groups: dict[str, list[tuple[float, Action]]] = {}
    for w, term in pairs:
        if isinstance(term, (TaskImpedance, Repeller)):
            groups.setdefault(term.frame, []).append((w, term))
    for frame, members in groups.items():
        fid = frame_id(model, frame)
        b.op(K.JAC, fid)
        for w, term in members:
            if isinstance(term, TaskImpedance):
                Kp, Bp = np.array(term.stiffness), np.array(term.damping)
                F0 = _grid_force(term.virtual, Kp, Bp, times)
                b.op(K.TASK, fid, np.concatenate([[w], Kp.ravel(), Bp.ravel()]), F0)
            else:
                assert isinstance(term, Repeller)
                o = term.obstacle._evaluate(times, 0)
                b.op(K.REPEL, fid, np.array([w, term.k, 0.5 * term.n, term.epsilon**2]), o)
        b.op(K.APPLY, fid)
    for w, term in pairs:
        if isinstance(term, JointImpedance):
            if term.virtual.n_dims != n:
                raise ShapeError(f"virtual has {term.virtual.n_dims} dimensions; "
                                 f"the robot has {n} joints")
            Kq, Bq = np.array(term.stiffness), np.array(term.damping)
            f0 = _grid_force(term.virtual, Kq, Bq, times)
            b.op(K.JOINT, params=np.concatenate([[w], Kq.ravel(), Bq.ravel()]), grid=f0)
        elif isinstance(term, JointDamping):
            b.op(K.DAMP, params=np.concatenate([[w], (-_gain(term.damping, n, "damping")).ravel()]))
        elif isinstance(term, GravityCompensation):
            b.op(K.GRAV, params=_gravity_params(model, w))
    if lim is not None:
        limits = torque_limits if lim.size == 0 else (
            np.full(n, float(lim)) if lim.ndim == 0 else lim)
        if limits.shape != (n,):
            raise ShapeError(f"limits has shape {limits.shape}; the robot has {n} joints")
        b.op(K.LIMIT, params=np.asarray(limits, dtype=float))
    return b.program(lim is not None)


def _grid_force(virtual: Trajectory, K: np.ndarray, B: np.ndarray, times: np.ndarray
                ) -> np.ndarray:
    # the Python binding's K x0 + B dx0 on the grid, from the values its sample() would hold
    return virtual._evaluate(times, 0) @ K.T + virtual._evaluate(times, 1) @ B.T


def _gravity_params(model: mujoco.MjModel, w: float) -> np.ndarray:
    rows = [[w, *model.opt.gravity]]
    for i in range(model.nv):
        jnt = int(model.dof_jntid[i])
        jtype = int(model.jnt_type[jnt])
        if jtype not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
            raise Unsupported("gravity compensation needs hinge or slide joints")
        body = int(model.jnt_bodyid[jnt])
        slide = 1.0 if jtype == int(mujoco.mjtJoint.mjJNT_SLIDE) else 0.0
        rows.append([jnt, body, slide, float(model.body_subtreemass[body])])
    return np.concatenate([np.asarray(r, dtype=float) for r in rows])
