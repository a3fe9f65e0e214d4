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

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from ..actions import Action, Superposition
from ..eda import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Repeller,
    Submovement,
    TaskImpedance,
    TorqueLimit,
)
from ..eda.variable import VariableTaskImpedance
from ..errors import ShapeError
from ..trajectory import Trajectory
from . import _layout as K

SUPPORTED = (JointImpedance, TaskImpedance, JointDamping, Repeller, GravityCompensation,
             TorqueLimit, VariableTaskImpedance)
TASK_TERMS = (TaskImpedance, Repeller, VariableTaskImpedance)


class Unsupported(Exception):
    """The action (or a part of it) has no compiled form; the message says which part."""


@dataclass
class Program:
    """One episode's program (see the module docstring)."""

    ops: np.ndarray
    params: np.ndarray
    grid: np.ndarray
    saturation: bool  # the action reports the "saturated" signal
    # the signals in the Python path's order: (name, values on the tick grid), (name, (column
    # of the run's signal rows the callback writes, shape of one value)), or (name, None) for
    # the torque limit's "saturated"
    signals: list[tuple[str, np.ndarray | tuple[int, tuple[int, ...]] | None]]
    width: int  # columns of signal rows the callback writes
    noise: np.ndarray | None = None  # per tick (n_q, n_dq) added to what the controller reads
    view: bool = False  # the controller reads its own data (noise, or its own model)


def frame_id(model: mujoco.MjModel, name: str) -> tuple[int, int]:
    """``(SITE or BODY, id)`` of a frame name, sites first (as the MuJoCo backend does)."""
    from ..robots.mujoco_model import site_or_body

    kind, i = site_or_body(model, name, "frames")
    return (K.SITE if kind == "site" else K.BODY), i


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
        self.ops.append([kind, frame[0], frame[1], po, go, -1])

    def program(self, saturation: bool, signals: list[Any], width: int) -> Program:
        cat = _joined
        return Program(np.array(self.ops, dtype=np.int64).reshape(-1, K.OP_WIDTH),
                       cat(self.params), cat(self.grid), saturation, signals, width)


def _joined(parts: list[np.ndarray]) -> np.ndarray:
    """The parts one after the other: a single part this builder owns is used as it is.

    (The callback writes into a program's grid, e.g. a held inertia root: an array someone
    else holds is copied.)
    """
    if not parts:
        return np.zeros(1)
    if len(parts) == 1 and parts[0].flags.owndata and parts[0].flags.writeable:
        return parts[0]
    return np.concatenate(parts)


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


@dataclass(frozen=True)
class Push:
    """A force [N] and moment [N m] (world axes) on a frame's origin over ``[t0, t1)`` [s]."""

    frame: str
    force: np.ndarray
    t0: float
    t1: float
    torque: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))


def _pushes(b: _Builder, pushes: Sequence[Push]) -> list[Any]:
    """CLEAR and PUSH ops (as the Python loop applies pushes) and the push signals."""
    if not pushes:
        return []
    m, times = b.m, b.times
    where = []
    for p in pushes:
        fid = frame_id(m, p.frame)
        body = int(m.site_bodyid[fid[1]]) if fid[0] == K.SITE else fid[1]
        if body == 0:
            raise Unsupported(f"frame {p.frame!r} is fixed in the world: nothing to push")
        where.append((fid, body))
    for body in dict.fromkeys(body for _, body in where):
        b.op(K.CLEAR, (-1, body))
    force = np.zeros((times.shape[0], 3))
    torque = np.zeros((times.shape[0], 3))
    for p, (fid, body) in zip(pushes, where):
        on = (times >= p.t0) & (times < p.t1)
        fm = np.zeros((times.shape[0], 6))
        fm[on, :3] = p.force
        fm[on, 3:] = p.torque
        force[on] += p.force
        torque[on] += p.torque
        b.op(K.PUSH, fid, np.array([float(body)]), fm)
    out: list[Any] = [("push_force", force)]
    if any(np.any(p.torque) for p in pushes):
        out.append(("push_torque", torque))
    return out


def translate(action: Action, model: mujoco.MjModel, times: np.ndarray,
              torque_limits: np.ndarray, pushes: Sequence[Push] = (),
              noise: np.ndarray | None = None, view: bool = False) -> Program:
    """Compile-ready arrays for ``action`` on ``model`` over the tick grid ``times``.

    ``pushes`` are applied first at every tick, through ``xfrc_applied``, as the Python loop's
    :meth:`~primitives.Simulation.push` does; they add the ``"push_force"`` signal. ``noise``
    (shape (len(times), 2, n): per tick the noise on q and on dq) is added to the state the
    controller reads, in its own data (``view``: also without noise, for a controller model that
    is not the simulated one); ``model`` is the controller's model.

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
    pushed = _pushes(b, pushes)
    groups: dict[str, list[tuple[int, float, Action]]] = {}
    own: dict[int, list[Any]] = {}  # term index: its signals
    width = 0
    for i, (w, term) in enumerate(pairs):
        if isinstance(term, TASK_TERMS):
            groups.setdefault(term.frame, []).append((i, w, term))
    for frame, members in groups.items():
        fid = frame_id(model, frame)
        b.op(K.JAC, fid)
        for i, w, term in members:
            if isinstance(term, TaskImpedance):
                Kp, Bp = np.array(term.stiffness), np.array(term.damping)
                F0 = _grid_force(term.virtual, Kp, Bp, times)
                b.op(K.TASK, fid, np.concatenate([[w], Kp.ravel(), Bp.ravel()]), F0)
            elif isinstance(term, VariableTaskImpedance):
                own[i], width = _variable(b, fid, w, term, width)
            else:
                assert isinstance(term, Repeller)
                o = term.obstacle._evaluate(times, 0)
                b.op(K.REPEL, fid, np.array([w, term.k, 0.5 * term.n, term.epsilon**2]), o)
        b.op(K.APPLY, fid)
    # the signals as the Python path's sum names them (a repeated name gets the term's index)
    signals: list[Any] = []
    seen: set[str] = set()
    for i in sorted(own):
        for name, value in own[i]:
            key = name if name not in seen else f"{name}_{i}"
            seen.add(key)
            signals.append((key, value))
    if lim is not None:  # the Python path's order: the action's, saturated, the pushes'
        signals.append(("saturated", None))
    signals += pushed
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
    prog = b.program(lim is not None, signals, width)
    if noise is not None:
        nz = np.ascontiguousarray(noise, dtype=float)
        if nz.shape != (times.shape[0], 2, n):
            raise ShapeError(f"noise has shape {nz.shape}; expected {(times.shape[0], 2, n)}")
        prog.noise = nz.reshape(-1)
    prog.view = view or noise is not None
    return prog


def _variable(b: _Builder, fid: tuple[int, int], w: float, term: VariableTaskImpedance,
              width: int) -> tuple[list[Any], int]:
    """A VAR op (see the kernel): the term's signals and the signal columns now in use."""
    times = b.times
    S = times.shape[0]
    s = term.virtual.sample(times)  # as the Python binding: the samples themselves if on grid
    x0, v0 = s.positions, s.velocities
    Kg, Bg = term.gains(times)  # raises as the Python path's binding does
    # the grid: K (9 S), p0 (3 S), v0 (3 S), then B (9 S), or c (S) and the held root (9)
    grid = np.empty(15 * S + (9 * S if Bg is not None else S + 9))
    _matrices_into(grid[:9 * S].reshape(S, 9), Kg)
    grid[9 * S:12 * S] = x0.reshape(-1)
    grid[12 * S:15 * S] = v0.reshape(-1)
    signals: list[Any] = [("stiffness", Kg)]
    if Bg is None:  # c(t) Lambda^(1/2), the root re-evaluated every inertia_every ticks
        mode = K.VAR_INERTIA
        grid[15 * S:16 * S] = 2.0 * term.damping_ratio * np.sqrt(Kg)
        grid[16 * S:] = 0.0
        signals.append(("damping", (width, (3, 3))))
        column = width
        width += 9
    else:
        mode = K.VAR_GRID
        _matrices_into(grid[15 * S:].reshape(S, 9), Bg)
        signals.append(("damping", Bg))
        column = -1
    b.op(K.VAR, fid, np.array([w, mode, term.inertia_every], dtype=float), grid)
    b.ops[-1][5] = column
    return signals, width


def _matrices_into(out: np.ndarray, g: np.ndarray) -> None:
    """Gains (S,), (S, 3) or (S, 3, 3) as row-major 3 x 3 matrices into ``out`` (S, 9)."""
    if g.ndim == 3:
        out[:] = g.reshape(-1, 9)
        return
    out[:] = 0.0
    for i in range(3):
        out[:, 4 * i] = g if g.ndim == 1 else g[:, i]


def _grid_force(virtual: Trajectory, K: np.ndarray, B: np.ndarray, times: np.ndarray
                ) -> np.ndarray:
    # the Python binding's K x0 + B dx0 on the grid, from the values its sample() would hold
    if type(virtual) is Submovement:  # its samples time-last: no transposing copies
        return (K @ virtual._rows(times, 0) + B @ virtual._rows(times, 1)).T
    return virtual._evaluate(times, 0) @ K.T + virtual._evaluate(times, 1) @ B.T


def _subtree_masses(model: mujoco.MjModel) -> list[float]:
    """Each body's subtree mass summed from ``body_mass`` (children come after parents)."""
    sub = model.body_mass.tolist()
    parent = model.body_parentid.tolist()
    for b in range(model.nbody - 1, 0, -1):
        sub[parent[b]] += sub[b]
    return sub


def _gravity_params(model: mujoco.MjModel, w: float) -> np.ndarray:
    # the callback reads MuJoCo's subtree masses and centres of mass, which MuJoCo derives from
    # body_mass when the model is compiled (mj_setConst): after masses were edited without it,
    # they are stale and the gravity torque wrong, so such a model runs on the Python path
    sub, stale = _subtree_masses(model), model.body_subtreemass.tolist()
    if any(abs(a - b) > 1e-9 * max(1.0, abs(a)) for a, b in zip(sub, stale)):
        raise Unsupported("the model's subtree masses are stale (body masses edited without "
                          "mujoco.mj_setConst(model, mujoco.MjData(model)))")
    # MuJoCo's own gravity torque (mj_rne, the Python path) is zero when gravity is disabled
    off = model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY
    rows = [[w, *(np.zeros(3) if off else model.opt.gravity)]]
    for i in range(model.nv):
        jnt = int(model.dof_jntid[i])
        jtype = int(model.jnt_type[jnt])
        if jtype not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
            raise Unsupported("gravity compensation needs hinge or slide joints")
        body = int(model.jnt_bodyid[jnt])
        slide = 1.0 if jtype == int(mujoco.mjtJoint.mjJNT_SLIDE) else 0.0
        rows.append([jnt, body, slide, float(model.body_subtreemass[body])])
    return np.concatenate([np.asarray(r, dtype=float) for r in rows])
