"""Validation helpers used at every public boundary: shapes, finiteness, ranges, SPD gains.

Every helper takes the argument's name so that messages say which argument is wrong, what was
expected and what came in.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from .errors import InvalidParameterError, ShapeError

T = TypeVar("T")

__all__ = [
    "as_real_array",
    "as_vector",
    "as_matrix",
    "as_gain",
    "as_times",
    "positive",
    "nonnegative",
    "real",
    "integer",
    "name_string",
    "readonly",
    "unchecked",
]

#: Largest magnitude accepted in a gain: products of two such numbers stay finite.
MAX_GAIN = 1e150


def readonly(a: np.ndarray) -> np.ndarray:
    """Return ``a`` with its write flag cleared (the caller owns a copy)."""
    a.setflags(write=False)
    return a


def unchecked(cls: type[T], values: Mapping[str, object]) -> T:
    """An instance of the frozen dataclass ``cls`` holding ``values``, which are already valid.

    Its ``__init__`` and checks are skipped (a copy of a validated object with validated parts
    replaced); arrays are made read-only, as the checks would leave them.
    """
    obj = object.__new__(cls)
    for name, value in values.items():
        if isinstance(value, np.ndarray) and value.flags.writeable:
            value.setflags(write=False)
        object.__setattr__(obj, name, value)
    return obj


def _describe(x: object) -> str:
    text = repr(x)
    return text if len(text) <= 80 else text[:77] + "..."


def _as_float_array(x: npt.ArrayLike, name: str) -> np.ndarray:
    """``x`` as a new float array; complex, text, booleans and objects are refused.

    NumPy would cast a complex value to its real part (with only a warning), parse the text
    ``"1.5"`` as a number and take ``True`` as 1; each of these hides a mistake, so each is an
    :class:`InvalidParameterError` naming the argument.
    """
    if type(x) is np.ndarray and x.dtype == np.float64:  # the common case, checked cheaply
        return x.copy()
    if isinstance(x, str | bytes):
        raise InvalidParameterError(f"{name} must be numeric; got the text {_describe(x)}")
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise InvalidParameterError(
            f"{name} must be numeric (a number or a regular array); got {_describe(x)}") from exc
    kind = raw.dtype.kind
    if kind == "c" or (kind == "O" and any(isinstance(v, complex | np.complexfloating)
                                           for v in raw.ravel())):
        raise InvalidParameterError(
            f"{name} must be real; got a complex value {_describe(x)} "
            "(pass the real part explicitly if that is what you mean)")
    if kind == "b" or (kind == "O" and any(isinstance(v, bool | np.bool_) for v in raw.ravel())):
        raise InvalidParameterError(f"{name} must be numeric; got booleans {_describe(x)}")
    if kind not in "iufO":
        raise InvalidParameterError(
            f"{name} must be numeric; got {_describe(x)} (dtype {raw.dtype})")
    try:
        a = np.array(raw, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidParameterError(f"{name} must be numeric; got {_describe(x)}") from exc
    return a


def as_real_array(x: npt.ArrayLike, name: str, *, finite: bool = True) -> np.ndarray:
    """Return ``x`` as a new float array of any shape (finite unless ``finite=False``).

    Raises
    ------
    InvalidParameterError
        Not numeric, complex, boolean, text, or (with ``finite``) NaN or infinite.
    """
    a = _as_float_array(x, name)
    if finite:
        _check_finite(a, name)
    return a


def _check_finite(a: np.ndarray, name: str) -> None:
    if not np.isfinite(a).all():
        bad = np.argwhere(~np.isfinite(a))
        where = tuple(int(i) for i in bad[0]) if a.ndim else ()
        raise InvalidParameterError(
            f"{name} must be finite; found {a[where] if a.ndim else a} at index {where}"
        )


def as_vector(x: npt.ArrayLike, name: str, n: int | None = None, *, broadcast: bool = False
              ) -> np.ndarray:
    """Return ``x`` as a finite float vector of shape ``(n,)``.

    Parameters
    ----------
    x : array_like
        The value.
    name : str
        The argument name, for messages.
    n : int, optional
        The required length; any length when None.
    broadcast : bool
        Accept a scalar and repeat it ``n`` times.

    Raises
    ------
    ShapeError, InvalidParameterError
    """
    a = _as_float_array(x, name)
    if a.ndim == 0 and broadcast and n is not None:
        a = np.full(n, float(a))
    if a.ndim != 1 or (n is not None and a.shape[0] != n):
        want = f"({n},)" if n is not None else "(n,)"
        raise ShapeError(f"{name} must have shape {want}; got shape {a.shape}")
    _check_finite(a, name)
    return a


def as_matrix(x: npt.ArrayLike, name: str, shape: tuple[int | None, ...]) -> np.ndarray:
    """Return ``x`` as a finite float array of the given shape (None matches any length)."""
    a = _as_float_array(x, name)
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        want = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ")"
        raise ShapeError(f"{name} must have shape {want}; got shape {a.shape}")
    _check_finite(a, name)
    return a


def as_gain(x: npt.ArrayLike, name: str, n: int, *, definite: bool = False) -> np.ndarray:
    """Return a gain as a symmetric positive (semi-)definite ``(n, n)`` matrix.

    Parameters
    ----------
    x : float or array_like, shape (n,) or (n, n)
        A scalar (times the identity), a diagonal, or a full matrix.
    name : str
        The argument name, for messages.
    n : int
        The dimension.
    definite : bool
        Require positive definite (otherwise semi-definite is accepted).

    Raises
    ------
    ShapeError
        The shape is neither scalar, ``(n,)`` nor ``(n, n)``.
    InvalidParameterError
        Not finite, not symmetric, or an eigenvalue is negative (or zero with ``definite``).
    """
    a = _as_float_array(x, name)
    _check_finite(a, name)
    if a.size and float(np.abs(a).max()) > MAX_GAIN:
        raise InvalidParameterError(
            f"{name} must be at most {MAX_GAIN:g} in magnitude; got {float(np.abs(a).max()):g}")
    if a.ndim == 0:
        a = np.eye(n) * float(a)
    elif a.ndim == 1 and a.shape[0] == n:
        a = np.diag(a)
    elif a.shape != (n, n):
        raise ShapeError(
            f"{name} must be a scalar, shape ({n},) or ({n}, {n}); got shape {a.shape}")
    _check_finite(a, name)
    scale = max(1.0, float(np.abs(a).max()))
    if not np.allclose(a, a.T, rtol=0.0, atol=1e-12 * scale):
        raise InvalidParameterError(f"{name} must be symmetric; got {a.tolist()}")
    a = 0.5 * (a + a.T)
    smallest = float(np.linalg.eigvalsh(a).min())
    if smallest < -1e-12 * scale or (definite and smallest <= 0.0):
        kind = "positive definite" if definite else "positive semi-definite"
        raise InvalidParameterError(
            f"{name} must be symmetric {kind}; smallest eigenvalue is {smallest:.6g}"
        )
    return a


def real(x: object, name: str, *, finite: bool = True) -> float:
    """Return ``x`` as a float: a real number (not bool, complex or text), finite by default."""
    if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real | np.ndarray):
        if isinstance(x, bool | np.bool_):
            what = f"the boolean {x!r}"
        elif isinstance(x, numbers.Complex):
            what = "a complex number"
        else:
            what = _describe(x)
        raise InvalidParameterError(f"{name} must be a real number; got {what}")
    if isinstance(x, np.ndarray):
        if x.shape != ():
            raise InvalidParameterError(
                f"{name} must be a real number; got an array of shape {x.shape}")
        if x.dtype.kind not in "iuf":
            raise InvalidParameterError(f"{name} must be a real number; got {_describe(x)}")
    try:
        v = float(x)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidParameterError(f"{name} must be a real number; got {_describe(x)}") from exc
    if finite and not np.isfinite(v):
        raise InvalidParameterError(f"{name} must be finite; got {v!r}")
    return v


def positive(x: object, name: str, *, allow_zero: bool = False) -> float:
    """Return ``x`` as a finite positive float (or non-negative with ``allow_zero``)."""
    v = real(x, name, finite=False)
    if not np.isfinite(v) or v < 0.0 or (v == 0.0 and not allow_zero):
        want = "non-negative" if allow_zero else "positive"
        raise InvalidParameterError(f"{name} must be finite and {want}; got {v!r}")
    return v


def nonnegative(x: object, name: str) -> float:
    """Return ``x`` as a finite non-negative float."""
    return positive(x, name, allow_zero=True)


def integer(x: object, name: str, *, minimum: int | None = None) -> int:
    """Return ``x`` as an int: an integral number (``3`` or ``3.0``, not ``3.5``, bool or text)."""
    if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real | np.ndarray):
        raise InvalidParameterError(f"{name} must be an integer; got {_describe(x)}")
    if isinstance(x, np.ndarray) and (x.shape != () or x.dtype.kind not in "iuf"):
        raise InvalidParameterError(f"{name} must be an integer; got {_describe(x)}")
    if isinstance(x, numbers.Integral | np.integer):
        i = int(x)
    else:
        v = float(x)  # type: ignore[arg-type]
        if not np.isfinite(v) or v != int(v):
            raise InvalidParameterError(f"{name} must be an integer; got {_describe(x)}")
        i = int(v)
    if minimum is not None and i < minimum:
        raise InvalidParameterError(f"{name} must be at least {minimum}; got {i}")
    return i


def name_string(x: object, name: str) -> str:
    """Return ``x`` if it is a non-empty ``str`` (a frame, body or option name)."""
    if not isinstance(x, str) or not x:
        raise InvalidParameterError(f"{name} must be a non-empty name (str); got {_describe(x)}")
    return x


def as_times(t: npt.ArrayLike, name: str = "t", *, min_len: int = 1,
             strictly_increasing: bool = True) -> np.ndarray:
    """Return time stamps as a finite 1-D float array, checked to increase.

    Raises
    ------
    ShapeError, InvalidParameterError
    """
    a = _as_float_array(t, name)
    if a.ndim != 1:
        raise ShapeError(f"{name} must be a 1-D array of time stamps; got shape {a.shape}")
    if a.shape[0] < min_len:
        raise InvalidParameterError(f"{name} needs at least {min_len} samples; got {a.shape[0]}")
    _check_finite(a, name)
    if strictly_increasing and a.shape[0] > 1:
        d = np.diff(a)
        if (d <= 0).any():
            i = int(np.argmax(d <= 0))
            raise InvalidParameterError(
                f"{name} must be strictly increasing; {name}[{i + 1}] = {a[i + 1]!r} "
                f"follows {name}[{i}] = {a[i]!r}"
            )
    return a


def as_name(x: object, argument: str, kind: str) -> str:
    """Return ``x`` if it is a name (a ``str``); anything else is refused, naming ``argument``.

    Checked before any lookup: MuJoCo's ``mj_name2id`` crashes on None and raises a bare
    ``TypeError`` on other non-strings; a list cannot key a dict.
    """
    if not isinstance(x, str):
        raise InvalidParameterError(
            f"{argument} must be a {kind} name (a str); got {_describe(x)}")
    return x
