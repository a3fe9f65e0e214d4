"""Factories that a lower floor calls and a higher floor provides (dependency inversion).

``RobotArm.simulation()`` lives on the robots floor, but a simulation is built on the
simulation floor above it: the robots floor must not import upwards. So the arm asks this
module for the factory, and the package's ``__init__`` (the composition root, which knows
every floor) provides one that imports :mod:`primitives.simulation` on first use. Nothing
here imports anything: importing it is free.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .errors import PrimitivesError

__all__ = ["provide_simulation", "simulation_factory"]

_simulation: Callable[..., Any] | None = None


def provide_simulation(factory: Callable[..., Any]) -> None:
    """Register ``factory(arm, **kwargs)``, the builder behind ``RobotArm.simulation()``."""
    global _simulation
    _simulation = factory


def simulation_factory() -> Callable[..., Any]:
    """The registered simulation factory; raises PrimitivesError if none is."""
    if _simulation is None:
        raise PrimitivesError("no simulation factory is registered (import primitives first)")
    return _simulation
