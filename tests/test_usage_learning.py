"""Every snippet of "Usage at a glance, part 2" (``docs/usage_learning.rst``) runs as written.

The page is the single source: the snippets are read from it and executed, each in a fresh
temporary folder. A snippet whose API has not landed yet is a *strict* expected failure, and
whether it is expected to fail is computed from the library itself: the moment the feature
exists the mark disappears and the snippet must pass. The Ray snippet runs in a subprocess, so
that Ray's workers and its global state never enter the pytest process.
"""

from __future__ import annotations

import importlib.util
import inspect
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import primitives as pm

PAGE = Path(__file__).resolve().parents[1] / "docs" / "usage_learning.rst"
FIRST = 7  # the page continues the numbering of docs/usage.rst


def _blocks() -> list[str]:
    pattern = r"\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)"
    blocks = [re.sub(r"^   ", "", b, flags=re.M) for b in re.findall(pattern, PAGE.read_text())]
    assert blocks, f"no python code blocks found in {PAGE}"
    return blocks


PYTHON = _blocks()

HAS_FIT_MANY = hasattr(pm.dmp.DMP, "fit_many")
HAS_LEARN = importlib.util.find_spec("primitives.learn") is not None
HAS_PLOT_REFERENCE = "reference" in inspect.signature(pm.simulation.Record.plot).parameters

# snippet number -> (the feature is there, what is missing and where it comes from)
NEEDS = {
    7: (HAS_FIT_MANY, "needs DMP.fit_many from branch dmplearn"),
    8: (HAS_LEARN, "needs primitives.learn from branch learn"),
    9: (HAS_LEARN, "needs primitives.learn from branch learn"),
    10: (HAS_PLOT_REFERENCE, "needs Record.plot(reference=...) from branch figures"),
}


def _param(number: int) -> object:
    present, reason = NEEDS[number]
    # raises=AttributeError: while the feature is missing, the snippet must get as far as the
    # missing name (snippet 7 checks its whole ProMP half first) and fail there, nowhere else
    marks = [] if present else [pytest.mark.xfail(strict=True, raises=AttributeError,
                                                   reason=reason)]
    return pytest.param(number, marks=marks, id=f"snippet-{number}")


def _snippet(number: int) -> str:
    return PYTHON[number - FIRST]


def test_the_page_has_the_four_python_snippets() -> None:
    assert len(PYTHON) == 4
    assert "fit_many" in _snippet(7) and "ProMP" in _snippet(7)
    assert 'executor="processes"' in _snippet(8)
    assert "ray.init(num_cpus=2)" in _snippet(9) and "ray.shutdown()" in _snippet(9)
    assert "sim.push(" in _snippet(10) and "run.plot(reference=" in _snippet(10)


@pytest.mark.parametrize("number", [_param(n) for n in (7, 8, 10)])
def test_python_snippet_runs(number: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                             ) -> None:
    monkeypatch.chdir(tmp_path)
    code = compile(_snippet(number), f"{PAGE.name}[snippet {number}]", "exec")
    exec(code, {"__name__": f"usage_snippet_{number}"})  # noqa: S102 - our own docs
    written = {7: [], 8: ["via-point.learn.npz"], 10: ["push.png"]}[number]
    for name in written:
        assert (tmp_path / name).stat().st_size > 0


_CHILD = textwrap.dedent("""
    import runpy, sys, traceback
    try:
        runpy.run_path(sys.argv[1], run_name="usage_snippet_9")
    except BaseException as exc:
        traceback.print_exc()
        print("SNIPPET-ERROR:" + type(exc).__name__, file=sys.stderr)
        try:  # never leave a local Ray running behind a failed snippet
            import ray
            ray.shutdown()
        except Exception:
            pass
        sys.exit(1)
""")


@pytest.mark.parametrize("number", [_param(9)])
def test_ray_snippet_runs_on_a_real_local_ray(number: int, tmp_path: Path) -> None:
    if importlib.util.find_spec("ray") is None:  # no silent skip: the suite needs Ray
        pytest.fail("snippet 9 needs Ray: pip install -e '.[dev]'")
    script = tmp_path / "snippet_9.py"
    script.write_text(_snippet(number))
    done = subprocess.run([sys.executable, "-c", _CHILD, str(script)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)
    if done.returncode != 0:
        if "SNIPPET-ERROR:AttributeError" in done.stderr:
            raise AttributeError(done.stderr[-3000:])
        pytest.fail(f"snippet {number} failed:\n{done.stderr[-3000:]}")
