"""The exception tree of `primitives`: one base class, a few specific subclasses.

Each subclass also derives from the built-in exception it refines, so callers may catch either
``primitives.InvalidParameterError`` or plain ``ValueError``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

__all__ = [
    "JointLimitWarning",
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
    "FitWarning",
]


class PrimitivesError(Exception):
    """Base class of every error raised by `primitives`."""


class InvalidParameterError(PrimitivesError, ValueError):
    """A parameter has a wrong value: not finite, not positive, not positive definite, ..."""


class ShapeError(InvalidParameterError):
    """An array argument has the wrong shape."""


class UnknownNameError(PrimitivesError, LookupError):
    """A robot, frame, body or example name is not known.

    Parameters
    ----------
    kind : str
        What was looked up (``"robot"``, ``"frame"``, ...).
    name : str
        The name that was asked for.
    available : sequence of str
        The names that exist; the message lists them.
    """

    def __init__(self, kind: str, name: str, available: Any) -> None:
        self.kind = kind
        self.name = name
        self.available = sorted(str(a) for a in available)
        super().__init__(f"unknown {kind} {name!r}; available: {self.available}")

    def __str__(self) -> str:  # LookupError would otherwise be fine, KeyError would quote
        return self.args[0]


class _RunError(PrimitivesError, RuntimeError):
    """An error during a simulation run, carrying the time and the last good state."""

    def __init__(
        self,
        message: str,
        *,
        time: float,
        q: np.ndarray | None = None,
        dq: np.ndarray | None = None,
    ) -> None:
        import numpy as np  # here, not at the top: `import primitives` stays free of NumPy

        self.time = float(time)
        self.q = None if q is None else np.array(q, dtype=float)
        self.dq = None if dq is None else np.array(dq, dtype=float)
        self.record: Any = None  # the record of the run up to the error, set by Simulation.run
        super().__init__(message)


class SingularityError(_RunError):
    """An exact inverse (of a Jacobian) was asked for at a singular configuration."""


class SimulationDiverged(_RunError):
    """The simulated state became non-finite or absurdly large, or MuJoCo gave up on it."""


class ControllerError(_RunError):
    """The controller raised, or returned a torque of the wrong shape or with NaN."""


class FileFormatError(PrimitivesError, ValueError):
    """A file is not a `primitives` file, is truncated, or has another format version."""


class JointLimitWarning(UserWarning):
    """A joint reference holds a joint at its limit where the task asks for more.

    Raised through :func:`warnings.warn` by the inverse kinematics of a task trajectory
    (:func:`primitives.control.joint_reference`,
    :class:`~primitives.control.TaskSpaceInverseDynamics`) when a target is not reached because
    joints sit at their position limits; the message says from when, which joints and how far
    the hand stays off.
    """


class FitWarning(UserWarning):
    """A fit succeeded but should not be trusted as is: ill-conditioned, or a large residual.

    Raised through :func:`warnings.warn`; the fitted object reports the numbers
    (e.g. ``DMP.fit_report``). Turn it into an error with
    ``warnings.simplefilter("error", FitWarning)``.
    """


class MissingFileError(PrimitivesError, FileNotFoundError):
    """A file that should be read does not exist (also a ``FileNotFoundError``)."""


class FileWriteError(PrimitivesError, OSError):
    """A file could not be written: no such folder, no permission, a folder in the way."""
