"""Compact, readable formatting of small arrays for the ``repr`` of primitives."""

from __future__ import annotations

import numpy as np


def fmt(a: np.ndarray) -> str:
    """Format a vector or matrix with up to 6 significant digits: ``[-0.001, 1.11764, 0]``."""
    a = np.asarray(a)
    if a.ndim == 0:
        return f"{float(a):.6g}"
    return "[" + ", ".join(fmt(x) for x in a) + "]"
