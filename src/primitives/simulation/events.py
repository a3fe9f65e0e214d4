"""Things that happen to a run from outside the controller: scripted events and pushes.

Both are scheduled on the tick grid before the run starts, so a step without any costs the loop
one look-up in a byte array.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from .loop import Simulation

Event = Callable[["Simulation"], object]


@dataclass(frozen=True, eq=False)
class Push:
    """A force [N] (and moment [N m]) in world axes on a frame's origin over ``[t0, t1)`` [s].

    ``body`` is the MuJoCo body the frame is fixed in; ``point`` the frame's position array in
    the data (the body's own origin for a body), so the force acts at the frame, not at the
    body's centre of mass.
    """

    frame: str
    body: int
    point: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    t0: float
    t1: float

    def active(self, times: np.ndarray) -> np.ndarray:
        """Boolean mask of the ticks the push acts on."""
        return (times >= self.t0) & (times < self.t1)


def event_flags(events: list[tuple[float, float, Event]], times: np.ndarray, dt: float
                ) -> bytearray:
    """1 at every tick where some scripted event runs (windows widened by half a step)."""
    flags = np.zeros(len(times), dtype=np.uint8)
    for t0, t1, _ in events:
        flags[(times >= t0 - 0.5 * dt) & (times <= t1 + 0.5 * dt)] = 1
    return bytearray(flags.tobytes())


def push_flags(pushes: list[Push], times: np.ndarray) -> tuple[bytearray, list[np.ndarray]]:
    """1 at every tick where a push acts, and at the tick after each window (to release it)."""
    flags = np.zeros(len(times) + 1, dtype=np.uint8)
    masks = []
    for p in pushes:
        mask = p.active(times)
        masks.append(mask)
        flags[:-1] |= mask
        flags[1:] |= mask  # the tick after the last one clears the force
    return bytearray(flags[:-1].tobytes()), masks


def apply_pushes(pushes: list[Push], masks: list[np.ndarray], k: int, d: mujoco.MjData,
                 xipos: np.ndarray) -> None:
    """Set ``xfrc_applied`` of every pushed body to the sum of the pushes active at tick ``k``.

    The force acts at the frame's origin ``p``: on the body it is the force and the moment
    ``(p - c) x F`` about the body's centre of mass ``c`` (where MuJoCo applies ``xfrc``).
    """
    xfrc = d.xfrc_applied
    for p in pushes:
        xfrc[p.body] = 0.0
    for p, mask in zip(pushes, masks):
        if mask[k]:
            r = p.point - xipos[p.body]
            f = p.force
            xfrc[p.body, :3] += f
            xfrc[p.body, 3:] += p.torque + np.cross(r, f)


def push_signals(pushes: list[Push], masks: list[np.ndarray], rows: np.ndarray
                 ) -> dict[str, np.ndarray]:
    """``push_force`` (and ``push_torque`` if any push has one) on the recorded rows."""
    if not pushes:
        return {}
    force = np.zeros((len(rows), 3))
    torque = np.zeros((len(rows), 3))
    for p, mask in zip(pushes, masks):
        on = mask[rows]
        force[on] += p.force
        torque[on] += p.torque
    out = {"push_force": force}
    if any(p.torque.any() for p in pushes):
        out["push_torque"] = torque
    return out
