"""The demonstration's start and goal under their 0.1 names, kept one release with a warning."""

from __future__ import annotations

import numpy as np

from .._deprecation import renamed

__all__ = ["OldDemoNames", "OldQuaternionDemoNames"]


class OldDemoNames:
    """``DMP.start_position`` / ``goal_position``: now ``demo_start`` / ``demo_goal``."""

    demo_start: np.ndarray
    demo_goal: np.ndarray

    @property
    def start_position(self) -> np.ndarray:
        """Deprecated name of ``demo_start`` (the demonstration's start)."""
        renamed("DMP.start_position", "demo_start")
        return self.demo_start

    @property
    def goal_position(self) -> np.ndarray:
        """Deprecated name of ``demo_goal`` (the demonstration's goal)."""
        renamed("DMP.goal_position", "demo_goal")
        return self.demo_goal


class OldQuaternionDemoNames:
    """``QuaternionDMP.start_orientation`` / ``goal_orientation``: now ``demo_*``."""

    demo_start: np.ndarray
    demo_goal: np.ndarray

    @property
    def start_orientation(self) -> np.ndarray:
        """Deprecated name of ``demo_start`` (the demonstration's start)."""
        renamed("QuaternionDMP.start_orientation", "demo_start")
        return self.demo_start

    @property
    def goal_orientation(self) -> np.ndarray:
        """Deprecated name of ``demo_goal`` (the demonstration's goal)."""
        renamed("QuaternionDMP.goal_orientation", "demo_goal")
        return self.demo_goal
