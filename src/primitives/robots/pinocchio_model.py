"""`PinocchioModel`: the Robot protocol computed by Pinocchio, from URDF or MJCF."""

from __future__ import annotations

import os
import threading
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


def _default_frames(model: pin.Model) -> dict[str, int]:
    """Every frame name of ``model`` and the id of the frame it means.

    Among frames of one name, an operational frame (``OP_FRAME``: what Pinocchio's MJCF parser
    makes of a site) wins, as a site does in MuJoCo; otherwise the last frame, as before.
    """
    frames: dict[str, int] = {}
    op: set[str] = set()  # names already given to an operational frame
    for i, f in enumerate(model.frames):
        if f.type == pin.FrameType.OP_FRAME:
            frames[f.name] = i
            op.add(f.name)
        elif f.name not in op:
            frames[f.name] = i
    return frames


def _mjcf_gravity(path: str) -> np.ndarray:
    """Gravity [m/s^2], shape (3,), that MuJoCo simulates the MJCF at ``path`` with."""
    import mujoco  # deferred: only an MJCF without an explicit gravity needs it

    try:
        mj = mujoco.MjModel.from_xml_path(path)
    except ValueError as exc:
        reason = " ".join(str(exc).split())[-300:]
        raise FileFormatError(
            f"path {path!r}: MuJoCo cannot compile this MJCF to read its gravity ({reason}); "
            "pass gravity= explicitly") from exc
    if mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY:
        return np.zeros(3)
    return np.array(mj.opt.gravity, dtype=float)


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

    Notes
    -----
    When several Pinocchio frames share a name, the default ``frames`` maps it as MuJoCo does
    (:class:`MujocoModel`: a site wins when a site and a body share a name): to the operational
    frame (``pin.FrameType.OP_FRAME``, what Pinocchio's MJCF parser makes of a ``<site>``) if
    there is one, else to the last frame of that name. In an MJCF, a site ``"tip"`` therefore
    wins over a body or a joint ``"tip"``. Pinocchio's URDF parser makes no operational frames:
    a URDF's shared names (a link and a joint, as in ANYmal's ``LF_HAA``) mean the last frame.
    """

    def __init__(self, model: pin.Model, torque_limits: npt.ArrayLike | None = None,
                 frames: dict[str, int] | None = None) -> None:
        self._model = model
        self._data = model.createData()
        self._scratch_data: pin.Data | None = None  # state-free queries, made on first use
        n = model.nv
        self._n = n
        self._frames = frames if frames is not None else _default_frames(model)
        self._names = tuple(model.names[1:])
        limits = np.full(n, np.inf) if torque_limits is None else np.array(
            torque_limits, dtype=float)
        if limits.shape != (n,) or np.any(np.isnan(limits)) or np.any(limits <= 0):
            raise InvalidParameterError(
                f"torque_limits must be positive (inf for none), shape ({n},); got {limits!r}")
        limits.setflags(write=False)
        self._torque_limits = limits
        self._state = StateCache(n, self._compute)
        self._values = self._state.values
        self._zero = np.zeros(n)
        self._scratch_lock = threading.Lock()

    def fresh(self) -> PinocchioModel:
        """A model of the same description with its own state and Pinocchio data.

        The ``pinocchio.Model`` is shared (read-only); every simulation and every thread should
        compute in its own fresh model.
        """
        return PinocchioModel(self._model, self._torque_limits, self._frames)

    def __reduce__(self) -> tuple[object, ...]:
        # the description only: the unpickled model starts with a fresh state and data
        return (PinocchioModel, (self._model, self._torque_limits, dict(self._frames)))

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | Path, gravity: npt.ArrayLike | None = None,
                  **kwargs: object) -> PinocchioModel:
        """Build from a URDF (``.urdf``) or MJCF (``.xml``) file.

        Parameters
        ----------
        path : str or path-like
            The description; ``.xml`` is read as MJCF, anything else as URDF.
        gravity : array_like, shape (3,), optional
            Gravity [m/s^2], world axes. By default, for an MJCF, the gravity MuJoCo simulates
            the file with: the compiled model's ``opt.gravity`` (``<option gravity>``, MuJoCo's
            default ``0 0 -9.81`` when absent), or zero under ``<flag gravity="disable"/>``;
            Pinocchio's MJCF parser reads neither. For a URDF, ``(0, 0, -9.81)``. A given
            ``gravity`` is used as is.
        **kwargs
            Passed to the constructor (``torque_limits``, ``frames``).

        Raises
        ------
        MissingFileError
            No such file (also a ``FileNotFoundError``).
        FileFormatError
            The file is not a description Pinocchio can read, or (an MJCF without ``gravity``)
            MuJoCo cannot compile it; the parser's reason is included.
        InvalidParameterError
            ``gravity`` is not three finite numbers.
        """
        if not isinstance(path, str | os.PathLike):
            raise InvalidParameterError(f"path must be a file path; got {type(path).__name__}")
        g = None if gravity is None else as_vector(gravity, "gravity", 3)
        path = os.fspath(path)
        if not os.path.isfile(path):
            what = "is a folder, not a file" if os.path.isdir(path) else "does not exist"
            raise MissingFileError(f"path {path!r} {what}")
        mjcf = path.endswith(".xml")
        build = pin.buildModelFromMJCF if mjcf else pin.buildModelFromUrdf
        kind = "MJCF" if mjcf else "URDF"
        try:
            model = build(path)
        except (ValueError, RuntimeError, OSError) as exc:
            reason = " ".join(str(exc).split())[-300:]
            raise FileFormatError(f"path {path!r} is not a valid {kind} file ({reason})") from exc
        if g is None:
            g = _mjcf_gravity(path) if mjcf else np.array([0.0, 0.0, -9.81])
        model.gravity.linear = g
        return cls(model, **kwargs)  # type: ignore[arg-type]

    @property
    def _scratch(self) -> pin.Data:
        # the data of state-free queries (so the state's cache stays valid); under the lock
        if self._scratch_data is None:
            self._scratch_data = self._model.createData()
        return self._scratch_data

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

    # --- the per-update table: each entry computed on first read --------------------------------
    def _kinematics(self) -> None:
        # joint placements and Jacobians (computeJointJacobians runs the placements itself)
        m, d = self._model, self._data
        pin.computeJointJacobians(m, d, self._state.q)
        pin.updateFramePlacements(m, d)

    def _velocities(self) -> None:
        # link velocities (and zero-ddq accelerations) for dJ/dt dq and the kinetic energy
        # (the joint placements it writes are those of "kin": the same q)
        pin.forwardKinematics(self._model, self._data, self._state.q, self._state.dq, self._zero)

    def _position(self, frame: str) -> np.ndarray:
        fid = check_frame(frame, self._frames)
        self._values["kin"]
        return _ro(self._data.oMf[fid].translation.copy())

    def _rotation(self, frame: str) -> np.ndarray:
        fid = check_frame(frame, self._frames)
        self._values["kin"]
        return _ro(self._data.oMf[fid].rotation.copy())

    def _jacobian(self, frame: str) -> np.ndarray:
        fid = check_frame(frame, self._frames)
        self._values["kin"]
        # (6, n) also for one joint, which the bindings hand back as a vector of 6
        return _ro(pin.getFrameJacobian(self._model, self._data, fid, _WORLD).reshape(6, self._n))

    def _jacobian_dot_dq(self, frame: str) -> np.ndarray:
        fid = check_frame(frame, self._frames)
        self._values["vel"]
        a = pin.getFrameClassicalAcceleration(self._model, self._data, fid, _WORLD)
        return _ro(np.concatenate([a.linear, a.angular]))

    def _mass(self) -> np.ndarray:
        M = pin.crba(self._model, self._data, self._state.q)
        return _ro(np.triu(M) + np.triu(M, 1).T)

    def _bias(self) -> np.ndarray:
        return _ro(pin.nonLinearEffects(self._model, self._data, self._state.q,
                                        self._state.dq).copy())

    def _gravity(self) -> np.ndarray:
        return _ro(pin.computeGeneralizedGravity(self._model, self._data, self._state.q).copy())

    def _coriolis(self) -> np.ndarray:
        return _ro(pin.computeCoriolisMatrix(self._model, self._data, self._state.q,
                                             self._state.dq).copy())

    def _kinetic(self) -> float:
        self._values["vel"]
        return float(pin.computeKineticEnergy(self._model, self._data))

    _per_frame = {"p": _position, "R": _rotation, "J": _jacobian, "dJ": _jacobian_dot_dq}
    _whole = {"kin": _kinematics, "vel": _velocities, "M": _mass, "b": _bias, "G": _gravity,
              "C": _coriolis, "T": _kinetic}

    # --- protocol: quantities of the current state (read-only, cached per update) -------------
    def frame_position(self, frame: str) -> np.ndarray:
        """Frame origin in world coordinates, shape (3,) [m]."""
        return self._values["p", frame]

    def frame_rotation(self, frame: str) -> np.ndarray:
        """Rotation from frame to world, shape (3, 3)."""
        return self._values["R", frame]

    def jacobian(self, frame: str) -> np.ndarray:
        """World-aligned Jacobian, shape (6, n): linear rows then angular."""
        return self._values["J", frame]

    def jacobian_dot_dq(self, frame: str) -> np.ndarray:
        """``dJ/dt dq``, shape (6,): the classical frame acceleration at ``ddq = 0``."""
        return self._values["dJ", frame]

    def frame_velocity(self, frame: str) -> np.ndarray:
        """Linear and angular velocity of the frame, shape (6,), world-aligned."""
        return self.jacobian(frame) @ self._state.dq

    def mass_matrix(self) -> np.ndarray:
        """``M(q)``, shape (n, n), symmetric."""
        return self._values["M"]

    def bias_forces(self) -> np.ndarray:
        """``C(q, dq) dq + G(q)``, shape (n,)."""
        return self._values["b"]

    def gravity(self) -> np.ndarray:
        """``G(q)``, shape (n,)."""
        return self._values["G"]

    def coriolis_matrix(self) -> np.ndarray:
        """Christoffel-consistent ``C(q, dq)`` (``dM/dt - 2C`` is skew-symmetric)."""
        return self._values["C"]

    def kinetic_energy(self) -> float:
        """``1/2 dq^T M dq`` [J], from the link velocities (no mass matrix needed)."""
        return float(self._values["T"])

    # --- state-free queries (in the scratch data, one thread at a time) ---------------------
    def inverse_dynamics(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike
                         ) -> np.ndarray:
        """``M(q) ddq + C(q, dq) dq + G(q)`` by recursive Newton-Euler, shape (n,)."""
        n = self._n
        q, dq, ddq = as_vector(q, "q", n), as_vector(dq, "dq", n), as_vector(ddq, "ddq", n)
        with self._scratch_lock:
            return pin.rnea(self._model, self._scratch, q, dq, ddq).copy()

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at ``q``, shape (3,) [m]."""
        return self.frame_pose(q, frame)[0]

    def frame_pose(self, q: npt.ArrayLike, frame: str = "ee") -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of ``frame`` at ``q``."""
        fid = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        with self._scratch_lock:
            pin.framesForwardKinematics(self._model, self._scratch, q)
            T = self._scratch.oMf[fid]
            return T.translation.copy(), T.rotation.copy()

    def frame_jacobian_at(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """World-aligned Jacobian of ``frame`` at ``q``, shape (6, n)."""
        fid = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        with self._scratch_lock:
            return pin.computeFrameJacobian(self._model, self._scratch, q, fid,
                                            _WORLD).reshape(6, self._n).copy()

    def __repr__(self) -> str:
        return f"PinocchioModel({self._model.name!r}, dof={self._n})"
