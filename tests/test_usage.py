"""Every snippet of the docs' "Usage at a glance" page (the copy of USAGE.md) runs as written.

The page is the single source: the snippets are read from ``docs/usage.rst`` and executed, each
in a fresh temporary folder, so the documentation cannot drift from working code.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[1] / "docs" / "usage.rst"


def _blocks(language: str) -> list[str]:
    text = PAGE.read_text()
    pattern = rf"\.\. code-block:: {language}\n\n((?:(?:   .*)?\n)+)"
    blocks = [re.sub(r"^   ", "", b, flags=re.M) for b in re.findall(pattern, text)]
    assert blocks, f"no {language} code blocks found in {PAGE}"
    return blocks


PYTHON = _blocks("python")


def test_the_page_has_the_five_python_snippets_of_usage_md() -> None:
    assert len(PYTHON) == 5


@pytest.mark.parametrize("index", range(len(PYTHON)), ids=lambda i: f"snippet-{i + 1}")
def test_python_snippet_runs(index: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                             ) -> None:
    monkeypatch.chdir(tmp_path)
    code = compile(PYTHON[index], f"{PAGE.name}[snippet {index + 1}]", "exec")
    exec(code, {"__name__": f"usage_snippet_{index + 1}"})  # noqa: S102 - our own docs


def test_command_line_snippet_runs(tmp_path: Path) -> None:
    [bash] = _blocks("bash")
    commands = [line.split("#")[0].strip() for line in bash.splitlines()]
    commands = [c for c in commands if c]
    assert commands[0] == "primitives list"
    for command in commands:
        argv = shlex.split(command)
        if argv[:2] == ["primitives", "reproduce"] and len(argv) > 2 and argv[2].startswith("-"):
            continue  # every example: the suite checks each run in tests/paper instead
        argv += ["--no-figures", "--out", str(tmp_path / "out")] if "reproduce" in argv else []
        done = subprocess.run([sys.executable, "-m", "primitives", *argv[1:]],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "sequencing" / "dmp.npz").exists()
    assert (tmp_path / "out" / "redundancy" / "eda-sequence.npz").exists()
