"""Robots: the `Robot` protocol, its Pinocchio and MuJoCo backends, and `load(name)`."""

from __future__ import annotations

import importlib
from typing import Any

from .protocol import Robot

__all__ = ["Robot", "PinocchioModel", "MujocoModel", "RobotArm", "load", "available",
           "example_robot_data_path"]

_LAZY = {
    "PinocchioModel": "pinocchio_model",
    "MujocoModel": "mujoco_model",
    "RobotArm": "library",
    "load": "library",
    "available": "library",
    "example_robot_data_path": "library",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'primitives.robots' has no attribute {name!r}")
