"""Plain, versioned, atomic files: nothing pickled, never half-written.

An ``.npz`` file written here is self-describing: besides the data arrays it holds ``format``
(what it is, e.g. ``"primitives.Record"``), ``version`` (an integer) and ``meta`` (a JSON
string). Readers check the first two and never unpickle anything.
"""

from __future__ import annotations

import functools
import json
import os
import tempfile
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from .errors import FileFormatError

__all__ = ["atomic_write", "atomic_savez", "atomic_write_text", "load_npz"]

_RESERVED = ("format", "version", "meta")


def atomic_write(path: str | os.PathLike[str], write: Callable[[IO[bytes]], object]) -> Path:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it over ``path``.

    An interruption at any point (an exception, Ctrl-C) leaves the previous file intact and no
    temporary file behind.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; honour the umask
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


@functools.cache
def _umask() -> int:
    # read once (os.umask can only be read by setting it, which is not thread-safe)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_savez(path: str | os.PathLike[str], kind: str, version: int,
                 arrays: dict[str, np.ndarray], meta: dict[str, Any] | None = None) -> Path:
    """Write ``arrays`` to ``path`` as an uncompressed, self-describing npz, atomically.

    Parameters
    ----------
    path : path-like
        Destination, written exactly (no suffix is added).
    kind : str
        What the file holds (checked on load), e.g. ``"primitives.Record"``.
    version : int
        Format version of ``kind`` (checked on load).
    arrays : dict of str to ndarray
        Plain numeric or string arrays (no objects).
    meta : dict, optional
        JSON-serialisable metadata.
    """
    payload = {k: np.asarray(v) for k, v in arrays.items()}
    for k, v in payload.items():
        if k in _RESERVED:
            raise ValueError(f"array name {k!r} is reserved for the file header")
        if v.dtype == object:
            raise TypeError(f"array {k!r} has dtype object; only plain arrays are saved")
    payload.update(format=np.array(kind), version=np.array(int(version)),
                   meta=np.array(json.dumps(meta or {})))
    return atomic_write(path, lambda fh: _write_npz(fh, payload))


def _write_npz(fh: IO[bytes], arrays: dict[str, np.ndarray]) -> None:
    # What np.savez does, without passing the names as keyword arguments: an array called
    # "file" or "allow_pickle" (a user's signal, say) would collide with savez's own.
    with zipfile.ZipFile(fh, mode="w", compression=zipfile.ZIP_STORED, allowZip64=True) as zf:
        for name, a in arrays.items():
            with zf.open(f"{name}.npy", "w", force_zip64=True) as entry:
                np.lib.format.write_array(entry, a, allow_pickle=False)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write(path, lambda fh: fh.write(text.encode("utf-8")))


def load_npz(path: str | os.PathLike[str], kind: str, version: int
             ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read a file written by :func:`atomic_savez`; never unpickles anything.

    Returns
    -------
    arrays : dict of str to ndarray
        The data arrays (without the header entries).
    meta : dict

    Raises
    ------
    FileNotFoundError
        No such file.
    FileFormatError
        Not such a file, truncated, of another kind, or of another format version.
    """
    name = os.fspath(path)
    try:
        with np.load(path, allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except FileNotFoundError:
        raise
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError) as exc:
        raise FileFormatError(f"{name} is not a readable {kind} file ({exc})") from exc
    found = str(arrays.pop("format", ""))
    if found != kind:
        what = f"holds a {found!r}" if found else "has no format header"
        raise FileFormatError(f"{name} {what}; it is not a {kind} file")
    try:
        found_version = int(arrays.pop("version"))
        meta = json.loads(str(arrays.pop("meta", "{}")))
    except (KeyError, ValueError, TypeError) as exc:
        raise FileFormatError(f"{name} has a damaged {kind} header ({exc})") from exc
    if found_version != version:
        raise FileFormatError(
            f"{name} has format version {found_version}; this version of primitives reads "
            f"{kind} version {version}"
        )
    return arrays, meta
