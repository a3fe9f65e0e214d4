"""DMP files: plain, versioned ``.npz`` archives (no pickles), written atomically.

:meth:`DMP.save` / :meth:`DMP.load` and :meth:`QuaternionDMP.save` /
:meth:`QuaternionDMP.load` call these functions; the file conventions (format name, version,
atomic replace) are :mod:`primitives._io`'s.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._io import atomic_savez, load_npz
from .._validation import as_vector, readonly
from ..errors import FileFormatError, InvalidParameterError
from ..rotations import ROTATION_TOL
from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .transformation_system import TransformationSystem

if TYPE_CHECKING:
    from .dmp import DMP
    from .quaternion import QuaternionDMP

__all__ = ["FORMAT_VERSION", "QUATERNION_FORMAT_VERSION", "save_dmp", "load_dmp",
           "save_quaternion_dmp", "load_quaternion_dmp"]

FORMAT_NAME = "primitives.dmp"
FORMAT_VERSION = 1
QUATERNION_FORMAT_NAME = "primitives.dmp.quaternion"
QUATERNION_FORMAT_VERSION = 1


def save_dmp(dmp: DMP, path: str | os.PathLike[str]) -> Path:
    """Write ``dmp`` to ``path`` (see :meth:`DMP.save`)."""
    data = {
        "kind": np.array(dmp.kind),
        "weights": dmp.weights,
        "centers": dmp.forcing_term.centers,
        "widths": dmp.forcing_term.widths,
        "alpha_z": np.array(dmp.alpha_z),
        "beta_z": np.array(dmp.beta_z),
        "alpha_s": np.array(dmp.alpha_s),
        "tau": np.array(dmp.tau),
        "start_position": dmp.demo_start,  # the file keeps its keys (format 1)
        "goal_position": dmp.demo_goal,
        "amplitude": dmp.amplitude,
        "scaled": dmp.scaled,
    }
    return atomic_savez(path, FORMAT_NAME, FORMAT_VERSION, data)


def load_dmp(cls: type[DMP], path: str | os.PathLike[str]) -> DMP:
    """Read a DMP file (see :meth:`DMP.load`); raises FileFormatError."""
    d, _ = load_npz(path, FORMAT_NAME, FORMAT_VERSION)
    try:
        kind = str(d["kind"])
        cs = CanonicalSystem(kind, float(d["alpha_s"]))  # type: ignore[arg-type]
        ft = ForcingTerm(kind, d["centers"], d["widths"])  # type: ignore[arg-type]
        ts = TransformationSystem(float(d["alpha_z"]), float(d["beta_z"]))
        return cls(cs, ft, ts, d["weights"], float(d["tau"]), d["start_position"],
                   d["goal_position"],
                   d["amplitude"], d["scaled"])
    except (KeyError, TypeError, ValueError) as exc:  # missing, malformed (e.g. a
        # scalar of shape (2,): TypeError) or invalid (InvalidParameterError) fields
        raise FileFormatError(f"{os.fspath(path)!r} is not a valid DMP file: {exc}") from exc


def save_quaternion_dmp(dmp: QuaternionDMP, path: str | os.PathLike[str]) -> Path:
    """Write ``dmp`` to ``path`` (see :meth:`QuaternionDMP.save`)."""
    data = {
        "weights": dmp.weights,
        "centers": dmp.forcing_term.centers,
        "widths": dmp.forcing_term.widths,
        "alpha_z": np.array(dmp.alpha_z),
        "beta_z": np.array(dmp.beta_z),
        "alpha_s": np.array(dmp.alpha_s),
        "tau": np.array(dmp.tau),
        "start_orientation": dmp.demo_start,  # the file keeps its keys (format 1)
        "goal_orientation": dmp.demo_goal,
        "scaling": np.array(dmp.scaling),
    }
    return atomic_savez(path, QUATERNION_FORMAT_NAME, QUATERNION_FORMAT_VERSION, data)


def load_quaternion_dmp(cls: type[QuaternionDMP], path: str | os.PathLike[str]
                        ) -> QuaternionDMP:
    """Read a quaternion DMP file (see :meth:`QuaternionDMP.load`); raises FileFormatError."""
    d, _ = load_npz(path, QUATERNION_FORMAT_NAME, QUATERNION_FORMAT_VERSION)
    try:
        cs = CanonicalSystem("discrete", float(d["alpha_s"]))
        ft = ForcingTerm("discrete", d["centers"], d["widths"])
        ts = TransformationSystem(float(d["alpha_z"]), float(d["beta_z"]))
        obj = cls(cs, ft, ts, d["weights"], float(d["tau"]), scaling=str(d["scaling"]))
        # the stored quaternions verbatim (validation would renormalise them)
        for k, attr in (("start_orientation", "demo_start"), ("goal_orientation", "demo_goal")):
            v = as_vector(d[k], k, 4)
            if abs(float(np.linalg.norm(v)) - 1.0) > ROTATION_TOL:
                raise InvalidParameterError(f"{k} is not a unit quaternion")
            object.__setattr__(obj, attr, readonly(np.array(v)))
        return obj
    except (KeyError, TypeError, ValueError) as exc:  # missing, malformed (e.g. a
        # scalar of shape (2,): TypeError) or invalid (InvalidParameterError) fields
        raise FileFormatError(
            f"{os.fspath(path)!r} is not a valid quaternion DMP file: {exc}") from exc
