"""Rolling a DMP out on a time grid: exact discretisation between integration nodes.

Given the forcing term the transformation system is linear, so :func:`rollout_dmp`
integrates it exactly (:meth:`TransformationSystem.propagate`) on nodes that hold the output
times and are fine enough for the forcing term (:func:`integration_nodes`); with a constant
goal it runs on the plan of what the grid alone decides (:mod:`~primitives.dmp.rollout_plan`),
kept for the next rollout on the same grid. With a coupling term the system depends on its
own state: :func:`rollout_online` steps a :class:`~primitives.dmp.DMPRunner` instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, readonly
from ..errors import InvalidParameterError, ShapeError
from ..trajectory import SampledTrajectory, Trajectory
from ._base import Coupling, GoalFilter
from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .goal import FilteredGoal, FirstOrderGoal, GoalSchedule, SecondOrderGoal, as_schedule
from .rollout_plan import (
    MAX_STEP,
    MAX_STEP_RHYTHMIC,
    basis_on,
    integration_nodes,
    plan_for,
    run_constant,
    with_breakpoints,
)
from .transformation_system import TransformationSystem

if TYPE_CHECKING:
    from .dmp import DMP

__all__ = ["DMPRollout", "rollout_dmp", "rollout_online", "integration_nodes", "forcing_on",
           "goal_trajectory", "MAX_STEP", "MAX_STEP_RHYTHMIC"]


@dataclass(frozen=True, eq=False, init=False)
class DMPRollout(SampledTrajectory):
    """A DMP rollout: a sampled trajectory, plus the phase, goal and forcing term on its grid.

    It is a :class:`~primitives.trajectory.SampledTrajectory`, so it can be tracked by a
    controller or used as the virtual trajectory of an impedance.

    Parameters
    ----------
    times, positions, velocities, accelerations
        As for :class:`~primitives.trajectory.SampledTrajectory`, shapes (m,) and (m, n).
    phases : ndarray, shape (m,)
        Canonical-system phase ``s`` at ``times``.
    goals : ndarray, shape (m, n)
        Goal ``g(t)`` that the transformation system was attracted to.
    forcing : ndarray, shape (m, n)
        Forcing term ``f`` (plus coupling term) at ``times``.
    """

    phases: np.ndarray | None = None
    goals: np.ndarray | None = None
    forcing: np.ndarray | None = None

    def __init__(self, times: npt.ArrayLike, positions: npt.ArrayLike,
                 velocities: npt.ArrayLike | None = None,
                 accelerations: npt.ArrayLike | None = None, phases: npt.ArrayLike | None = None,
                 goals: npt.ArrayLike | None = None, forcing: npt.ArrayLike | None = None) -> None:
        super().__init__(times, positions, velocities, accelerations)
        for name, a in (("phases", phases), ("goals", goals), ("forcing", forcing)):
            object.__setattr__(self, name,
                               None if a is None else readonly(np.array(a, dtype=float)))

    @classmethod
    def _own(cls, times: np.ndarray, positions: np.ndarray, velocities: np.ndarray,
             accelerations: np.ndarray, phases: np.ndarray, goals: np.ndarray,
             forcing: np.ndarray) -> DMPRollout:
        """Wrap arrays this module just computed (no re-validation; a view is copied)."""
        obj = object.__new__(cls)
        arrays = (times, positions, velocities, accelerations, phases, goals, forcing)
        kept = [np.array(a) if a.base is not None or not a.flags.owndata else a for a in arrays]
        for a in kept:
            a.setflags(write=False)
        obj.__dict__.update(zip(_ARRAYS, kept))
        return obj

    def __repr__(self) -> str:
        return (f"DMPRollout({self.times.shape[0]} samples, {self.n_dims} dims, "
                f"t in [{self.times[0]:g}, {self.times[-1]:g}] s)")


#: The arrays of a rollout, in the order of :meth:`DMPRollout._own`.
_ARRAYS = ("times", "positions", "velocities", "accelerations", "phases", "goals", "forcing")


def rollout_dmp(dmp: DMP, ts: np.ndarray, st: np.ndarray, gl: Any, tau_: float, t0: float,
                v0: np.ndarray, goal_filter: GoalFilter | None, amp: np.ndarray,
                forcing_window: bool) -> DMPRollout:
    """The batch rollout of :meth:`DMP.rollout` (no coupling), arguments validated."""
    n = dmp.n_dims
    g = _constant_goal(dmp, gl, goal_filter)
    if g is not None and _plain(dmp):  # the parts the grid decides are planned (and kept)
        plan = plan_for(dmp, ts, tau_, t0, forcing_window)
        pos, vel, acc, goals, frc = run_constant(dmp, plan, st, g, tau_, v0, amp)
        if not all(map(math.isfinite, pos[-1].tolist())):
            raise InvalidParameterError("the rollout diverged; check the gains and tau")
        return DMPRollout._own(ts.copy(), pos, vel, acc, plan.phases.copy(), goals, frc)
    goal_traj = goal_trajectory(n, gl, goal_filter, tau_)
    # validated times: the trajectory's own evaluation (position() would check them again)
    g_ref = goal_traj._evaluate(np.array([t0]), 0)[0]
    k0 = int(np.searchsorted(ts, t0, side="left"))
    m = ts.shape[0]
    pos = np.empty((m, n))
    vel = np.zeros((m, n))
    acc = np.zeros((m, n))
    pos[:k0] = st
    goals = goal_traj._evaluate(ts, 0)
    frc = np.zeros((m, n))
    phases = dmp.canonical.phase(ts, tau_, t0)
    if k0 < m:
        # the output grid from t0 on, refined where needed; out[i] is the node of ts[k0 + i]
        h_max = MAX_STEP * tau_ if dmp.kind == "discrete" \
            else MAX_STEP_RHYTHMIC * 2.0 * math.pi * tau_
        grid, out = integration_nodes(ts[k0:], t0, h_max)
        hold, schedule = "linear", None
        if isinstance(goal_traj, GoalSchedule) and goal_traj.times.shape[0]:
            hold, schedule = "step", goal_traj  # (a constant goal is linear too: no jumps)
        elif isinstance(goal_traj, FilteredGoal) and goal_traj.tau == tau_:
            # exact: the filter's own states enter the step (a filter built for another tau
            # is an ordinary goal trajectory, below)
            hold, schedule = "step", goal_traj.schedule
        if schedule is not None:  # goal jumps are nodes: the held goal is then exact
            grid, out = with_breakpoints(grid, out, schedule.times)
        t_end = t0 + tau_ if (forcing_window and dmp.kind == "discrete") else math.inf
        if math.isfinite(t_end):  # so is the end of the forcing window
            grid, out = with_breakpoints(grid, out, np.array([t_end]))
        f = forcing_on(dmp, grid, st, g_ref, tau_, t0, amp, forcing_window)
        f_start = f
        if math.isfinite(t_end) and np.any(grid == t_end):
            f_start = f.copy()  # the forcing term at t_end: its left limit ends a step,
            f_start[grid == t_end] = 0.0  # the step from t_end starts from zero
        # the filter of the goal itself, whether the caller passed goal_filter= or a
        # FilteredGoal as the goal
        filt = goal_traj.filter if schedule is not None and isinstance(goal_traj, FilteredGoal) \
            else None
        if schedule is None:
            gg = goals[k0:] if out is None else goal_traj._evaluate(grid, 0)
            gin = gg
        else:
            gin = schedule.value(grid)  # right-continuous: the goal held over each step
            gg = gin if filt is None else goal_traj._evaluate(grid, 0)
        states = None
        if filt is not None:
            assert isinstance(goal_traj, FilteredGoal)
            states = goal_traj._evaluate(grid, 0)[:, None, :]
            if filt.n_states == 2:
                states = np.stack([states[:, 0], goal_traj._evaluate(grid, 1)], axis=1)
        tr = dmp.transformation
        y, v = tr.propagate(grid, f, st, v0, tau_, gin, hold, filt, states, f_start)
        k = tr.stiffness
        a = (k * (gg + f / k - y) - dmp.alpha_z * tau_ * v) / (tau_ * tau_)
        if out is not None:
            y, v, a, f = y[out], v[out], a[out], f[out]
        pos[k0:], vel[k0:], acc[k0:], frc[k0:] = y, v, a, f
    if not np.all(np.isfinite(pos[-1])):
        raise InvalidParameterError("the rollout diverged; check the gains and tau")
    return DMPRollout._own(ts.copy(), pos, vel, acc, phases, goals, frc)


def _constant_goal(dmp: DMP, goal: Any, goal_filter: GoalFilter | None) -> np.ndarray | None:
    """The goal vector (n,) of a rollout whose goal never changes, validated; else None."""
    if goal_filter is not None:
        return None
    if goal is dmp.demo_goal:  # the DMP's own (validated, read-only)
        return goal
    if isinstance(goal, GoalSchedule):
        if goal.times.shape[0] or goal.n_dims != dmp.n_dims:
            return None  # jumps, or the wrong size (goal_trajectory says so)
        return goal.goals[0]
    if isinstance(goal, Trajectory):
        return None
    return as_vector(goal, "goal", dmp.n_dims, broadcast=True)


def _plain(dmp: DMP) -> bool:
    """Whether the DMP's parts are this library's own classes (whose plans are keyed)."""
    return (type(dmp.canonical) is CanonicalSystem and type(dmp.forcing_term) is ForcingTerm
            and type(dmp.transformation) is TransformationSystem)


def forcing_on(dmp: DMP, ta: np.ndarray, start: np.ndarray, goal_ref: np.ndarray, tau: float,
               t0: float, amplitude: np.ndarray, window: bool) -> np.ndarray:
    """The forcing term (m, n) at increasing times ``ta``: zero outside its window."""
    n = dmp.n_dims
    out = np.zeros((ta.shape[0], n))
    active = ta >= t0
    if dmp.kind == "discrete" and window:
        active &= ta <= t0 + tau
    if not np.any(active):
        return out
    i0 = int(np.argmax(active))
    i1 = ta.shape[0] - int(np.argmax(active[::-1]))
    sl = slice(i0, i1)  # active samples are contiguous for increasing times
    scale = dmp._scale(start, goal_ref, amplitude)
    wz = np.empty((dmp.n_basis, n + 1))
    wz[:, :n] = (dmp.weights * scale[:, None]).T
    wz[:, n] = 1.0
    s = dmp.canonical.phase(ta[sl], tau, t0)
    out[sl] = dmp.forcing_term.evaluate_fast(s, wz, basis_on(dmp, s, ta[sl], tau, t0))
    out[sl][~active[sl]] = 0.0
    return out


def goal_trajectory(n: int, goal: Any, goal_filter: GoalFilter | None, tau: float
                    ) -> Trajectory:
    """The goal ``g(t)`` of an ``n``-dimensional rollout: constant, a trajectory or filtered."""
    if goal_filter is not None:
        if not isinstance(goal_filter, FirstOrderGoal | SecondOrderGoal):
            raise InvalidParameterError(
                f"goal_filter must be a FirstOrderGoal or SecondOrderGoal; got {goal_filter!r}"
            )
        return goal_filter.filtered(as_schedule(goal, n), tau)
    if isinstance(goal, Trajectory):
        if goal.n_dims != n:
            raise ShapeError(f"goal must have {n} dimensions; got {goal.n_dims}")
        return goal
    return GoalSchedule.constant(as_vector(goal, "goal", n, broadcast=True))


def rollout_online(dmp: DMP, ts: np.ndarray, st: np.ndarray, gl: Any, tau: float, t0: float,
                   v0: np.ndarray, goal_filter: GoalFilter | None, amp: np.ndarray,
                   coupling: Coupling, window: bool) -> DMPRollout:
    """The rollout of :meth:`DMP.rollout` with a coupling term: a runner stepped on ``ts``."""
    if isinstance(gl, Trajectory) and not isinstance(gl, GoalSchedule):
        raise InvalidParameterError(
            "goal must be constant or a GoalSchedule when a coupling term is given"
        )
    t_begin = min(float(ts[0]), t0)
    run = dmp.start(start=st, goal=gl, tau=tau, t0=t0, time=t_begin, velocity=v0,
                    goal_filter=goal_filter, amplitude=amp, coupling=coupling,
                    forcing_window=window)
    # the nodes of the batch rollout (the grid, refined where it is coarse): the same
    # discretisation, the coupling term held over each node's step
    h_max = MAX_STEP * tau if dmp.kind == "discrete" else MAX_STEP_RHYTHMIC * 2.0 * math.pi * tau
    k0 = int(np.searchsorted(ts, t0, side="left"))  # ts[:k0]: resting, before t0
    nodes, out = ts, np.arange(ts.shape[0])
    if k0 < ts.shape[0]:
        tail, out_t = integration_nodes(ts[k0:], t0, h_max)  # starts at t0
        at = np.arange(tail.shape[0]) if out_t is None else np.arange(tail.shape[0])[out_t]
        nodes = np.concatenate((ts[:k0], tail))
        out = np.concatenate((np.arange(k0), k0 + at))
    idx_out = out.tolist()
    m, n = ts.shape[0], dmp.n_dims
    pos, vel, acc = np.empty((m, n)), np.empty((m, n)), np.empty((m, n))
    goals, frc = np.empty((m, n)), np.empty((m, n))
    dts = np.diff(nodes)
    j = 0
    for i in range(nodes.shape[0]):
        if i:
            run.step(float(dts[i - 1]))
            run._sync_clock(float(nodes[i]))
        if i == idx_out[j]:
            pos[j], vel[j] = run.position, run.velocity
            acc[j] = run.acceleration
            goals[j] = run.goal
            frc[j] = run.forcing
            j += 1
            if j == m:
                break
    return DMPRollout(ts, pos, vel, acc, phases=dmp.canonical.phase(ts, tau, t0),
                      goals=goals, forcing=frc)
