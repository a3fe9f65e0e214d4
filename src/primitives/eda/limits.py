"""Actuator limits: :class:`TorqueLimit` saturates any action's torque to symmetric bounds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_real_array, readonly
from ..actions import Action, BoundAction
from ..errors import InvalidParameterError, ShapeError
from ..robots.protocol import Robot
from ._format import fmt as _fmt

__all__ = ["TorqueLimit"]


@dataclass(frozen=True, eq=False, init=False)
class TorqueLimit(Action):
    """Saturate an action's torque to actuator limits: ``clip(tau, -limits, limits)``.

    Reports the signal ``"saturated"`` (True on a tick where any joint was clipped), besides the
    wrapped action's own signals.

    Parameters
    ----------
    action : Action
        The wrapped action (typically a sum).
    limits : float or array_like, shape (n,), [N m], optional
        Symmetric limits, positive; the robot's ``torque_limits`` when None.
    """

    action: Action
    limits: np.ndarray | None = None

    def __init__(self, action: Action, limits: npt.ArrayLike | None = None) -> None:
        object.__setattr__(self, "action", action)
        object.__setattr__(self, "limits", None)
        if not isinstance(self.action, Action):
            raise InvalidParameterError(
                f"action must be an Action; got {type(self.action).__name__}")
        if limits is not None:
            lim = as_real_array(limits, "limits", finite=False)
            if lim.ndim > 1 or lim.size == 0:
                raise ShapeError(
                    f"limits must be a scalar or shape (n,) [N m]; got shape {lim.shape}")
            if np.any(np.isnan(lim)) or np.any(lim <= 0.0):
                raise InvalidParameterError(
                    f"limits must be positive [N m] (inf for none); got {lim.tolist()}")
            object.__setattr__(self, "limits", readonly(lim))

    def _limits(self, robot: Robot) -> np.ndarray:
        if self.limits is None:
            return np.asarray(robot.torque_limits, dtype=float)
        if self.limits.ndim == 0:
            return np.full(robot.dof, float(self.limits))
        if self.limits.shape != (robot.dof,):
            raise ShapeError(f"limits must be a scalar or shape ({robot.dof},) for this robot; "
                             f"got shape {self.limits.shape}")
        return np.array(self.limits)

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Return the wrapped action's torque, clipped [N m], shape (n,)."""
        lim = self._limits(robot)
        return np.clip(self.action.torque(robot, t), -lim, lim)

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Bind the wrapped action and read the limits once."""
        return _BoundTorqueLimit(self.action.bind(robot, times), self._limits(robot))

    def __repr__(self) -> str:
        lim = "robot" if self.limits is None else _fmt(self.limits)
        return f"TorqueLimit({self.action!r}, limits={lim})"


class _BoundTorqueLimit(BoundAction):
    def __init__(self, inner: BoundAction, limits: np.ndarray) -> None:
        self.inner, self.hi, self.lo = inner, limits, -limits
        self.signals = dict(inner.signals)
        self.signals["saturated"] = False

    def torque(self, k: int, t: float) -> np.ndarray:
        tau = self.inner.torque(k, t)
        out = np.clip(tau, self.lo, self.hi)
        s = self.signals
        s.update(self.inner.signals)
        s["saturated"] = bool((out != tau).any())
        return out
