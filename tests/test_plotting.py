"""Figures and videos of the paper's runs."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from primitives import paper
from primitives.plotting import COLORS, example_figure, render_videos, save_figure


def test_example_figure_has_a_column_per_variant_in_the_papers_colours(get, tmp_path: Path
                                                                       ) -> None:
    ex = paper.example("unexpected-contact")
    runs = [get(ex.name, v) for v in ("dmp", "eda-modulated")]
    fig = example_figure(ex, runs)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == ["dmp", "eda-modulated"]
    colours = {ax.title.get_color() for ax in fig.axes if ax.get_title()}
    assert colours == {COLORS["dmp"], COLORS["eda"]}
    assert len(fig.axes) == 6  # traces, path, and the lambda/energy row
    path = save_figure(fig, tmp_path / "figure.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    mode = stat.S_IMODE(path.stat().st_mode)
    umask = os.umask(0)
    os.umask(umask)
    assert mode == 0o666 & ~umask           # written atomically, yet with ordinary permissions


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
