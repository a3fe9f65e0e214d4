"""Simulation: the MuJoCo loop (`Simulation`), its checks, pushes and events, and `Record`.

``primitives.Simulation``, ``primitives.Record`` and ``primitives.simulation.Simulation`` are the
public names; the modules split the loop (:mod:`.loop`, :mod:`.run`), the record
(:mod:`.record`), external events and pushes (:mod:`.events`) and the checks (:mod:`.checks`).
"""

from __future__ import annotations

from .loop import Simulation
from .record import Record

__all__ = ["Simulation", "Record"]
