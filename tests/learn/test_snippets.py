"""The two snippets of the "Learning by trial" page run as written (the second on a real Ray).

The page is the single source: the snippets are read from ``docs/concepts/learning.rst``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[2] / "docs" / "concepts" / "learning.rst"


def _snippets() -> list[str]:
    pattern = r"\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)"
    return [re.sub(r"^   ", "", b, flags=re.M) for b in re.findall(pattern, PAGE.read_text())]


@pytest.fixture(scope="module")
def local_ray():
    try:
        import ray
    except ImportError:  # no silent skip: the suite needs the Ray extra
        pytest.fail("the Ray tests need Ray: pip install -e '.[dev]' (or '.[ray]')")
    ray.init(num_cpus=2, include_dashboard=False)
    yield ray
    ray.shutdown()


def _run(code: str, name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{PAGE.name}[{name}]", "exec"), {"__name__": name})  # noqa: S102


def test_the_page_has_both_snippets() -> None:
    assert len(_snippets()) == 2


def test_variable_impedance_via_point_snippet(tmp_path: Path,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    _run(_snippets()[0], "learning_snippet_1", tmp_path, monkeypatch)
    assert (tmp_path / "via-point.learn.npz").exists()


def test_ray_and_cma_snippet(local_ray, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _run(_snippets()[1], "learning_snippet_2", tmp_path, monkeypatch)
    assert local_ray.is_initialized()
