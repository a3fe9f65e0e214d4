"""`Record`: what happened in a run, one row per recorded physics step; saves to ``.npz``."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .._io import atomic_savez, check_schema, load_npz
from ..errors import FileFormatError, UnknownNameError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["Record"]

_RECORD_VERSION = 1
# what Record.load requires: one row per tick everywhere ("m"), one column per joint ("n")
_RECORD_SCHEMA: dict[str, tuple[int | str, ...]] = {
    "t": ("m",), "q": ("m", "n"), "dq": ("m", "n"), "tau": ("m", "n"),
    "frame:*": ("m", 3), "rotation:*": ("m", 3, 3), "signal:*": ("m", "..."),
}


@dataclass(frozen=True, eq=False)
class Record:
    """What happened in a run, sampled at every recorded physics step.

    Row ``k`` holds the state at the start of a step and the torque MuJoCo applied during it.

    Attributes
    ----------
    t : ndarray, shape (m,)
        Times [s].
    q, dq : ndarray, shape (m, n)
        Joint positions [rad] and velocities [rad/s].
    tau : ndarray, shape (m, n)
        Joint torques MuJoCo applied [N m]: after its control range, force range and actuator
        limits. Where that differs from what the controller asked for, the request is the signal
        ``"tau_requested"``.
    frames : dict of str to ndarray, shape (m, 3)
        World positions of the recorded frames [m].
    rotations : dict of str to ndarray, shape (m, 3, 3)
        Their rotation matrices (frame to world).
    signals : dict of str to ndarray, shape (m,) or (m, ...)
        What the controller reported every tick (e.g. ``"lambda"``, ``"energy"``), the requested
        torque where it was clipped (``"tau_requested"``), external pushes (``"push_force"``).
    meta : dict
        Robot name, time step ``dt``, ``control_model``, ``record_every``, ``stopped`` (None, or
        why the run stopped early) and ``engine`` (``"python"``, or ``"native"`` for a run
        compiled into MuJoCo's step).
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    frames: Mapping[str, np.ndarray] = field(default_factory=dict)
    rotations: Mapping[str, np.ndarray] = field(default_factory=dict)
    signals: Mapping[str, np.ndarray] = field(default_factory=dict)
    meta: Mapping[str, Any] = field(default_factory=dict)

    @property
    def p(self) -> np.ndarray:
        """End-effector (frame ``"ee"``) positions, shape (m, 3) [m]."""
        return self._frame("ee", self.frames)

    @property
    def R(self) -> np.ndarray:
        """End-effector rotation matrices, shape (m, 3, 3)."""
        return self._frame("ee", self.rotations)

    @property
    def stopped(self) -> str | None:
        """None for a run that went the full duration, else the reason it stopped."""
        return self.meta.get("stopped")

    def __post_init__(self) -> None:
        # a frozen record: its tables cannot be rebound, nor their entries replaced
        for name in ("frames", "rotations", "signals", "meta"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    def _frame(self, name: str, table: Mapping[str, np.ndarray]) -> np.ndarray:
        if name not in table:
            raise UnknownNameError("recorded frame", name, table)
        return table[name]

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        m = len(self)
        span = f"{float(self.t[0]):g}-{float(self.t[-1]):g} s" if m else "empty"
        robot = self.meta.get("robot", "?")
        stopped = self.stopped
        why = "ran the full duration" if stopped is None else f"stopped: {stopped}"
        if len(why) > 120:
            why = why[:117] + "..."
        signals = ", ".join(self.signals) or "none"
        return (f"Record({robot!r}, {m} steps over {span}, dof={self.q.shape[1]}, "
                f"frames=[{', '.join(self.frames)}], signals=[{signals}], {why})")

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the record to ``path`` (``.npz``), atomically. Returns the path written.

        Every array is stored once: ``t``, ``q``, ``dq``, ``tau``, then ``frame:<name>``,
        ``rotation:<name>`` and ``signal:<name>`` (plain ``numpy.load`` reads them too).
        """
        arrays: dict[str, np.ndarray] = {"t": self.t, "q": self.q, "dq": self.dq, "tau": self.tau}
        for k, v in self.frames.items():
            arrays[f"frame:{k}"] = v
        for k, v in self.rotations.items():
            arrays[f"rotation:{k}"] = v
        for k, v in self.signals.items():
            arrays[f"signal:{k}"] = v
        return atomic_savez(path, "primitives.Record", _RECORD_VERSION, arrays, dict(self.meta))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Record:
        """Read a record written by :meth:`save` (also by earlier versions, which kept copies)."""
        arrays, meta = load_npz(path, "primitives.Record", _RECORD_VERSION)
        check_schema(arrays, path, "primitives.Record", _RECORD_SCHEMA, finite=False)

        def group(prefix: str) -> dict[str, np.ndarray]:
            return {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)}
        try:
            return cls(arrays["t"], arrays["q"], arrays["dq"], arrays["tau"], group("frame:"),
                       group("rotation:"), group("signal:"), meta)
        except KeyError as exc:
            raise FileFormatError(f"{path} lacks the array {exc}") from exc

    def plot(self, *, reference: npt.ArrayLike | None = None, ax: Any = None) -> Figure:
        """Plot the run; see :func:`primitives.plotting.plot_record`. Returns the figure."""
        from ..plotting import plot_record

        return plot_record(self, reference=reference, ax=ax)
