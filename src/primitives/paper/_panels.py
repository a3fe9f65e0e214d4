"""The panels of the planar examples' figures (time-lapses, traces, the box, the obstacle)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..plotting import COLORS, legend, stick_figure
from ._registry import PaperRun

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

Runs = dict[str, PaperRun]
T_LABEL = "$t$ [s]"
PLAN: dict[str, Any] = {"ls": ":", "color": "k", "lw": 1.3}


def color(run: PaperRun) -> str:
    return COLORS.get(run.approach, "k")


def samples(plan: Any, t: np.ndarray) -> np.ndarray:
    """A trajectory or samples, as samples on ``t``, shape (m, d)."""
    if hasattr(plan, "position"):
        return np.asarray(plan.position(t), dtype=float).reshape(len(t), -1)
    return np.asarray(plan, dtype=float)[: len(t)]


def plan_label(run: PaperRun) -> str:
    sym = "q" if run.space == "joint" else r"\mathbf{p}"
    return (rf"DMP plan ${sym}_d(t)$" if run.approach == "dmp"
            else rf"virtual trajectory ${sym}_0(t)$")


def _title(ax: Axes, text: str, run: PaperRun | None = None) -> None:
    ax.set_title(text, color=color(run) if run is not None else "k", fontsize="medium")


def _xy(ax: Axes) -> None:
    ax.set(xlabel="$x$ [m]", ylabel="$y$ [m]")
    ax.set_aspect("equal", adjustable="datalim")


def mark_stop(ax: Axes, run: PaperRun, x: float, y: float) -> None:
    if run.record.stopped:
        t_stop = run.record.t[-1] + run.record.meta.get("dt", 0.0)
        ax.plot(x, y, "x", color="C3", ms=9, mew=2,
                label=f"{run.variant} stopped, $t$ = {t_stop:.3f} s")


# --- time-lapses --------------------------------------------------------------------------
def lapse(ax: Axes, run: PaperRun, title: str, plan: Any = None, *,
          plan_text: str | None = None, also: PaperRun | None = None,
          goals: Sequence[np.ndarray] | None = None, n: int = 6,
          times: Sequence[float] | None = None) -> None:
    """The arm drawn at ``n`` times (light to dark), its tip path, the plan, start and goal."""
    rec, c = run.record, color(run)
    t_end = float(rec.t[-1]) if len(rec.t) else 0.0
    times = list(np.linspace(0.0, t_end, n)) if times is None else list(times)
    stick_figure(ax, run, times, c, label=f"arm at $t$ = {times[0]:.3g} ... {times[-1]:.3g} s")
    p = rec.p
    ax.plot(p[:, 0], p[:, 1], color=c, lw=1.8, label=f"{run.variant}: end effector")
    if also is not None:
        ax.plot(also.record.p[:, 0], also.record.p[:, 1], "--", color=c, lw=1.5,
                label=f"{also.variant}: end effector")
    if plan is not None:
        ref = samples(plan, rec.t)
        ax.plot(ref[:, 0], ref[:, 1], **PLAN, label=plan_text or plan_label(run))
    start = r"start $\mathbf{p}_i$" if run.space == "task" else "start"
    ax.plot(p[0, 0], p[0, 1], "o", color="k", ms=6, mfc="w", label=start)
    if goals is not None:
        ax.plot(*goals[0][:2], "s", color="0.55", ms=7, label=r"$\mathbf{g}_{old}$")
        ax.plot(*goals[1][:2], "s", color="k", ms=7, label=r"$\mathbf{g}_{new}$")
    elif run.goal is not None and run.space == "task":
        ax.plot(*run.goal[:2], "s", color="k", ms=6, label=r"goal $\mathbf{g}$")
    mark_stop(ax, run, p[-1, 0], p[-1, 1])
    _title(ax, title, run)
    _xy(ax)
    legend(ax)


def joint_plan() -> Any:
    from . import joint_discrete as jd
    from ._common import minimum_jerk

    return minimum_jerk(jd.START, jd.GOAL, jd.D, jd.T0)


def task_plan(singular: bool, t0: float = 0.0) -> Any:
    from . import task_discrete as td
    from ._common import minimum_jerk, p_i

    return minimum_jerk(p_i(), td.goal(singular), td.D, t0)


def joint_trace(ax: Axes, runs: Runs, j: int, plan: Any) -> None:
    """``q_j(t)`` of both approaches, the minimum-jerk plan and the goal."""
    t = None
    for v in ("dmp", "eda"):
        if v in runs:
            run = runs[v]
            t = run.record.t
            ax.plot(t, run.record.q[:, j], color=color(run), lw=1.8, label=v.upper())
    assert t is not None
    ax.plot(t, samples(plan, t)[:, j], **PLAN, label="minimum-jerk plan")
    ax.set(xlabel=T_LABEL, ylabel=f"$q_{j + 1}$ [rad]")
    legend(ax)


def task_y(ax: Axes, runs: Runs, variants: Sequence[str]) -> None:
    """``p_y(t)`` of the runs, with the minimum-jerk plan."""
    t = None
    for v in variants:
        if v in runs:
            t = runs[v].record.t
            ax.plot(t, runs[v].record.p[:, 1], color=color(runs[v]), lw=1.8, label=v.upper())
    assert t is not None
    ax.plot(t, samples(task_plan(False), t)[:, 1], **PLAN, label="minimum-jerk plan")
    ax.set(xlabel=T_LABEL, ylabel="$p_y$ [m]")
    _title(ax, "hand height")
    legend(ax)


def sigma_panel(ax: Axes, runs: Runs) -> None:
    """(E) sigma_min / sigma_max of the Jacobian toward the stretch, and where it is passed."""
    styles = {"dmp-singular": "-", "dmp-damped": "--", "eda-singular": "-"}
    for v, ls in styles.items():
        if v not in runs:
            continue
        run = runs[v]
        s = run.extra["sigma_ratio"]
        ax.plot(run.record.t, s, ls, color=color(run), lw=1.8, label=v)
        mark_stop(ax, run, float(run.record.t[-1]), float(s[-1]))
        if v == "eda-singular":
            k = np.flatnonzero((s[1:-1] < s[:-2]) & (s[1:-1] <= s[2:]) & (s[1:-1] < 0.05)) + 1
            times = ", ".join(f"{run.record.t[i]:.2f}" for i in k)
            ax.plot(run.record.t[k], s[k], "o", color="0.5", ms=7,
                    label=f"EDA passes the singularity ($t$ = {times} s)")
    ax.set(xlabel=T_LABEL, ylabel=r"$\sigma_{\min}(J)\,/\,\sigma_{\max}(J)$")
    _title(ax, "(E) distance to the singularity")
    legend(ax)


# --- example 3: the box -----------------------------------------------------------------
def _box() -> tuple[np.ndarray, np.ndarray, float, float]:
    """The box's centre and half-size at the start, its shift [m] and the tip's radius [m]."""
    from .. import robots
    from . import unexpected_contact as uc

    m = robots.load("planar2-box").mj_model
    geom = m.geom("box")
    centre = np.array(m.body(int(geom.bodyid[0])).pos[:2])
    steps = round((uc.BOX_WINDOW[1] - uc.BOX_WINDOW[0]) / float(m.opt.timestep)) + 1
    return centre, np.array(geom.size[:2]), uc.BOX_STEP * steps, float(m.geom("tip_sphere").size[0])


def draw_box(ax: Axes) -> None:
    from matplotlib.patches import Rectangle

    from . import unexpected_contact as uc

    centre, half, shift, _ = _box()
    w0, w1 = uc.BOX_WINDOW
    ax.add_patch(Rectangle(tuple(centre - half), *(2 * half), color="0.45", alpha=0.8,
                           label=f"box, $t$ < {w0:g} s"))
    ax.add_patch(Rectangle(tuple(centre - half + [shift, 0.0]), *(2 * half), fill=False,
                           ls="--", ec="0.45", label=f"box after sliding, $t$ > {w1:g} s"))


def contact_time(run: PaperRun) -> float | None:
    """The first time the tip sphere touches the box (1 mm tolerance), or None."""
    centre, half, _, radius = _box()
    p = run.record.p[:, :2]
    gap = np.linalg.norm(np.maximum(np.abs(p - centre) - half, 0.0), axis=1) - radius
    k = np.flatnonzero(gap < 1e-3)
    return float(run.record.t[k[0]]) if len(k) else None


def contact_scene(ax: Axes, runs: Runs, variants: Sequence[str], title: str) -> None:
    """(A, E) the arm at the moment of contact, the box, and both variants' tip paths."""
    first = next(runs[v] for v in variants if v in runs)
    draw_box(ax)
    tc = contact_time(first)
    if tc is not None:
        stick_figure(ax, first, [tc], "k", label=f"arm at contact, $t$ = {tc:.2f} s")
    for v, ls in zip(variants, ("--", "-")):
        if v in runs:
            p = runs[v].record.p
            ax.plot(p[:, 0], p[:, 1], ls, color=color(runs[v]), lw=1.6, label=v)
    p0, g = first.record.p[0], first.goal
    assert g is not None
    ax.plot([p0[0], g[0]], [p0[1], g[1]], **PLAN, label="minimum-jerk plan")
    ax.plot(p0[0], p0[1], "o", color="k", mfc="w", ms=6, label=r"start $\mathbf{p}_i$")
    ax.plot(g[0], g[1], "s", color="k", ms=6, label=r"goal $\mathbf{g}$")
    _title(ax, title, first)
    _xy(ax)
    legend(ax)


def box_lapse(ax: Axes, run: PaperRun, title: str) -> None:
    draw_box(ax)
    lapse(ax, run, title, n=7)


def contact_y(ax: Axes, runs: Runs, variants: Sequence[str], approach: str, title: str) -> None:
    """(D, H) hand height: without (dotted) and with (solid) the remedy; plan; contact."""
    from . import unexpected_contact as uc

    centre, half, _, radius = _box()
    t = None
    for v, ls in zip(variants, (":", "-")):
        if v in runs:
            t = runs[v].record.t
            ax.plot(t, runs[v].record.p[:, 1], ls, color=color(runs[v]), lw=2.0, label=v)
    assert t is not None
    t0 = uc.EDA_T0 if approach == "eda" else 0.0
    ax.plot(t, samples(task_plan(False, t0), t)[:, 1], ls="--", color="k", lw=1.0,
            label=f"minimum-jerk plan ($t_0$ = {t0:g} s)")
    ax.axhline(centre[1] - half[1] - radius, color="0.5", lw=0.8, label="tip touches the box")
    ax.axvspan(*uc.BOX_WINDOW, color="0.5", alpha=0.12, label="box slides away")
    ax.set(xlabel=T_LABEL, ylabel="$p_y$ [m]")
    _title(ax, title)
    legend(ax)


def lambda_panel(ax: Axes, runs: Runs) -> None:
    from . import unexpected_contact as uc

    run = runs["eda-modulated"]
    ax.plot(run.record.t, run.extra["lam"], color=color(run), lw=1.8,
            label=r"$\lambda$ (eda-modulated)")
    ax.axvspan(*uc.BOX_WINDOW, color="0.5", alpha=0.12, label="box slides away")
    ax.set(xlabel=T_LABEL, ylabel=r"$\lambda$", ylim=(-0.05, 1.1))
    _title(ax, r"impedance modulation $\lambda$")
    legend(ax)


def energy_panel(ax: Axes, runs: Runs) -> None:
    from . import unexpected_contact as uc

    run = runs["eda-modulated"]
    ax.plot(run.record.t, run.extra["energy"], color=color(run), lw=1.8,
            label=r"$\mathcal{L}_c = T + \lambda U$ (eda-modulated)")
    ax.axhline(2.5, color="C3", ls="--", lw=1.0, label=r"$\mathcal{L}_{max}$ = 2.5 J")
    ax.axvspan(*uc.BOX_WINDOW, color="0.5", alpha=0.12, label="box slides away")
    ax.set(xlabel=T_LABEL, ylabel=r"$\mathcal{L}_c$ [J]")
    _title(ax, r"controller energy $\mathcal{L}_c$")
    legend(ax)


# --- example 4: the obstacle ------------------------------------------------------------
def draw_obstacle(ax: Axes) -> None:
    from matplotlib.patches import Circle

    from .obstacle_avoidance import OBSTACLE

    ax.add_patch(Circle(tuple(OBSTACLE[:2]), 0.03, color="C3", alpha=0.8,
                        label=r"obstacle $\mathbf{o}$"))


def obstacle_paths(ax: Axes, runs: Runs) -> None:
    draw_obstacle(ax)
    first = next(iter(runs.values()))
    for v in ("dmp", "eda"):
        if v in runs:
            p = runs[v].record.p
            ax.plot(p[:, 0], p[:, 1], color=color(runs[v]), lw=1.8, label=v.upper())
    p0, g = first.record.p[0], first.goal
    assert g is not None
    ax.plot([p0[0], g[0]], [p0[1], g[1]], **PLAN, label="minimum-jerk plan")
    ax.plot(p0[0], p0[1], "o", color="k", ms=6, label=r"start $\mathbf{p}_i$")
    ax.plot(g[0], g[1], "o", color="k", ms=6, mfc="w", label=r"goal $\mathbf{g}$")
    _title(ax, "end-effector paths")
    _xy(ax)
    legend(ax)


def obstacle_lapse(ax: Axes, run: PaperRun, title: str) -> None:
    draw_obstacle(ax)
    p0, g = run.record.p[0], run.goal
    assert g is not None
    lapse(ax, run, title)
    ax.plot([p0[0], g[0]], [p0[1], g[1]], **PLAN, label="minimum-jerk plan")
    legend(ax)


def obstacle_distance(ax: Axes, runs: Runs) -> None:
    from .obstacle_avoidance import OBSTACLE

    for v in ("dmp", "eda"):
        if v in runs:
            d = np.linalg.norm(runs[v].record.p - OBSTACLE, axis=1)
            ax.plot(runs[v].record.t, d, color=color(runs[v]), lw=1.8,
                    label=f"{v.upper()} (closest {d.min():.2f} m)")
    ax.set(xlabel=T_LABEL, ylabel=r"$|\mathbf{p} - \mathbf{o}|$ [m]")
    _title(ax, "distance to the obstacle")
    legend(ax)


# --- rhythmic, discrete-rhythmic, sequences ---------------------------------------------
def traces(ax: Axes, run: PaperRun, plan: Any, letter: str) -> None:
    """Joint or task coordinates over time, with the plan (dashed)."""
    joint = run.space == "joint"
    values = run.record.q if joint else run.record.p[:, :2]
    ref = samples(plan if plan is not None else run.reference, run.record.t)
    sym, unit = ("q", "rad") if joint else ("p", "m")
    names = ["1", "2"] if joint else ["x", "y"]
    for j, ls in zip(range(2), ("-", "--")):
        ax.plot(run.record.t, values[:, j], ls, color=color(run), lw=1.6,
                label=f"${sym}_{names[j]}$")
        ax.plot(run.record.t, ref[:, j], ls="-." if j else ":", color="k", lw=1.0,
                label=f"plan ${sym}_{names[j]}$")
    ax.set(xlabel=T_LABEL, ylabel=f"${sym}$ [{unit}]")
    _title(ax, f"{letter} {run.variant}", run)
    legend(ax, ncol=2)


def nested_goal(ax: Axes, run: PaperRun, j: int | None, letter: str) -> None:
    """(C, E, I) a DMP whose goal is nested: the step g_0 (solid) and the filtered g(t)."""
    from .discrete_rhythmic import goal_steps

    t, g = run.record.t, run.extra["g"]
    g0 = goal_steps(t, run.space)
    cols = [j] if j is not None else [0, 1]
    values = run.record.q if run.space == "joint" else run.record.p
    sym, unit = ("q", "rad") if run.space == "joint" else ("p", "m")
    names = ["1", "2"] if run.space == "joint" else ["x", "y"]
    for c, ls in zip(cols, ("-", "--")):
        sub = names[c]
        ax.plot(t, values[:, c], ls, color=color(run), lw=1.4, label=f"${sym}_{sub}$")
        ax.plot(t, g0[:, c], "-", color="k", lw=1.2, label=f"step goal $g_{{0,{sub}}}$")
        ax.plot(t, g[:, c], ":", color="k", lw=1.6, label=f"filtered goal $g_{sub}(t)$")
    ax.set(xlabel=T_LABEL, ylabel=f"${sym}_{names[cols[0]]}$ [{unit}]" if j is not None
           else f"${sym}$ [{unit}]")
    _title(ax, f"{letter} {run.variant}: nested goal", run)
    legend(ax, ncol=len(cols))


def virtual_trace(ax: Axes, run: PaperRun, j: int | None, letter: str) -> None:
    """(D, F, J) an EDA and its virtual trajectory q_0(t) or p_0(t) (dotted)."""
    t = run.record.t
    cols = [j] if j is not None else [0, 1]
    values = run.record.q if run.space == "joint" else run.record.p
    sym, unit = ("q", "rad") if run.space == "joint" else ("p", "m")
    names = ["1", "2"] if run.space == "joint" else ["x", "y"]
    for c, ls in zip(cols, ("-", "--")):
        sub = names[c]
        ax.plot(t, values[:, c], ls, color=color(run), lw=1.4, label=f"${sym}_{sub}$")
        ax.plot(t, run.reference[:, c], ":", color="k", lw=1.6,
                label=f"virtual ${sym}_{{0,{sub}}}(t)$")
    note = ""
    if run.space == "task":  # the paper's setup: from rest at p_i, off the virtual trajectory
        gap = float(np.linalg.norm(run.reference[0] - run.record.p[0]))
        note = f"\nfrom rest at $\\mathbf{{p}}_i$, {gap:.2f} m off $\\mathbf{{p}}_0(0)$"
    ax.set(xlabel=T_LABEL, ylabel=f"${sym}_{names[cols[0]]}$ [{unit}]" if j is not None
           else f"${sym}$ [{unit}]")
    _title(ax, f"{letter} {run.variant}{note}", run)
    legend(ax, ncol=len(cols))


def sequence_paths(ax: Axes, runs: Runs, variants: Sequence[str], g_old: np.ndarray,
                   g_new: np.ndarray, title: str) -> None:
    for v in variants:
        if v in runs:
            run = runs[v]
            ax.plot(run.record.p[:, 0], run.record.p[:, 1], color=color(run), lw=1.8,
                    label=v.upper())
            ax.plot(run.reference[:, 0], run.reference[:, 1], ":", color=color(run), lw=1.2,
                    label=plan_label(run))
            p0 = run.record.p[0]
    ax.plot(p0[0], p0[1], "o", color="k", mfc="w", ms=6, label=r"start $\mathbf{p}_i$")
    ax.plot(*g_old[:2], "s", color="0.55", ms=7, label=r"$\mathbf{g}_{old}$")
    ax.plot(*g_new[:2], "s", color="k", ms=7, label=r"$\mathbf{g}_{new}$")
    _title(ax, title)
    _xy(ax)
    legend(ax)


def sequence_trace(ax: Axes, runs: Runs, variants: Sequence[str], j: int | None,
                   t_g: dict[str, float], letter: str) -> None:
    """(D, E) p_x or p_y over time (both with ``j=None``), the plans and the switch t_g."""
    cols = [j] if j is not None else [0, 1]
    for v in variants:
        if v not in runs:
            continue
        run = runs[v]
        for c, ls in zip(cols, ("-", "--")):
            xy = "xy"[c]
            ax.plot(run.record.t, run.record.p[:, c], ls, color=color(run), lw=1.6,
                    label=f"{v} $p_{xy}$")
            ax.plot(run.record.t, run.reference[:, c], ":", color=color(run), lw=1.1,
                    label=f"{plan_label(run)}, ${xy}$")
        if v in t_g:
            ax.axvline(t_g[v], color=color(run), ls="-.", lw=0.9,
                       label=f"$t_g$ ({v}) = {t_g[v]:g} s")
    name = "$p_x$ [m]" if j == 0 else "$p_y$ [m]" if j == 1 else "$p$ [m]"
    ax.set(xlabel=T_LABEL, ylabel=name)
    _title(ax, f"{letter} {'end effector' if j is None else name.split()[0]} over time")
    legend(ax, ncol=2 if j is None else 1)


def goal_distance(ax: Axes, runs: Runs, variants: Sequence[str], g_new: np.ndarray,
                  t_g: dict[str, float]) -> None:
    for v in variants:
        if v in runs:
            run = runs[v]
            d = np.linalg.norm(run.record.p - g_new, axis=1)
            ax.plot(run.record.t, d, color=color(run), lw=1.6,
                    label=f"{v.upper()} (at the end: {d[-1] * 100:.1f} cm)")
            ax.axvline(t_g[v], color=color(run), ls="-.", lw=0.9,
                       label=f"$t_g$ ({v}) = {t_g[v]:g} s")
    ax.axhline(0.01, color="0.5", lw=0.8, label="1 cm")
    ax.set(xlabel=T_LABEL, ylabel=r"$|\mathbf{p} - \mathbf{g}_{new}|$ [m]", yscale="log")
    _title(ax, r"distance to $\mathbf{g}_{new}$")
    legend(ax)
