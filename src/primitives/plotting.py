"""Drawing runs (matplotlib, Agg-safe): DMP in blue, EDA in orange.

This module draws records and arms; it knows nothing of the paper's examples (their figures,
built from these pieces, are :func:`primitives.paper.example_figure`), so that
:meth:`primitives.Record.plot` can use it from below the paper's floor.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from ._io import atomic_write
from .errors import InvalidParameterError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .paper import PaperRun
    from .robots.library import RobotArm
    from .simulation import Record

__all__ = ["COLORS", "plot_record", "save_figure", "stick_figure", "legend",
           "render_videos", "select_offscreen_gl"]

#: The paper's colours: DMP blue, EDA orange.
COLORS = {"dmp": "#1f77b4", "eda": "#ff7f0e"}


def _pyplot() -> Any:
    import matplotlib

    if "MPLBACKEND" not in os.environ and not os.environ.get("DISPLAY"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _link_points(arm: RobotArm, q: np.ndarray) -> np.ndarray:
    """Base, joint and tip positions of a planar arm at ``q``, shape (n + 1, 3)."""
    names = [f"link{k}" for k in range(1, arm.dof + 1)] + ["ee"]
    return np.array([arm.forward_kinematics(q, frame=f) for f in names])


def stick_figure(ax: Axes, run: PaperRun | Record, times: Sequence[float] | np.ndarray,
                 color: str, label: str | None = None, arm: RobotArm | None = None) -> None:
    """Draw the planar arm at the given times, fading from light to dark.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw (x, y in metres).
    run : PaperRun or Record
        The run (its record names the robot).
    times : sequence of float
        Times [s]; those after the end of the run are skipped.
    color : str
        Matplotlib colour.
    label : str, optional
        Legend entry shared by all the drawn postures (default "arm at t = a ... b s").
    arm : RobotArm, optional
        The arm the run simulated; by default the robot :func:`~primitives.robots.load` gives
        for the name the record holds (pass your own arm, which ``load`` does not know).
    """
    from . import robots

    record = run.record if hasattr(run, "record") else run
    if arm is None:
        arm = robots.load(record.meta["robot"])
    elif not isinstance(arm, robots.RobotArm):
        raise InvalidParameterError(f"arm must be a RobotArm; got {arm!r}")
    elif arm.dof != record.q.shape[1]:
        raise InvalidParameterError(f"arm has {arm.dof} joints, the run {record.q.shape[1]}")
    missing = [f for f in [f"link{k}" for k in range(1, arm.dof + 1)] + ["ee"]
               if f not in arm.frames]
    if missing:
        raise InvalidParameterError(
            f"stick_figure draws a planar arm whose links are frames link1 ... link{arm.dof} "
            f"and whose hand is 'ee' (as the bundled planar arms); {arm!r} has no {missing}")
    t = record.t
    times = [ti for ti in times if len(t) and ti <= t[-1]]
    if label is None and times:
        label = f"arm, t = {times[0]:g} ... {times[-1]:g} s"
    for i, ti in enumerate(times):
        k = min(int(np.searchsorted(t, ti)), len(t) - 1)
        pts = _link_points(arm, record.q[k])  # link1 starts at the base
        alpha = min(1.0, 0.2 + 0.8 * (i + 1) / len(times))
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=color, alpha=alpha, ms=3, lw=1.5, label=label)


def legend(ax: Axes, **kw: Any) -> None:
    """A legend with one entry per distinct label (repeated postures share one).

    With more than five entries it goes below the axes, in columns, so that it hides no data.
    """
    handles, labels = ax.get_legend_handles_labels()
    seen: dict[str, Any] = {}
    for h, lab in zip(handles, labels):
        seen.setdefault(lab, h)
    if not seen:
        return
    kw.setdefault("fontsize", "x-small")
    if len(seen) > 5 and "loc" not in kw:
        kw.update(loc="upper center", bbox_to_anchor=(0.5, -0.24), ncol=2, frameon=False)
    kw.setdefault("loc", "best")
    ax.legend(list(seen.values()), list(seen), **kw)


def _planar(run: PaperRun | Record) -> bool:
    record = run.record if hasattr(run, "record") else run
    return str(record.meta.get("robot", "")).startswith("planar")


def _reference_samples(reference: Any, t: np.ndarray) -> np.ndarray:
    """A trajectory, a constant or samples, as samples on ``t``, shape (m, d)."""
    if hasattr(reference, "position"):
        return np.asarray(reference.position(t), dtype=float).reshape(len(t), -1)
    ref = np.asarray(reference, dtype=float)
    if ref.ndim <= 1:
        return np.broadcast_to(ref.reshape(1, -1), (len(t), ref.size))
    if ref.shape[0] < len(t):
        raise InvalidParameterError(
            f"reference has {ref.shape[0]} samples; the record has {len(t)} ticks")
    return ref[: len(t)].reshape(len(t), -1)


def _time_panel(ax: Axes, t: np.ndarray, values: np.ndarray, symbol: str, unit: str,
                names: Sequence[str], ref: np.ndarray | None = None, ref_label: str = "") -> None:
    for j in range(values.shape[1]):
        line, = ax.plot(t, values[:, j], lw=1.5, label=f"${symbol}_{{{names[j]}}}$")
        if ref is not None:
            ax.plot(t, ref[:, j], ":", color=line.get_color(), lw=1.2,
                    label=f"{ref_label} ${symbol}_{{{names[j]}}}$")
    ax.set(xlabel="$t$ [s]", ylabel=f"${symbol}$ [{unit}]", xlim=(t[0], t[-1]))
    legend(ax, ncol=2 if values.shape[1] > 3 else 1)


def plot_record(record: Record, reference: Any = None, ax: Any = None, *,
                panels: Sequence[str] | None = None) -> Figure:
    """Plot any run: joint traces, the end-effector's path and traces, and the signals.

    Parameters
    ----------
    record : Record
        The run.
    reference : Trajectory or array_like, optional
        What the run should have followed: a trajectory (evaluated on ``record.t``), samples of
        shape (m, d) or a constant of shape (d,). With ``d`` equal to the number of joints it is
        drawn (dotted) over the joint traces, with ``d`` of 2 or 3 over the end-effector's
        coordinates [m]. By default the record's ``q_ref`` or ``p_ref`` signal, if any.
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        Draw there instead of a new figure: one axes gets the traces in the reference's space
        (joints when there is none); a sequence is filled in the order joints, end-effector
        path, end-effector traces, signals, as far as it goes.
    panels : sequence of str, optional
        Which panels, in order: ``"joints"``, ``"path"``, ``"ee"`` and signal names (default
        all of them).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into. A path whose z coordinate moves is drawn in 3-D.
    """
    plt = _pyplot()
    t, q = record.t, record.q
    n = q.shape[1]
    signals = dict(record.signals)
    if reference is None:
        reference = signals.get("q_ref", signals.get("p_ref"))
    ref = None if reference is None else _reference_samples(reference, t)
    space = None if ref is None else ("joint" if ref.shape[1] == n else "task")
    if ref is not None and space == "task" and ref.shape[1] not in (2, 3):
        raise InvalidParameterError(
            f"reference must have {n} columns (joints) or 2 or 3 (end-effector position); "
            f"got {ref.shape[1]}")
    p = record.frames.get("ee")
    extra = {k: np.asarray(v) for k, v in signals.items()
             if k not in ("q_ref", "p_ref", "dq_ref", "dp_ref") and np.asarray(v).ndim <= 2
             and np.asarray(v).size // max(len(t), 1) <= 7}
    every = ["joints"] + (["path", "ee"] if p is not None else []) + list(extra)
    explicit = panels is not None
    if panels is not None:
        unknown = [k for k in panels if k not in every]
        if unknown:
            from .errors import UnknownNameError

            raise UnknownNameError("panel", unknown[0], every)
        every = list(panels)
    chosen = every
    if ax is not None:
        axes = list(np.ravel(ax)) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
        if len(axes) == 1 and not explicit:
            chosen = ["ee" if space == "task" and p is not None else "joints"]
        fig = axes[0].figure
    else:
        cols = min(3, len(chosen))
        rows = -(-len(chosen) // cols)
        fig = plt.figure(figsize=(4.2 * cols, 3.3 * rows), layout="constrained")
        moving_z = p is not None and np.ptp(p[:, 2]) > 1e-6
        axes = []
        for i, name in enumerate(chosen):
            kw = {"projection": "3d"} if name == "path" and moving_z else {}
            axes.append(fig.add_subplot(rows, cols, i + 1, **kw))
    for name, a in zip(chosen, axes):
        if name == "joints":
            _time_panel(a, t, q, "q", "rad", [str(j + 1) for j in range(n)],
                        ref if space == "joint" else None, "reference")
        elif name == "ee":
            assert p is not None
            m = 3 if ref is None else ref.shape[1]
            _time_panel(a, t, p[:, :m], "p", "m", "xyz", ref if space == "task" else None,
                        "reference")
        elif name == "path":
            assert p is not None
            three_d = getattr(a, "name", "") == "3d"
            xyz = p.T if three_d else p[:, :2].T
            a.plot(*xyz, color=COLORS["dmp"], lw=1.5, label="end effector")
            a.plot(*xyz[:, :1], "o", color="k", ms=4, label="start")
            if space == "task" and ref is not None:
                r3 = np.hstack([ref, np.zeros((len(ref), 3 - ref.shape[1]))])
                rxyz = r3.T if three_d else r3[:, :2].T
                a.plot(*rxyz, ":", color="k", lw=1.2, label="reference")
            if _planar(record) and len(t) and not three_d:
                stick_figure(a, record, np.linspace(t[0], t[-1], 5), "0.5")
            a.set(xlabel="$x$ [m]", ylabel="$y$ [m]")
            if three_d:
                a.set_zlabel("$z$ [m]")
            else:
                a.set_aspect("equal", adjustable="datalim")
            legend(a)
        else:
            v = extra[name].reshape(len(t), -1)
            for j in range(v.shape[1]):
                a.plot(t, v[:, j], lw=1.5,
                       label=name if v.shape[1] == 1 else f"{name}[{j}]")
            a.set(xlabel="$t$ [s]", ylabel=_signal_label(name), xlim=(t[0], t[-1]))
            legend(a)
    return fig


#: Axis labels of the signals controllers report.
SIGNAL_LABELS = {"lambda": r"$\lambda$", "energy": r"$\mathcal{L}_c$ [J]",
                 "kinetic": r"$T$ [J]", "potential": r"$U$ [J]"}


def _signal_label(name: str) -> str:
    return SIGNAL_LABELS.get(name, name)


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


def __getattr__(name: str) -> Any:
    # Deprecated alias, kept for one release: example_figure moved to primitives.paper, which
    # draws on this module. The paper is found by name, at the call, so that this floor keeps no
    # import of the floor above it; the alias goes with the next release.
    if name == "example_figure":
        import importlib
        import warnings

        warnings.warn("primitives.plotting.example_figure is deprecated and will be removed in "
                      "the next release; use primitives.paper.example_figure",
                      DeprecationWarning, stacklevel=2)
        return importlib.import_module("primitives.paper").example_figure
    raise AttributeError(f"module 'primitives.plotting' has no attribute {name!r}")
