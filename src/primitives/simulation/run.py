"""The hot loop of :meth:`Simulation.run` and the record it leaves, also when it stops early."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from .._validation import readonly
from ..actions import BoundAction
from ..errors import ControllerError, PrimitivesError, SimulationDiverged
from . import checks
from .events import apply_pushes, event_flags, push_flags, push_signals
from .record import Record

if TYPE_CHECKING:  # pragma: no cover
    from .loop import Simulation

_BLOCK = 256  # joint speeds are checked on the buffer every this many steps
_F64 = np.dtype(np.float64)


class _Stop(Exception):
    """Internal: leave the loop keeping ``keep`` rows, raising ``error`` with the record."""

    def __init__(self, error: PrimitivesError, keep: int, reason: str | None = None) -> None:
        self.error, self.keep = error, keep
        self.reason = str(error) if reason is None else reason


class _Loop:
    """One run: the buffers, the views the robot reads, and the loop over the steps."""

    def __init__(self, sim: Simulation, bound: BoundAction,
                 frame_ids: list[tuple[str, tuple[str, int]]], times: np.ndarray,
                 buf: np.ndarray, tau_rows: np.ndarray, req_rows: np.ndarray | None,
                 every: int) -> None:
        self.sim, self.bound, self.times, self.every = sim, bound, times, every
        self.buf, self.tau_rows, self.req_rows = buf, tau_rows, req_rows
        self.frame_ids = frame_ids
        self.n = sim.mj_model.nv
        self.signals: dict[str, np.ndarray] = {}
        self.done = 0          # rows whose state and applied torque are both recorded
        self.checked = 0       # rows whose joint speeds have been checked
        self.ring = np.zeros((_BLOCK, self.n))  # speeds of unrecorded steps (record_every > 1)

    # --- the loop -----------------------------------------------------------------------------
    def run(self) -> Record:
        from .views import SimulatedRobot

        sim, bound, n, every = self.sim, self.bound, self.n, self.every
        m, d = sim.mj_model, sim.mj_data
        dt = float(m.opt.timestep)
        steps = len(self.times)
        buf, tau_rows, req_rows, ring = self.buf, self.tau_rows, self.req_rows, self.ring
        sources: list[np.ndarray] = [d.qpos, d.qvel]
        for _, (kind, i) in self.frame_ids:
            sources += ([d.site_xpos[i], d.site_xmat[i]] if kind == "site"
                        else [d.xpos[i], d.xmat[i]])
        srcs = tuple(sources)
        concatenate = np.concatenate
        # the robot reads the recorded row itself: read-only views that never change again
        qv, dqv = buf[:, :n].view(), buf[:, n:2 * n].view()
        qv.flags.writeable = dqv.flags.writeable = False
        robot = sim.robot
        view = robot if isinstance(robot, SimulatedRobot) else None
        if view is not None:
            rows = []
            for j, (name, _) in enumerate(self.frame_ids):
                c = 2 * n + 12 * j
                positions = buf[:, c:c + 3].view()
                positions.flags.writeable = False
                rows.append((name, positions))
            view.rows = tuple(rows) if every == 1 else ()
        state = robot._state  # type: ignore[attr-defined]
        adopt, set_copy = state.adopt, state.set_unchecked
        tick = view.tick if view is not None else None
        # a fused controller reads MuJoCo's data itself: the robot gets its state only when
        # something may read it (an event, the end of the run), from `ticked`, the last tick
        # whose state was taken (`last` holds it when the rows do not)
        fused = None
        if view is not None:
            from .fused import fuse

            fused = fuse(bound, view, m, d)
        torque = bound.torque if fused is None else fused
        last = np.empty(2 * n) if fused is not None and every != 1 else None
        ticked = -1
        events = sorted(sim._events, key=lambda e: e[0])
        eflags = event_flags(events, self.times, dt) if events else bytearray(steps)
        pushes = list(sim._pushes)
        pflags, masks = push_flags(pushes, self.times) if pushes else (bytearray(steps), [])
        xipos = d.xipos
        ctrl, qfrc, qvel, qpos = d.ctrl, d.qfrc_actuator, d.qvel, d.qpos
        index = None if sim._identity else sim._actuator_dof
        scale = sim._ctrl_scale
        direct = index is None and scale is None
        warn = d.warning.number
        clean = bytes(warn.tobytes())
        shape = (n,)
        ndarray = np.ndarray
        vmax = sim.max_velocity
        bar = sim._progress(steps)
        sig_sources: list[tuple[str, np.ndarray, tuple[int, ...]]] = []
        n_sig = -1
        tau: Any = None
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        block = _BLOCK
        block_end = _BLOCK - 1
        k = r = 0
        t = 0.0
        try:
            for k in range(steps):
                t = k * dt  # == times[k], bit for bit
                d.time = t
                if eflags[k]:
                    if fused is not None and ticked >= 0:
                        self._sync(view, ticked, qv, dqv, last)
                    self._events(events, t, dt)
                step1(m, d)
                if every == 1:
                    r = k
                    rec = True
                    concatenate(srcs, out=buf[k])
                    if fused is not None:
                        ticked = k
                    elif tick is not None:
                        tick(k, qv[k], dqv[k])
                    else:
                        adopt(qv[k], dqv[k])
                else:
                    rec = k % every == 0
                    if rec:
                        r = k // every
                        concatenate(srcs, out=buf[r])
                    if last is not None:
                        concatenate((qpos, qvel), out=last)
                        ticked = k
                    elif tick is not None:
                        q_copy, dq_copy = qpos.copy(), qvel.copy()
                        q_copy.flags.writeable = dq_copy.flags.writeable = False
                        tick(k, q_copy, dq_copy)
                    else:
                        set_copy(qpos, qvel)
                if pflags[k]:
                    apply_pushes(pushes, masks, k, d, xipos)
                try:
                    tau = torque(k, t)
                    if tau.__class__ is not ndarray or tau.dtype is not _F64 \
                            or tau.shape != shape:
                        tau = checks.coerce_torque(tau, n, t)
                except PrimitivesError as exc:
                    self._reset_in_step1(warn, clean, t, tau)
                    if isinstance(exc, ControllerError) and exc.q is None:
                        exc.q, exc.dq = np.array(qpos), np.array(qvel)
                    raise _Stop(exc, self.done,
                                f"{type(exc).__name__} at t = {t:.4f} s: {exc}") from None
                except Exception as exc:
                    self._reset_in_step1(warn, clean, t, tau)
                    err = ControllerError(f"the controller raised at t = {t:.4f} s: {exc!r}",
                                          time=t, q=qpos, dq=qvel)
                    err.__cause__ = exc
                    raise _Stop(err, self.done) from None
                if rec:
                    sig = bound.signals
                    if sig or n_sig >= 0:
                        if n_sig < 0:
                            n_sig = self._allocate_signals(sig, buf.shape[0], sig_sources)
                        self._record_signals(sig, n_sig, sig_sources, r, t)
                    if req_rows is not None:
                        req_rows[r] = tau
                if direct:
                    ctrl[:] = tau
                elif index is None:
                    ctrl[:] = tau / scale
                else:
                    ctrl[:] = tau[index] if scale is None else tau[index] / scale
                step2(m, d)
                if warn.tobytes() != clean:
                    good = buf[max(self.done - 1, 0)]  # MuJoCo may have reset the data
                    err0, _ = checks.warning_error(np.array(warn), t, tau, good[:n],
                                                   good[n:2 * n])
                    raise _Stop(err0, self.done)
                if rec:
                    tau_rows[r] = qfrc
                    self.done = r + 1
                if every != 1:
                    ring[k % _BLOCK] = qvel
                if k % block == block_end:
                    self._check_speeds(k, vmax, dt)
                    if view is not None:
                        view.forget()
                    if bar is not None:
                        bar.update(_BLOCK)
            self._check_speeds(steps - 1, vmax, dt)
            if not np.abs(qvel).max() <= vmax:  # the state after the last step
                raise _Stop(self._diverged(steps * dt, qvel, self.done), self.done)
        except _Stop as first:
            stop = first
            try:  # a speed above the limit before the stop ends the record earlier
                self._check_speeds(k, vmax, dt, up_to=stop.keep)
            except _Stop as earlier:
                stop = earlier
            error = stop.error
            error.record = self._record(stop.keep, stop.reason)  # type: ignore[attr-defined]
            raise error from error.__cause__
        finally:
            if bar is not None:
                bar.close()
            if fused is not None and ticked >= 0:
                self._sync(view, ticked, qv, dqv, last)
        return self._record(self.done, None)

    def _sync(self, view: Any, k: int, qv: np.ndarray, dqv: np.ndarray,
              last: np.ndarray | None) -> None:
        # the robot's state of tick k, as the unfused loop would have left it
        if last is None:
            view.sync(qv[k], dqv[k])
        else:
            n = self.n
            q, dq = last[:n].copy(), last[n:].copy()
            q.flags.writeable = dq.flags.writeable = False
            view.sync(q, dq)

    def _events(self, events: list[Any], t: float, dt: float) -> None:
        for t0, t1, ev in events:
            if t0 - 0.5 * dt <= t <= t1 + 0.5 * dt:
                try:
                    ev(self.sim)
                except Exception as exc:
                    err = ControllerError(f"the scripted event {ev!r} raised at t = {t:.4f} s: "
                                          f"{exc!r}", time=t, q=self.sim.mj_data.qpos,
                                          dq=self.sim.mj_data.qvel)
                    err.__cause__ = exc
                    raise _Stop(err, self.done) from None

    def _reset_in_step1(self, warn: np.ndarray, clean: bytes, t: float, tau: Any) -> None:
        # a controller that failed on a state MuJoCo had just reset: the reset is the cause
        if warn.tobytes() != clean:
            last = self.buf[max(self.done - 1, 0)]
            err, _ = checks.warning_error(np.array(warn), t, tau, last[:self.n],
                                          last[self.n:2 * self.n])
            raise _Stop(err, self.done)

    # --- signals --------------------------------------------------------------------------------
    def _allocate_signals(self, sig: dict[str, Any], rows: int,
                          out: list[tuple[str, np.ndarray, tuple[int, ...]]]) -> int:
        for key, v in sig.items():
            shape = np.shape(v)
            arr = np.full((rows, *shape), np.nan)
            self.signals[key] = arr
            out.append((key, arr, shape))
        return len(sig)

    def _record_signals(self, sig: dict[str, Any], n_sig: int,
                        sources: list[tuple[str, np.ndarray, tuple[int, ...]]], r: int,
                        t: float) -> None:
        if len(sig) != n_sig:
            raise _Stop(ControllerError(
                f"the controller's signals changed at t = {t:.4f} s: it reported "
                f"{sorted(sig)}, after {[s[0] for s in sources]}", time=t), self.done)
        try:
            for key, arr, shape in sources:
                v = sig[key]
                if shape and np.shape(v) != shape:
                    raise ValueError(f"shape {np.shape(v)}, was {shape}")
                arr[r] = v
        except (KeyError, ValueError, TypeError) as exc:
            raise _Stop(ControllerError(
                f"the controller's signal {key!r} changed at t = {t:.4f} s: {exc}",
                time=t), self.done) from None

    # --- joint speeds, checked on the record in blocks ------------------------------------------
    def _check_speeds(self, k: int, vmax: float, dt: float, up_to: int | None = None) -> None:
        if self.every != 1:
            lo = k - k % _BLOCK
            block = self.ring[: k - lo + 1]
            bad = ~(np.abs(block) <= vmax).all(axis=1)
            if bad.any():
                kb = lo + int(np.argmax(bad)) + 1  # the tick whose start state was too fast
                keep = min(self.done, (kb - 1) // self.every + 1)
                raise _Stop(self._diverged(kb * dt, block[int(np.argmax(bad))], keep), keep)
            return
        end = self.done if up_to is None else up_to
        if end <= self.checked:
            return
        n = self.n
        block = self.buf[self.checked:end, n:2 * n]
        if block.max() <= vmax and -vmax <= block.min():  # also False for a NaN
            self.checked = end
            return
        bad = ~(np.abs(block) <= vmax).all(axis=1)
        if bad.any():
            i = int(np.argmax(bad))
            j = self.checked + i
            self.checked = j
            raise _Stop(self._diverged(j * dt, block[i], j), j)
        self.checked = end

    def _diverged(self, t: float, dq: np.ndarray, keep: int) -> SimulationDiverged:
        # the last good state is the last row the record keeps (not the last row written)
        q_last = self.buf[max(keep - 1, 0), :self.n].copy()
        dq_last = self.buf[max(keep - 1, 0), self.n:2 * self.n].copy()
        return SimulationDiverged(
            f"the simulation diverged at t = {t:.4f} s (max |dq| = {np.abs(dq).max():.3g} "
            f"rad/s > max_velocity = {self.sim.max_velocity:g}); last good state "
            f"q = {q_last}, dq = {dq_last}", time=t, q=q_last, dq=dq_last)

    # --- the record -----------------------------------------------------------------------------
    def _record(self, keep: int, stopped: str | None) -> Record:
        sim, n, every = self.sim, self.n, self.every
        buf = self.buf[:keep]
        t = np.arange(0, len(self.times), every)[:keep] * float(sim.mj_model.opt.timestep)
        frames, rotations = {}, {}
        for j, (name, _) in enumerate(self.frame_ids):
            c = 2 * n + 12 * j
            frames[name] = readonly(np.ascontiguousarray(buf[:, c:c + 3]))
            rotations[name] = readonly(buf[:, c + 3:c + 12].reshape(keep, 3, 3).copy())
        tau = self.tau_rows[:keep]
        signals = {k: readonly(v[:keep].copy()) for k, v in self.signals.items()}
        if self.req_rows is not None and not np.array_equal(self.req_rows[:keep], tau):
            signals["tau_requested"] = readonly(self.req_rows[:keep].copy())
        rows = np.arange(0, len(self.times), every)[:keep]
        if sim._pushes:
            _, masks = push_flags(list(sim._pushes), self.times)
            signals.update({k: readonly(v) for k, v in
                            push_signals(list(sim._pushes), masks, rows).items()})
        meta = {"robot": sim.arm.name, "dt": float(sim.mj_model.opt.timestep),
                "control_model": sim.control_model, "record_every": every, "stopped": stopped,
                "engine": "python"}
        return Record(readonly(t), readonly(np.ascontiguousarray(buf[:, :n])),
                      readonly(np.ascontiguousarray(buf[:, n:2 * n])), readonly(tau.copy()),
                      frames, rotations, signals, meta)
