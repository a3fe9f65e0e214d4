r"""A point repeller: the paper's potential barrier around an obstacle, finite everywhere.

.. math:: F = -k\, \frac{o - p}{(\lVert o - p \rVert^2 + \epsilon^2)^{n/2}}

The force is evaluated in log space where it could overflow (a large exponent ``n`` near the
obstacle, or ``epsilon = 0``), and its magnitude is capped at ``MAX_FORCE`` (1e100 N), so it is a
finite number for every finite input.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._validation import MAX_GAIN, name_string, positive
from ..actions import BoundTaskAction, TaskSpaceAction
from ..errors import InvalidParameterError
from ..robots.protocol import Robot
from ..trajectory import Trajectory, as_trajectory
from ._format import fmt as _fmt
from .impedance import check_frame

__all__ = ["Repeller", "MAX_FORCE"]

#: Cap on the repeller's force magnitude [N]: far beyond any physical actuator, far below overflow.
MAX_FORCE = 1e100
_LOG_MAX_FORCE = math.log(MAX_FORCE)
# Below this scale factor s = k r2^(-n/2) the force s |d| cannot reach the cap for |d| < 1e50 m.
_S_SAFE = 1e50


def repeller_scale(k: float, half_n: float, r2: float, d2: float) -> float:
    """The factor ``s`` of ``F = s d``, with ``s |d|`` capped at :data:`MAX_FORCE`.

    ``r2 = |d|^2 + epsilon^2`` and ``d2 = |d|^2``; zero when ``r2`` is zero (at the obstacle
    with ``epsilon = 0``, where the direction is undefined).
    """
    if r2 <= 0.0 or d2 <= 0.0:
        return 0.0
    try:
        s = k * r2**-half_n
    except OverflowError:
        s = math.inf
    if s <= _S_SAFE:
        return s
    # log |F| = log k + log |d| - (n/2) log r2, compared with the cap without overflowing
    log_f = math.log(k) + 0.5 * math.log(d2) - half_n * math.log(r2)
    if log_f <= _LOG_MAX_FORCE:
        return math.exp(log_f) / math.sqrt(d2)
    return MAX_FORCE / math.sqrt(d2)


@dataclass(frozen=True, eq=False, init=False)
class Repeller(TaskSpaceAction):
    r"""A point repeller, the paper's potential barrier around an obstacle ``o``.

    .. math:: F = -k\, \frac{o - p}{(\lVert o - p \rVert^2 + \epsilon^2)^{n/2}}

    With ``epsilon = 0`` this is the paper's ``-k (o - p)/||o - p||^n``. The regularisation
    ``epsilon`` bounds it: the force vanishes at the obstacle point itself (where the direction
    is undefined) and its magnitude is at most ``k epsilon^(1-n) (n-1)^((n-1)/2) / n^(n/2)``,
    reached at distance ``epsilon / sqrt(n-1)`` (for ``n > 1``). At distance ``d`` the relative
    change from the paper's force is about ``n epsilon^2 / (2 d^2)``: 8e-5 at ``d = 0.2 m`` with
    the default. Whatever the parameters, the magnitude is also capped at
    ``primitives.eda.repeller.MAX_FORCE`` (1e100 N), so the force is finite everywhere,
    also with ``epsilon = 0`` or a large ``n`` right next to the obstacle.

    Parameters
    ----------
    obstacle : array_like, shape (3,), or Trajectory
        Obstacle point ``o`` [m] (a trajectory for a moving obstacle).
    k : float
        Gain ``k`` > 0 [N m^(n-1)], at most 1e150.
    n : float
        Exponent ``n`` > 0 (the paper uses a positive integer; 6 in example 4).
    frame : str
        The frame that is repelled.
    epsilon : float
        Regularisation length [m], >= 0 and at most 1e100 (1 mm by default).
    """

    obstacle: Trajectory
    k: float
    n: float
    frame: str = "ee"
    epsilon: float = 1e-3

    def __init__(self, obstacle: Trajectory | Sequence[float] | np.ndarray, k: float, n: float,
                 frame: str = "ee", epsilon: float = 1e-3) -> None:
        object.__setattr__(self, "obstacle", as_trajectory(obstacle, "obstacle", 3))
        object.__setattr__(self, "k", positive(k, "k"))
        object.__setattr__(self, "n", positive(n, "n"))
        object.__setattr__(self, "frame", name_string(frame, "frame"))
        object.__setattr__(self, "epsilon", positive(epsilon, "epsilon", allow_zero=True))
        if self.k > MAX_GAIN:
            raise InvalidParameterError(f"k must be at most {MAX_GAIN:g}; got {self.k:g}")
        if self.epsilon > 1e100:
            raise InvalidParameterError(f"epsilon must be at most 1e100 m; got {self.epsilon:g}")

    def _force(self, o: np.ndarray, p: np.ndarray) -> np.ndarray:
        d = p - o
        d2 = float(d.dot(d))
        return repeller_scale(self.k, 0.5 * self.n, d2 + self.epsilon**2, d2) * d

    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Repulsive force [N] on the frame (zero moment), shape (6,), world axes."""
        check_frame(robot, self.frame)
        f = self._force(self.obstacle.position(t), robot.frame_position(self.frame))
        return np.concatenate([f, np.zeros(3)])

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Sample the obstacle position on the tick grid."""
        check_frame(robot, self.frame)
        return _BoundRepeller(self, robot, times)

    def __repr__(self) -> str:
        o = self.obstacle
        where = (_fmt(o.value)
                 if hasattr(o, "value") else repr(o))
        return f"Repeller({where}, k={self.k:g}, n={self.n:g}, frame={self.frame!r})"


class _BoundRepeller(BoundTaskAction):
    # Three components: Python floats beat numpy calls on a 3-vector (same formula as _force).
    def __init__(self, z: Repeller, robot: Robot, times: np.ndarray) -> None:
        self.robot, self.frame, self.signals = robot, z.frame, {}
        self.o = z.obstacle.sample(times).positions.tolist()
        self.k, self.half_n, self.eps2 = z.k, 0.5 * z.n, z.epsilon**2
        self._out = np.zeros(6)

    def force(self, k: int, t: float) -> np.ndarray:
        px, py, pz = self.robot.frame_position(self.frame).tolist()
        ox, oy, oz = self.o[k]
        dx, dy, dz = px - ox, py - oy, pz - oz
        d2 = dx * dx + dy * dy + dz * dz
        r2 = d2 + self.eps2
        try:
            s = self.k * r2**-self.half_n if d2 > 0.0 else 0.0
        except (OverflowError, ZeroDivisionError):
            s = math.inf
        if s > _S_SAFE:
            s = repeller_scale(self.k, self.half_n, r2, d2)
        out = self._out
        out[0], out[1], out[2] = s * dx, s * dy, s * dz
        return out
