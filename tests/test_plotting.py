"""Figures and videos of the paper's runs."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives import paper
from primitives.plotting import COLORS, render_videos, save_figure


def _artists(ax) -> list:
    return list(ax.lines) + list(ax.patches) + list(ax.collections) + list(ax.images)


def _check_readable(fig) -> None:
    """No empty axes, no collapsed axes, every line in its axes' legend."""
    fig.canvas.draw()
    assert fig.axes
    for ax in fig.axes:
        assert _artists(ax), f"empty axes {ax.get_title()!r}"
        box = ax.get_position()
        assert box.width > 0.05 and box.height > 0.05, f"collapsed axes {ax.get_title()!r}"
        if ax.name != "3d":
            x0, x1 = ax.get_xlim()
            y0, y1 = ax.get_ylim()
            assert x1 > x0 and y1 > y0
        leg = ax.get_legend()
        assert leg is not None, f"axes {ax.get_title()!r} has no legend"
        shown = {t.get_text() for t in leg.get_texts()}
        for line in ax.lines:
            assert not line.get_label().startswith("_"), f"unlabelled line in {ax.get_title()!r}"
            assert line.get_label() in shown
        assert ax.get_xlabel() and (ax.name == "3d" or ax.get_ylabel())


@pytest.mark.parametrize("name", list(paper.EXAMPLES))
def test_every_example_figure_is_readable(get, name: str) -> None:
    ex = paper.example(name)
    fig = paper.example_figure(ex, [get(name, v) for v in ex.variants])
    _check_readable(fig)
    # time axes that are compared share their range: the longest run's
    end = max(get(name, v).record.t[-1] for v in ex.variants)
    for ax in fig.axes:
        if ax.get_xlabel().startswith("$t$"):
            assert ax.get_xlim() == pytest.approx((0.0, end))
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_a_partial_set_of_runs_leaves_no_empty_slot(get) -> None:
    ex = paper.example("unexpected-contact")
    fig = paper.example_figure(ex, [get(ex.name, "dmp")])
    _check_readable(fig)
    titles = [ax.get_title() for ax in fig.axes]
    assert not any("EDA" in t or "lambda" in t for t in titles)
    assert all(ax.get_title().startswith(("(A)", "(B)", "(D)")) for ax in fig.axes)


def test_contact_figure_draws_the_box_and_the_moment_of_contact(get) -> None:
    from matplotlib.patches import Rectangle

    ex = paper.example("unexpected-contact")
    fig = paper.example_figure(ex, [get(ex.name, v) for v in ex.variants])
    scenes = [ax for ax in fig.axes if "contact" in ax.get_title()]
    assert len(scenes) == 2
    for ax in scenes:
        boxes = [p for p in ax.patches if isinstance(p, Rectangle)]
        assert len(boxes) == 2  # where it stands, and where it has slid to
        # the box of the model: a 0.2 m square centred at (0, 1.2)
        assert boxes[0].get_xy() == pytest.approx((-0.1, 1.1))
        assert boxes[0].get_width() == pytest.approx(0.2)
        assert any("arm at contact" in line.get_label() for line in ax.lines)
    # lambda and L_c on their own, labelled axes
    ylabels = [ax.get_ylabel() for ax in fig.axes]
    assert r"$\lambda$" in ylabels and r"$\mathcal{L}_c$ [J]" in ylabels
    # the DMP meets the box earlier than the EDA (t0 = 0 against 0.3 s)
    (tc_dmp,), (tc_eda,) = [[float(line.get_label().split("= ")[1].split()[0])
                             for line in ax.lines if "arm at contact" in line.get_label()]
                            for ax in scenes]
    assert 0.3 < tc_dmp < tc_eda < 1.0


def test_obstacle_figure_draws_the_obstacle_and_overlays_the_paths(get) -> None:
    from matplotlib.patches import Circle

    from primitives.paper.obstacle_avoidance import OBSTACLE

    ex = paper.example("obstacle-avoidance")
    fig = paper.example_figure(ex, [get(ex.name, v) for v in ex.variants])
    paths = fig.axes[0]
    [circle] = [p for p in paths.patches if isinstance(p, Circle)]
    assert circle.center == pytest.approx(tuple(OBSTACLE[:2]))
    labels = [line.get_label() for line in paths.lines]
    assert {"DMP", "EDA", "minimum-jerk plan"} <= set(labels)
    assert any("start" in lab for lab in labels)
    # the dotted plan is the straight minimum-jerk path from p_i to the goal, not a rollout
    [plan] = [line for line in paths.lines if line.get_label() == "minimum-jerk plan"]
    assert np.allclose(plan.get_xdata(), 0.0, atol=1e-6)


def test_singularity_markers_where_the_paper_puts_them(get) -> None:
    ex = paper.example("task-discrete")
    fig = paper.example_figure(ex, [get(ex.name, v) for v in ex.variants])
    [ax] = [a for a in fig.axes if "sigma" in a.get_ylabel()]
    [marks] = [line for line in ax.lines if "passes the singularity" in line.get_label()]
    # the paper: "near t = 1.0 and t = 2.4"
    assert marks.get_xdata() == pytest.approx([1.0, 2.4], abs=0.1)


def test_goal_changes_are_marked(get) -> None:
    for name, variants in (("sequencing", ("dmp", "eda")),
                           ("redundancy", ("dmp-sequence", "eda-sequence"))):
        ex = paper.example(name)
        fig = paper.example_figure(ex, [get(name, v) for v in ex.variants])
        labels = {line.get_label() for ax in fig.axes for line in ax.lines}
        assert {r"$\mathbf{g}_{old}$", r"$\mathbf{g}_{new}$"} <= labels
        t_g = sorted(lab for lab in labels if lab.startswith("$t_g$"))
        assert [lab.split("(")[1].split(")")[0] for lab in t_g] == sorted(variants)


def test_pose_figure_shows_the_3d_path_and_the_orientation(get) -> None:
    ex = paper.example("pose")
    fig = paper.example_figure(ex, [get(ex.name, v) for v in ex.variants])
    [three_d] = [ax for ax in fig.axes if ax.name == "3d"]
    z = np.concatenate([line.get_data_3d()[2] for line in three_d.lines])
    assert np.ptp(z) > 1e-3                      # the Panda's z motion is drawn
    assert sum("deg" in ax.get_ylabel() for ax in fig.axes) >= 3
    # the orientation turns by 90 degrees, as the setup says
    [angle] = [ax for ax in fig.axes if "goal orientation" in ax.get_ylabel()]
    ref = next(line for line in angle.lines if line.get_label() == "reference orientation")
    assert ref.get_ydata()[0] == pytest.approx(90.0, abs=0.5)


def test_discrete_rhythmic_shows_the_nested_goal(get) -> None:
    ex = paper.example("discrete-rhythmic")
    fig = paper.example_figure(ex, [get(ex.name, v) for v in ex.variants])
    labels = [line.get_label() for ax in fig.axes for line in ax.lines]
    assert sum("step goal" in lab for lab in labels) == 4  # q1, q2, x, y
    assert sum("filtered goal" in lab for lab in labels) == 4


def test_example_figure_in_the_papers_colours(get, tmp_path: Path) -> None:
    ex = paper.example("unexpected-contact")
    runs = [get(ex.name, v) for v in ("dmp", "eda-modulated")]
    fig = paper.example_figure(ex, runs)
    colours = {ax.title.get_color() for ax in fig.axes if ax.get_title().startswith("(")}
    assert {COLORS["dmp"], COLORS["eda"]} <= colours
    path = save_figure(fig, tmp_path / "figure.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    mode = stat.S_IMODE(path.stat().st_mode)
    umask = os.umask(0)
    os.umask(umask)
    assert mode == 0o666 & ~umask           # written atomically, yet with ordinary permissions


# --- plotting any run -------------------------------------------------------------------
def test_record_plot_takes_a_joint_reference_trajectory(get) -> None:
    run = get("joint-discrete", "eda")
    fig = run.record.plot(reference=run.reference)
    _check_readable(fig)
    [joints] = [ax for ax in fig.axes if ax.get_ylabel() == "$q$ [rad]"]
    refs = [line for line in joints.lines if line.get_label().startswith("reference")]
    assert len(refs) == 2 and np.allclose(refs[0].get_ydata(), run.reference[:, 0])


def test_record_plot_of_a_3d_run_with_a_constant_task_reference(get) -> None:
    run = get("pose", "eda")
    goal = run.goal
    fig = run.record.plot(reference=goal)
    _check_readable(fig)
    [three_d] = [ax for ax in fig.axes if ax.name == "3d"]
    assert np.ptp(three_d.lines[0].get_data_3d()[2]) > 1e-3
    [ee] = [ax for ax in fig.axes if ax.get_ylabel() == "$p$ [m]"]
    refs = [line for line in ee.lines if line.get_label().startswith("reference")]
    assert [line.get_ydata()[0] for line in refs] == pytest.approx(list(goal))


def test_record_plot_honours_ax_and_puts_signals_on_their_own_axes(get) -> None:
    import matplotlib.pyplot as plt

    run = get("unexpected-contact", "eda-modulated")
    fig, ax = plt.subplots()
    assert run.record.plot(reference=run.reference, ax=ax) is fig
    assert fig.axes == [ax] and ax.get_ylabel() == "$p$ [m]"   # a task reference: p(t)
    fig = run.record.plot()
    ylabels = [a.get_ylabel() for a in fig.axes]
    assert r"$\lambda$" in ylabels and r"$\mathcal{L}_c$ [J]" in ylabels
    _check_readable(fig)
    plt.close("all")


def test_record_plot_rejects_a_reference_of_the_wrong_shape(get) -> None:
    from primitives.errors import InvalidParameterError

    run = get("redundancy", "eda")          # five joints
    with pytest.raises(InvalidParameterError, match="reference must have 5 columns"):
        run.record.plot(reference=np.zeros(4))


def test_videos_are_rendered_offscreen_or_skipped_with_a_message(get, tmp_path: Path) -> None:
    run = get("sequencing", "eda")
    [message] = list(render_videos([run], tmp_path, fps=5))
    if message.startswith("video:"):
        gif = tmp_path / "eda.gif"
        assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    else:
        assert message.startswith("video skipped") and "OpenGL" in message


def test_offscreen_gl_is_only_named_when_its_library_exists(monkeypatch) -> None:
    import ctypes.util

    from primitives.plotting import select_offscreen_gl

    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: None)
    assert select_offscreen_gl() is None and "MUJOCO_GL" not in os.environ
    monkeypatch.setattr(ctypes.util, "find_library",
                        lambda name: "libOSMesa.so" if name == "OSMesa" else None)
    assert select_offscreen_gl() == "osmesa" and os.environ["MUJOCO_GL"] == "osmesa"
    monkeypatch.setenv("MUJOCO_GL", "glfw")        # the user's choice is kept
    assert select_offscreen_gl() == "glfw"


def test_a_stick_figure_draws_the_arm_it_is_given_not_the_loaded_one_of_its_name() -> None:
    import matplotlib.pyplot as plt

    from primitives.errors import UnknownNameError
    from primitives.plotting import stick_figure

    stock = pm.robots.load("planar2")
    mine = pm.robots.RobotArm("my-planar", stock.model, stock.mj_model, [0.4, 0.9])
    run = mine.simulation().run(pm.eda.JointImpedance(50.0, 5.0, [0.6, 0.5]), 0.2)
    fig, ax = plt.subplots()
    try:
        with pytest.raises(UnknownNameError, match="my-planar"):
            stick_figure(ax, run, [0.1], "k")  # load() does not know the name: said so
        stick_figure(ax, run, [0.0, float(run.t[-1])], "k", arm=mine)
        k = len(run.t) - 1
        tip = ax.lines[-1].get_xydata()[-1]
        np.testing.assert_allclose(tip, mine.forward_kinematics(run.q[k])[:2], atol=1e-12)
        with pytest.raises(pm.errors.InvalidParameterError, match="arm has 7 joints"):
            stick_figure(ax, run, [0.1], "k", arm=pm.robots.load("panda"))
        with pytest.raises(pm.errors.InvalidParameterError, match="arm must be a RobotArm"):
            stick_figure(ax, run, [0.1], "k", arm="planar2")  # type: ignore[arg-type]
        urdf = pm.robots.example_robot_data_path() / "asr_twodof_description/urdf/TwoDofs.urdf"
        other = pm.robots.from_urdf(urdf, "Link2", torque_limits=[1.0, 1.0])
        with pytest.raises(pm.errors.InvalidParameterError, match=r"has no \['link1'"):
            stick_figure(ax, run, [0.1], "k", arm=other)  # not one point, silently
    finally:
        plt.close(fig)
