"""``primitives reproduce --out`` naming a place it cannot write: one line and a non-zero exit."""

from __future__ import annotations

from pathlib import Path

import pytest

from primitives.cli import main


@pytest.mark.parametrize("where, message", [
    ("a-file", "is an existing file"),
    ("a-file/below", "cannot write there"),
    ("folder/a-file-in-the-way", "is an existing file"),
])
def test_an_unwritable_out_is_one_line_and_exit_2(tmp_path: Path, where: str, message: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "a-file").write_text("keep me")
    (tmp_path / "folder").mkdir()
    (tmp_path / "folder" / "a-file-in-the-way").write_text("keep me too")
    out = tmp_path / where
    code = main(["reproduce", "joint-discrete:eda", "--no-figures", "--quiet", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"primitives: --out {out}: ") and message in err
    assert (tmp_path / "a-file").read_text() == "keep me"   # nothing was overwritten


def test_a_folder_that_turns_out_unwritable_mid_run_is_one_line_and_exit_1(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "joint-discrete").write_text("a file where the example's folder goes")
    code = main(["reproduce", "joint-discrete:eda", "--no-figures", "--quiet",
                 "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err and err.count("\n") == 1
    assert "joint-discrete" in err
