"""`load(name)`: the bundled planar arms and arms from `example-robot-data`.

A :class:`RobotArm` ties one model description to both backends: ``arm.model`` is the Pinocchio
model (the default for control), ``arm.simulation()`` a fresh MuJoCo simulation of the same
description, ``arm.mujoco_model()`` the MuJoCo backend of the protocol. Nothing is read or
compiled until a robot is loaded.
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.resources
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._factories import simulation_factory
from ..errors import PrimitivesError, UnknownNameError

if TYPE_CHECKING:  # pragma: no cover
    import mujoco

    from ..simulation import Simulation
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
        Kinematics and dynamics for controllers (the Robot protocol).
    home : numpy.ndarray, shape (n,)
        A comfortable configuration at which simulations start by default [rad].
    """

    name: str
    model: PinocchioModel
    _mj_model: mujoco.MjModel = field(repr=False)
    home: np.ndarray = field(repr=False)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.model.dof

    @property
    def frames(self) -> tuple[str, ...]:
        """Frame names (of the Pinocchio model; ``"ee"`` is the end effector)."""
        return self.model.frames

    @property
    def mj_model(self) -> mujoco.MjModel:
        """The compiled MuJoCo model (shared; simulations copy what they change)."""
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
        from .._validation import as_vector  # local: the module's imports are arranged elsewhere

        home = as_vector(self.home, "home", self.model.dof)  # one finite angle per joint
        home.setflags(write=False)  # the default start of every simulation of this arm
        object.__setattr__(self, "home", home)

    def __reduce__(self) -> tuple[object, ...]:
        # A loaded arm pickles as its name (and home): the worker loads it again, cheaply and
        # without shipping the compiled models. Any other arm pickles its models by value.
        cached = _load_cached.cache_info().currsize and self.name in _LOADERS and (
            _load_cached(self.name).mj_model is self._mj_model
            and _load_cached(self.name).model.pinocchio_model is self.model.pinocchio_model)
        if cached:
            return (_reload, (self.name, self.home.tolist()))
        return (RobotArm, (self.name, self.model, self._mj_model, self.home.tolist()))

    def __repr__(self) -> str:
        return f"RobotArm({self.name!r}, dof={self.dof})"


# --- the bundled planar arms -------------------------------------------------------------------
def _asset(filename: str) -> Path:
    return Path(str(importlib.resources.files("primitives.robots") / "assets" / filename))


def _from_mjcf(name: str, filename: str, home: npt.ArrayLike) -> RobotArm:
    import mujoco

    from .pinocchio_model import PinocchioModel

    path = _asset(filename)
    mj = mujoco.MjModel.from_xml_path(str(path))
    model = PinocchioModel.from_file(path, gravity=mj.opt.gravity)
    frames = {k: v for k, v in model._frames.items() if k not in ("universe", "box")}
    model = PinocchioModel(model.pinocchio_model, frames=frames)
    return RobotArm(name, model, mj, np.asarray(home, dtype=float))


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
    for f in dist.files or ():
        parts = Path(str(f)).parts
        if "example-robot-data" in parts and "robots" in parts:
            i = parts.index("robots")
            return Path(str(dist.locate_file(Path(*parts[: i + 1]))))
    raise PrimitivesError("example-robot-data ships no 'robots' folder in this installation")


@dataclass(frozen=True)
class _UrdfArm:
    urdf: str              # relative to the robots folder
    ee_parent: str         # Pinocchio frame / MuJoCo body the "ee" point is fixed in
    ee_offset: tuple[float, float, float]
    locked: tuple[str, ...]  # joints removed (locked at 0) for a fixed arm
    home: tuple[float, ...]


_URDF_ARMS = {
    "panda": _UrdfArm(
        "panda_description/urdf/panda.urdf", "panda_hand_tcp", (0.0, 0.0, 0.0),
        ("panda_finger_joint1", "panda_finger_joint2"),
        (0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4),
    ),
    "ur5": _UrdfArm(
        "ur_description/urdf/ur5_robot.urdf", "tool0", (0.0, 0.0, 0.0), (),
        (0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0),
    ),
}


def _urdf_text(root: Path, rel: str) -> str:
    path = root / rel
    if not path.is_file():
        raise PrimitivesError(f"example-robot-data has no {rel} under {root}")
    text = path.read_text()
    text = text.replace("package://example-robot-data/robots/", f"{root}/")
    # MuJoCo cannot read the .dae visual meshes; the collision meshes (.stl) stay.
    return re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)


def _from_urdf(name: str) -> RobotArm:
    import mujoco
    import pinocchio as pin

    from .pinocchio_model import PinocchioModel

    spec_ = _URDF_ARMS[name]
    text = _urdf_text(example_robot_data_path(), spec_.urdf)

    # Pinocchio: the URDF, with the locked joints removed at q = 0.
    full = pin.buildModelFromXML(text)
    lock = [full.getJointId(j) for j in spec_.locked]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    parent = model.getFrameId(spec_.ee_parent)
    if parent >= len(model.frames):
        raise PrimitivesError(f"{name}: the URDF has no frame {spec_.ee_parent!r}")
    pf = model.frames[parent]
    placement = pf.placement * pin.SE3(np.eye(3), np.array(spec_.ee_offset))
    model.addFrame(pin.Frame("ee", pf.parentJoint, parent, placement, pin.FrameType.OP_FRAME))
    frames = {f.name: i for i, f in enumerate(model.frames) if f.name != "universe"}
    effort = np.array(model.effortLimit, dtype=float)

    # MuJoCo: the same URDF, static links kept as bodies, locked joints and their mimic
    # constraint removed, torque motors on the arm joints, self-collision off.
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="true" '
                  r'fusestatic="false" strippath="false" angle="radian"/></mujoco>', text, count=1)
    spec = mujoco.MjSpec.from_string(text)
    spec.option.timestep = 0.001
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for j in list(spec.joints):
        if j.name in spec_.locked:
            spec.delete(j)
    for e in list(spec.equalities):
        spec.delete(e)
    for g in spec.geoms:
        g.contype, g.conaffinity = 0, 1  # no self-collision; obstacles with contype=1 collide
    body = spec.body(spec_.ee_parent)
    if body is None:
        raise PrimitivesError(f"{name}: MuJoCo kept no body {spec_.ee_parent!r}")
    site = body.add_site()
    site.name, site.pos = "ee", list(spec_.ee_offset)
    for j, lim in zip([j for j in spec.joints], effort):
        act = spec.add_actuator()
        act.name, act.target = f"motor_{j.name}", j.name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [-lim, lim]
    mj = spec.compile()
    model.gravity.linear = np.array(mj.opt.gravity)
    return RobotArm(name, PinocchioModel(model, torque_limits=effort, frames=frames), mj,
                    np.array(spec_.home))


_LOADERS: dict[str, tuple[Callable[[], RobotArm], str]] = {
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


@functools.cache
def _load_cached(name: str) -> RobotArm:
    return _LOADERS[name][0]()


def _reload(name: str, home: list[float]) -> RobotArm:
    arm = load(name)
    return RobotArm(arm.name, arm.model, arm.mj_model, np.array(home))


def load(name: str) -> RobotArm:
    """Load a robot by name.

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
    arm = _load_cached(name)
    # Each caller gets its own Pinocchio state, sharing the (immutable) compiled models.
    from .pinocchio_model import PinocchioModel

    m = arm.model
    model = PinocchioModel(m.pinocchio_model, torque_limits=m.torque_limits, frames=m._frames)
    return RobotArm(arm.name, model, arm.mj_model, arm.home.copy())
