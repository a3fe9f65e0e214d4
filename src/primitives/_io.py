"""Plain, versioned, atomic files: nothing pickled, never half-written.

An ``.npz`` file written here is self-describing: besides the data arrays it holds ``format``
(what it is, e.g. ``"primitives.Record"``), ``version`` (an integer) and ``meta`` (a JSON
string). Readers check the first two and never unpickle anything.
"""

from __future__ import annotations

import functools
import json
import os
import socket
import tempfile
import time
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from .errors import FileFormatError, FileWriteError, InvalidParameterError, MissingFileError

__all__ = ["atomic_write", "atomic_savez", "atomic_write_text", "load_npz", "read_npz",
           "check_schema", "clean_stale_temporaries"]

_RESERVED = ("format", "version", "meta")


#: Temporary files are named ``<target>.incomplete-<host>-<pid>-<random>.tmp`` beside the target.
TEMP_MARK = ".incomplete-"
#: A temporary file this old is stale whoever wrote it [s] (no save takes a day).
STALE_AGE = 24 * 3600.0


def _host() -> str:
    return "".join(c for c in socket.gethostname() if c.isalnum())[:20] or "host"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # exists (another user's) or unknown: keep its file
    return True


def clean_stale_temporaries(path: str | os.PathLike[str]) -> list[Path]:
    """Remove temporary files a killed save of ``path`` left behind; returns those removed.

    Only files named like our own temporaries *for this target* are considered, and of those
    only ones whose writer is gone (same host, no such process) or that are older than
    :data:`STALE_AGE`. A save in progress in another process or thread is left alone.
    """
    path = Path(path)
    prefix = path.name + TEMP_MARK
    removed: list[Path] = []
    try:
        candidates = [p for p in path.parent.iterdir()
                      if p.name.startswith(prefix) and p.name.endswith(".tmp")]
    except OSError:
        return removed
    host, now = _host(), time.time()
    for p in candidates:
        parts = p.name[len(prefix):-len(".tmp")].rsplit("-", 2)
        if len(parts) != 3 or not parts[1].isdigit():
            continue  # not one of ours
        writer_host, pid = parts[0], int(parts[1])
        try:
            age = now - p.lstat().st_mtime
        except OSError:
            continue
        gone = writer_host == host and pid != os.getpid() and not _pid_alive(pid)
        if gone or age > STALE_AGE:
            try:
                p.unlink()
                removed.append(p)
            except OSError:
                pass
    return removed


def atomic_write(path: str | os.PathLike[str], write: Callable[[IO[bytes]], object]) -> Path:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it over ``path``.

    An interruption at any point (an exception, Ctrl-C) leaves the previous file intact and no
    temporary file behind. A process killed outright (SIGKILL, power loss) leaves the previous
    or the new file, never a mix, and possibly its temporary file, visibly named
    ``<name>.incomplete-<host>-<pid>-<random>.tmp``; the next save of the same path removes
    it once its writer is gone (see :func:`clean_stale_temporaries`).

    If ``path`` is a symbolic link, the link itself is replaced by the new file: the file it
    pointed to is left unchanged (the rename never writes outside ``path``'s folder).

    Raises
    ------
    FileWriteError
        The folder does not exist or is not writable, ``path`` is a folder, the disk is full.
    """
    _check_path(path)
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        raise FileWriteError(f"cannot write {os.fspath(path)!r}: it is a folder")
    clean_stale_temporaries(path)
    tmp = ""
    try:
        fd, tmp = tempfile.mkstemp(prefix=f"{path.name}{TEMP_MARK}{_host()}-{os.getpid()}-",
                                   suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; honour the umask
        os.replace(tmp, path)
    except OSError as exc:
        if tmp:
            Path(tmp).unlink(missing_ok=True)
        raise FileWriteError(f"cannot write {os.fspath(path)!r}: {exc.strerror or exc}"
                             ) from exc
    except BaseException:
        if tmp:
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


#: Array dtypes a file of ours may hold: booleans, integers, reals and text; never objects.
_DTYPE_KINDS = "biufU"
#: Most entries a file of ours may have (a record has a few per frame and signal).
_MAX_ENTRIES = 100_000


def _refuse(name: str, kind: str, why: str) -> FileFormatError:
    return FileFormatError(f"{name} is not a {kind} file: {why}")


def _read_entry(zf: zipfile.ZipFile, info: zipfile.ZipInfo, name: str, kind: str) -> np.ndarray:
    """One ``.npy`` entry, its declared shape and dtype checked against its stored size first."""
    entry = info.filename
    if info.compress_type != zipfile.ZIP_STORED:
        raise _refuse(name, kind, f"entry {entry!r} is compressed (files of ours are stored)")
    with zf.open(info) as fh:
        try:
            major, minor = np.lib.format.read_magic(fh)
            if (major, minor) == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(fh)
            elif (major, minor) in ((2, 0), (3, 0)):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(fh)
            else:
                raise ValueError(f"npy format version {major}.{minor}")
        except (ValueError, EOFError, OSError, SyntaxError, TypeError) as exc:
            raise _refuse(name, kind, f"entry {entry!r} has no valid array header ({exc})") from exc
        header_len = fh.tell()
        if dtype.hasobject or dtype.kind not in _DTYPE_KINDS or dtype.fields is not None:
            raise _refuse(name, kind, f"entry {entry!r} has dtype {dtype} (objects are never read)")
        count = 1
        for d in shape:
            count *= int(d)  # Python ints: a declared 10**12 x 10**12 does not overflow
        declared = count * dtype.itemsize
        stored = info.file_size - header_len
        if declared != stored:
            raise _refuse(name, kind, f"entry {entry!r} declares shape {shape} of {dtype} "
                          f"({declared} bytes) but stores {stored} bytes")
        try:
            # allocates at most `stored` bytes, bounded by the file's size (checked by the caller)
            data = fh.read(declared)
        except (zipfile.BadZipFile, OSError, EOFError) as exc:  # CRC mismatch, truncation
            raise _refuse(name, kind, f"entry {entry!r} is damaged ({exc})") from exc
        if len(data) != declared:
            raise _refuse(name, kind, f"entry {entry!r} is truncated")
    flat = np.frombuffer(data, dtype=dtype)
    return (flat.reshape(shape, order="F") if fortran else flat.reshape(shape)).copy()


def read_npz(path: str | os.PathLike[str], kind: str) -> dict[str, np.ndarray]:
    """Every array of an npz file, each checked before it is read; nothing is unpickled.

    Refused with :class:`FileFormatError`: anything that is not a zip of ``.npy`` entries
    (a plain ``np.save`` file, text, a truncated file), a compressed or duplicated entry, an
    entry whose header declares more (or less) data than it stores, object or structured
    dtypes. No array larger than the file itself is ever allocated.

    Raises
    ------
    MissingFileError
        No such file.
    FileFormatError
        As above.
    """
    _check_path(path)
    name = repr(os.fspath(path))
    try:
        size = os.stat(path).st_size
        fh = open(path, "rb")  # noqa: SIM115 (closed below; a ZipFile needs the open handle)
    except FileNotFoundError:
        raise MissingFileError(f"no such file: {name}") from None
    except IsADirectoryError:
        raise MissingFileError(f"{name} is a folder, not a {kind} file") from None
    except OSError as exc:  # no permission, a name too long, ...
        raise FileFormatError(f"{name} cannot be read as a {kind} file ({exc.strerror or exc})"
                              ) from exc
    with fh:
        head = fh.read(6)
        fh.seek(0)
        if head == b"\x93NUMPY":
            raise _refuse(name, kind, "it holds a single array (np.save), not an archive")
        try:
            zf = zipfile.ZipFile(fh)
        except MemoryError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure to parse untrusted bytes
            raise _refuse(name, kind, f"it is not a zip archive ({exc!r})") from exc
        with zf:
            infos = zf.infolist()
            if len(infos) > _MAX_ENTRIES:
                raise _refuse(name, kind, f"it has {len(infos)} entries")
            arrays: dict[str, np.ndarray] = {}
            for info in infos:
                if not info.filename.endswith(".npy") or info.is_dir():
                    raise _refuse(name, kind, f"entry {info.filename!r} is not an array")
                if info.file_size > size or info.header_offset + info.compress_size > size:
                    raise _refuse(name, kind, f"entry {info.filename!r} declares "
                                  f"{info.file_size} bytes in a file of {size}")
                key = info.filename[:-4]
                if key in arrays:
                    raise _refuse(name, kind, f"entry {info.filename!r} appears twice")
                try:
                    arrays[key] = _read_entry(zf, info, name, kind)
                except (FileFormatError, MemoryError):
                    raise
                except Exception as exc:  # noqa: BLE001 - zipfile's many ways to fail on
                    # damaged bytes: BadZipFile, NotImplementedError (flag bits), RuntimeError
                    # (encrypted), struct.error, UnicodeDecodeError, ...
                    raise _refuse(name, kind, f"entry {info.filename!r} is damaged ({exc!r})"
                                  ) from exc
    return arrays


def _check_path(path: object) -> None:
    if not isinstance(path, str | os.PathLike):
        raise InvalidParameterError(f"path must be a file path; got {type(path).__name__}")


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
    MissingFileError
        No such file (also a ``FileNotFoundError``).
    FileFormatError
        Not such a file (see :func:`read_npz`), of another kind, of another format version, or
        with a header entry of the wrong type (a non-integer version, a ``meta`` that is not a
        JSON object).
    """
    _check_path(path)
    name = repr(os.fspath(path))
    arrays = read_npz(path, kind)
    fmt = arrays.pop("format", None)
    found = str(fmt) if fmt is not None and fmt.shape == () and fmt.dtype.kind == "U" else ""
    if found != kind:
        what = f"holds a {found!r}" if found else "has no format header"
        raise FileFormatError(f"{name} {what}; it is not a {kind} file")
    v = arrays.pop("version", None)
    if v is None or v.shape != () or v.dtype.kind not in "iu":
        shown = "none" if v is None else f"{v.tolist()!r} (dtype {v.dtype})"
        raise FileFormatError(
            f"{name} has a damaged {kind} header: version must be an integer; got {shown}")
    found_version = int(v)
    if found_version != version:
        raise FileFormatError(
            f"{name} has format version {found_version}; this version of primitives reads "
            f"{kind} version {version}"
        )
    m = arrays.pop("meta", None)
    if m is None or m.shape != () or m.dtype.kind != "U":
        raise FileFormatError(f"{name} has a damaged {kind} header: meta must be a JSON text")
    try:
        meta = json.loads(str(m))
    except ValueError as exc:
        raise FileFormatError(f"{name} has a damaged {kind} header: meta is not JSON ({exc})"
                              ) from exc
    if not isinstance(meta, dict):
        raise FileFormatError(
            f"{name} has a damaged {kind} header: meta must be a JSON object; "
            f"got a {type(meta).__name__}")
    return arrays, meta


_Dim = int | str


def check_schema(arrays: dict[str, np.ndarray], path: str | os.PathLike[str], kind: str,
                 schema: dict[str, tuple[_Dim, ...]], *, finite: bool = True) -> None:
    """Check a loaded file's arrays against a schema of shapes with named dimensions.

    Parameters
    ----------
    arrays : dict of str to ndarray
        From :func:`load_npz`.
    path, kind : for messages.
    schema : dict of str to tuple
        Array name (or a prefix ending in ``*``, matching zero or more arrays) to its shape:
        each entry an int (that exact length), a name (the same length wherever the name
        appears, e.g. ``"m"`` for the number of rows of ``t`` and ``q``), or ``"..."`` as the
        last entry (any further dimensions). Names without ``*`` are required.
    finite : bool
        Also require the numeric arrays of the schema to be real and finite.

    Raises
    ------
    FileFormatError
        A required array is missing, has the wrong number of dimensions, a length disagrees
        with the same named length elsewhere, or holds a non-numeric or non-finite value.
    """
    name = repr(os.fspath(path))
    sizes: dict[str, tuple[int, str]] = {}
    for pattern, shape in schema.items():
        if pattern.endswith("*"):
            keys = sorted(k for k in arrays if k.startswith(pattern[:-1]))
        else:
            if pattern not in arrays:
                raise FileFormatError(f"{name} is not a complete {kind} file: it lacks the "
                                      f"array {pattern!r}")
            keys = [pattern]
        for key in keys:
            a = arrays[key]
            open_end = bool(shape) and shape[-1] == "..."
            fixed = shape[:-1] if open_end else shape
            if a.ndim < len(fixed) or (not open_end and a.ndim != len(fixed)):
                want = "(" + ", ".join(map(str, shape)) + ")"
                raise FileFormatError(f"{name}: array {key!r} must have shape {want}; got "
                                      f"shape {a.shape}")
            for d, n in zip(fixed, a.shape):
                if isinstance(d, int):
                    if n != d:
                        raise FileFormatError(f"{name}: array {key!r} must have length {d} in "
                                              f"that dimension; got shape {a.shape}")
                elif d in sizes and sizes[d][0] != n:
                    first_n, first_key = sizes[d]
                    raise FileFormatError(
                        f"{name}: array {key!r} has {n} rows where {first_key!r} has "
                        f"{first_n} (shape {a.shape}); a {kind} file has one length {d}")
                else:
                    sizes.setdefault(d, (n, key))
            if a.dtype.kind not in "iuf" and a.dtype.kind != "b":
                raise FileFormatError(f"{name}: array {key!r} must be numeric; got dtype "
                                      f"{a.dtype}")
            if finite and a.dtype.kind == "f" and not np.all(np.isfinite(a)):
                raise FileFormatError(f"{name}: array {key!r} holds non-finite values")
