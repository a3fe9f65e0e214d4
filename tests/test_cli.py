"""The command line: list, reproduce, bad names, interruption."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from primitives import cli, paper


def test_list_names_every_example_and_variant(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    for name, ex in paper.EXAMPLES.items():
        assert name in out
        for v in ex.variants:
            assert v in out


def test_help_answers_without_importing_the_backends() -> None:
    code = ("import sys, primitives.cli as c\n"
            "try:\n    c.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "assert 'mujoco' not in sys.modules and 'pinocchio' not in sys.modules\n"
            "assert 'matplotlib' not in sys.modules\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


def test_import_is_cheap() -> None:
    code = ("import sys, primitives\n"
            "heavy = {'mujoco', 'pinocchio', 'matplotlib', 'scipy'} & set(sys.modules)\n"
            "assert not heavy, heavy\n"
            "assert primitives.__version__\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


def test_reproduce_writes_data_figure_and_summary(tmp_path: Path) -> None:
    assert cli.main(["reproduce", "sequencing:eda", "--out", str(tmp_path), "--quiet"]) == 0
    data = np.load(tmp_path / "sequencing" / "eda.npz", allow_pickle=False)
    for key in ("t", "q", "dq", "p", "p_ref"):
        assert key in data.files
    n = data["t"].shape[0]
    assert data["q"].shape == (n, 2) and data["p"].shape == (n, 3) and data["p_ref"].shape == (n, 3)
    assert (tmp_path / "sequencing" / "figure.png").stat().st_size > 10_000
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["complete"] is True
    [row] = summary["runs"]
    assert row["example"] == "sequencing" and row["final_error"] < 1e-2
    assert "| sequencing | eda |" in (tmp_path / "summary.md").read_text()


def test_reproduce_with_a_bad_name_lists_the_valid_ones(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["reproduce", "sequencng", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unknown example 'sequencng'" in err and "sequencing" in err and "redundancy" in err
    assert cli.main(["reproduce", "sequencing:pd", "--out", str(tmp_path)]) == 2
    assert "'eda'" in capsys.readouterr().err


def test_interrupted_reproduce_keeps_the_finished_runs(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    real = paper.run
    calls = []

    def run_then_interrupt(name: str, variant: str) -> paper.PaperRun:
        calls.append(variant)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(name, variant)

    monkeypatch.setattr(paper, "run", run_then_interrupt)
    code = cli.main(["reproduce", "redundancy:eda", "redundancy:eda-sequence", "--out",
                     str(tmp_path), "--no-figures", "--quiet"])
    assert code == 130
    assert (tmp_path / "redundancy" / "eda.npz").exists()
    assert not (tmp_path / "redundancy" / "eda-sequence.npz").exists()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["complete"] is False and len(summary["runs"]) == 1
    assert not [p for p in tmp_path.rglob("*.tmp")]


def test_a_failing_run_is_reported_and_the_others_still_run(tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    real = paper.run

    def sometimes_broken(name: str, variant: str) -> paper.PaperRun:
        if variant == "eda":
            raise RuntimeError("broken on purpose")
        return real(name, variant)

    monkeypatch.setattr(paper, "run", sometimes_broken)
    code = cli.main(["reproduce", "redundancy:eda", "redundancy:eda-sequence", "--out",
                     str(tmp_path), "--no-figures", "--quiet"])
    assert code == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert [r["variant"] for r in summary["runs"]] == ["eda", "eda-sequence"]
    assert "broken on purpose" in summary["runs"][0]["stopped"]
    assert (tmp_path / "redundancy" / "eda-sequence.npz").exists()


def test_a_partial_rerun_merges_into_the_summary(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    args = ["--out", str(tmp_path), "--no-figures", "--quiet"]
    assert cli.main(["reproduce", "sequencing:eda", *args]) == 0
    first = json.loads((tmp_path / "summary.json").read_text())["runs"][0]
    assert cli.main(["reproduce", "joint-discrete:eda", *args]) == 0
    rows = json.loads((tmp_path / "summary.json").read_text())["runs"]
    # both kept, in the order of `primitives list`; the earlier row unchanged
    assert [(r["example"], r["variant"]) for r in rows] == [("joint-discrete", "eda"),
                                                            ("sequencing", "eda")]
    assert rows[1] == first
    md = (tmp_path / "summary.md").read_text()
    assert "| joint-discrete | eda |" in md and "| sequencing | eda |" in md
    assert "Key:" in md and "virtual trajectory" in md      # the columns are explained
    # a rerun replaces its row, and a failed rerun removes the data it would have replaced
    real = paper.run

    def broken(name: str, variant: str) -> paper.PaperRun:
        if name == "joint-discrete":
            raise RuntimeError("broken on purpose")
        return real(name, variant)

    monkeypatch.setattr(paper, "run", broken)
    assert (tmp_path / "joint-discrete" / "eda.npz").exists()
    assert cli.main(["reproduce", "joint-discrete:eda", *args]) == 1
    rows = json.loads((tmp_path / "summary.json").read_text())["runs"]
    assert len(rows) == 2 and "broken on purpose" in rows[0]["stopped"]
    assert not (tmp_path / "joint-discrete" / "eda.npz").exists()
