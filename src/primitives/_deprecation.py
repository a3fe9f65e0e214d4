"""Renamed keywords and attributes: the old name keeps working for one release, with a warning."""

from __future__ import annotations

import warnings
from typing import Any

from .errors import InvalidParameterError

__all__ = ["renamed", "renamed_keyword"]


def renamed(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn that ``old`` is deprecated in favour of ``new`` (a DeprecationWarning)."""
    warnings.warn(f"{old} is deprecated and will be removed in the next release; use {new}",
                  DeprecationWarning, stacklevel=stacklevel)


def renamed_keyword(owner: str, new: str, value: Any, old: str, old_value: Any,
                    *, required: bool = False) -> tuple[Any, str]:
    """Resolve a keyword renamed from ``old`` to ``new``: ``(value, name to report)``.

    The old keyword warns (DeprecationWarning); both at once is an error, as is neither when
    ``required``. The name returned is the one the caller used, so that a validation error
    names the argument as it was written.
    """
    if old_value is not None:
        if value is not None:
            raise InvalidParameterError(
                f"{owner}: give {new}= (or the deprecated {old}=), not both")
        renamed(f"{owner}({old}=...)", f"{new}=", stacklevel=4)
        return old_value, old
    if value is None and required:
        raise InvalidParameterError(f"{owner}: {new} is required")
    return value, new
