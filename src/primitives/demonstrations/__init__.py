"""Demonstrations: recorded movements as ``(t, y)`` pairs, and the tools to get them in.

A :class:`Demonstration` holds time stamps (irregular, each recording its own duration) and
positions; :func:`as_demonstrations` validates a list of them or of plain ``(t, y)`` pairs, as
every learner does. :func:`resample`, :func:`trim_rest` and :func:`stack` prepare recordings;
:func:`read_csv` reads one from a text file and :func:`lasa` loads the public LASA handwriting
data set.
"""

from __future__ import annotations

from .demonstration import Demonstration, DemonstrationLike, as_demonstrations
from .files import lasa, lasa_shapes, read_csv
from .processing import resample, speed, stack, trim_rest

__all__ = [
    "Demonstration",
    "DemonstrationLike",
    "as_demonstrations",
    "resample",
    "trim_rest",
    "speed",
    "stack",
    "read_csv",
    "lasa",
    "lasa_shapes",
]
