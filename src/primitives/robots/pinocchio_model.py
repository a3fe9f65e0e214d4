"""`PinocchioModel`: the Robot protocol computed by Pinocchio, from URDF or MJCF."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .._validation import as_vector
from ..errors import FileFormatError, InvalidParameterError, MissingFileError
from ._frames import BackendBase, StateCache, check_frame

__all__ = ["PinocchioModel"]

_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _ro(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)  # cached for every caller in this tick: nobody may change it
    return a


class PinocchioModel(BackendBase):
    """Kinematics and dynamics of a fixed-base arm, computed by Pinocchio.

    Quantities are computed on first use after :meth:`update` and cached until the next update,
    so all terms of a controller share one computation per control tick.

    Parameters
    ----------
    model : pinocchio.Model
        The kinematic tree (fixed base, one DOF per joint).
    torque_limits : array_like, shape (n,), optional
        Actuator limits [N m]; unlimited by default.
    frames : dict of str to int, optional
        Frame names accepted by the frame queries and their Pinocchio frame ids; every
        Pinocchio frame by default.
    """

    def __init__(self, model: pin.Model, torque_limits: npt.ArrayLike | None = None,
                 frames: dict[str, int] | None = None) -> None:
        self._model = model
        self._data = model.createData()
        self._scratch = model.createData()  # for state-free queries, so the cache stays valid
        n = model.nv
        self._n = n
        self._frames = frames if frames is not None else {
            f.name: i for i, f in enumerate(model.frames)
        }
        self._names = tuple(model.names[1:])
        limits = np.full(n, np.inf) if torque_limits is None else np.array(
            torque_limits, dtype=float)
        if limits.shape != (n,) or np.any(np.isnan(limits)) or np.any(limits <= 0):
            raise InvalidParameterError(
                f"torque_limits must be positive (inf for none), shape ({n},); got {limits!r}")
        limits.setflags(write=False)
        self._torque_limits = limits
        self._state = StateCache(n)
        self._zero = np.zeros(n)

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | Path, gravity: npt.ArrayLike = (0.0, 0.0, -9.81),
                  **kwargs: object) -> PinocchioModel:
        """Build from a URDF (``.urdf``) or MJCF (``.xml``) file.

        Parameters
        ----------
        path : str or path-like
            The description; ``.xml`` is read as MJCF, anything else as URDF.
        gravity : array_like, shape (3,)
            Gravity [m/s^2], world axes.
        **kwargs
            Passed to the constructor (``torque_limits``, ``frames``).

        Raises
        ------
        MissingFileError
            No such file (also a ``FileNotFoundError``).
        FileFormatError
            The file is not a description Pinocchio can read (the parser's reason is included).
        InvalidParameterError
            ``gravity`` is not three finite numbers.
        """
        if not isinstance(path, str | os.PathLike):
            raise InvalidParameterError(f"path must be a file path; got {type(path).__name__}")
        g = as_vector(gravity, "gravity", 3)
        path = os.fspath(path)
        if not os.path.isfile(path):
            what = "is a folder, not a file" if os.path.isdir(path) else "does not exist"
            raise MissingFileError(f"path {path!r} {what}")
        build = pin.buildModelFromMJCF if path.endswith(".xml") else pin.buildModelFromUrdf
        kind = "MJCF" if path.endswith(".xml") else "URDF"
        try:
            model = build(path)
        except (ValueError, RuntimeError, OSError) as exc:
            reason = " ".join(str(exc).split())[-300:]
            raise FileFormatError(f"path {path!r} is not a valid {kind} file ({reason})") from exc
        model.gravity.linear = g
        return cls(model, **kwargs)  # type: ignore[arg-type]

    @property
    def pinocchio_model(self) -> pin.Model:
        """The underlying ``pinocchio.Model``."""
        return self._model

    # --- protocol: description ----------------------------------------------------------------
    @property
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits, shape (n,) each [rad]."""
        lo = np.array(self._model.lowerPositionLimit, dtype=float)
        hi = np.array(self._model.upperPositionLimit, dtype=float)
        # Pinocchio stores "no limit" as the largest double; report it as infinity.
        lo[lo <= -1e300] = -np.inf
        hi[hi >= 1e300] = np.inf
        return lo, hi

    def update(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        """Set the state; everything else is recomputed lazily."""
        self._state.set(q, dq)

    # --- lazily computed groups ---------------------------------------------------------------
    def _kinematics(self) -> None:
        v = self._state.values
        if "kin" not in v:
            m, d, s = self._model, self._data, self._state
            pin.forwardKinematics(m, d, s.q, s.dq, self._zero)
            pin.computeJointJacobians(m, d, s.q)
            pin.updateFramePlacements(m, d)
            v["kin"] = self._zero

    def frame_position(self, frame: str) -> np.ndarray:
        """Frame origin in world coordinates, shape (3,) [m] (read-only, cached per update)."""
        key = ("p", frame)
        cache = self._state.values
        p = cache.get(key)
        if p is None:
            fid = check_frame(frame, self._frames)
            self._kinematics()
            p = cache[key] = _ro(self._data.oMf[fid].translation.copy())
        return p

    def frame_rotation(self, frame: str) -> np.ndarray:
        """Rotation from frame to world, shape (3, 3)."""
        fid = check_frame(frame, self._frames)
        self._kinematics()
        return self._data.oMf[fid].rotation.copy()

    def jacobian(self, frame: str) -> np.ndarray:
        """World-aligned Jacobian, shape (6, n): linear rows then angular."""
        key = ("J", frame)
        cache = self._state.values
        J = cache.get(key)
        if J is None:
            fid = check_frame(frame, self._frames)
            self._kinematics()
            J = cache[key] = _ro(pin.getFrameJacobian(self._model, self._data, fid, _WORLD))
        return J

    def jacobian_dot_dq(self, frame: str) -> np.ndarray:
        """``dJ/dt dq``, shape (6,): the classical frame acceleration at ``ddq = 0``."""
        fid = check_frame(frame, self._frames)
        self._kinematics()
        a = pin.getFrameClassicalAcceleration(self._model, self._data, fid, _WORLD)
        return np.concatenate([a.linear, a.angular])

    def frame_velocity(self, frame: str) -> np.ndarray:
        """Linear and angular velocity of the frame, shape (6,), world-aligned."""
        return self.jacobian(frame) @ self._state.dq

    def mass_matrix(self) -> np.ndarray:
        """``M(q)``, shape (n, n), symmetric."""
        cache = self._state.values
        if "M" not in cache:
            M = pin.crba(self._model, self._data, self._state.q)
            cache["M"] = _ro(np.triu(M) + np.triu(M, 1).T)
        return cache["M"]

    def bias_forces(self) -> np.ndarray:
        """``C(q, dq) dq + G(q)``, shape (n,)."""
        cache = self._state.values
        if "b" not in cache:
            cache["b"] = _ro(pin.nonLinearEffects(self._model, self._data, self._state.q,
                                                  self._state.dq).copy())
        return cache["b"]

    def gravity(self) -> np.ndarray:
        """``G(q)``, shape (n,)."""
        cache = self._state.values
        if "G" not in cache:
            cache["G"] = _ro(pin.computeGeneralizedGravity(self._model, self._data,
                                                           self._state.q).copy())
        return cache["G"]

    def coriolis_matrix(self) -> np.ndarray:
        """Christoffel-consistent ``C(q, dq)`` (``dM/dt - 2C`` is skew-symmetric)."""
        cache = self._state.values
        if "C" not in cache:
            cache["C"] = _ro(pin.computeCoriolisMatrix(self._model, self._data, self._state.q,
                                                       self._state.dq).copy())
        return cache["C"]

    def kinetic_energy(self) -> float:
        """``1/2 dq^T M dq`` [J], from the link velocities (no mass matrix needed)."""
        cache = self._state.values
        if "T" not in cache:
            self._kinematics()  # forward kinematics with dq: the link velocities are set
            cache["T"] = pin.computeKineticEnergy(self._model, self._data)  # type: ignore[assignment]
        return float(cache["T"])

    # --- state-free queries -------------------------------------------------------------------
    def inverse_dynamics(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike
                         ) -> np.ndarray:
        """``M(q) ddq + C(q, dq) dq + G(q)`` by recursive Newton-Euler, shape (n,)."""
        n = self._n
        return pin.rnea(self._model, self._scratch, as_vector(q, "q", n), as_vector(dq, "dq", n),
                        as_vector(ddq, "ddq", n)).copy()

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at ``q``, shape (3,) [m]."""
        fid = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        pin.framesForwardKinematics(self._model, self._scratch, q)
        return self._scratch.oMf[fid].translation.copy()

    def frame_pose(self, q: npt.ArrayLike, frame: str = "ee") -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of ``frame`` at ``q``."""
        fid = check_frame(frame, self._frames)
        pin.framesForwardKinematics(self._model, self._scratch, as_vector(q, "q", self._n))
        T = self._scratch.oMf[fid]
        return T.translation.copy(), T.rotation.copy()

    def frame_jacobian_at(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """World-aligned Jacobian of ``frame`` at ``q``, shape (6, n)."""
        fid = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        return pin.computeFrameJacobian(self._model, self._scratch, q, fid, _WORLD).copy()

    def __repr__(self) -> str:
        return f"PinocchioModel({self._model.name!r}, dof={self._n})"
