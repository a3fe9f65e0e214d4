"""Run compiled programs through ``mujoco.rollout`` and turn what the callback wrote into records.

MuJoCo's control callback is one pointer for the whole process. While at least one native run
is under way the compiled callback is installed; it acts only on the ``MjData`` objects of the
runs registered with it (looked up by address), so any other simulation of the process, on any
thread, steps as before. The first run saves the previous callback, the last run to finish
restores it, and the registry rows of a run are cleared however it ends.

While native runs are under way MuJoCo's profiling timer (``mjcb_time``) is also replaced by one
that reads no clock, unless someone installed their own: the bindings' default timer costs about
a third of a small arm's step, and only the diagnostic ``MjData.timer`` (which this library never
reads) of the simulations stepping meanwhile is left at zero.
"""

from __future__ import annotations

import ctypes
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from mujoco import rollout

from .._cache import BoundedCache
from .._validation import as_name
from ..errors import ControllerError, SimulationDiverged
from ..robots.mujoco_model import torque_motors
from . import _layout as K
from ._program import Program, frame_id

if TYPE_CHECKING:  # pragma: no cover
    from ..robots.library import RobotArm
    from ..simulation import Record

_FULL = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)
_CTRL = int(mujoco.mjtState.mjSTATE_CTRL)


class CallbackBusy(Exception):
    """Another MuJoCo control callback is installed: the native path would displace it."""


class _Installed:
    """Process-wide bookkeeping of the installed callback and the registry rows in use."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.users = 0
        self.previous: Any = None
        self.timer = False  # the no-clock timer is installed

    @contextmanager
    def slots(self, contexts: list[tuple[int, int]]) -> Iterator[None]:
        """Register ``(data address, context address)`` rows for the duration of a run."""
        from ._kernel import compiled, no_clock  # numba: imported by the first native run

        rows: list[int] = []
        with self.lock:
            cfunc, registry = compiled()  # under the lock: one callback and registry, ever
            current = mujoco.get_mjcb_control()
            if self.users == 0 and current is not None and current is not cfunc.ctypes:
                raise CallbackBusy(
                    "a MuJoCo control callback is already installed (mujoco.set_mjcb_control)")
            free = (1 + np.flatnonzero(registry[1:, 0] == 0)).tolist()
            if len(free) < len(contexts):
                raise CallbackBusy(f"more than {K.REGISTRY_SLOTS - 1} native simulations at once")
            for i, (data_address, context_address) in zip(free, contexts):
                registry[i, 1] = context_address  # the context first: the callback may look
                registry[i, 0] = data_address
                rows.append(i)
            registry[0, 0] = max(int(registry[0, 0]), max(rows, default=0) + 1)
            if self.users == 0:
                self.previous = current
                mujoco.set_mjcb_control(cfunc.ctypes)
                self.timer = mujoco.get_mjcb_time() is None
                if self.timer:
                    mujoco.set_mjcb_time(no_clock().ctypes)
            self.users += 1
        try:
            yield
        finally:
            with self.lock:
                for i in rows:
                    registry[i, 0] = 0
                    registry[i, 1] = 0
                used = np.flatnonzero(registry[1:, 0])
                registry[0, 0] = int(used[-1]) + 2 if used.size else 0
                self.users -= 1
                if self.users == 0:
                    mujoco.set_mjcb_control(self.previous)
                    self.previous = None
                    if self.timer:
                        mujoco.set_mjcb_time(None)
                        self.timer = False


INSTALLED = _Installed()


class _DataPool:
    """Reusable ``MjData`` per model (making one costs about as much as a few hundred steps)."""

    def __init__(self, models: int = 8) -> None:
        self.lock = threading.Lock()
        self.free: dict[int, tuple[mujoco.MjModel, list[mujoco.MjData]]] = {}
        self.models = models

    def take(self, model: mujoco.MjModel, count: int) -> list[mujoco.MjData]:
        with self.lock:
            _, free = self.free.get(id(model), (model, []))
            out = [free.pop() for _ in range(min(count, len(free)))]
        return out + [mujoco.MjData(model) for _ in range(count - len(out))]

    def give(self, model: mujoco.MjModel, datas: list[mujoco.MjData]) -> None:
        with self.lock:
            if id(model) not in self.free and len(self.free) >= self.models:
                self.free.pop(next(iter(self.free)))
            entry = self.free.setdefault(id(model), (model, []))  # keeps the model alive
            entry[1].extend(datas)


DATA = _DataPool()


_RUN_SIZES = [K.R_NV, K.R_NSTEP, K.R_NBATCH, K.R_NFRAME, K.R_NU, K.R_NSIG]
_RUN_ARRAYS = [K.R_Q, K.R_DQ, K.R_TAU, K.R_P, K.R_R, K.R_SAT, K.R_SIG, K.R_STATUS, K.R_FRAMES,
               K.R_EPISODES, K.R_CTRLIDX]
_LAYOUTS: BoundedCache[tuple[mujoco.MjModel, np.ndarray, np.ndarray, int]] = \
    BoundedCache(16, 2**20)
_CONTROLS: BoundedCache[np.ndarray] = BoundedCache(4, 16 * 2**20)  # arrays of 8 MB at most


def _model_layout(m: mujoco.MjModel, frames: tuple[str, ...]
                  ) -> tuple[np.ndarray, np.ndarray, int]:
    """The actuated dofs, the frames' ids and the state size of ``m`` (kept for a few models).

    The model object is held with them, so its id is not reused while it is kept; they are
    read from its structure (actuators, names, sizes), which a compiled model does not change
    unless its arrays are edited in place (then load the model again).
    """
    for f in frames:
        as_name(f, "frames", "frame")  # before the key is hashed: a list is refused by name
    key = (id(m), frames)
    hit = _LAYOUTS.get(key)
    if hit is not None and hit[0] is m:
        return hit[1], hit[2], hit[3]
    ctrl = torque_motors(m)[0]
    ids = np.array([frame_id(m, f) for f in frames], dtype=np.int64).reshape(-1, 2)
    nstate = int(mujoco.mj_stateSize(m, _FULL))
    for a in (ctrl, ids):
        a.setflags(write=False)
    _LAYOUTS.put(key, (m, ctrl, ids, nstate), ctrl.nbytes + ids.nbytes)
    return ctrl, ids, nstate


def _row_controls(nb: int, steps: int, nu: int) -> np.ndarray:
    """The controls MuJoCo writes into ``ctrl`` before each step: the row's index in column 0.

    The callback reads which row of the run it computes from there (and overwrites ``ctrl``);
    MuJoCo only reads the array, so batches of one shape share it (read-only; those of the
    last few shapes, up to 8 MB each, are kept).
    """
    key = (nb, steps, nu)
    hit = _CONTROLS.get(key)
    if hit is not None:
        return hit
    control = np.zeros((nb, steps, nu))
    control[:, :, 0] = np.arange(nb * steps, dtype=float).reshape(nb, steps)
    control.setflags(write=False)
    _CONTROLS.put(key, control, control.nbytes)
    return control


_BASES: dict[int, tuple[mujoco.MjData, np.ndarray]] = {}  # data address: (data, addresses)
_BASES_LOCK = threading.Lock()


def _context(d: mujoco.MjData, run: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """The callback's context of ``d`` for one run (the data's own addresses made once)."""
    key = d._address
    with _BASES_LOCK:
        entry = _BASES.get(key)
        if entry is None or entry[0] is not d:
            if len(_BASES) >= 64:  # datas come from the pool: a few per model
                _BASES.clear()
            entry = _BASES[key] = (d, _addresses(d))
    ctx = entry[1].copy()
    ctx[K.C_SCRATCH], ctx[K.C_RUN] = scratch.ctypes.data, run.ctypes.data
    ctx[K.C_LASTROW] = -1
    ctypes.c_int.from_address(int(ctx[K.C_WARN])).value = 0  # the callback counts from zero
    return ctx


def _addresses(d: mujoco.MjData) -> np.ndarray:
    ctx = np.zeros(K.CTX_SIZE, dtype=np.int64)
    ctx[K.C_QPOS], ctx[K.C_QVEL], ctx[K.C_CTRL] = (d.qpos.ctypes.data, d.qvel.ctypes.data,
                                                   d.ctrl.ctypes.data)
    ctx[K.C_SITE_XPOS], ctx[K.C_SITE_XMAT] = d.site_xpos.ctypes.data, d.site_xmat.ctypes.data
    ctx[K.C_XPOS], ctx[K.C_XMAT] = d.xpos.ctypes.data, d.xmat.ctypes.data
    ctx[K.C_SUBCOM], ctx[K.C_XANCHOR] = d.subtree_com.ctypes.data, d.xanchor.ctypes.data
    ctx[K.C_XAXIS] = d.xaxis.ctypes.data
    ctx[K.C_BIAS], ctx[K.C_PASSIVE] = d.qfrc_bias.ctypes.data, d.qfrc_passive.ctypes.data
    ctx[K.C_XFRC], ctx[K.C_XIPOS] = d.xfrc_applied.ctypes.data, d.xipos.ctypes.data
    number = d.warning.number  # a strided view of the live warning table
    ctx[K.C_WARN] = number.ctypes.data + K.BADQACC * number.strides[0]
    assert number.dtype == np.int32
    return ctx


def execute(arm: RobotArm, programs: Sequence[Program], steps: int, q0: np.ndarray,
            dq0: np.ndarray, frames: Sequence[str], threads: int, max_velocity: float,
            final: list[np.ndarray] | None = None,
            view_model: mujoco.MjModel | None = None) -> list[Record]:
    """Run one episode per program (initial states ``q0[e], dq0[e]``); records in order.

    ``final``, if given, receives every episode's end state (MuJoCo's full physics state).
    ``view_model`` is the model of the controller's own data (for programs with ``view``; the
    simulated model by default).

    Raises the first episode's :class:`SimulationDiverged` or :class:`ControllerError` (with
    ``.record``, and ``.records`` for all episodes as far as they went).
    """
    m = arm.mj_model
    n, nu, nb = m.nv, m.nu, len(programs)
    ctrl_index, frame_ids, nstate = _model_layout(m, tuple(frames))
    nf = len(frames)
    Q, DQ, TAU = (np.empty((nb * steps, n)) for _ in range(3))
    P, R = np.empty((nb * steps, nf, 3)), np.empty((nb * steps, nf, 9))
    SAT = np.zeros(nb * steps)
    nsig = max([1] + [p.width for p in programs])
    SIG = np.zeros((nb * steps, nsig))
    status = np.zeros((nb, 2), dtype=np.int64)
    episodes = np.array([[p.ops.ctypes.data, p.ops.shape[0], p.params.ctypes.data,
                          p.grid.ctypes.data, 0 if p.noise is None else p.noise.ctypes.data,
                          int(p.view)] for p in programs], dtype=np.int64)
    run = np.zeros(K.RUN_SIZE, dtype=np.int64)
    run[_RUN_SIZES] = n, steps, nb, nf, nu, nsig
    run[_RUN_ARRAYS] = [a.ctypes.data for a in (Q, DQ, TAU, P, R, SAT, SIG, status, frame_ids,
                                               episodes, ctrl_index)]
    run.view(np.float64)[K.R_VMAX2] = min(max_velocity, 1e150) ** 2

    # initial states as Simulation.run makes them: reset, set q and dq, forward
    threads = max(1, min(int(threads), nb))
    datas = DATA.take(m, threads)
    d0 = datas[0]
    init = np.empty((nb, nstate))
    made: dict[bytes, int] = {}  # episodes that start alike share the computation
    for e in range(nb):
        key = q0[e].tobytes() + dq0[e].tobytes()
        if key in made:
            init[e] = init[made[key]]
            continue
        made[key] = e
        mujoco.mj_resetData(m, d0)
        d0.qpos[:], d0.qvel[:] = q0[e], dq0[e]
        mujoco.mj_forward(m, d0)
        mujoco.mj_getState(m, d0, init[e], _FULL)
    for d in datas:
        mujoco.mj_resetData(m, d)
    control = _row_controls(nb, steps, nu)
    from ._kernel import scratch_size  # numba: imported here, once an action has compiled

    scratch = [np.zeros(scratch_size(n)) for _ in datas]
    ctxs = [_context(d, run, s) for d, s in zip(datas, scratch)]
    vm = m if view_model is None else view_model
    views = DATA.take(vm, len(datas)) if any(p.view for p in programs) else []
    vctxs = []
    for c, s, v in zip(ctxs, scratch, views):
        mujoco.mj_resetData(vm, v)
        vc = _context(v, run, s)
        vctxs.append(vc)
        c[K.C_VIEW], c[K.C_VIEWDATA], c[K.C_VIEWMODEL] = vc.ctypes.data, v._address, vm._address
    keep = (programs, vctxs, Q, DQ, TAU, P, R, SAT, SIG, status, episodes, run, scratch, ctxs,
            frame_ids)
    state = np.empty((nb, steps, init.shape[1]))
    sensors = np.empty((nb, steps, m.nsensordata))
    try:
        with INSTALLED.slots([(d._address, c.ctypes.data) for d, c in zip(datas, ctxs)]):
            with rollout.Rollout(nthread=threads if threads > 1 else 0) as pool:
                # every array made here to the wrapper's specification: its checks skipped
                pool.rollout([m] * nb, datas, init, control, control_spec=_CTRL, nstep=steps,
                             skip_checks=True, state=state, sensordata=sensors,
                             chunk_size=max(1, nb // (10 * threads)))
    finally:
        del keep
        DATA.give(m, datas)
        if views:
            DATA.give(vm, views)
    # what the callback could not see: a warning in, or a bad velocity after, the last step
    for d, c in zip(datas, ctxs):
        if int(d.warning.number[K.BADQACC]) != 0 and c[K.C_LASTROW] >= 0:
            e, k = divmod(int(c[K.C_LASTROW]), steps)
            if status[e, 1] == K.OK:
                status[e] = k, K.BAD_ACCELERATION
    v = state[:, -1, 1 + m.nq: 1 + m.nq + n]
    for e in range(nb):
        if status[e, 1] == K.OK and not float(v[e] @ v[e]) < min(max_velocity, 1e150) ** 2:
            status[e] = steps, K.BAD_VELOCITY
    if final is not None:
        final.extend(state[:, -1].copy())
    applied = _applied(m, ctrl_index, TAU)
    return _records(arm, steps, frames, Q, DQ, TAU, applied, P, R, SAT, SIG, status, programs)


def _signals(program: Program, SIG: np.ndarray, SAT: np.ndarray, sl: slice, keep: int
             ) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name, source in program.signals:
        if source is None:  # the torque limit's flag
            out[name] = _ro(SAT[sl].reshape(-1))
        elif isinstance(source, np.ndarray):
            out[name] = _ro(source[:keep])
        else:
            column, shape = source
            size = int(np.prod(shape))
            out[name] = _ro(SIG[sl, column: column + size].reshape(-1, *shape))
    return out


def _applied(m: mujoco.MjModel, dofs: np.ndarray, tau: np.ndarray) -> np.ndarray | None:
    """The joint torques MuJoCo applies for the requested rows ``tau`` (rows, nv).

    None when no range can change them. The motors are plain, of unit gear and gain (the
    native path's models), actuator ``a`` on dof ``dofs[a]``: MuJoCo clamps the control to its
    range (unless the model disables that), the force to its range, then the joint's actuator
    force to the joint's range. As on the Python path, which reads ``qfrc_actuator``, a record
    holds these.
    """
    nv = m.nv
    stages = []
    clamp = not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL
    for limited, ranges, on in ((m.actuator_ctrllimited, m.actuator_ctrlrange, clamp),
                                (m.actuator_forcelimited, m.actuator_forcerange, True)):
        sel = np.asarray(limited, dtype=bool)
        if on and sel.any():
            lo, hi = np.full(nv, -np.inf), np.full(nv, np.inf)
            lo[dofs[sel]], hi[dofs[sel]] = ranges[sel, 0], ranges[sel, 1]
            stages.append((lo, hi))
    joints = np.flatnonzero(m.jnt_actfrclimited)
    if joints.size:
        lo, hi = np.full(nv, -np.inf), np.full(nv, np.inf)
        at = m.jnt_dofadr[joints]
        lo[at], hi[at] = m.jnt_actfrcrange[joints, 0], m.jnt_actfrcrange[joints, 1]
        stages.append((lo, hi))
    if not stages:
        return None
    out = tau.copy()
    for lo, hi in stages:
        np.clip(out, lo, hi, out=out)
    return out


def _records(arm: RobotArm, steps: int, frames: Sequence[str], Q: np.ndarray, DQ: np.ndarray,
             TAU: np.ndarray, applied: np.ndarray | None, P: np.ndarray, R: np.ndarray,
             SAT: np.ndarray, SIG: np.ndarray, status: np.ndarray, programs: Sequence[Program]
             ) -> list[Record]:
    """The episodes' records, with the torques MuJoCo applied.

    ``TAU`` holds the torques asked for, ``applied`` (None: the same) those MuJoCo applied,
    which the records hold, with the signal ``tau_requested`` where the two differ.
    """
    from ..simulation.record import Record

    dt = float(arm.mj_model.opt.timestep)
    times = np.arange(steps) * dt
    out: list[Record] = []
    first_error: Exception | None = None
    for e, program in enumerate(programs):
        rows, code = int(status[e, 0]), int(status[e, 1])
        keep = steps if code == K.OK else rows
        sl = slice(e * steps, e * steps + keep)
        error = None if code == K.OK else _error(code, keep, dt, Q[sl], DQ[sl])
        meta = {"robot": arm.name, "dt": dt, "control_model": "mujoco",
                "record_every": 1, "stopped": None if error is None else str(error),
                "engine": "native"}
        signals = _signals(program, SIG, SAT, sl, keep)
        tau = TAU[sl]
        if applied is not None and not np.array_equal(applied[sl], tau):
            signals["tau_requested"] = _ro(tau)
            tau = applied[sl]
        rec = Record(_ro(times[:keep]), _ro(Q[sl]), _ro(DQ[sl]), _ro(tau),
                     {f: _ro(P[sl, i]) for i, f in enumerate(frames)},
                     {f: _ro(R[sl, i].reshape(-1, 3, 3)) for i, f in enumerate(frames)},
                     signals, meta)
        out.append(rec)
        if error is not None:
            error.record = rec  # type: ignore[attr-defined]
            first_error = first_error or error
    if first_error is not None:
        first_error.records = out  # type: ignore[attr-defined]
        raise first_error
    return out


def _ro(a: np.ndarray) -> np.ndarray:
    a = a.view()  # a read-only view of the run's buffers, which nobody else holds
    a.setflags(write=False)
    return a


def _error(code: int, rows: int, dt: float, Q: np.ndarray, DQ: np.ndarray) -> Exception:
    # as the Python loop: the time of the step that went wrong (row ``rows``), the record and
    # the state up to the last good row before it
    t = rows * dt
    q, dq = (Q[-1], DQ[-1]) if rows else (None, None)
    if code == K.BAD_TORQUE:
        return ControllerError(
            f"the controller returned a torque not finite or above 1e+10 N m at t = {t:.4f} s, "
            f"which MuJoCo refuses (and would replace by zero)", time=t, q=q, dq=dq)
    why = ("MuJoCo warnings: ['mjWARN_BADQACC']" if code == K.BAD_ACCELERATION
           else "joint speed above max_velocity or not finite")
    return SimulationDiverged(
        f"the simulation diverged at t = {t:.4f} s ({why}); last good state q = {q}, dq = {dq}",
        time=t, q=q, dq=dq)
