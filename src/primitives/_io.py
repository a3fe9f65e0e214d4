"""Plain, versioned, atomic ``.npz`` files: nothing pickled, never half-written."""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from .errors import FileFormatError

__all__ = ["atomic_savez", "atomic_write_text", "load_npz"]


def atomic_savez(path: str | os.PathLike[str], kind: str, version: int,
                 arrays: dict[str, np.ndarray], meta: dict[str, Any] | None = None) -> Path:
    """Write ``arrays`` to ``path`` as an uncompressed npz, atomically.

    The file is written to a temporary file in the same folder and renamed over ``path`` only
    when complete, so an interrupted save leaves any previous file intact.

    Parameters
    ----------
    path : path-like
        Destination; ``.npz`` is appended when missing.
    kind : str
        What the file holds (checked on load), e.g. ``"primitives.Record"``.
    version : int
        Format version of ``kind`` (checked on load).
    arrays : dict of str to ndarray
        Plain numeric arrays.
    meta : dict, optional
        JSON-serialisable metadata.
    """
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    header = {"kind": kind, "version": int(version), "meta": meta or {}}
    payload = {k: np.asarray(v) for k, v in arrays.items()}
    for k, v in payload.items():
        if v.dtype == object:
            raise TypeError(f"array {k!r} has dtype object; only plain arrays are saved")
    payload["__header__"] = np.array(json.dumps(header))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_npz(path: str | os.PathLike[str], kind: str, version: int
             ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read a file written by :func:`atomic_savez`; never unpickles anything.

    Returns
    -------
    arrays : dict of str to ndarray
    meta : dict

    Raises
    ------
    FileNotFoundError
        No such file.
    FileFormatError
        Not such a file, truncated, of another kind, or of another format version.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except FileNotFoundError:
        raise
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError) as exc:
        raise FileFormatError(f"{path} is not a readable {kind} file ({exc})") from exc
    try:
        header = json.loads(str(arrays.pop("__header__")))
    except (KeyError, ValueError) as exc:
        raise FileFormatError(f"{path} has no primitives header; not a {kind} file") from exc
    if header.get("kind") != kind:
        raise FileFormatError(f"{path} holds a {header.get('kind')!r}, not a {kind!r}")
    if header.get("version") != version:
        raise FileFormatError(
            f"{path} has format version {header.get('version')!r}; this version of primitives "
            f"reads version {version}"
        )
    return arrays, header.get("meta", {})


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically (temporary file in the same folder, then rename)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
