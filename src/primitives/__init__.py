"""Robot control with motor primitives: Dynamic Movement Primitives and Elementary Dynamic Actions.

Import is cheap: the subpackages (and with them MuJoCo, Pinocchio and matplotlib) are loaded on
first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from . import _factories
from ._startup import prefer_bundled_glfw as _prefer_bundled_glfw
from ._version import __version__
from .errors import (
    ControllerError,
    FileFormatError,
    FileWriteError,
    InvalidParameterError,
    MissingFileError,
    PrimitivesError,
    ShapeError,
    SimulationDiverged,
    SingularityError,
    UnknownNameError,
)

_prefer_bundled_glfw()  # before anything imports mujoco: saves ~0.2 s of a cold start

__all__ = [
    "__version__",
    "robots",
    "dmp",
    "eda",
    "control",
    "paper",
    "rotations",
    "Action",
    "Superposition",
    "Trajectory",
    "SampledTrajectory",
    "Constant",
    "OrientationTrajectory",
    "Simulation",
    "Record",
    "PrimitivesError",
    "InvalidParameterError",
    "ShapeError",
    "UnknownNameError",
    "SingularityError",
    "SimulationDiverged",
    "ControllerError",
    "FileFormatError",
    "MissingFileError",
    "FileWriteError",
]

_SUBMODULES = {"robots", "dmp", "eda", "control", "paper", "plotting", "actions", "trajectory",
               "orientation", "simulation", "errors", "rotations"}
_SUBMODULES |= {"demonstrations", "promp", "learn"}
_LAZY = {
    "Action": "actions",
    "Superposition": "actions",
    "Trajectory": "trajectory",
    "SampledTrajectory": "trajectory",
    "Constant": "trajectory",
    "OrientationTrajectory": "orientation",
    "Simulation": "simulation",
    "Record": "simulation",
}

if TYPE_CHECKING:  # pragma: no cover
    from . import control, dmp, eda, paper, robots, rotations
    from .actions import Action, Superposition
    from .orientation import OrientationTrajectory
    from .simulation import Record, Simulation
    from .trajectory import Constant, SampledTrajectory, Trajectory


def _simulation_of(arm: Any, **kwargs: Any) -> Any:
    """``arm.simulation(**kwargs)``: the robots floor asks for it through ``_factories``."""
    from .simulation import Simulation

    return Simulation(arm, **kwargs)


_factories.provide_simulation(_simulation_of)


def __getattr__(name: str) -> Any:
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'primitives' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
