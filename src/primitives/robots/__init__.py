"""Robots: the `Robot` protocol, its Pinocchio and MuJoCo backends, and `load(name)`."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from .protocol import Robot

__all__ = ["Robot", "PinocchioModel", "MujocoModel", "RobotArm", "load", "available",
           "example_robot_data_path", "actuator_limits", "check_simulable", "from_urdf"]

_LAZY = {
    "Robot": "protocol",
    "PinocchioModel": "pinocchio_model",
    "MujocoModel": "mujoco_model",
    "RobotArm": "library",
    "load": "library",
    "available": "library",
    "example_robot_data_path": "library",
    "actuator_limits": "mujoco_model",
    "check_simulable": "mujoco_model",
    "from_urdf": "urdf",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        __import__(f"{__name__}.{_LAZY[name]}")  # as import_module; `-X importtime` logs it
        return getattr(sys.modules[f"{__name__}.{_LAZY[name]}"], name)
    raise AttributeError(f"module 'primitives.robots' has no attribute {name!r}")
