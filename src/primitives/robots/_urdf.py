"""Reading a URDF into both backends (internal; see :func:`primitives.robots.from_urdf`).

MuJoCo and Pinocchio each read the same URDF text. MuJoCo gets a fixed base, every link a
body (static links kept, so each is a frame), torque motors on the joints limited to the
URDF's efforts, the visual meshes dropped and no self-collision; Pinocchio the same joints
(continuous joints as revolute ones without limits, so that a configuration has one angle per
joint) and the same gravity. Locked joints are removed at zero in both.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._validation import as_vector
from ..errors import FileFormatError, InvalidParameterError, PrimitivesError

if TYPE_CHECKING:  # pragma: no cover
    import mujoco

    from .pinocchio_model import PinocchioModel

#: MuJoCo's compiler settings for a URDF: each link its own body (a frame), the mesh paths as
#: given, radians. A user's file also takes inertia from ``<inertial>`` only, as Pinocchio.
COMPILER = {"discardvisual": "true", "fusestatic": "false", "strippath": "false",
            "angle": "radian"}
OWN_COMPILER = {**COMPILER, "inertiafromgeom": "false"}


@dataclass(frozen=True)
class UrdfArm:
    """How an arm is made of a URDF text (internal): the "ee" point, the locked joints."""

    ee_parent: str                       # link the "ee" point is fixed in
    ee_offset: tuple[float, float, float]  # in that link's frame [m]
    locked: tuple[str, ...]              # joints removed (at 0)
    home: tuple[float, ...] | None       # None: 0, clipped into the joint ranges
    torque_limits: tuple[float, ...] | None = None  # None: the URDF's efforts
    timestep: float | None = 0.001       # None: the file's own <option timestep>
    euler: bool = True                   # False: the file's own <option integrator>
    own: bool = False                    # a user's file: its own frames and limits rules


def inject_compiler(text: str) -> str:
    """The URDF ``text`` with MuJoCo's compiler settings of the loaded arms (their own files)."""
    settings = " ".join(f'{k}="{v}"' for k, v in COMPILER.items())
    return re.sub(r"(<robot\b[^>]*>)", rf"\1<mujoco><compiler {settings}/></mujoco>", text,
                  count=1)


def description(name: str, mjcf: str, urdf: str, arm: UrdfArm
                ) -> tuple[mujoco.MjModel, np.ndarray, Callable[[], PinocchioModel]]:
    """Both readings of a URDF, as one robot.

    ``mjcf`` is the text for MuJoCo (compiler settings in), ``urdf`` the text for Pinocchio
    (continuous joints as revolute ones). Returns the compiled MuJoCo model, the home, and
    what builds the Pinocchio model (called once, later).
    """
    import mujoco

    try:
        spec = mujoco.MjSpec.from_string(mjcf)
    except ValueError as exc:
        raise FileFormatError(f"{name}: MuJoCo cannot read the URDF: {_one_line(exc)}") from exc
    if arm.timestep is not None:
        spec.option.timestep = arm.timestep
    if arm.euler:
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for j in list(spec.joints):
        if j.name in arm.locked:
            spec.delete(j)
    for e in list(spec.equalities):  # mimic constraints: of locked joints only (checked)
        spec.delete(e)
    for g in spec.geoms:
        g.contype, g.conaffinity = 0, 1  # no self-collision; obstacles with contype=1 collide
    body = spec.body(arm.ee_parent)
    if body is None:
        raise PrimitivesError(f"{name}: MuJoCo kept no body {arm.ee_parent!r}")
    site = body.add_site()
    site.name, site.pos = "ee", list(arm.ee_offset)
    joints = list(spec.joints)
    if not joints:
        raise InvalidParameterError(f"{name}: no joint is left to move (all fixed or locked)")
    limits = _limits(name, joints, arm.torque_limits)
    for j, lim in zip(joints, limits):
        act = spec.add_actuator()
        act.name, act.target = f"motor_{j.name}", j.name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        if np.isfinite(lim):
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-lim, lim]
        if arm.torque_limits is not None:  # the joint's own range would cap the motor
            j.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
    try:
        mj = spec.compile()
    except ValueError as exc:
        hint = (" (a link that moves needs an <inertial> with a mass and an inertia)"
                if "mass and inertia" in str(exc) else "")
        raise FileFormatError(
            f"{name}: MuJoCo cannot compile the URDF: {_one_line(exc)}{hint}") from exc
    if arm.own:  # what the file's own <option> may have set, refused here by name
        from .mujoco_model import check_simulable

        if not (np.isfinite(mj.opt.timestep) and mj.opt.timestep > 0.0):
            raise InvalidParameterError(f"{name}: the file's <option timestep> must be a "
                                        f"positive number of seconds; got {mj.opt.timestep}")
        check_simulable(mj)
    names = [j.name for j in joints]
    home = _default_home(mj) if arm.home is None else _home_within(mj, names, arm.home)

    def pinocchio() -> PinocchioModel:
        return _pinocchio(name, urdf, arm, names, limits, mj)

    return mj, home, pinocchio


def _one_line(exc: Exception) -> str:
    return " ".join(str(exc).split())


def _home_within(mj: mujoco.MjModel, names: list[str], home: tuple[float, ...]) -> np.ndarray:
    from .mujoco_model import joint_ranges

    q = as_vector(home, "home", mj.nv)
    for name, x, lo, hi in zip(names, q.tolist(), *(r.tolist() for r in joint_ranges(mj))):
        if not lo - 1e-9 <= x <= hi + 1e-9:
            raise InvalidParameterError(
                f"home puts joint {name!r} at {x:g}, outside its range [{lo:g}, {hi:g}]")
    return q


def _limits(name: str, joints: list, given: tuple[float, ...] | None) -> np.ndarray:
    """The motors' limits [N m or N], (n,): the URDF's efforts, or ``given`` (checked)."""
    if given is None:
        lim = np.array([float(j.actfrcrange[1]) for j in joints])  # the URDF's effort
        bad = [j.name for j, x in zip(joints, lim) if not x > 0]
        if bad:
            raise InvalidParameterError(
                f"{name}: the URDF gives joints {bad} no effort limit; pass torque_limits")
        return lim
    lim = np.array(given, dtype=float)
    if lim.shape != (len(joints),):
        raise InvalidParameterError(f"torque_limits must be {len(joints)} positive numbers (inf "
                                    f"for none), one per joint {[j.name for j in joints]}; "
                                    f"got {list(given)}")
    return lim


def _default_home(mj: mujoco.MjModel) -> np.ndarray:
    """Zero, clipped into the joints' ranges."""
    from .mujoco_model import joint_ranges

    return np.clip(np.zeros(mj.nv), *joint_ranges(mj))


def _pinocchio(name: str, urdf: str, arm: UrdfArm, names: list[str], limits: np.ndarray,
               mj: mujoco.MjModel) -> PinocchioModel:
    import mujoco
    import pinocchio as pin

    from .pinocchio_model import PinocchioModel

    try:
        full = pin.buildModelFromXML(urdf)
    except (ValueError, RuntimeError) as exc:
        raise FileFormatError(f"{name}: Pinocchio cannot read the URDF: {_one_line(exc)} (its "
                              f"parser printed the reason to standard error)") from exc
    lock = [full.getJointId(j) for j in arm.locked]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if list(model.names[1:]) != names:
        ours = list(model.names[1:])
        error = InvalidParameterError if arm.own else PrimitivesError
        raise error(f"{name}: Pinocchio orders the joints {ours}, MuJoCo {names} (the tree "
                    f"branches, and each walks it its own way); the library needs one order: "
                    f"lock the joints of the side branches (locked=[...])")
    if arm.own:  # the position limits MuJoCo simulates (it ignores a range of zero width)
        from .mujoco_model import joint_ranges

        model.lowerPositionLimit, model.upperPositionLimit = joint_ranges(mj)
    parent = model.getFrameId(arm.ee_parent, pin.FrameType.BODY)  # the link, not a joint
    if parent >= len(model.frames):
        raise PrimitivesError(f"{name}: the URDF has no frame {arm.ee_parent!r}")
    pf = model.frames[parent]
    placement = pf.placement * pin.SE3(np.eye(3), np.array(arm.ee_offset))
    model.addFrame(pin.Frame("ee", pf.parentJoint, parent, placement, pin.FrameType.OP_FRAME))
    if arm.own:  # the links and "ee", as MuJoCo has them (bodies and sites); not the joints
        kinds = (pin.FrameType.OP_FRAME, pin.FrameType.BODY)
        frames = {f.name: i for i, f in enumerate(model.frames)
                  if f.type in kinds and f.name != "universe"}
    else:
        frames = {f.name: i for i, f in enumerate(model.frames) if f.name != "universe"}
    off = mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY  # <flag gravity="disable">
    model.gravity.linear = np.zeros(3) if off else np.array(mj.opt.gravity)
    return PinocchioModel(model, torque_limits=limits, frames=frames)
