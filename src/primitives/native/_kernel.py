"""The compiled control callback: a small interpreter of impedance programs, run inside MuJoCo.

MuJoCo calls the callback from ``mj_step`` with its ``mjModel*`` and ``mjData*``; the callback
finds the data's slot in a registry (a table of ``(data address, context address)`` rows),
reads the row index that the rollout wrote into ``ctrl[0]`` just before the step, interprets the
episode's program and writes the torque into ``ctrl``. A data that is not in the registry
(another simulation stepping in the same process) is left untouched.

This module imports numba: it is imported only by a native run. The interpreter,
:func:`control`, is compiled into the C function :func:`control_entry` on first use and cached
on disk by numba (it holds no address of this process); :func:`compiled` makes, once per
process, the small C callback that carries the addresses (the registry, ``mj_jacSite``,
``mj_jacBody``, ...) and calls the cached entry through its address, so a new process compiles
a few instructions, not the interpreter. The layouts are in
:mod:`primitives.native._layout`, the pointer and C-call intrinsics in
:mod:`~primitives.native._intrinsics`, the small linear algebra in
:mod:`~primitives.native._linalg`.
"""

from __future__ import annotations

import ctypes
import functools
import importlib
import os
from typing import Any

import numpy as np

from ._intrinsics import (
    as_address,
    as_pointer,
    call_control,
    call_fullm,
    call_jacobian,
    call_stage,
    f64,
)
from ._layout import (
    APPLY,
    BAD_ACCELERATION,
    BAD_TORQUE,
    BAD_VELOCITY,
    BADQACC,
    C_BIAS,
    C_CTRL,
    C_LASTROW,
    C_PASSIVE,
    C_QPOS,
    C_QVEL,
    C_RUN,
    C_SCRATCH,
    C_SITE_XMAT,
    C_SITE_XPOS,
    C_SUBCOM,
    C_VIEW,
    C_VIEWDATA,
    C_VIEWMODEL,
    C_WARN,
    C_XANCHOR,
    C_XAXIS,
    C_XFRC,
    C_XIPOS,
    C_XMAT,
    C_XPOS,
    CLEAR,
    CTX_SIZE,
    DAMP,
    EPISODE_WIDTH,
    GRAV,
    JAC,
    JOINT,
    LIMIT,
    OK,
    OP_WIDTH,
    PUSH,
    R_CTRLIDX,
    R_DQ,
    R_EPISODES,
    R_FRAMES,
    R_NBATCH,
    R_NFRAME,
    R_NSIG,
    R_NSTEP,
    R_NU,
    R_NV,
    R_P,
    R_Q,
    R_R,
    R_SAT,
    R_SIG,
    R_STATUS,
    R_TAU,
    R_VMAX2,
    REGISTRY_SLOTS,
    REPEL,
    RUN_SIZE,
    SITE,
    TASK,
    VAR,
    VAR_INERTIA,
)
from ._linalg import inertia_sqrt

#: The digest of the modules compiled into the cached interpreter with it (``_layout``,
#: ``_linalg``, ``_intrinsics``). numba invalidates its cache when this file changes, not when
#: they do: a test keeps this in step with them, so editing one of them edits this file too.
SOURCES_DIGEST = "935e45c4358c0e9a"

# numba's decorators confuse type checkers; everything below is typed by numba itself
numba: Any = importlib.import_module("numba")
_types: Any = numba.types
carray = numba.carray


def scratch_size(nv: int) -> int:
    """Floats of per-data scratch: J (3 nv), tau (nv), 8 slots, M (nv^2), X (3 nv), 32."""
    return 4 * nv + 8 + nv * nv + 3 * nv + 32


@numba.njit(inline="always")
def park(ctx: Any, run: Any, rows: int, first: int, nv: int, nu: int
         ) -> None:  # pragma: no cover - runs in compiled code
    """Hold a stopped episode still for the rest of its rollout.

    No torque, no velocity, the forces of this step cleared, back at its first recorded state:
    MuJoCo does not go on integrating a diverged state (and warning about it) while the other
    episodes of the batch run.
    """
    ctrl = f64(ctx[C_CTRL], nu)
    for a in range(nu):
        ctrl[a] = 0.0
    q = f64(ctx[C_QPOS], nv)
    dq = f64(ctx[C_QVEL], nv)
    bias = f64(ctx[C_BIAS], nv)
    passive = f64(ctx[C_PASSIVE], nv)
    q0 = f64(run[R_Q] + 8 * nv * first, nv)
    for i in range(nv):
        if rows > 0:
            q[i] = q0[i]
        dq[i] = 0.0
        bias[i] = 0.0
        passive[i] = 0.0


# Compiled into control_entry below (the addresses are plain int64 arguments, so the cache
# entries are the same in every process); a process that finds control_entry in numba's cache
# does not load this function's own entry.
@numba.njit(cache=True, error_model="numpy")
def control(m: Any, d: Any, reg_address: int, jac_site: int, jac_body: int, full_m: int,
            fwd_position: int) -> None:  # pragma: no cover - runs in compiled code
    """One control tick for the data ``d``, if it is registered (see the module docstring)."""
    reg = carray(as_pointer(reg_address), (REGISTRY_SLOTS, 2), dtype=np.int64)
    me = as_address(d)
    ca = 0
    # row 0 holds the number of rows in use (a bound), the slots follow
    for slot in range(1, min(reg[0, 0], REGISTRY_SLOTS)):
        if reg[slot, 0] == me:
            ca = reg[slot, 1]
            break
    if ca == 0:
        return
    ctx = carray(as_pointer(ca), CTX_SIZE, dtype=np.int64)
    run = carray(as_pointer(ctx[C_RUN]), RUN_SIZE, dtype=np.int64)
    runf = f64(ctx[C_RUN], RUN_SIZE)
    nv, nstep, nbatch, nframe, nu = run[R_NV], run[R_NSTEP], run[R_NBATCH], run[R_NFRAME], \
        run[R_NU]
    ctrl = f64(ctx[C_CTRL], nu)
    status = carray(as_pointer(run[R_STATUS]), (nbatch, 2), dtype=np.int64)
    # a BADQACC warning since the last call: the step from the last row went wrong. The
    # counter is zeroed here, as MuJoCo's automatic reset would zero it before counting.
    warn = carray(as_pointer(ctx[C_WARN]), 1, dtype=np.int32)
    if warn[0] != 0:
        warn[0] = 0
        last = ctx[C_LASTROW]
        if last >= 0:
            el = last // nstep
            if status[el, 1] == OK:
                status[el, 0] = last - el * nstep  # that row's step failed: not kept
                status[el, 1] = BAD_ACCELERATION
    r = np.int64(ctrl[0])
    if not (0 <= r < nbatch * nstep):
        return
    ctx[C_LASTROW] = r
    e = r // nstep
    k = r - e * nstep
    if status[e, 1] != OK:
        park(ctx, run, status[e, 0], e * nstep, nv, nu)
        return
    q = f64(ctx[C_QPOS], nv)
    dq = f64(ctx[C_QVEL], nv)
    if k > 0:
        v2 = 0.0
        for i in range(nv):
            v2 += dq[i] * dq[i]
        if not v2 < runf[R_VMAX2]:
            status[e, 0] = k
            status[e, 1] = BAD_VELOCITY
            park(ctx, run, k, e * nstep, nv, nu)
            return
    scratch = f64(ctx[C_SCRATCH], 4 * nv + 8 + nv * nv + 3 * nv + 32)
    jac = scratch[: 3 * nv]
    tau = scratch[3 * nv: 4 * nv]
    fp = scratch[4 * nv: 4 * nv + 8]  # force (3), position (3), saturated flag
    nsig = run[R_NSIG]
    sig = f64(run[R_SIG] + 8 * nsig * r, nsig)
    for i in range(nv):
        tau[i] = 0.0
    vx = 0.0
    vy = 0.0
    vz = 0.0
    ep = carray(as_pointer(run[R_EPISODES]), (nbatch, EPISODE_WIDTH), dtype=np.int64)
    # what the controller reads: the simulated data, or its own view (noisy state, own model)
    kx = ctx
    km = m
    kd = d
    qc = q
    dqc = dq
    if ep[e, 5] != 0 and ctx[C_VIEW] != 0:
        kx = carray(as_pointer(ctx[C_VIEW]), CTX_SIZE, dtype=np.int64)
        km = as_pointer(ctx[C_VIEWMODEL])
        kd = as_pointer(ctx[C_VIEWDATA])
        qc = f64(kx[C_QPOS], nv)
        dqc = f64(kx[C_QVEL], nv)
        if ep[e, 4] != 0:  # q + n_q, dq + n_dq, as the Python path's arithmetic
            nz = f64(ep[e, 4] + 16 * nv * k, 2 * nv)
            for i in range(nv):
                qc[i] = q[i] + nz[i]
                dqc[i] = dq[i] + nz[nv + i]
        else:
            for i in range(nv):
                qc[i] = q[i]
                dqc[i] = dq[i]
        call_stage(fwd_position, km, kd)
    nops = ep[e, 1]
    ops = carray(as_pointer(ep[e, 0]), (nops, OP_WIDTH), dtype=np.int64)
    par = ep[e, 2]
    grid = ep[e, 3]
    fp[6] = 0.0
    for o in range(nops):
        kind = ops[o, 0]
        po = ops[o, 3]
        go = ops[o, 4]
        if kind == JAC:
            fid = ops[o, 2]
            if ops[o, 1] == SITE:
                pos = f64(kx[C_SITE_XPOS] + 24 * fid, 3)
                call_jacobian(jac_site, km, kd, as_pointer(ctx[C_SCRATCH]), fid)
            else:
                pos = f64(kx[C_XPOS] + 24 * fid, 3)
                call_jacobian(jac_body, km, kd, as_pointer(ctx[C_SCRATCH]), fid)
            fp[3], fp[4], fp[5] = pos[0], pos[1], pos[2]
            vx = 0.0
            vy = 0.0
            vz = 0.0
            for j in range(nv):
                vx += jac[j] * dqc[j]
                vy += jac[nv + j] * dqc[j]
                vz += jac[2 * nv + j] * dqc[j]
            fp[0], fp[1], fp[2] = 0.0, 0.0, 0.0
        elif kind == TASK:
            p = f64(par + 8 * po, 19)  # weight, K (3x3), B (3x3)
            F0 = f64(grid + 8 * (go + 3 * k), 3)
            w = p[0]
            for i in range(3):
                s = (p[1 + 3 * i] * fp[3] + p[2 + 3 * i] * fp[4] + p[3 + 3 * i] * fp[5]
                     + p[10 + 3 * i] * vx + p[11 + 3 * i] * vy + p[12 + 3 * i] * vz)
                fp[i] += w * (F0[i] - s)
        elif kind == REPEL:
            p = f64(par + 8 * po, 4)  # weight, k, n/2, epsilon^2
            ob = f64(grid + 8 * (go + 3 * k), 3)
            dx = fp[3] - ob[0]
            dy = fp[4] - ob[1]
            dz = fp[5] - ob[2]
            r2 = dx * dx + dy * dy + dz * dz + p[3]
            s = p[1] * r2 ** -p[2] if r2 > 0.0 else 0.0
            fp[0] += p[0] * (s * dx)
            fp[1] += p[0] * (s * dy)
            fp[2] += p[0] * (s * dz)
        elif kind == CLEAR:  # a pushed body's applied force and moment, before the pushes
            xf = f64(ctx[C_XFRC] + 48 * ops[o, 2], 6)
            for i in range(6):
                xf[i] = 0.0
        elif kind == PUSH:  # force f, moment m + (p - c) x f about the body's centre c
            fid = ops[o, 2]
            body = np.int64(f64(par + 8 * po, 1)[0])
            if ops[o, 1] == SITE:
                pt = f64(ctx[C_SITE_XPOS] + 24 * fid, 3)
            else:
                pt = f64(ctx[C_XPOS] + 24 * fid, 3)
            c = f64(ctx[C_XIPOS] + 24 * body, 3)
            fm = f64(grid + 8 * (go + 6 * k), 6)
            xf = f64(ctx[C_XFRC] + 48 * body, 6)
            rx = pt[0] - c[0]
            ry = pt[1] - c[1]
            rz = pt[2] - c[2]
            xf[0] += fm[0]
            xf[1] += fm[1]
            xf[2] += fm[2]
            xf[3] += fm[3] + (ry * fm[2] - rz * fm[1])
            xf[4] += fm[4] + (rz * fm[0] - rx * fm[2])
            xf[5] += fm[5] + (rx * fm[1] - ry * fm[0])
        elif kind == VAR:
            # weight, damping mode, inertia_every; grid: K (9 S), p0 (3 S), v0 (3 S), then
            # B (9 S) or c (S) and the held Lambda^(1/2) (9)
            p = f64(par + 8 * po, 3)
            w = p[0]
            Kk = f64(grid + 8 * (go + 9 * k), 9)
            x0 = f64(grid + 8 * (go + 9 * nstep + 3 * k), 3)
            v0 = f64(grid + 8 * (go + 12 * nstep + 3 * k), 3)
            Bk = fp  # placeholder, replaced below
            if np.int64(p[1]) == VAR_INERTIA:
                held = f64(grid + 8 * (go + 16 * nstep), 9)
                if k % np.int64(p[2]) == 0:
                    base = 4 * nv + 8
                    call_fullm(full_m, km, kd, as_pointer(ctx[C_SCRATCH] + 8 * base))
                    inertia_sqrt(jac, scratch[base: base + nv * nv],
                                 scratch[base + nv * nv: base + nv * nv + 3 * nv],
                                 scratch[base + nv * nv + 3 * nv:], nv, held)
                ck = f64(grid + 8 * (go + 15 * nstep + k), 1)[0]
                Bk = sig[ops[o, 5]: ops[o, 5] + 9]
                for i in range(9):
                    Bk[i] = ck * held[i]
            else:
                Bk = f64(grid + 8 * (go + 15 * nstep + 9 * k), 9)
            dx = x0[0] - fp[3]
            dy = x0[1] - fp[4]
            dz = x0[2] - fp[5]
            ux = v0[0] - vx
            uy = v0[1] - vy
            uz = v0[2] - vz
            for i in range(3):
                F = (Kk[3 * i] * dx + Kk[3 * i + 1] * dy + Kk[3 * i + 2] * dz) \
                    + (Bk[3 * i] * ux + Bk[3 * i + 1] * uy + Bk[3 * i + 2] * uz)
                fp[i] += w * F
        elif kind == APPLY:
            for j in range(nv):
                tau[j] += fp[0] * jac[j] + fp[1] * jac[nv + j] + fp[2] * jac[2 * nv + j]
        elif kind == JOINT:
            p = f64(par + 8 * po, 1 + 2 * nv * nv)  # weight, K, B
            f0 = f64(grid + 8 * (go + nv * k), nv)
            w = p[0]
            for i in range(nv):
                s = 0.0
                for j in range(nv):
                    s += p[1 + nv * i + j] * qc[j] + p[1 + nv * nv + nv * i + j] * dqc[j]
                tau[i] += w * (f0[i] - s)
        elif kind == DAMP:
            p = f64(par + 8 * po, 1 + nv * nv)  # weight, minus B
            w = p[0]
            for i in range(nv):
                s = 0.0
                for j in range(nv):
                    s += p[1 + nv * i + j] * dqc[j]
                tau[i] += w * s
        elif kind == GRAV:
            # G_i = -m_sub g . (a_i x (c_sub - x_i)) for a hinge, -m_sub g . a_i for a slide
            p = f64(par + 8 * po, 4 + 4 * nv)  # weight, gravity, (joint, body, type, mass)
            w = p[0]
            for i in range(nv):
                jnt = np.int64(p[4 + 4 * i])
                body = np.int64(p[5 + 4 * i])
                mass = p[7 + 4 * i]
                ax = f64(kx[C_XAXIS] + 24 * jnt, 3)
                if p[6 + 4 * i] == 0.0:
                    an = f64(kx[C_XANCHOR] + 24 * jnt, 3)
                    c = f64(kx[C_SUBCOM] + 24 * body, 3)
                    rx = c[0] - an[0]
                    ry = c[1] - an[1]
                    rz = c[2] - an[2]
                    ux = ax[1] * rz - ax[2] * ry
                    uy = ax[2] * rx - ax[0] * rz
                    uz = ax[0] * ry - ax[1] * rx
                else:
                    ux, uy, uz = ax[0], ax[1], ax[2]
                tau[i] += w * (-mass * (p[1] * ux + p[2] * uy + p[3] * uz))
        elif kind == LIMIT:
            lim = f64(par + 8 * po, nv)
            for i in range(nv):
                if tau[i] > lim[i]:
                    tau[i] = lim[i]
                    fp[6] = 1.0
                elif tau[i] < -lim[i]:
                    tau[i] = -lim[i]
                    fp[6] = 1.0
    bad = False
    for i in range(nv):  # MuJoCo zeroes every control above 1e10 or not finite (BADCTRL)
        if not abs(tau[i]) <= 1e10:
            bad = True
    if bad:
        status[e, 0] = k
        status[e, 1] = BAD_TORQUE
        park(ctx, run, k, e * nstep, nv, nu)
        return
    Q = f64(run[R_Q] + 8 * nv * r, nv)
    DQ = f64(run[R_DQ] + 8 * nv * r, nv)
    TAU = f64(run[R_TAU] + 8 * nv * r, nv)
    for i in range(nv):
        Q[i] = q[i]
        DQ[i] = dq[i]
        TAU[i] = tau[i]
    if nframe > 0:
        frames = carray(as_pointer(run[R_FRAMES]), (nframe, 2), dtype=np.int64)
        P = f64(run[R_P] + 24 * nframe * r, (nframe, 3))
        R = f64(run[R_R] + 72 * nframe * r, (nframe, 9))
        for fr in range(nframe):
            fid = frames[fr, 1]
            if frames[fr, 0] == SITE:
                src_p = f64(ctx[C_SITE_XPOS] + 24 * fid, 3)
                src_r = f64(ctx[C_SITE_XMAT] + 72 * fid, 9)
            else:
                src_p = f64(ctx[C_XPOS] + 24 * fid, 3)
                src_r = f64(ctx[C_XMAT] + 72 * fid, 9)
            for i in range(3):
                P[fr, i] = src_p[i]
            for i in range(9):
                R[fr, i] = src_r[i]
    sat = f64(run[R_SAT] + 8 * r, 1)
    sat[0] = fp[6]
    idx = carray(as_pointer(run[R_CTRLIDX]), nu, dtype=np.int64)
    for a in range(nu):
        ctrl[a] = tau[idx[a]]


# The interpreter as a C function of its own, cached on disk like it: a process loads it and
# compiles only the small callback below, which calls it through its address.
@numba.cfunc(_types.void(_types.voidptr, _types.voidptr, _types.int64, _types.int64,
                         _types.int64, _types.int64, _types.int64), cache=True,
             error_model="numpy")
def control_entry(m: Any, d: Any, reg_address: int, jac_site: int, jac_body: int, full_m: int,
                  fwd_position: int) -> None:  # pragma: no cover - runs in compiled code
    control(m, d, reg_address, jac_site, jac_body, full_m, fwd_position)


def _libmujoco() -> ctypes.CDLL:
    import mujoco

    folder = os.path.dirname(mujoco.__file__)
    names = sorted(f for f in os.listdir(folder) if f.startswith("libmujoco.so")
                   or f.startswith("libmujoco") and f.endswith(".dylib")
                   or f == "mujoco.dll")
    if not names:
        raise OSError(f"no MuJoCo shared library in {folder}")
    return ctypes.CDLL(os.path.join(folder, names[0]))


@functools.cache
def no_clock() -> Any:
    """A timer callback that reads no clock.

    MuJoCo's profiling timers, which this library never reads, cost about a third of a small
    arm's step through the bindings' default timer.
    """
    @numba.cfunc(_types.float64())
    def clock() -> float:  # pragma: no cover - runs in compiled code
        return 0.0

    return clock


@functools.cache
def compiled() -> tuple[Any, np.ndarray]:
    """The C callback of this process and its registry, made on first use.

    The registry is an int64 array of shape (REGISTRY_SLOTS, 2) whose address is compiled into
    the callback: row 0 holds one past the highest row in use, rows 1 and up ``(data address,
    context address)``; the runner writes and clears them.
    """
    import mujoco

    if int(mujoco.mjtWarning.mjWARN_BADQACC) != BADQACC:  # pragma: no cover
        raise RuntimeError("this MuJoCo numbers its warnings differently")
    lib = _libmujoco()
    jac_site = int(ctypes.cast(lib.mj_jacSite, ctypes.c_void_p).value or 0)
    jac_body = int(ctypes.cast(lib.mj_jacBody, ctypes.c_void_p).value or 0)
    full_m = int(ctypes.cast(lib.mj_fullM, ctypes.c_void_p).value or 0)
    fwd_position = int(ctypes.cast(lib.mj_fwdPosition, ctypes.c_void_p).value or 0)
    registry = np.zeros((REGISTRY_SLOTS, 2), dtype=np.int64)
    reg_address = int(registry.ctypes.data)

    entry = int(control_entry.address)

    @numba.cfunc(_types.void(_types.voidptr, _types.voidptr), error_model="numpy")
    def callback(m: Any, d: Any) -> None:  # pragma: no cover - runs in compiled code
        call_control(entry, m, d, reg_address, jac_site, jac_body, full_m, fwd_position)

    return callback, registry
