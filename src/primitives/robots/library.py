"""`load(name)`: the bundled planar arms and arms from `example-robot-data`.

A :class:`RobotArm` ties one model description to both backends: ``arm.model`` is the Pinocchio
model (the default for control), ``arm.simulation()`` a fresh MuJoCo simulation of the same
description, ``arm.mujoco_model()`` the MuJoCo backend of the protocol. Nothing is read or
compiled until a robot is loaded, and :func:`load` compiles the MuJoCo model only: the Pinocchio
model (and the import of Pinocchio) waits for the first read of ``arm.model``.
"""

from __future__ import annotations

import dataclasses
import importlib.metadata
import importlib.resources
import re
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._factories import simulation_factory
from ..errors import PrimitivesError, UnknownNameError

if TYPE_CHECKING:  # pragma: no cover
    import mujoco
    import numpy.typing as npt

    from ..simulation import Simulation
    from ._urdf import UrdfArm
    from .mujoco_model import MujocoModel
    from .pinocchio_model import PinocchioModel

__all__ = ["RobotArm", "load", "available", "example_robot_data_path"]


@dataclass(frozen=True, eq=False)
class RobotArm:
    """A robot: one description, a Pinocchio model and MuJoCo simulations built from it.

    Attributes
    ----------
    name : str
        The name it was loaded by.
    model : PinocchioModel
        Kinematics and dynamics for controllers (the Robot protocol). An arm from :func:`load`
        builds it on first read (once, also when threads read it at the same time).
    home : numpy.ndarray, shape (n,)
        A comfortable configuration at which simulations start by default [rad].
    """

    name: str
    model: PinocchioModel
    _mj_model: mujoco.MjModel = field(repr=False)
    home: np.ndarray = field(repr=False)

    def __getattr__(self, attr: str) -> Any:
        # Only reached while an arm from load() has no model yet (see _Description.arm).
        source = self.__dict__.get("_source") if attr == "model" else None
        if source is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {attr!r}",
                                 name=attr, obj=self)
        return source.model_of(self)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self.home)  # one angle per joint of the model (checked when it is made)

    @property
    def frames(self) -> tuple[str, ...]:
        """Frame names (of the Pinocchio model; ``"ee"`` is the end effector)."""
        return self.model.frames

    @property
    def mj_model(self) -> mujoco.MjModel:
        """The compiled MuJoCo model (shared; simulations copy what they change).

        An arm from :func:`load` shares it with every arm of its name: do not edit it in place.
        For other masses or options, edit a copy (``copy.deepcopy``), derive its constants
        again (``mujoco.mj_setConst(copy, mujoco.MjData(copy))``: MuJoCo's subtree masses,
        which the native engine's gravity compensation reads, follow the masses only then)
        and make an arm of it, ``RobotArm(arm.name, arm.model, copy, arm.home)``, which
        ``control_model="auto"`` then checks against the Pinocchio model.
        """
        return self._mj_model

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at configuration ``q``, shape (3,) [m]."""
        return self.model.forward_kinematics(q, frame)

    def frame_pose(self, q: npt.ArrayLike, frame: str = "ee") -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) [m] and rotation (3, 3) (frame to world) of ``frame`` at ``q``.

        The pose counterpart of :meth:`forward_kinematics`; neither changes the state of
        ``model``.
        """
        return self.model.frame_pose(q, frame)

    def mujoco_model(self) -> MujocoModel:
        """A :class:`MujocoModel` (the protocol computed by MuJoCo) with its own data."""
        from .mujoco_model import MujocoModel

        return MujocoModel(self._mj_model)

    def simulation(self, **kwargs: object) -> Simulation:
        """A fresh MuJoCo simulation of this robot (see :class:`primitives.Simulation`).

        The simulation floor sits above the robots floor, so the factory is looked up, not
        imported: the package registers it (see ``primitives._factories``).
        """
        sim: Simulation = simulation_factory()(self, **kwargs)
        return sim

    def __post_init__(self) -> None:
        object.__setattr__(self, "home", _home(self.home, self.model.dof))

    def __reduce__(self) -> tuple[object, ...]:
        # A loaded arm pickles as its name (and home): the worker loads it again, cheaply and
        # without shipping the compiled models. Any other arm pickles its models by value.
        source = _DESCRIPTIONS.get(self.name)
        if source is not None and source.made(self):
            return (_reload, (self.name, self.home.tolist()))
        return (RobotArm, (self.name, self.model, self._mj_model, self.home.tolist()))

    def __repr__(self) -> str:
        return f"RobotArm({self.name!r}, dof={self.dof})"


def with_mujoco_model(arm: RobotArm, mj_model: mujoco.MjModel) -> RobotArm:
    """``arm`` simulated with another compiled MuJoCo model of the same joints (internal).

    Its ``model`` has a state of its own, and an arm from :func:`load` still builds it only on
    first read (a payload the controller does not know, e.g., needs no Pinocchio model).
    """
    source = arm.__dict__.get("_source")
    if source is None:
        return dataclasses.replace(arm, model=arm.model.fresh(), _mj_model=mj_model)
    return source.arm(arm.home, mj_model)


def disagreement(arm: RobotArm, data: mujoco.MjData | None = None) -> str | None:
    """How ``arm``'s Pinocchio and MuJoCo models differ, or None when they describe one arm.

    Compares the mass matrix, the gravity torque and the position of every frame both models
    name (``"ee"`` first) at ``home`` and at one other configuration (relative 1e-6; a frame
    whose name means another place in each model differs there), computing in ``data`` (its
    state is overwritten; a new ``MjData`` by default). An arm from :func:`load` holds models
    that agree (a test checks every quantity): it is not computed again.
    """
    source = _DESCRIPTIONS.get(arm.name)
    if source is not None and source.made(arm):
        return None
    from .mujoco_model import MujocoModel

    pin, mj = arm.model.fresh(), MujocoModel(arm.mj_model, data)
    if pin.dof != mj.dof:
        return f"{pin.dof} joints in Pinocchio, {mj.dof} in MuJoCo"
    shared = set(mj.frames)
    frames = sorted((f for f in pin.frames if f in shared), key=lambda f: f != "ee")
    zero = np.zeros(pin.dof)
    for q in (arm.home, arm.home + 0.3 * (-1.0) ** np.arange(pin.dof)):
        pin.update(q, zero)
        mj.update(q, zero)
        pairs = [("mass matrix", pin.mass_matrix(), mj.mass_matrix()),
                 ("gravity torque", pin.gravity(), mj.bias_forces())]  # dq = 0: G
        pairs += [(f"position of {f!r}", pin.frame_position(f), mj.frame_position(f))
                  for f in frames]
        for what, a, b in pairs:
            gap = float(np.abs(a - b).max())
            if not gap <= 1e-6 * max(1.0, float(np.abs(b).max())):
                return (f"{what} at q = {np.round(q, 3).tolist()}: {gap:.3g} apart "
                        f"(Pinocchio {np.round(a, 4).tolist()}, MuJoCo {np.round(b, 4).tolist()})")
    return None


def _home(home: npt.ArrayLike, dof: int) -> np.ndarray:
    from .._validation import as_vector  # local: the module's imports are arranged elsewhere

    home = as_vector(home, "home", dof)  # one finite angle per joint
    home.setflags(write=False)  # the default start of every simulation of this arm
    return home


class _Description:
    """One loaded robot: its MuJoCo model and home, and its Pinocchio model once needed.

    ``pinocchio`` builds the shared :class:`PinocchioModel` (it imports Pinocchio), at most
    once, under the lock; every arm then gets its own state around the same ``pinocchio.Model``.
    """

    def __init__(self, name: str, mj: mujoco.MjModel, home: npt.ArrayLike,
                 pinocchio: Callable[[], PinocchioModel]) -> None:
        self.name = name
        self.mj_model = mj
        self.home = np.array(home, dtype=float)  # our constants: one finite angle per joint
        if self.home.shape != (mj.nv,):
            raise PrimitivesError(f"{name}: home has shape {self.home.shape}, not ({mj.nv},)")
        self.home.setflags(write=False)
        self._pinocchio = pinocchio
        self._base: PinocchioModel | None = None
        self._lock = threading.Lock()

    def arm(self, home: npt.ArrayLike | None = None,
            mj_model: mujoco.MjModel | None = None) -> RobotArm:
        """A new arm of this description (at its own ``home``), without its model yet.

        ``mj_model`` replaces the description's compiled model (the same joints, other masses).
        """
        if home is None:
            own = self.home.copy()
            own.setflags(write=False)
        else:
            own = _home(home, len(self.home))
        arm = object.__new__(RobotArm)
        for k, v in (("name", self.name), ("_mj_model", mj_model or self.mj_model),
                     ("home", own), ("_source", self)):
            object.__setattr__(arm, k, v)
        return arm

    def base(self) -> PinocchioModel:
        """The shared Pinocchio model, built on the first call."""
        with self._lock:
            if self._base is None:
                base = self._pinocchio()
                if base.dof != len(self.home):
                    raise PrimitivesError(f"{self.name}: Pinocchio has {base.dof} joints, "
                                          f"MuJoCo {len(self.home)}")
                self._base = base
            return self._base

    def model_of(self, arm: RobotArm) -> PinocchioModel:
        """``arm.model`` of an arm from :meth:`arm`: made on the first call, then kept."""
        from .pinocchio_model import PinocchioModel

        base = self.base()
        with self._lock:
            model = arm.__dict__.get("model")
            if model is None:
                # its own Pinocchio state, sharing the (immutable) compiled models
                model = PinocchioModel(base.pinocchio_model, torque_limits=base.torque_limits,
                                       frames=base._frames)
                object.__setattr__(arm, "model", model)
            return model

    def made(self, arm: RobotArm) -> bool:
        """Whether ``arm`` holds this description's models (then it pickles by name)."""
        if arm._mj_model is not self.mj_model:
            return False
        model = arm.__dict__.get("model")
        if model is None:
            return arm.__dict__.get("_source") is self
        with self._lock:
            return self._base is not None and (
                model.pinocchio_model is self._base.pinocchio_model)


# --- the bundled planar arms -------------------------------------------------------------------
def _asset(filename: str) -> Path:
    return Path(str(importlib.resources.files("primitives.robots") / "assets" / filename))


def _from_mjcf(name: str, filename: str, home: npt.ArrayLike) -> _Description:
    import mujoco

    path = _asset(filename)
    mj = mujoco.MjModel.from_xml_path(str(path))

    def pinocchio() -> PinocchioModel:
        from .pinocchio_model import PinocchioModel

        model = PinocchioModel.from_file(path, gravity=mj.opt.gravity)
        frames = {k: v for k, v in model._frames.items() if k not in ("universe", "box")}
        return PinocchioModel(model.pinocchio_model, frames=frames)

    return _Description(name, mj, np.asarray(home, dtype=float), pinocchio)


# --- arms from example-robot-data --------------------------------------------------------------
def example_robot_data_path() -> Path:
    """The ``robots`` folder of the installed `example-robot-data` distribution.

    Raises
    ------
    PrimitivesError
        The distribution is not installed, or ships no robots folder.
    """
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise PrimitivesError(
            "example-robot-data is not installed; `pip install example-robot-data`"
        ) from exc
    for f in _files_naming(dist, "example-robot-data", "robots"):
        parts = Path(f).parts
        if "example-robot-data" in parts and "robots" in parts:
            i = parts.index("robots")
            return Path(str(dist.locate_file(Path(*parts[: i + 1]))))
    raise PrimitivesError("example-robot-data ships no 'robots' folder in this installation")


def _files_naming(dist: importlib.metadata.Distribution, *words: str) -> Iterator[str]:
    """The files of ``dist`` (in ``dist.files``' order) whose paths contain all ``words``.

    ``dist.files`` makes a path object of each of the distribution's thousand files (~50 ms);
    this reads the lines of its ``RECORD`` (which ``dist.files`` is made from) one at a time.
    """
    import csv
    import io

    record = dist.read_text("RECORD")
    if record is None:  # not a wheel's install: what dist.files reads otherwise
        yield from (str(f) for f in dist.files or () if all(w in str(f) for w in words))
        return
    lines = (line for line in io.StringIO(record) if all(w in line for w in words))
    yield from (str(importlib.metadata.PackagePath(row[0])) for row in csv.reader(lines) if row)


def _urdf_arms() -> dict[str, tuple[str, UrdfArm]]:
    """The file under example-robot-data's robots folder, and the arm made of it."""
    from ._urdf import UrdfArm

    return {
        "panda": ("panda_description/urdf/panda.urdf", UrdfArm(
            "panda_hand_tcp", (0.0, 0.0, 0.0), ("panda_finger_joint1", "panda_finger_joint2"),
            (0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4))),
        "ur5": ("ur_description/urdf/ur5_robot.urdf", UrdfArm(
            "tool0", (0.0, 0.0, 0.0), (),
            (0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0))),
    }


def _urdf_text(root: Path, rel: str) -> str:
    path = root / rel
    if not path.is_file():
        raise PrimitivesError(f"example-robot-data has no {rel} under {root}")
    text = path.read_text()
    text = text.replace("package://example-robot-data/robots/", f"{root}/")
    # MuJoCo cannot read the .dae visual meshes; the collision meshes (.stl) stay.
    return re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)


def _from_urdf(name: str) -> _Description:
    # as robots.from_urdf reads a user's URDF (see robots/_urdf.py), with our constants
    from ._urdf import description, inject_compiler

    rel, arm = _urdf_arms()[name]
    text = _urdf_text(example_robot_data_path(), rel)
    return _Description(name, *description(name, inject_compiler(text), text, arm))


_LOADERS: dict[str, tuple[Callable[[], _Description], str]] = {
    "planar2": (lambda: _from_mjcf("planar2", "planar2.xml", [0.0, 0.0]),
                "the paper's 2-link planar arm (examples 1-7)"),
    "planar2-box": (lambda: _from_mjcf("planar2-box", "planar2_box.xml", [0.0, 0.0]),
                    "the 2-link arm with example 3's box obstacle (a mocap body 'box')"),
    "planar5": (lambda: _from_mjcf("planar5", "planar5.xml", [0.0, np.pi / 2, 0.0, 0.0, np.pi / 2]),
                "the paper's 5-link planar arm (example 8)"),
    "panda": (lambda: _from_urdf("panda"),
              "Franka Emika Panda from example-robot-data: 7 arm joints, no fingers, gravity on"),
    "ur5": (lambda: _from_urdf("ur5"), "Universal Robots UR5 from example-robot-data, gravity on"),
}


def available() -> dict[str, str]:
    """Names that :func:`load` accepts, with one line each."""
    return {k: v[1] for k, v in _LOADERS.items()}


_DESCRIPTIONS: dict[str, _Description] = {}
_DESCRIPTIONS_LOCK = threading.Lock()


def _description(name: str) -> _Description:
    # compiled once per process (also when threads load the same robot at once)
    with _DESCRIPTIONS_LOCK:
        if name not in _DESCRIPTIONS:
            _DESCRIPTIONS[name] = _LOADERS[name][0]()
        return _DESCRIPTIONS[name]


def _reload(name: str, home: list[float]) -> RobotArm:
    return _description(name).arm(home)


def load(name: str) -> RobotArm:
    """Load a robot by name.

    The MuJoCo model is compiled on the first load of a name in a process; the Pinocchio model
    on the first read of ``arm.model`` (or of what needs it: ``frames``, ``forward_kinematics``,
    a simulation's controller).

    Parameters
    ----------
    name : str
        One of :func:`available`: ``"planar2"``, ``"planar2-box"``, ``"planar5"``, ``"panda"``,
        ``"ur5"``.

    Returns
    -------
    RobotArm

    Raises
    ------
    UnknownNameError
        For a name that is not available; the message lists the names.
    """
    if not isinstance(name, str) or name not in _LOADERS:  # a list is no key (TypeError)
        raise UnknownNameError("robot", name, _LOADERS)
    # Each caller gets its own Pinocchio state, sharing the (immutable) compiled models.
    return _description(name).arm()
