"""The figures of the paper's examples: one builder per example, with the paper's panels.

Each builder takes the runs it is given (a dict variant -> :class:`PaperRun`, possibly only
some of the example's variants) and lays out the panels those runs can fill: a panel whose
runs are missing is left out, never left empty. DMP is blue, EDA orange; the plan (the
minimum-jerk trajectory, the circle, the virtual trajectory) is black and dotted; time axes
of one figure share their range.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from ..plotting import COLORS, _pyplot
from . import _panels as P
from . import _pose_panels as PP
from ._registry import PaperRun

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ._registry import Example

__all__ = ["FIGURES", "example_figure", "generic_figure", "layout"]

Runs = dict[str, PaperRun]
MJ = "minimum-jerk plan"
#: Postures of the rhythmic arms: spread over one 2 s period (whole periods would coincide).
PERIOD_TIMES = (0.0, 0.4, 0.8, 1.2, 1.6)
#: Postures of the joint-space reach (0.3 s to 1.3 s, then settling).
MOVING = (0.3, 0.6, 0.8, 1.0, 1.3, 2.0)
#: A panel: the variants it needs (any one of them) and how it draws itself.
Panel = tuple[Sequence[str], Callable[["Axes", Runs], None], str]


def layout(plt: Any, runs: Runs, rows: list[list[Panel]], width: float = 3.9,
           height: float = 3.3) -> Figure:
    """Lay out the panels that ``runs`` can fill, row by row; no slot stays empty.

    Rows keep their order; a shorter row's panels are widened to fill the figure's width.
    Axes whose x label is the time share the longest run's time range.
    """
    kept = [[p for p in row if any(v in runs for v in p[0])] for row in rows]
    kept = [row for row in kept if row]
    if not kept:
        return generic_figure(plt, runs)
    ncols = max(len(row) for row in kept)
    span = math.lcm(*(len(row) for row in kept))
    fig = plt.figure(figsize=(width * ncols, height * len(kept)), layout="constrained")
    grid = fig.add_gridspec(len(kept), span)
    for r, row in enumerate(kept):
        w = span // len(row)
        for c, (_, draw, projection) in enumerate(row):
            kw = {"projection": projection} if projection else {}
            ax = fig.add_subplot(grid[r, c * w:(c + 1) * w], **kw)
            draw(ax, runs)
    end = max((float(r.record.t[-1]) for r in runs.values() if len(r.record.t)), default=1.0)
    for ax in fig.axes:
        if ax.get_xlabel().startswith("$t$"):
            ax.set_xlim(0.0, end)
    return fig


def generic_figure(plt: Any, runs: Runs) -> Figure:
    """A column per run: its traces against its reference, and its path."""
    from ..plotting import plot_record

    cols = max(1, len(runs))
    fig, axes = plt.subplots(2, cols, figsize=(4.0 * cols, 6.4), squeeze=False,
                             layout="constrained")
    for c, run in enumerate(runs.values()):
        axes[0, c].set_title(run.variant, color=COLORS.get(run.approach, "k"))
        first = "joints" if run.space == "joint" else "ee"
        plot_record(run.record, reference=run.reference, ax=axes[:, c],
                    panels=[first, "path"])
    return fig


# --- the examples -----------------------------------------------------------------------
def _joint_discrete(plt: Any, runs: Runs) -> Figure:
    return layout(plt, runs, [[
        (["dmp"], lambda ax, r: P.lapse(ax, r["dmp"], "DMP", times=MOVING), ""),
        (["eda"], lambda ax, r: P.lapse(ax, r["eda"], "EDA", times=MOVING), ""),
        (["dmp", "eda"], lambda ax, r: P.joint_trace(ax, r, 0, P.joint_plan()), ""),
        (["dmp", "eda"], lambda ax, r: P.joint_trace(ax, r, 1, P.joint_plan()), ""),
    ]])


def _task_discrete(plt: Any, runs: Runs) -> Figure:
    return layout(plt, runs, [
        [(["dmp"], lambda ax, r: P.lapse(ax, r["dmp"], "(A) DMP", P.task_plan(False),
                                               plan_text=MJ), ""),
         (["eda"], lambda ax, r: P.lapse(ax, r["eda"], "(B) EDA", P.task_plan(False),
                                               plan_text=MJ), ""),
         (["dmp", "eda"], lambda ax, r: P.task_y(ax, r, ("dmp", "eda")), "")],
        [(["dmp-singular", "dmp-damped"], lambda ax, r: P.lapse(
            ax, r.get("dmp-singular") or r["dmp-damped"], "(C) DMP toward the stretch",
            P.task_plan(True), plan_text=MJ, also=r.get("dmp-damped")), ""),
         (["eda-singular"], lambda ax, r: P.lapse(
             ax, r["eda-singular"], "(D) EDA toward the stretch", P.task_plan(True),
             plan_text=MJ), ""),
         (["dmp-singular", "eda-singular", "dmp-damped"], P.sigma_panel, "")],
    ])


def _draw(fn: Callable[..., None], *args: Any, pick: str | None = None,
          **kw: Any) -> Callable[[Axes, Runs], None]:
    """A panel's draw function: ``fn(ax, runs, *args)``, or ``fn(ax, runs[pick], *args)``."""
    def draw(ax: Axes, runs: Runs) -> None:
        fn(ax, runs if pick is None else runs[pick], *args, **kw)

    return draw


def _unexpected_contact(plt: Any, runs: Runs) -> Figure:
    rows: list[list[Panel]] = []
    for approach, (plain, other), letters in (("dmp", ("dmp", "dmp-pd"), "ABCD"),
                                              ("eda", ("eda", "eda-modulated"), "EFGH")):
        name = approach.upper()
        rows.append([
            ([plain, other], _draw(P.contact_scene, (plain, other),
                                   f"({letters[0]}) {name}: moment of contact"), ""),
            ([plain], _draw(P.box_lapse, f"({letters[1]}) {plain}", pick=plain), ""),
            ([other], _draw(P.box_lapse, f"({letters[2]}) {other}", pick=other), ""),
            ([plain, other], _draw(P.contact_y, (plain, other), approach,
                                   f"({letters[3]}) {name}: hand height"), ""),
        ])
    rows.append([(["eda-modulated"], P.lambda_panel, ""), (["eda-modulated"], P.energy_panel, "")])
    return layout(plt, runs, rows)


def _obstacle_avoidance(plt: Any, runs: Runs) -> Figure:
    return layout(plt, runs, [[
        (["dmp", "eda"], P.obstacle_paths, ""),
        (["dmp"], lambda ax, r: P.obstacle_lapse(ax, r["dmp"], "DMP"), ""),
        (["eda"], lambda ax, r: P.obstacle_lapse(ax, r["eda"], "EDA"), ""),
        (["dmp", "eda"], P.obstacle_distance, ""),
    ]])


def _rhythmic(plt: Any, runs: Runs) -> Figure:
    from . import rhythmic as rh

    rows: list[list[Panel]] = []
    for space, plan, letters in (("joint", rh.joint_oscillation(), "ABCD"),
                                 ("task", rh.circle(), "EFGH")):
        d, e = f"dmp-{space}", f"eda-{space}"
        rows.append([
            ([d], _draw(_rhythmic_lapse, plan, letters[0], pick=d), ""),
            ([e], _draw(_rhythmic_lapse, plan, letters[1], pick=e), ""),
            ([d], _draw(P.traces, plan, f"({letters[2]})", pick=d), ""),
            ([e], _draw(P.traces, plan, f"({letters[3]})", pick=e), ""),
        ])
    return layout(plt, runs, rows)


def _rhythmic_lapse(ax: Axes, run: PaperRun, plan: Any, letter: str) -> None:
    space = run.variant.split("-")[1]
    P.lapse(ax, run, f"({letter}) {run.approach.upper()}, {space} space",
            plan if space == "task" else None, plan_text="circle", times=PERIOD_TIMES)


def _discrete_rhythmic(plt: Any, runs: Runs) -> Figure:
    return layout(plt, runs, [
        [(["dmp-joint"], lambda ax, r: P.nested_goal(ax, r["dmp-joint"], 0, "(C)"), ""),
         (["dmp-joint"], lambda ax, r: P.nested_goal(ax, r["dmp-joint"], 1, "(E)"), ""),
         (["eda-joint"], lambda ax, r: P.virtual_trace(ax, r["eda-joint"], 0, "(D)"), ""),
         (["eda-joint"], lambda ax, r: P.virtual_trace(ax, r["eda-joint"], 1, "(F)"), "")],
        [(["dmp-task"], lambda ax, r: P.lapse(ax, r["dmp-task"], "(G) DMP, task space",
                                              r["dmp-task"].reference), ""),
         (["eda-task"], lambda ax, r: P.lapse(ax, r["eda-task"], "(H) EDA, task space",
                                              r["eda-task"].reference), ""),
         (["dmp-task"], lambda ax, r: P.nested_goal(ax, r["dmp-task"], None, "(I)"), ""),
         (["eda-task"], lambda ax, r: P.virtual_trace(ax, r["eda-task"], None, "(J)"), "")],
    ])


def _sequencing(plt: Any, runs: Runs) -> Figure:
    from . import sequencing as sq

    g_old, g_new = sq.goals()
    tg = {"dmp": sq.T_G_DMP, "eda": sq.T_G_EDA}
    return layout(plt, runs, [
        [(["dmp", "eda"], lambda ax, r: P.sequence_paths(ax, r, ("dmp", "eda"), g_old, g_new,
                                                          "(A) paths"), ""),
         (["dmp"], lambda ax, r: P.lapse(ax, r["dmp"], "(B) DMP", r["dmp"].reference,
                                         goals=(g_old, g_new)), ""),
         (["eda"], lambda ax, r: P.lapse(ax, r["eda"], "(C) EDA", r["eda"].reference,
                                         goals=(g_old, g_new)), "")],
        [(["dmp", "eda"], lambda ax, r: P.sequence_trace(ax, r, ("dmp", "eda"), 0, tg, "(D)"),
          ""),
         (["dmp", "eda"], lambda ax, r: P.sequence_trace(ax, r, ("dmp", "eda"), 1, tg, "(E)"),
          ""),
         (["dmp", "eda"], lambda ax, r: P.goal_distance(ax, r, ("dmp", "eda"), g_new, tg), "")],
    ])


def _redundancy(plt: Any, runs: Runs) -> Figure:
    from . import redundancy as rd

    _, g_old, g_new = rd.sequence_goals()
    tg = {"dmp-sequence": 1.5, "eda-sequence": 1.3}  # the goal switch, the second submovement
    return layout(plt, runs, [
        [(["dmp"], lambda ax, r: P.lapse(ax, r["dmp"], "(A) DMP", r["dmp"].reference), ""),
         (["eda"], lambda ax, r: P.lapse(ax, r["eda"], "(B) EDA", r["eda"].reference), ""),
         (["dmp", "eda"], lambda ax, r: P.sequence_trace(ax, r, ("dmp", "eda"), None, {},
                                                          "(C)"), "")],
        [(["dmp-sequence"], lambda ax, r: P.lapse(
            ax, r["dmp-sequence"], "(D) DMP, goal change", r["dmp-sequence"].reference,
            goals=(g_old, g_new)), ""),
         (["eda-sequence"], lambda ax, r: P.lapse(
             ax, r["eda-sequence"], "(E) EDA, two submovements", r["eda-sequence"].reference,
             goals=(g_old, g_new)), ""),
         (["dmp-sequence", "eda-sequence"], lambda ax, r: P.sequence_trace(
             ax, r, ("dmp-sequence", "eda-sequence"), None, tg, "(F)"), "")],
    ])


def _pose(plt: Any, runs: Runs) -> Figure:
    both = ["dmp", "eda"]
    return layout(plt, runs, [
        [(both, PP.pose_path, "3d"), (both, PP.pose_position, ""),
         (both, PP.pose_position_error, "")],
        [(both, PP.pose_rotvec, ""), (both, PP.pose_angle_to_goal, ""),
         (both, PP.pose_orientation_error, "")],
    ], width=4.3)


#: The figure builder of each example, by name.
FIGURES: dict[str, Callable[[Any, Runs], Figure]] = {
    "joint-discrete": _joint_discrete,
    "task-discrete": _task_discrete,
    "unexpected-contact": _unexpected_contact,
    "obstacle-avoidance": _obstacle_avoidance,
    "rhythmic": _rhythmic,
    "discrete-rhythmic": _discrete_rhythmic,
    "sequencing": _sequencing,
    "redundancy": _redundancy,
    "pose": _pose,
}


def example_figure(example: Example, runs: Sequence[PaperRun]) -> Figure:
    """The figure of one of the paper's examples, in the layout of the paper's figure.

    Each example has its own panels (paths with the robot drawn, time traces on shared time
    axes, signals on their own axes); with only some of its variants given, the panels that
    need the others are left out rather than left empty. An example without a figure of its
    own gets a column per run (traces and path).

    Parameters
    ----------
    example : primitives.paper.Example
        The example (for the title and the choice of panels).
    runs : sequence of PaperRun
        Some or all of its runs.
    """
    plt = _pyplot()
    build = FIGURES.get(example.name, generic_figure)
    fig = build(plt, {r.variant: r for r in runs})
    fig.suptitle(example.title)
    return fig
