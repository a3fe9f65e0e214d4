"""The panels of the pose example (Panda): the path in 3-D, position and orientation."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from ..plotting import legend
from ._panels import T_LABEL, Runs, color, plan_label
from ._registry import PaperRun

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = ["pose_path", "pose_position", "pose_position_error", "pose_rotvec",
           "pose_angle_to_goal", "pose_orientation_error"]


def _runs(runs: Runs) -> list[tuple[str, PaperRun]]:
    return [(v, runs[v]) for v in ("dmp", "eda") if v in runs]


def _angle(R_a: np.ndarray, R_b: np.ndarray) -> np.ndarray:
    """The angle of R_a^T R_b [deg], per row."""
    rel = np.einsum("...ji,...jk->...ik", R_a, R_b)
    return np.degrees(Rotation.from_matrix(rel).magnitude())


def pose_path(ax: Axes, runs: Runs) -> None:
    """The end effector's path in 3-D (the z motion is visible), its plan, start and goal."""
    for v, run in _runs(runs):
        p, ref = run.record.p, run.reference
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color(run), lw=1.8, label=v.upper())
        ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], ":", color=color(run), lw=1.2,
                label=plan_label(run))
    first = next(r for _, r in _runs(runs))
    p0, g = first.record.p[0], first.goal
    ax.plot([p0[0]], [p0[1]], [p0[2]], "o", color="k", mfc="w", ms=6, label="start")
    if g is not None:
        ax.plot([g[0]], [g[1]], [g[2]], "s", color="k", ms=6, label="goal")
    ax.set(xlabel="$x$ [m]", ylabel="$y$ [m]", zlabel="$z$ [m]")
    ax.set_title("end-effector path", fontsize="medium")
    legend(ax)


def pose_position(ax: Axes, runs: Runs) -> None:
    for v, run in _runs(runs):
        for j, ls in enumerate(("-", "--", "-.")):
            ax.plot(run.record.t, run.record.p[:, j], ls, color=color(run), lw=1.5,
                    label=f"{v.upper()} $p_{'xyz'[j]}$")
        ax.plot(run.record.t, run.reference[:, 0], ":", color="k", lw=1.0,
                label=f"{plan_label(run)} (each axis)")
        for j in (1, 2):
            ax.plot(run.record.t, run.reference[:, j], ":", color="k", lw=1.0,
                    label=f"{plan_label(run)} (each axis)")
    ax.set(xlabel=T_LABEL, ylabel="$p$ [m]")
    ax.set_title("position", fontsize="medium")
    legend(ax, ncol=2)


def pose_position_error(ax: Axes, runs: Runs) -> None:
    for v, run in _runs(runs):
        err = np.linalg.norm(run.record.p - run.reference, axis=1)
        ax.plot(run.record.t, np.maximum(err, 1e-12), color=color(run), lw=1.5,
                label=f"{v.upper()} (max {err.max() * 1000:.3g} mm)")
    ax.set(xlabel=T_LABEL, ylabel=r"$|\mathbf{p} - \mathbf{p}_{ref}|$ [m]", yscale="log")
    ax.set_title("position tracking error", fontsize="medium")
    legend(ax)


def pose_rotvec(ax: Axes, runs: Runs) -> None:
    """The orientation as the rotation vector from the start orientation [deg]."""
    for v, run in _runs(runs):
        R, R_ref = run.record.R, run.extra["R_ref"]
        rel = Rotation.from_matrix(np.einsum("ji,mjk->mik", R_ref[0], R)).as_rotvec()
        ref = Rotation.from_matrix(np.einsum("ji,mjk->mik", R_ref[0], R_ref)).as_rotvec()
        for j, ls in enumerate(("-", "--", "-.")):
            ax.plot(run.record.t, np.degrees(rel[:, j]), ls, color=color(run), lw=1.5,
                    label=f"{v.upper()} $\\theta_{'xyz'[j]}$")
            ax.plot(run.record.t, np.degrees(ref[:, j]), ":", color="k", lw=1.0,
                    label="reference orientation")
    ax.set(xlabel=T_LABEL, ylabel=r"$\log(R_{start}^T R)$ [deg]")
    ax.set_title("orientation (rotation vector, start frame)", fontsize="medium")
    legend(ax, ncol=2)


def pose_angle_to_goal(ax: Axes, runs: Runs) -> None:
    for v, run in _runs(runs):
        R_ref = run.extra["R_ref"]
        ax.plot(run.record.t, _angle(R_ref[-1], run.record.R), color=color(run), lw=1.5,
                label=v.upper())
        ax.plot(run.record.t, _angle(R_ref[-1], R_ref), ":", color="k", lw=1.0,
                label="reference orientation")
    ax.set(xlabel=T_LABEL, ylabel="angle to the goal orientation [deg]")
    ax.set_title("orientation: angle to the goal", fontsize="medium")
    legend(ax)


def pose_orientation_error(ax: Axes, runs: Runs) -> None:
    for v, run in _runs(runs):
        err = _angle(run.extra["R_ref"], run.record.R)
        ax.plot(run.record.t, np.maximum(err, 1e-12), color=color(run), lw=1.5,
                label=f"{v.upper()} (max {err.max():.3g} deg)")
    ax.set(xlabel=T_LABEL, ylabel=r"$\angle(R_{ref}^T R)$ [deg]", yscale="log")
    ax.set_title("orientation tracking error", fontsize="medium")
    legend(ax)
