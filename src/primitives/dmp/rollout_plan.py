"""What a batch rollout computes from its time grid alone, kept for the next rollout on it.

A learning loop rolls one DMP basis out on one grid thousands of times, each time with new
weights (and perhaps a new start or goal). :func:`rollout_dmp` then spends most of its time not
on arithmetic but on finding, again, the same integration nodes, phases, basis values, runs of
equal steps and block matrices of the recurrence. They depend on the grid, ``t0``, ``tau``,
the window, the basis, the canonical system and the gains, not on the weights, start or goal:
:func:`plan_for` computes them once (with the very functions of the rollout) and keeps them
for grids of 256 times or more (8 plans at most and ``PLAN_BYTES``, the least recently used
dropped first, under a lock: rollouts may run in several threads). :func:`run_constant` is
the rollout with a constant goal on a plan, the same arithmetic in the same order as the
general path of :func:`~primitives.dmp.rollout.rollout_dmp`, so the result is the same bit
for bit (the tests compare both on many grids).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .._cache import BoundedCache
from .._validation import readonly
from .forcing_term import Blocks
from .recurrence import HoldPlan, hold_plan, run_hold
from .transformation_system import _foh

if TYPE_CHECKING:
    from .dmp import DMP

__all__ = ["RolloutPlan", "plan_for", "run_constant", "clear_plans", "integration_nodes",
           "with_breakpoints", "basis_on", "MAX_STEP", "MAX_STEP_RHYTHMIC", "BASIS_BYTES",
           "PLAN_BYTES"]

#: Largest integration step of :meth:`DMP.rollout`: a fraction of ``tau`` (discrete: the
#: duration) or of the period ``2 pi tau`` (rhythmic). A coarser output grid, or the stretch
#: from ``t0`` to a grid that starts later, is integrated on a finer one.
MAX_STEP = 1.0 / 400.0
MAX_STEP_RHYTHMIC = 1.0 / 1000.0
#: Memory kept for the basis values of recent rollout grids (see :func:`basis_on`) [bytes].
BASIS_BYTES = 16 * 2**20
#: Memory kept for the plans of recent rollout grids [bytes].
PLAN_BYTES = 16 * 2**20
#: Output grids shorter than this are planned for each rollout, not kept.
MIN_KEPT = 256
_BASIS: BoundedCache[Blocks] = BoundedCache(8, BASIS_BYTES)
_PLANS: BoundedCache[RolloutPlan] = BoundedCache(8, PLAN_BYTES)


class Run(NamedTuple):
    """Steps ``a .. b - 1`` of the integration nodes, all of one length: their recurrence."""

    a: int
    b: int
    hold: HoldPlan


class RolloutPlan(NamedTuple):
    """The grid-only parts of a batch rollout (internal; every array read-only).

    ``k0``: output samples before ``t0``; ``phases`` at the output times; ``nodes`` the
    integration nodes from ``t0`` (None if every output time is before it) and ``out`` the
    node of each output time from ``k0`` on (None: the nodes are those times); ``active`` the
    slice of nodes where the forcing term is on (None: nowhere), ``inactive`` the nodes inside
    it where it is off (None: none), ``s`` and ``blocks`` its phases and basis values there;
    ``end`` the node at the end of the forcing window (None: no such node); ``runs`` the runs
    of equal steps, ``runs_cut`` the same split at ``end`` as well (the forcing term jumps
    there unless it is zero).
    """

    k0: int
    phases: np.ndarray
    nodes: np.ndarray | None
    out: np.ndarray | slice | None
    active: slice | None
    inactive: np.ndarray | None
    s: np.ndarray | None
    blocks: Blocks | None
    end: int | None
    runs: tuple[Run, ...]
    runs_cut: tuple[Run, ...]
    nbytes: int


def basis_on(dmp: DMP, s: np.ndarray, ta: np.ndarray, tau: float, t0: float
             ) -> Blocks:
    """The basis values of the forcing term at the times ``ta`` (phases ``s``; internal).

    They depend on the basis, the phase, ``tau``, ``t0`` and the times, not on the weights,
    start or goal, so those of grids of 256 times or more are kept for the process (8 grids
    and ``BASIS_BYTES`` at most, the least recently used dropped first): rolling out again
    on the same times (new weights in a learning loop, a new start or goal) skips the
    exponentials, with the same result bit for bit (``ForcingTerm.evaluate_fast`` does the
    same arithmetic either way).
    """
    ft, cs = dmp.forcing_term, dmp.canonical
    if ta.shape[0] < MIN_KEPT:  # a few samples (an ODE solver's calls): nothing worth keeping
        return ft.exponentials(s)
    tb = ta.tobytes()
    key = (ft.kind, ft.centers.tobytes(), ft.widths.tobytes(), cs.kind, cs.alpha_s, tau, t0, tb)
    hit = _BASIS.get(key)  # rollouts may run in several threads at once: the cache locks
    if hit is not None:
        return hit
    blocks = ft.exponentials(s)
    for _, _, e in blocks:
        e.setflags(write=False)
    _BASIS.put(key, blocks, sum(e.nbytes + i.nbytes for _, i, e in blocks) + len(tb))
    return blocks


def integration_nodes(grid: np.ndarray, t0: float, h_max: float
                      ) -> tuple[np.ndarray, np.ndarray | slice | None]:
    """Integration nodes for output times ``grid`` (all ``>= t0``) and each one's index.

    The nodes run from ``t0`` to ``grid[-1]``, hold every time of ``grid`` and are at most
    ``h_max`` apart (up to one part in 1000). A grid that is already that fine, starting at
    most ``h_max`` after ``t0``, is used as it is, ``t0`` prepended (the fast path; the
    index is None when the grid starts at ``t0``). Otherwise a uniform grid is refined
    uniformly and the stretch from ``t0`` to ``grid[0]`` filled with steps of the same size
    (the first one, from ``t0``, shorter), so the recurrence stays one filter pass; a
    non-uniform grid has each interval split into equal steps.
    """
    m = grid.shape[0]
    gap = float(grid[0]) - t0
    d = np.diff(grid)
    fine = h_max * (1.0 + 1e-3)
    if gap <= fine and (m == 1 or float(d.max()) <= fine):
        if gap > 0:
            return np.concatenate(([t0], grid)), slice(1, None)
        return grid, None
    if m == 1:
        h, uniform = h_max, True
    else:
        h = float(grid[-1] - grid[0]) / (m - 1)
        uniform = float(np.max(np.abs(d - h))) <= 1e-9 * h + 1e-13 * float(np.abs(grid).max())
    if uniform:
        r = max(math.ceil(h / h_max - 1e-3), 1)
        hs = h / r
        body = float(grid[0]) + hs * np.arange((m - 1) * r + 1)
        body[::r] = grid
        out = np.arange(0, (m - 1) * r + 1, r)
    else:
        nsub = np.maximum(np.ceil(d / h_max - 1e-3).astype(int), 1)
        ends = np.cumsum(nsub)
        steps = np.repeat(d / nsub, nsub)
        k = np.arange(ends[-1]) - np.repeat(ends - nsub, nsub)
        body = np.append(np.repeat(grid[:-1], nsub) + steps * k, grid[-1])
        body[ends] = grid[1:]
        out = np.concatenate(([0], ends))
        hs = min(h_max, float(d[0]))
    if gap <= 0:
        return body, out
    j = max(math.ceil(gap / hs - 1e-3), 1)
    pre = np.concatenate(([t0], float(grid[0]) - hs * np.arange(j - 1, 0, -1)))
    return np.concatenate((pre, body)), out + pre.shape[0]



def with_breakpoints(grid: np.ndarray, out: np.ndarray | slice | None, breaks: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray | slice | None]:
    """Integration nodes with the times ``breaks`` inside ``(grid[0], grid[-1])`` added.

    ``out`` (the node index of each output time, or None / a slice as returned by
    :func:`integration_nodes`) is remapped to the new nodes. A few breaks: no sort.
    """
    pos = np.searchsorted(grid, breaks)
    keep = (breaks > grid[0]) & (breaks < grid[-1])
    keep[keep] = grid[pos[keep]] != breaks[keep]
    if not np.any(keep):
        return grid, out
    b, at = breaks[keep], pos[keep]
    idx = np.arange(grid.shape[0]) if out is None else np.arange(grid.shape[0])[out]
    shift = np.searchsorted(at, idx, side="right")  # breaks inserted before each node
    return np.insert(grid, at, b), idx + shift


def clear_plans() -> None:
    """Forget every kept plan (for tests and memory measurements)."""
    _PLANS.clear()


def plan_for(dmp: DMP, ts: np.ndarray, tau: float, t0: float, window: bool) -> RolloutPlan:
    """The plan of a rollout of ``dmp`` on the validated times ``ts`` (kept, see module)."""
    ft, cs, tr = dmp.forcing_term, dmp.canonical, dmp.transformation
    m = ts.shape[0]
    if m < MIN_KEPT:
        return _build(dmp, ts, tau, t0, window)
    tb = ts.tobytes()
    key = (ft.kind, ft.centers.tobytes(), ft.widths.tobytes(), cs.kind, cs.alpha_s,
           tr.alpha_z, tr.beta_z, tau, t0, math.copysign(1.0, t0), bool(window), tb)
    hit = _PLANS.get(key)
    if hit is not None:
        return hit
    plan = _build(dmp, ts, tau, t0, window)
    _PLANS.put(key, plan, plan.nbytes + len(tb))
    return plan


def _build(dmp: DMP, ts: np.ndarray, tau: float, t0: float, window: bool) -> RolloutPlan:
    """The parts of :func:`~primitives.dmp.rollout.rollout_dmp` that only the grid decides."""
    k0 = int(np.searchsorted(ts, t0, side="left"))
    m = ts.shape[0]
    phases = readonly(dmp.canonical.phase(ts, tau, t0))
    nbytes = ts.nbytes + phases.nbytes
    if k0 >= m:
        return RolloutPlan(k0, phases, None, None, None, None, None, None, None, (), (), nbytes)
    h_max = MAX_STEP * tau if dmp.kind == "discrete" \
        else MAX_STEP_RHYTHMIC * 2.0 * math.pi * tau
    grid, out = integration_nodes(ts[k0:], t0, h_max)
    t_end = t0 + tau if (window and dmp.kind == "discrete") else math.inf
    if math.isfinite(t_end):
        grid, out = with_breakpoints(grid, out, np.array([t_end]))
    grid = readonly(np.array(grid))
    if isinstance(out, np.ndarray):
        out = readonly(out.copy())
    nbytes += grid.nbytes + (out.nbytes if isinstance(out, np.ndarray) else 0)
    # the forcing term's window (as forcing_on)
    active = grid >= t0
    if dmp.kind == "discrete" and window:
        active &= grid <= t0 + tau
    sl = s = blocks = inactive = None
    if np.any(active):
        i0 = int(np.argmax(active))
        i1 = grid.shape[0] - int(np.argmax(active[::-1]))
        sl = slice(i0, i1)
        s = readonly(dmp.canonical.phase(grid[sl], tau, t0))
        blocks = basis_on(dmp, s, grid[sl], tau, t0)
        for _, idx, e in blocks:
            idx.setflags(write=False)
            e.setflags(write=False)
        if not np.all(active[sl]):
            inactive = readonly(~active[sl])
        nbytes += s.nbytes + sum(e.nbytes + i.nbytes for _, i, e in blocks)
    end = None
    if math.isfinite(t_end) and np.any(grid == t_end):
        end = int(np.flatnonzero(grid == t_end)[0])
    # runs of equal steps (as TransformationSystem.propagate)
    runs: tuple[Run, ...] = ()
    runs_cut: tuple[Run, ...] = ()
    g = grid.shape[0]
    if g > 1:
        dts = np.diff(grid)
        eps = 1e-13 * max(abs(float(grid[0])), abs(float(grid[-1])))
        cut = np.abs(np.diff(dts)) > 1e-9 * dts[1:] + eps
        runs = _runs(dmp, dts, cut, tau)
        if end is not None and 1 <= end <= g - 2 and not cut[end - 1]:
            cut[end - 1] = True
            runs_cut = _runs(dmp, dts, cut, tau)
        else:
            runs_cut = runs
    return RolloutPlan(k0, phases, grid, out, sl, inactive, s, blocks, end, runs, runs_cut,
                       nbytes)


def _runs(dmp: DMP, dts: np.ndarray, cut: np.ndarray, tau: float) -> tuple[Run, ...]:
    starts = np.concatenate(([0], np.flatnonzero(cut) + 1))
    ends = np.append(starts[1:], dts.shape[0])
    tr = dmp.transformation
    out = []
    for a, b in zip(starts.tolist(), ends.tolist()):
        dt = float(dts[a]) if b - a == 1 else float(dts[a:b].mean())
        phi, b0, b1 = _foh(tr.alpha_z, tr.beta_z, tau, dt)
        out.append(Run(a, b, hold_plan(phi, b0, b1, b - a)))
    return tuple(out)


def run_constant(dmp: DMP, plan: RolloutPlan, st: np.ndarray, g: np.ndarray, tau: float,
                 v0: np.ndarray, amp: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities, accelerations, goals and forcing (m, n): a constant goal ``g``.

    The arithmetic of ``rollout_dmp``, ``forcing_on`` and ``TransformationSystem.propagate``
    for a goal that never changes (a constant goal is linear between nodes, as there).
    """
    m, n = plan.phases.shape[0], g.shape[0]
    k0 = plan.k0
    pos = np.empty((m, n))
    vel = np.zeros((m, n))
    acc = np.zeros((m, n))
    pos[:k0] = st
    frc = np.zeros((m, n))
    grid = plan.nodes
    rows = m if grid is None else max(m, grid.shape[0])
    # the goal repeated on every row (contiguous: elementwise operations with it stream)
    gr = np.empty((rows, n))  # C order, as the goals of the general path, and its own data
    gr[:] = g
    goals = gr if rows == m else gr[:m].copy()
    if grid is None:
        return pos, vel, acc, goals, frc
    gg = gr[:grid.shape[0]]
    out = plan.out
    # the nodes are the output times from k0 on (out None): compute in the outputs' rows,
    # else on the nodes and pick the outputs' rows at the end
    direct = out is None
    f = frc[k0:] if direct else np.zeros((grid.shape[0], n))  # the forcing term on the nodes
    sl = plan.active
    if sl is not None:
        assert plan.s is not None and plan.blocks is not None
        scale = dmp._scale(st, g, amp)
        wz = np.empty((dmp.n_basis, n + 1))
        wz[:, :n] = (dmp.weights * scale[:, None]).T
        wz[:, n] = 1.0
        dmp.forcing_term.evaluate_fast(plan.s, wz, plan.blocks, out=f[sl])
        if plan.inactive is not None:
            f[sl][plan.inactive] = 0.0
    # the exact recurrence (TransformationSystem.propagate, hold "linear")
    tr = dmp.transformation
    k = tr.stiffness
    end = plan.end
    runs = plan.runs
    if end is not None and any(f[end].tolist()):
        runs = plan.runs_cut  # the forcing term jumps to zero at the end of its window
    y, v = (pos[k0:], vel[k0:]) if direct else (np.empty(f.shape), np.empty(f.shape))
    y[0], v[0] = st, v0
    u = f / k
    u += gg  # gg + f / k, bit for bit
    for run in runs:
        a, b = run.a, run.b
        ur = u[a:b + 1]
        if a == end:  # the run starts from the right limit: no forcing term
            ur = ur.copy()
            ur[0] = 0.0 / k + g
        x = run_hold(run.hold, np.array([y[a], v[a]]), ur.T)
        y[a + 1:b + 1] = x[0].T
        v[a + 1:b + 1] = x[1].T
    # (k * (gg + f / k - y) - alpha_z * tau * v) / tau^2, in place and bit for bit
    a_ = acc[k0:] if direct else np.empty(f.shape)
    np.subtract(u, y, out=a_)
    a_ *= k
    a_ -= dmp.alpha_z * tau * v
    a_ /= tau * tau
    if not direct:
        pos[k0:], vel[k0:], acc[k0:], frc[k0:] = y[out], v[out], a_[out], f[out]
    return pos, vel, acc, goals, frc
