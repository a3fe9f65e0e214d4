"""Figures in the paper's layout (matplotlib, Agg-safe): DMP in blue, EDA in orange."""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from ._io import atomic_write

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .paper import Example, PaperRun

__all__ = ["COLORS", "example_figure", "save_figure", "stick_figure", "render_videos",
           "select_offscreen_gl"]

#: The paper's colours: DMP blue, EDA orange.
COLORS = {"dmp": "#1f77b4", "eda": "#ff7f0e"}


def _pyplot() -> Any:
    import matplotlib

    if "MPLBACKEND" not in os.environ and not os.environ.get("DISPLAY"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _link_points(run: PaperRun, q: np.ndarray) -> np.ndarray:
    """Base, joint and tip positions of a planar arm at ``q``, shape (n + 1, 3)."""
    from . import robots

    arm = robots.load(run.record.meta["robot"])
    names = [f"link{k}" for k in range(1, arm.dof + 1)] + ["ee"]
    return np.array([arm.forward_kinematics(q, frame=f) for f in names if f in arm.frames])


def stick_figure(ax: Axes, run: PaperRun, times: Sequence[float] | np.ndarray, color: str
                 ) -> None:
    """Draw the planar arm at the given times, fading from light to dark."""
    t = run.record.t
    for i, ti in enumerate(times):
        if len(t) == 0 or ti > t[-1]:
            continue
        k = int(np.searchsorted(t, ti))
        pts = _link_points(run, run.record.q[k])  # link1 starts at the base
        alpha = min(1.0, 0.2 + 0.8 * (i + 1) / len(times))
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=color, alpha=alpha, ms=3, lw=1.5)


def _traces(ax: Axes, run: PaperRun, color: str) -> None:
    t = run.record.t
    actual = run.actual
    dims = range(actual.shape[1]) if run.space == "joint" else range(2 if _planar(run) else 3)
    label = "q" if run.space == "joint" else "p"
    styles = ["-", "--", "-."]
    for j in dims:
        ax.plot(t, actual[:, j], styles[j % 3], color=color, lw=1.6,
                label=f"{label}{'xyz'[j] if label == 'p' else j + 1}")
        ax.plot(run.record.t, run.reference[: len(t), j], ":", color="k", lw=1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("q [rad]" if run.space == "joint" else "p [m]")
    ax.legend(loc="best", fontsize="x-small")


def _planar(run: PaperRun) -> bool:
    return str(run.record.meta.get("robot", "")).startswith("planar")


def _path(ax: Axes, run: PaperRun, color: str) -> None:
    p, ref = run.record.p, run.reference
    if run.space == "task":
        ax.plot(ref[:, 0], ref[:, 1], ":", color="k", lw=1.0)
    ax.plot(p[:, 0], p[:, 1], color=color, lw=1.6)
    if _planar(run):
        span = run.record.t[-1] if len(run.record.t) else 0.0
        stick_figure(ax, run, np.linspace(0.0, span, 6), color)
    if run.goal is not None and run.space == "task":
        ax.plot(run.goal[0], run.goal[1], "ks", ms=5)
    ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")


def _signals(ax: Axes, run: PaperRun, color: str) -> bool:
    t = run.record.t
    drew = False
    if "lam" in run.extra:
        ax.plot(t, run.extra["lam"], color=color, label="lambda")
        ax.plot(t, run.extra["energy"], "--", color="k", label="L_c [J]")
        ax.axhline(2.5, color="grey", lw=0.8)
        drew = True
    if "sigma_ratio" in run.extra:
        ax.plot(t, run.extra["sigma_ratio"], color=color, label="sigma_min/sigma_max")
        drew = True
    if drew:
        ax.set_xlabel("t [s]")
        ax.legend(loc="best", fontsize="x-small")
    return drew


def example_figure(example: Example, runs: Sequence[PaperRun]) -> Figure:
    """One figure per example: a column per variant; traces, path (with stick figures), signals.

    Parameters
    ----------
    example : primitives.paper.Example
        The example (for the title).
    runs : sequence of PaperRun
        Its runs, in the order of the columns.
    """
    plt = _pyplot()
    has_signals = any(("lam" in r.extra or "sigma_ratio" in r.extra) for r in runs)
    rows = 3 if has_signals else 2
    cols = max(1, len(runs))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.0 * rows), squeeze=False)
    for c, run in enumerate(runs):
        color = COLORS.get(run.approach, "k")
        title = run.variant + (" (stopped)" if run.record.stopped else "")
        axes[0, c].set_title(title, color=color, fontsize="medium")
        _traces(axes[0, c], run, color)
        _path(axes[1, c], run, color)
        if has_signals and not _signals(axes[2, c], run, color):
            axes[2, c].axis("off")
    fig.suptitle(example.title)
    fig.tight_layout()
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: int = 110) -> Path:
    """Save a figure atomically (PNG) and close it."""
    plt = _pyplot()
    try:
        return atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=dpi))
    finally:
        plt.close(fig)


def select_offscreen_gl() -> str | None:
    """Point ``MUJOCO_GL`` at an offscreen OpenGL that this machine has; return its name.

    Call it before MuJoCo is first imported (MuJoCo picks its backend then). A value the user
    set is kept. EGL is preferred, then OSMesa; with neither library installed nothing is set
    (naming a missing one would make ``import mujoco`` itself fail) and None is returned.
    """
    import ctypes.util

    if os.environ.get("MUJOCO_GL"):
        return os.environ["MUJOCO_GL"]
    for backend, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(library):
            os.environ["MUJOCO_GL"] = backend
            return backend
    return None


def render_videos(runs: Sequence[PaperRun], folder: Path, fps: int = 30) -> Iterator[str]:
    """Render each run offscreen with MuJoCo into ``folder/VARIANT.gif``; yields messages.

    Needs an offscreen OpenGL (``MUJOCO_GL=egl`` or ``osmesa``); without one each run is
    skipped with a message.
    """
    select_offscreen_gl()  # effective only if MuJoCo has not been imported yet
    try:
        import mujoco
        from PIL import Image
    except ImportError as exc:  # pragma: no cover
        yield f"video skipped: {exc}"
        return
    from . import robots

    for run in runs:
        arm = robots.load(run.record.meta["robot"])
        try:
            renderer = mujoco.Renderer(arm.mj_model, 240, 320)
        except Exception as exc:  # no OpenGL context: say so, do not fail the command
            yield f"video skipped for {run.variant}: no offscreen OpenGL ({exc})"
            return
        data = mujoco.MjData(arm.mj_model)
        step = max(1, int(round(1.0 / (fps * run.record.meta.get("dt", 1e-3)))))
        frames = []
        cam = mujoco.MjvCamera()
        cam.lookat[:] = [0.0, 1.0, 0.0] if _planar(run) else [0.3, 0.0, 0.4]
        cam.distance, cam.elevation, cam.azimuth = (6.0, -90.0, 90.0) if _planar(run) else (
            2.0, -20.0, 135.0)
        for q in run.record.q[::step]:
            data.qpos[:] = q
            mujoco.mj_forward(arm.mj_model, data)
            renderer.update_scene(data, camera=cam)
            frames.append(Image.fromarray(renderer.render()))
        renderer.close()
        path = folder / f"{run.variant}.gif"
        def write_gif(fh: IO[bytes], frames: list[Any] = frames) -> None:
            frames[0].save(fh, format="GIF", save_all=True, append_images=frames[1:],
                           duration=1000 // fps, loop=0)

        atomic_write(path, write_gif)
        yield f"video: {path}"
