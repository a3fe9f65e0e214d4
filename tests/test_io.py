"""Files: loaders refuse everything that is not their own complete file; saves are atomic.

Every hostile file below is built by hand (zipfile + numpy's own npy writer), independently of
the code under test, and every loader must answer it with FileFormatError, never another
exception, and without allocating more than the file's size.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
import tracemalloc
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives import _io, dmp
from primitives.errors import FileFormatError, FileWriteError, MissingFileError, PrimitivesError

T = np.linspace(0.0, 1.0, 50)
FITTED = dmp.DMP.discrete(n_dims=2, n_basis=10).fit(T, np.c_[T**2, np.sin(T)])
QDMP = dmp.QuaternionDMP.discrete(n_basis=10)
LOADERS: dict[str, Callable[[Path], object]] = {
    "DMP": dmp.DMP.load, "QuaternionDMP": dmp.QuaternionDMP.load, "Record": pm.Record.load}


def _npy(a: np.ndarray) -> bytes:
    b = io.BytesIO()
    np.lib.format.write_array(b, np.asarray(a), allow_pickle=False)
    return b.getvalue()


def _zip(path: Path, entries: dict[str, bytes], compression: int = zipfile.ZIP_STORED) -> Path:
    with zipfile.ZipFile(path, "w", compression=compression) as zf:
        for name, data in entries.items():
            zf.writestr(name, data)
    return path


def _record(m: int = 5, n: int = 2, **signals: np.ndarray) -> pm.Record:
    t = np.arange(m) * 1e-3
    q = np.linspace(0, 1, m * n).reshape(m, n)
    return pm.Record(t, q, 2 * q, 3 * q, {"ee": np.ones((m, 3))}, {}, signals,
                     {"robot": "planar2", "dt": 1e-3, "stopped": None})


def _record_entries(**override: np.ndarray) -> dict[str, bytes]:
    rec = {"format": np.array("primitives.Record"), "version": np.array(1),
           "meta": np.array("{}"), "t": np.zeros(4), "q": np.zeros((4, 2)),
           "dq": np.zeros((4, 2)), "tau": np.zeros((4, 2))}
    rec.update(override)
    return {f"{k}.npy": _npy(v) for k, v in rec.items()}


def _refused(load: Callable[[Path], object], path: Path, pattern: str = "") -> FileFormatError:
    tracemalloc.start()
    try:
        with pytest.raises(FileFormatError, match=pattern) as info:
            load(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000 + 20 * path.stat().st_size, f"allocated {peak} bytes"
    return info.value


@pytest.mark.parametrize("loader", LOADERS)
def test_a_plain_np_save_file_is_refused(tmp_path: Path, loader: str) -> None:
    np.save(tmp_path / "a.npy", np.zeros(3))
    (tmp_path / "a.npy").rename(tmp_path / "a.npz")
    _refused(LOADERS[loader], tmp_path / "a.npz", "single array")


@pytest.mark.parametrize("loader", LOADERS)
def test_a_small_file_declaring_a_huge_array_is_refused_without_allocating(
        tmp_path: Path, loader: str) -> None:
    hdr = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        hdr, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)})
    path = _zip(tmp_path / "bomb.npz", {"weights.npy": hdr.getvalue() + b"\0" * 64,
                                        "t.npy": hdr.getvalue()})
    assert path.stat().st_size < 600
    _refused(LOADERS[loader], path, "declares shape")


@pytest.mark.parametrize("entries, pattern", [
    (_record_entries(meta=np.array(json.dumps([1, 2]))), "meta must be a JSON object"),
    (_record_entries(meta=np.array("{not json")), "meta is not JSON"),
    (_record_entries(meta=np.array(3.0)), "meta must be a JSON text"),
    (_record_entries(version=np.array(1.5)), "version must be an integer"),
    (_record_entries(version=np.array(1.0)), "version must be an integer"),
    (_record_entries(version=np.array("1")), "version must be an integer"),
    (_record_entries(version=np.array([1, 1])), "version must be an integer"),
    (_record_entries(version=np.array(2)), "format version 2"),
    (_record_entries(format=np.array(7)), "no format header"),
    (_record_entries(q=np.zeros((5, 2))), "'q' has 5 rows where 't' has 4"),
    (_record_entries(tau=np.zeros((4, 3))), "'tau'"),
    (_record_entries(t=np.zeros((4, 1))), "'t' must have shape"),
    (_record_entries(**{"frame:ee": np.zeros((4, 2))}), "'frame:ee'"),
    (_record_entries(**{"signal:x": np.zeros(3)}), "'signal:x' has 3 rows"),
    (_record_entries(q=np.array([["a", "b"]] * 4)), "'q' must be numeric"),
])
def test_record_files_with_a_wrong_header_or_table_are_refused(
        tmp_path: Path, entries: dict[str, bytes], pattern: str) -> None:
    _refused(pm.Record.load, _zip(tmp_path / "r.npz", entries), pattern)


def test_a_missing_array_a_compressed_entry_or_a_foreign_entry_is_refused(
        tmp_path: Path) -> None:
    entries = _record_entries()
    del entries["dq.npy"]
    _refused(pm.Record.load, _zip(tmp_path / "a.npz", entries), "lacks the array 'dq'")
    _refused(pm.Record.load, _zip(tmp_path / "b.npz", _record_entries(),
                                  zipfile.ZIP_DEFLATED), "compressed")
    _refused(pm.Record.load, _zip(tmp_path / "c.npz", {**_record_entries(), "x.txt": b"hi"}),
             "not an array")
    hdr = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        hdr, {"descr": "|O", "fortran_order": False, "shape": (1,)})
    objects = hdr.getvalue() + b"\0" * 8
    _refused(pm.Record.load, _zip(tmp_path / "d.npz", {**_record_entries(), "x.npy": objects}),
             "objects are never read")


def test_a_missing_file_is_ours_and_a_file_not_found_error(tmp_path: Path) -> None:
    for load in LOADERS.values():
        with pytest.raises(MissingFileError, match="no such file") as info:
            load(tmp_path / "nothing.npz")
        assert isinstance(info.value, FileNotFoundError)
        with pytest.raises(MissingFileError, match="folder"):
            load(tmp_path)


def test_a_signal_named_like_a_frame_reads_back_as_a_signal(tmp_path: Path) -> None:
    rec = _record(**{"frame:tool": np.arange(5.0), "rotation:x": np.ones(5), "p": np.ones(5)})
    back = pm.Record.load(rec.save(tmp_path / "r.npz"))
    assert set(back.frames) == {"ee"}
    assert set(back.rotations) == set()
    assert set(back.signals) == {"frame:tool", "rotation:x", "p"}
    np.testing.assert_array_equal(back.signals["frame:tool"], np.arange(5.0))
    np.testing.assert_array_equal(back.frames["ee"], rec.frames["ee"])


def test_a_record_round_trips_exactly(tmp_path: Path) -> None:
    rec = _record(**{"lambda": np.linspace(0, 1, 5), "saturated": np.zeros(5, dtype=bool)})
    back = pm.Record.load(rec.save(tmp_path / "r.npz"))
    for name in ("t", "q", "dq", "tau"):
        np.testing.assert_array_equal(getattr(back, name), getattr(rec, name))
    np.testing.assert_array_equal(back.signals["saturated"], rec.signals["saturated"])
    assert dict(back.meta) == dict(rec.meta)


# --- atomic saves ---------------------------------------------------------------------------
_KILLED_SAVE = """
import os, signal, sys
from primitives import _io
def write(fh):
    fh.write(b"x" * 8_000_000)
    fh.flush()
    os.kill(os.getpid(), signal.SIGKILL)   # killed in the middle of the save
_io.atomic_write(sys.argv[1], write)
"""


def _killed_save(path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(Path(pm.__file__).parents[1])}
    proc = subprocess.run([sys.executable, "-c", _KILLED_SAVE, str(path)], env=env,
                          capture_output=True, timeout=60)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()


def test_a_killed_save_keeps_the_old_file_and_the_next_save_removes_its_leftover(
        tmp_path: Path) -> None:
    path = FITTED.save(tmp_path / "reach.npz")
    before = path.read_bytes()
    _killed_save(path)
    assert path.read_bytes() == before                     # the old file, intact
    left = [p for p in tmp_path.iterdir() if p != path]
    assert len(left) == 1
    assert left[0].name.startswith("reach.npz.incomplete-") and not left[0].name.startswith(".")
    assert left[0].stat().st_size == 8_000_000             # visible, and named for what it is
    FITTED.save(path)                                       # the next save of that path
    assert sorted(tmp_path.iterdir()) == [path]
    dmp.DMP.load(path)


def test_cleanup_spares_live_writers_other_targets_and_foreign_files(tmp_path: Path) -> None:
    target = tmp_path / "run.npz"
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        host = _io._host()
        ours_live = tmp_path / f"run.npz.incomplete-{host}-{live.pid}-abc.tmp"
        ours_old = tmp_path / f"run.npz.incomplete-{host}-{live.pid}-old.tmp"
        other_host = tmp_path / "run.npz.incomplete-elsewhere-1-abc.tmp"
        other_target = tmp_path / f"walk.npz.incomplete-{host}-999999999-abc.tmp"
        foreign = [tmp_path / "run.npz.backup", tmp_path / "run.npz.incomplete-notes.tmp"]
        for p in (ours_live, ours_old, other_host, other_target, *foreign):
            p.write_bytes(b"x")
        old = time.time() - 2 * _io.STALE_AGE
        os.utime(ours_old, (old, old))
        removed = _io.clean_stale_temporaries(target)
        assert removed == [ours_old]
        for p in (ours_live, other_host, other_target, *foreign):
            assert p.exists()
    finally:
        live.kill()
        live.wait()
    assert _io.clean_stale_temporaries(target) == [ours_live]   # its writer is gone now


def test_saving_over_a_symlink_replaces_the_link_and_keeps_its_target(tmp_path: Path) -> None:
    target = FITTED.save(tmp_path / "original.npz")
    before = target.read_bytes()
    link = tmp_path / "latest.npz"
    link.symlink_to(target)
    other = dmp.DMP.discrete(n_dims=2, n_basis=5).fit(T, np.c_[T, T])
    other.save(link)
    assert not link.is_symlink() and link.is_file()
    assert target.read_bytes() == before
    assert dmp.DMP.load(link).n_basis == 5 and dmp.DMP.load(target).n_basis == 10


def test_unwritable_places_are_our_error_and_leave_nothing(tmp_path: Path) -> None:
    with pytest.raises(FileWriteError, match="no-such-folder") as info:
        FITTED.save(tmp_path / "no-such-folder" / "x.npz")
    assert isinstance(info.value, OSError) and isinstance(info.value, PrimitivesError)
    (tmp_path / "folder.npz").mkdir()
    with pytest.raises(FileWriteError, match="it is a folder"):
        _record().save(tmp_path / "folder.npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.npz"]


@pytest.mark.parametrize("path", [123, None, b"run.npz", ["run.npz"]])
def test_a_path_that_is_not_a_path_is_refused_by_name(path: object) -> None:
    # an int would otherwise be taken as an open file descriptor by os.stat
    from primitives.errors import InvalidParameterError

    for load in LOADERS.values():
        with pytest.raises(InvalidParameterError, match="path must be a file path"):
            load(path)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="path must be a file path"):
        FITTED.save(path)  # type: ignore[arg-type]
