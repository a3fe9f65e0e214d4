"""Robot control with motor primitives: Dynamic Movement Primitives and Elementary Dynamic Actions.

Import is cheap: the subpackages (and with them MuJoCo, Pinocchio and matplotlib) are loaded on
first use.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

from . import _factories
from ._startup import defer_glfw as _defer_glfw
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
_defer_glfw()  # pyGLFW (and cffi, pycparser) run when something renders: ~40 ms more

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
    # __import__, not importlib.import_module: the same import, and `-X importtime` logs it
    if name in _SUBMODULES:
        __import__(f"{__name__}.{name}")
        return sys.modules[f"{__name__}.{name}"]
    if name in _LAZY:
        __import__(f"{__name__}.{_LAZY[name]}")
        return getattr(sys.modules[f"{__name__}.{_LAZY[name]}"], name)
    raise AttributeError(f"module 'primitives' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
