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

_COMPILER = ('<compiler discardvisual="true" fusestatic="false" strippath="false" '
             'angle="radian"{}/>')


@dataclass(frozen=True)
class UrdfArm:
    """How an arm is made of a URDF text (internal): the "ee" point, the locked joints."""

    ee_parent: str                       # link the "ee" point is fixed in
    ee_offset: tuple[float, float, float]  # in that link's frame [m]
    locked: tuple[str, ...]              # joints removed (at 0)
    home: tuple[float, ...] | None       # None: 0, clipped into the joint ranges
    torque_limits: tuple[float, ...] | None = None  # None: the URDF's efforts
    timestep: float = 0.001
    own: bool = False                    # a user's file: inertia only from <inertial>


def description(name: str, text: str, arm: UrdfArm
                ) -> tuple[mujoco.MjModel, np.ndarray, Callable[[], PinocchioModel]]:
    """Both readings of the URDF ``text`` (meshes resolved, visuals dropped).

    Returns the compiled MuJoCo model, the home, and what builds the Pinocchio model (called
    once, later).
    """
    import mujoco

    extra = ' inertiafromgeom="false"' if arm.own else ""
    compiler = _COMPILER.format(extra)
    if re.search(r"<mujoco\b[^>]*>", text):
        mjcf = re.sub(r"(<mujoco\b[^>]*>)", rf"\1{compiler}", text, count=1)
    else:
        mjcf = re.sub(r"(<robot\b[^>]*>)", rf"\1<mujoco>{compiler}</mujoco>", text, count=1)
    try:
        spec = mujoco.MjSpec.from_string(mjcf)
    except ValueError as exc:
        raise FileFormatError(f"{name}: MuJoCo cannot read the URDF: {exc}") from exc
    spec.option.timestep = arm.timestep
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
        why = " ".join(str(exc).split())
        raise FileFormatError(f"{name}: MuJoCo cannot compile the URDF: {why}{hint}") from exc
    names = [j.name for j in joints]
    home = _default_home(mj) if arm.home is None else as_vector(arm.home, "home", mj.nv)

    def pinocchio() -> PinocchioModel:
        return _pinocchio(name, text, arm, names, limits, mj.opt.gravity)

    return mj, home, pinocchio


def _limits(name: str, joints: list, given: tuple[float, ...] | None) -> np.ndarray:
    if given is None:
        lim = np.array([float(j.actfrcrange[1]) for j in joints])  # the URDF's effort
        bad = [j.name for j, x in zip(joints, lim) if not x > 0]
        if bad:
            raise InvalidParameterError(
                f"{name}: the URDF gives joints {bad} no effort limit; pass torque_limits")
        return lim
    lim = np.array(given, dtype=float)
    if lim.shape != (len(joints),) or np.isnan(lim).any() or (lim <= 0).any():
        raise InvalidParameterError(f"torque_limits must be {len(joints)} positive numbers (inf "
                                    f"for none), one per joint {[j.name for j in joints]}; "
                                    f"got {list(given)}")
    return lim


def _default_home(mj: mujoco.MjModel) -> np.ndarray:
    """Zero, clipped into the joints' ranges (one joint per dof: hinges and slides)."""
    lo, hi = np.full(mj.nv, -np.inf), np.full(mj.nv, np.inf)
    limited = np.flatnonzero(mj.jnt_limited)
    lo[limited], hi[limited] = mj.jnt_range[limited, 0], mj.jnt_range[limited, 1]
    return np.clip(np.zeros(mj.nv), lo, hi)


def _pinocchio(name: str, text: str, arm: UrdfArm, names: list[str], limits: np.ndarray,
               gravity: np.ndarray) -> PinocchioModel:
    import pinocchio as pin

    from .pinocchio_model import PinocchioModel

    # continuous joints as revolute ones (one angle each, not Pinocchio's cos/sin pair)
    continuous = re.findall(r'<joint\b[^>]*?name="([^"]*)"[^>]*?type="continuous"', text) \
        + re.findall(r'<joint\b[^>]*?type="continuous"[^>]*?name="([^"]*)"', text)
    text = re.sub(r'(<joint\b[^>]*?type=")continuous(")', r"\1revolute\2", text)
    try:
        full = pin.buildModelFromXML(text)
    except (ValueError, RuntimeError) as exc:
        raise FileFormatError(f"{name}: Pinocchio cannot read the URDF: {exc}") from exc
    for j in continuous:
        if full.existJointName(j):
            i = full.idx_qs[full.getJointId(j)]
            full.lowerPositionLimit[i], full.upperPositionLimit[i] = -np.inf, np.inf
    lock = [full.getJointId(j) for j in arm.locked]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if list(model.names[1:]) != names:
        raise PrimitivesError(f"{name}: Pinocchio's joints {list(model.names[1:])} are not "
                              f"MuJoCo's {names}")
    parent = model.getFrameId(arm.ee_parent)
    if parent >= len(model.frames):
        raise PrimitivesError(f"{name}: the URDF has no frame {arm.ee_parent!r}")
    pf = model.frames[parent]
    placement = pf.placement * pin.SE3(np.eye(3), np.array(arm.ee_offset))
    model.addFrame(pin.Frame("ee", pf.parentJoint, parent, placement, pin.FrameType.OP_FRAME))
    frames = {f.name: i for i, f in enumerate(model.frames) if f.name != "universe"}
    model.gravity.linear = np.array(gravity)
    return PinocchioModel(model, torque_limits=limits, frames=frames)
