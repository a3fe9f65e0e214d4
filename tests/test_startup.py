"""``import primitives`` spares pyGLFW its library search, and loads the library it would pick."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytest.importorskip("glfw")


def _glfw_library(prelude: str) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYGLFW_LIBRARY", "MUJOCO_GL")}
    code = prelude + "import glfw.library as L; print(os.path.realpath(L.glfw._name))"
    out = subprocess.run([sys.executable, "-c", "import os; " + code], env=env, check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def test_the_same_glfw_library_is_loaded_with_and_without_primitives():
    searched = _glfw_library("")  # pyGLFW's own search, version checks in subprocesses
    from primitives import _startup

    check = "" if _startup._other_glfw() else "assert os.environ.get('PYGLFW_LIBRARY'); "
    named = _glfw_library("import primitives; " + check)
    assert named == searched


def test_an_explicit_choice_is_left_alone(monkeypatch):
    from primitives import _startup

    monkeypatch.setenv("MUJOCO_GL", "egl")
    monkeypatch.delenv("PYGLFW_LIBRARY", raising=False)
    _startup.prefer_bundled_glfw()
    assert "PYGLFW_LIBRARY" not in os.environ
    monkeypatch.delenv("MUJOCO_GL")
    monkeypatch.setenv("PYGLFW_LIBRARY", "/somewhere/libglfw.so")
    _startup.prefer_bundled_glfw()
    assert os.environ["PYGLFW_LIBRARY"] == "/somewhere/libglfw.so"
