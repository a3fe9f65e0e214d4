"""`MujocoModel`: the Robot protocol computed by MuJoCo (a second backend and a cross-check)."""

from __future__ import annotations

import copy
import math
import threading

import mujoco
import numpy as np
import numpy.typing as npt

from .._validation import as_vector
from ..errors import InvalidParameterError
from ._frames import BackendBase, StateCache, check_frame, readonly_result

__all__ = ["MujocoModel", "actuator_limits", "check_simulable", "torque_motors"]

# MuJoCo's enums as plain ints: comparing an array with the enum itself costs 5 us a time
_JOINT = int(mujoco.mjtTrn.mjTRN_JOINT)
_NO_DYNAMICS = int(mujoco.mjtDyn.mjDYN_NONE)
_FIXED_GAIN = int(mujoco.mjtGain.mjGAIN_FIXED)
_NO_BIAS = int(mujoco.mjtBias.mjBIAS_NONE)
_RK4 = int(mujoco.mjtIntegrator.mjINT_RK4)
_NO_ACTUATION = int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
_NO_GRAVITY = int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)


def _names(model: mujoco.MjModel) -> tuple[dict[str, int], dict[str, int], tuple[str, ...]]:
    """Site and body names to ids, and joint names in dof order (mj_id2name: no accessors)."""
    name = mujoco.mj_id2name
    obj = mujoco.mjtObj
    site, body, joint = obj.mjOBJ_SITE, obj.mjOBJ_BODY, obj.mjOBJ_JOINT
    sites = {x: i for i in range(model.nsite) if (x := name(model, site, i))}
    bodies = {x: i for i in range(model.nbody) if (x := name(model, body, i))}
    joints = tuple(name(model, joint, int(model.dof_jntid[i])) or "" for i in range(model.nv))
    return sites, bodies, joints


def site_or_body(model: mujoco.MjModel, name: str, argument: str = "frame") -> tuple[str, int]:
    """``("site" | "body", id)`` of a frame name of ``model``, a site first (as everywhere).

    Raises UnknownNameError listing the sites and bodies for a name that is neither.
    """
    from .._validation import as_name
    from ..errors import UnknownNameError

    as_name(name, argument, "frame")  # mj_name2id crashes on None
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if sid >= 0:
        return "site", sid
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid >= 0:
        return "body", bid
    sites, bodies, _ = _names(model)
    raise UnknownNameError("frame", name, [*sites, *bodies])


def joint_ranges(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position limits of each dof MuJoCo simulates, shape (nv,) each.

    Infinite where the dof's joint is not limited (hinge and slide joints: one dof each).
    """
    lo, hi = np.full(model.nv, -np.inf), np.full(model.nv, np.inf)
    for i in range(model.nv):
        j = model.dof_jntid[i]
        if model.jnt_limited[j]:
            lo[i], hi[i] = model.jnt_range[j]
    return lo, hi


def check_simulable(model: mujoco.MjModel) -> None:
    """Refuse a model whose simulation the library's controllers would misread.

    Raises
    ------
    InvalidParameterError
        The model integrates with RK4 (the control loop steps in two halves around the control,
        ``mj_step1`` and ``mj_step2``, which RK4 does not have: it would run Euler silently),
        disables actuation (no torque would reach the joints), or compensates gravity itself
        (``gravcomp`` on a body the joints move, with gravity on: every controller's gravity
        and bias forces would count a weight the arm does not feel).
    """
    opt = model.opt
    flags = int(opt.disableflags)
    if int(opt.integrator) == _RK4:
        raise InvalidParameterError(
            "the model integrates with RK4, which has no mj_step1/mj_step2 halves for a control "
            "in between; use integrator 'Euler', 'implicit' or 'implicitfast'")
    if flags & _NO_ACTUATION:
        raise InvalidParameterError(
            "the model disables actuation (<flag actuation='disable'/>): no torque would reach "
            "the joints")
    if flags & _NO_GRAVITY or not any(opt.gravity.tolist()) or not any(
            model.body_gravcomp.tolist()):
        return
    # a body the joints move: the body it is welded to has dofs (not the world, not mocap)
    moving = (model.body_gravcomp != 0.0) & (model.body_dofnum[model.body_weldid] > 0)
    bodies = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or f"#{b}"
              for b in np.flatnonzero(moving)]
    if not bodies:
        return
    joints = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"#{j}"
              for j in np.flatnonzero(model.jnt_actgravcomp)]
    where = ", ".join([f"body {b!r}" for b in bodies] + [f"joint {j!r}" for j in joints])
    raise InvalidParameterError(
        f"the model compensates gravity itself ({where}): the controllers' gravity and "
        "bias forces would count a weight the arm does not feel; remove gravcomp (and "
        "actuatorgravcomp) and add GravityCompensation() to the controller instead")


def torque_motors(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """The dof each actuator drives and its torque per unit of control, shapes (nu,).

    Raises
    ------
    InvalidParameterError
        The model has a free or ball joint, an actuator drives no joint, a joint has no motor
        or two, an actuator is not a plain motor (activation dynamics, a gain that is not
        fixed, a bias), or its gear or gain is zero (no control could give a torque).
    """
    if model.nq != model.nv:
        raise InvalidParameterError(
            f"the model has a free or ball joint (nq = {model.nq}, nv = {model.nv}): the "
            "library drives hinge and slide joints, each with its torque motor")
    # plain Python over lists: a handful of actuators (numpy's per-call cost dominates here)
    if any(t != _JOINT for t in model.actuator_trntype.tolist()):
        raise InvalidParameterError("every actuator must drive a joint (torque motors)")
    dofadr = model.jnt_dofadr.tolist()
    dofs = [dofadr[j] for j in model.actuator_trnid[:, 0].tolist()]
    if sorted(dofs) != list(range(model.nv)):
        raise InvalidParameterError("every joint needs exactly one torque motor")
    if (any(x != _NO_DYNAMICS for x in model.actuator_dyntype.tolist())
            or any(x != _FIXED_GAIN for x in model.actuator_gaintype.tolist())
            or any(x != _NO_BIAS for x in model.actuator_biastype.tolist())):
        raise InvalidParameterError("every actuator must be a plain motor (no dynamics, "
                                    "fixed gain, no bias)")
    scale = model.actuator_gear[:, 0] * model.actuator_gainprm[:, 0]
    for a, k in enumerate(scale.tolist()):
        if k == 0.0:
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) or f"#{a}"
            raise InvalidParameterError(
                f"actuator {name!r} has gear {model.actuator_gear[a, 0]:g} and gain "
                f"{model.actuator_gainprm[a, 0]:g}: a zero applies no torque for any control")
    return np.array(dofs, dtype=np.int64), scale


def _scaled(k: float, lo: float, hi: float) -> tuple[float, float]:
    """The interval ``k [lo, hi]`` (``0 inf`` is 0: a zero gain or gear passes nothing)."""
    if k == 0.0:
        return 0.0, 0.0
    a, b = k * lo, k * hi
    return (a, b) if a <= b else (b, a)


def _clipped(lo: float, hi: float, r_lo: float, r_hi: float) -> tuple[float, float]:
    """What ``[lo, hi]`` becomes when MuJoCo clamps each value to ``[r_lo, r_hi]``."""
    return min(max(lo, r_lo), r_hi), min(max(hi, r_lo), r_hi)


def actuator_limits(model: mujoco.MjModel) -> np.ndarray:
    """Torque limit per dof [N m] that MuJoCo applies through the joints' motors (inf where none).

    What a controller computing with MuJoCo takes as the robot's limits. A motor on a joint
    applies its gear times its force; the force is its gain times its control, within the
    control range (when the control is limited and MuJoCo clamps it) and within the force range
    (when the force is limited). The motors of a joint add up, and the joint's own actuator
    force range bounds their sum. The limit is the torque the motors can apply in both
    directions: a range that is not symmetric gives its smaller side (0 when the motor cannot
    push one way). For the bundled arms and those from example-robot-data these are the
    description's effort limits, which the Pinocchio model reads too. A motor whose force is
    not a fixed gain times its control (a bias, a gain that varies, activation dynamics) is
    bounded by its force range alone. Read-only, shape (nv,).
    """
    inf = math.inf
    nv = model.nv
    lo, hi, driven = [0.0] * nv, [0.0] * nv, [False] * nv
    clamped = not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL
    dofadr = model.jnt_dofadr.tolist()
    # plain Python over lists: a handful of actuators, each a few float operations
    for trn, target, dyn, gaintype, bias, gain, gear, ctrl_on, ctrl, force_on, force in zip(
            model.actuator_trntype.tolist(), model.actuator_trnid[:, 0].tolist(),
            model.actuator_dyntype.tolist(), model.actuator_gaintype.tolist(),
            model.actuator_biastype.tolist(), model.actuator_gainprm[:, 0].tolist(),
            model.actuator_gear[:, 0].tolist(), model.actuator_ctrllimited.tolist(),
            model.actuator_ctrlrange.tolist(), model.actuator_forcelimited.tolist(),
            model.actuator_forcerange.tolist()):
        if trn != _JOINT:
            continue
        f_lo, f_hi = -inf, inf
        if dyn == _NO_DYNAMICS and gaintype == _FIXED_GAIN and bias == _NO_BIAS:
            c_lo, c_hi = ctrl if clamped and ctrl_on else (-inf, inf)
            f_lo, f_hi = _scaled(gain, c_lo, c_hi)  # force = gain * control
        if force_on:
            f_lo, f_hi = _clipped(f_lo, f_hi, *force)
        t_lo, t_hi = _scaled(gear, f_lo, f_hi)
        dof = dofadr[target]
        lo[dof] += t_lo  # the motors of a joint add up
        hi[dof] += t_hi
        driven[dof] = True
    for dof in range(nv):
        if not driven[dof]:
            lo[dof], hi[dof] = -inf, inf  # no motor: nothing to limit (the protocol's inf)
    for j in np.flatnonzero(model.jnt_actfrclimited).tolist():
        dof = dofadr[j]
        lo[dof], hi[dof] = _clipped(lo[dof], hi[dof], *model.jnt_actfrcrange[j].tolist())
    limits = np.array([min(max(-a, 0.0), max(b, 0.0)) for a, b in zip(lo, hi)])
    limits.setflags(write=False)
    return limits


class MujocoModel(BackendBase):
    """Kinematics and dynamics of a MuJoCo model (hinge or slide joints only).

    Frames are the model's sites and bodies (a site wins when both share a name).

    Parameters
    ----------
    model : mujoco.MjModel
        The model; ``nq == nv`` is required (no free or ball joints).
    data : mujoco.MjData, optional
        The data to compute in. When it is a simulation's data, :meth:`synced` tells the model
        that MuJoCo has just computed the state (``mj_step1``), so nothing is recomputed.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData | None = None) -> None:
        if model.nq != model.nv:
            raise InvalidParameterError(
                "MujocoModel supports hinge and slide joints only; the model has a free or "
                f"ball joint (nq = {model.nq}, nv = {model.nv})")
        self._m = model
        self._d = data if data is not None else mujoco.MjData(model)
        self._scratch_data: mujoco.MjData | None = None  # made on first state-free query
        n = model.nv
        self._n = n
        self._sites, self._bodies, self._names = _names(model)
        self._frames = {**{k: -1 - v for k, v in self._bodies.items()}, **self._sites}
        self._state = StateCache(n, self._compute)
        self._values = self._state.values
        self._scratch_lock = threading.Lock()
        self._torque_limits = actuator_limits(model)

    @property
    def _scratch(self) -> mujoco.MjData:
        # only under _scratch_lock
        if self._scratch_data is None:
            self._scratch_data = mujoco.MjData(self._m)
        return self._scratch_data

    @property
    def mj_model(self) -> mujoco.MjModel:
        """The underlying ``mujoco.MjModel``."""
        return self._m

    @property
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits, shape (n,) each [rad]."""
        return joint_ranges(self._m)

    def update(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        """Set the state and run MuJoCo's position and velocity stages."""
        self._state.set(q, dq)
        d = self._d
        d.qpos[:] = self._state.q
        d.qvel[:] = self._state.dq
        mujoco.mj_fwdPosition(self._m, d)
        mujoco.mj_fwdVelocity(self._m, d)

    def synced(self) -> None:
        """Take the state from the data, which MuJoCo has just brought up to date."""
        self._state.set_unchecked(self._d.qpos, self._d.qvel)

    # --- the per-update table: each entry computed on first read --------------------------------
    def _point(self, frame: str) -> tuple[np.ndarray, np.ndarray, int]:
        i = check_frame(frame, self._frames)
        d = self._d
        if i >= 0:
            return d.site_xpos[i], d.site_xmat[i], int(self._m.site_bodyid[i])
        b = -1 - i
        return d.xpos[b], d.xmat[b], b

    def _position(self, frame: str) -> np.ndarray:
        return readonly_result(self._point(frame)[0].copy())

    def _rotation(self, frame: str) -> np.ndarray:
        return readonly_result(self._point(frame)[1].reshape(3, 3).copy())

    def _jacobian(self, frame: str) -> np.ndarray:
        i = check_frame(frame, self._frames)
        J = np.empty((6, self._n))
        if i >= 0:  # sites and bodies have their own, cheaper Jacobian calls
            mujoco.mj_jacSite(self._m, self._d, J[:3], J[3:], i)
        else:
            mujoco.mj_jacBody(self._m, self._d, J[:3], J[3:], -1 - i)
        return readonly_result(J)

    def _jacobian_dot_dq(self, frame: str) -> np.ndarray:
        p, _, body = self._point(frame)
        Jd = np.zeros((6, self._n))
        mujoco.mj_jacDot(self._m, self._d, Jd[:3], Jd[3:], p, body)
        return readonly_result(Jd @ self._state.dq)

    def _mass(self) -> np.ndarray:
        M = np.zeros((self._n, self._n))
        mujoco.mj_fullM(self._m, self._d, M)
        return readonly_result(M)

    def _bias(self) -> np.ndarray:
        return readonly_result(self._d.qfrc_bias.copy())

    def _gravity(self) -> np.ndarray:
        return readonly_result(self._rne(self._state.q, np.zeros(self._n), None))

    def _coriolis(self) -> np.ndarray:
        # Christoffel-consistent C from central differences of M (slow)
        n, q, dq = self._n, self._state.q, self._state.dq
        h = 1e-6
        dM = np.empty((n, n, n))  # dM[k] = dM/dq_k
        for k in range(n):
            e = np.zeros(n)
            e[k] = h
            dM[k] = (self._mass_at(q + e) - self._mass_at(q - e)) / (2 * h)
        # C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) dq_k
        C = 0.5 * (np.einsum("kij,k->ij", dM, dq) + np.einsum("jik,k->ij", dM, dq)
                   - np.einsum("ijk,k->ij", dM, dq))
        return readonly_result(C)

    def _kinetic(self) -> float:
        dq = self._state.dq
        Mdq = np.zeros(self._n)
        mujoco.mj_mulM(self._m, self._d, Mdq, dq)
        return 0.5 * float(dq @ Mdq)

    _per_frame = {"p": _position, "R": _rotation, "J": _jacobian, "dJ": _jacobian_dot_dq}
    _whole = {"M": _mass, "b": _bias, "G": _gravity, "C": _coriolis, "T": _kinetic}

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
        """``dJ/dt dq``, shape (6,)."""
        return self._values["dJ", frame]

    def frame_velocity(self, frame: str) -> np.ndarray:
        """Linear and angular velocity, shape (6,), world-aligned."""
        return self.jacobian(frame) @ self._state.dq

    def mass_matrix(self) -> np.ndarray:
        """``M(q)``, shape (n, n)."""
        return self._values["M"]

    def bias_forces(self) -> np.ndarray:
        """``C(q, dq) dq + G(q)`` (MuJoCo's ``qfrc_bias``), shape (n,)."""
        return self._values["b"]

    def gravity(self) -> np.ndarray:
        """``G(q)``, shape (n,)."""
        return self._values["G"]

    def coriolis_matrix(self) -> np.ndarray:
        """Christoffel-consistent ``C(q, dq)`` from central differences of ``M`` (slow)."""
        return self._values["C"]

    def kinetic_energy(self) -> float:
        """``1/2 dq^T M dq`` [J], by MuJoCo's sparse ``M dq`` product."""
        return float(self._values["T"])

    # --- state-free queries -------------------------------------------------------------------
    def _mass_at(self, q: np.ndarray) -> np.ndarray:
        with self._scratch_lock:
            return self._mass_at_unlocked(q)

    def _mass_at_unlocked(self, q: np.ndarray) -> np.ndarray:
        d = self._scratch
        d.qpos[:] = q
        mujoco.mj_kinematics(self._m, d)
        mujoco.mj_comPos(self._m, d)
        mujoco.mj_crb(self._m, d)
        M = np.zeros((self._n, self._n))
        mujoco.mj_fullM(self._m, d, M)
        return M

    def _rne(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray | None) -> np.ndarray:
        with self._scratch_lock:
            return self._rne_unlocked(q, dq, ddq)

    def _rne_unlocked(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray | None
                      ) -> np.ndarray:
        m, d = self._m, self._scratch
        d.qpos[:] = q
        d.qvel[:] = dq
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        out = np.zeros(self._n)
        if ddq is None:
            mujoco.mj_rne(m, d, 0, out)
        else:
            d.qacc[:] = ddq
            mujoco.mj_rne(m, d, 1, out)
            out += m.dof_armature * ddq  # M includes the armature, mj_rne does not
        return out

    def inverse_dynamics(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike
                         ) -> np.ndarray:
        """``M(q) ddq + C(q, dq) dq + G(q)`` by MuJoCo's RNE, shape (n,).

        ``M`` includes the joints' armature (rotor inertia), as :meth:`mass_matrix` does.
        """
        n = self._n
        return self._rne(as_vector(q, "q", n), as_vector(dq, "dq", n), as_vector(ddq, "ddq", n))

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at ``q``, shape (3,) [m]."""
        i = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        with self._scratch_lock:
            d = self._scratch
            d.qpos[:] = q
            mujoco.mj_kinematics(self._m, d)
            return (d.site_xpos[i] if i >= 0 else d.xpos[-1 - i]).copy()

    def frame_jacobian_at(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """World-aligned Jacobian of ``frame`` at ``q``, shape (6, n); the state is unchanged."""
        i = check_frame(frame, self._frames)
        q = as_vector(q, "q", self._n)
        J = np.zeros((6, self._n))
        with self._scratch_lock:
            m, d = self._m, self._scratch
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)  # mj_jac reads cdof and subtree_com
            p, body = ((d.site_xpos[i], int(m.site_bodyid[i])) if i >= 0
                       else (d.xpos[-1 - i], -1 - i))
            mujoco.mj_jac(m, d, J[:3], J[3:], p, body)
        return J

    def __reduce__(self) -> tuple[object, ...]:
        # the model and a copy of the data it computes in (MjModel and MjData both pickle)
        return (MujocoModel, (self._m, copy.copy(self._d)))

    def __repr__(self) -> str:
        return f"MujocoModel(dof={self._n}, frames={len(self._frames)})"
