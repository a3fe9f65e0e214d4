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


def _fresh(code: str, env_extra: dict[str, str] | None = None, path: str = "") -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYGLFW_LIBRARY", "MUJOCO_GL")}
    env.update(env_extra or {})
    if path:
        env["PYTHONPATH"] = os.pathsep.join([path, env.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def test_mujoco_imported_after_primitives_leaves_pyglfw_unrun_until_used():
    code = ("import sys, primitives, mujoco; from primitives import _startup; "
            "print(_startup.is_deferred('glfw'), 'cffi' in sys.modules, "
            "'pycparser' in sys.modules); import glfw; glfw.ERROR_REPORTING = 'ignore'; "
            "print(_startup.is_deferred('glfw')); print(glfw.get_version(), "
            "glfw.ERROR_REPORTING, _startup.is_deferred('glfw'), type(glfw).__name__)")
    lines = _fresh(code).splitlines()
    assert lines[:2] == ["True False False", "True"]  # `import glfw` runs nothing either
    plain = _fresh("import glfw; print(glfw.get_version(), glfw.ERROR_REPORTING)").split()
    version, reporting, deferred, kind = lines[2].rsplit(" ", 3)
    assert version == " ".join(plain[:-1]) and plain[-1] != "ignore"
    assert (reporting, deferred, kind) == ("ignore", "False", "module")  # the user's setting


def test_a_deferred_module_runs_once_however_many_threads_touch_it(tmp_path):
    (tmp_path / "slowmod.py").write_text(
        "import pathlib, time\n"
        f"pathlib.Path({str(tmp_path / 'runs')!r}).open('a').write('x')\n"
        "time.sleep(0.2)\n"
        "VALUE = 42\n")
    code = ("import sys, threading; from primitives import _startup\n"
            "assert _startup.defer('slowmod')\n"
            "import slowmod\n"
            "barrier, seen = threading.Barrier(6), []\n"
            "def read():\n"
            "    barrier.wait()\n"
            "    seen.append(slowmod.VALUE)\n"
            "ts = [threading.Thread(target=read) for _ in range(6)]\n"
            "[t.start() for t in ts]; [t.join() for t in ts]\n"
            "print(seen, _startup.is_deferred('slowmod'), _startup.defer('slowmod'))")
    assert _fresh(code, path=str(tmp_path)) == "[42, 42, 42, 42, 42, 42] False False"
    assert (tmp_path / "runs").read_text() == "x"


def test_a_deferred_module_that_fails_fails_as_an_import_and_again_on_retry(tmp_path):
    (tmp_path / "badmod.py").write_text("A = 1\nraise ImportError('no library here')\n")
    code = ("import sys; from primitives import _startup\n"
            "_startup.defer('badmod'); import badmod\n"
            "for _ in range(2):\n"
            "    try:\n"
            "        badmod.A\n"
            "    except ImportError as e:\n"
            "        ns = object.__getattribute__(badmod, '__dict__')  # vars() would run it\n"
            "        print(e, 'badmod' in sys.modules, 'A' in ns)\n")
    assert _fresh(code, path=str(tmp_path)).splitlines() == ["no library here False False"] * 2
