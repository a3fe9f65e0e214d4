"""`MujocoModel`: the Robot protocol computed by MuJoCo (a second backend and a cross-check)."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from .._validation import as_vector
from ..errors import InvalidParameterError
from ._frames import BackendBase, StateCache, check_frame

__all__ = ["MujocoModel"]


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
            raise InvalidParameterError("MujocoModel supports hinge and slide joints only")
        self._m = model
        self._d = data if data is not None else mujoco.MjData(model)
        self._scratch = mujoco.MjData(model)
        n = model.nv
        self._n = n
        self._sites = {model.site(i).name: i for i in range(model.nsite) if model.site(i).name}
        self._bodies = {model.body(i).name: i for i in range(model.nbody) if model.body(i).name}
        self._frames = {**{k: -1 - v for k, v in self._bodies.items()}, **self._sites}
        self._names = tuple(model.joint(model.dof_jntid[i]).name for i in range(n))
        self._state = StateCache(n)
        self._jac = np.zeros((6, n))
        limits = np.full(n, np.inf)
        for a in range(model.nu):
            j = model.actuator_trnid[a, 0]
            if model.actuator_ctrllimited[a]:
                limits[model.jnt_dofadr[j]] = np.max(np.abs(model.actuator_ctrlrange[a]))
        limits.setflags(write=False)
        self._torque_limits = limits

    @property
    def mj_model(self) -> mujoco.MjModel:
        """The underlying ``mujoco.MjModel``."""
        return self._m

    @property
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits, shape (n,) each [rad]."""
        m = self._m
        lo, hi = np.full(self._n, -np.inf), np.full(self._n, np.inf)
        for i in range(self._n):
            j = m.dof_jntid[i]
            if m.jnt_limited[j]:
                lo[i], hi[i] = m.jnt_range[j]
        return lo, hi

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
        s = self._state
        s.q = self._d.qpos.copy()
        s.dq = self._d.qvel.copy()
        s.q.setflags(write=False)
        s.dq.setflags(write=False)
        s.values.clear()

    def _point(self, frame: str) -> tuple[np.ndarray, np.ndarray, int]:
        i = check_frame(frame, self._frames)
        d = self._d
        if i >= 0:
            return d.site_xpos[i], d.site_xmat[i], int(self._m.site_bodyid[i])
        b = -1 - i
        return d.xpos[b], d.xmat[b], b

    def frame_position(self, frame: str) -> np.ndarray:
        """Frame origin in world coordinates, shape (3,) [m] (read-only, cached per update)."""
        key = ("p", frame)
        cache = self._state.values
        p = cache.get(key)
        if p is None:
            i = check_frame(frame, self._frames)
            p = (self._d.site_xpos[i] if i >= 0 else self._d.xpos[-1 - i]).copy()
            p.flags.writeable = False
            cache[key] = p
        return p

    def frame_rotation(self, frame: str) -> np.ndarray:
        """Rotation from frame to world, shape (3, 3)."""
        return self._point(frame)[1].reshape(3, 3).copy()

    def jacobian(self, frame: str) -> np.ndarray:
        """World-aligned Jacobian, shape (6, n): linear rows then angular."""
        key = ("J", frame)
        cache = self._state.values
        J = cache.get(key)
        if J is None:
            i = check_frame(frame, self._frames)
            J = np.empty((6, self._n))
            if i >= 0:  # sites and bodies have their own, cheaper Jacobian calls
                mujoco.mj_jacSite(self._m, self._d, J[:3], J[3:], i)
            else:
                mujoco.mj_jacBody(self._m, self._d, J[:3], J[3:], -1 - i)
            J.flags.writeable = False
            cache[key] = J
        return J

    def jacobian_dot_dq(self, frame: str) -> np.ndarray:
        """``dJ/dt dq``, shape (6,)."""
        p, _, body = self._point(frame)
        Jd = np.zeros((6, self._n))
        mujoco.mj_jacDot(self._m, self._d, Jd[:3], Jd[3:], p, body)
        return Jd @ self._state.dq

    def frame_velocity(self, frame: str) -> np.ndarray:
        """Linear and angular velocity, shape (6,), world-aligned."""
        return self.jacobian(frame) @ self._state.dq

    def mass_matrix(self) -> np.ndarray:
        """``M(q)``, shape (n, n)."""
        cache = self._state.values
        if "M" not in cache:
            M = np.zeros((self._n, self._n))
            mujoco.mj_fullM(self._m, self._d, M)
            M.setflags(write=False)
            cache["M"] = M
        return cache["M"]

    def bias_forces(self) -> np.ndarray:
        """``C(q, dq) dq + G(q)`` (MuJoCo's ``qfrc_bias``), shape (n,)."""
        cache = self._state.values
        if "b" not in cache:
            b = self._d.qfrc_bias.copy()
            b.setflags(write=False)
            cache["b"] = b
        return cache["b"]

    def gravity(self) -> np.ndarray:
        """``G(q)``, shape (n,)."""
        cache = self._state.values
        if "G" not in cache:
            G = self._rne(self._state.q, np.zeros(self._n), None)
            G.setflags(write=False)
            cache["G"] = G
        return cache["G"]

    def coriolis_matrix(self) -> np.ndarray:
        """Christoffel-consistent ``C(q, dq)`` from central differences of ``M`` (slow)."""
        cache = self._state.values
        if "C" not in cache:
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
            C.setflags(write=False)
            cache["C"] = C
        return cache["C"]

    def kinetic_energy(self) -> float:
        """``1/2 dq^T M dq`` [J], by MuJoCo's sparse ``M dq`` product."""
        dq = self._state.dq
        Mdq = np.zeros(self._n)
        mujoco.mj_mulM(self._m, self._d, Mdq, dq)
        return 0.5 * float(dq @ Mdq)

    # --- state-free queries -------------------------------------------------------------------
    def _mass_at(self, q: np.ndarray) -> np.ndarray:
        d = self._scratch
        d.qpos[:] = q
        mujoco.mj_kinematics(self._m, d)
        mujoco.mj_comPos(self._m, d)
        mujoco.mj_crb(self._m, d)
        M = np.zeros((self._n, self._n))
        mujoco.mj_fullM(self._m, d, M)
        return M

    def _rne(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray | None) -> np.ndarray:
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
        return out

    def inverse_dynamics(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike
                         ) -> np.ndarray:
        """``M(q) ddq + C(q, dq) dq + G(q)`` by MuJoCo's RNE, shape (n,)."""
        n = self._n
        return self._rne(as_vector(q, "q", n), as_vector(dq, "dq", n), as_vector(ddq, "ddq", n))

    def forward_kinematics(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """Position of ``frame`` at ``q``, shape (3,) [m]."""
        i = check_frame(frame, self._frames)
        d = self._scratch
        d.qpos[:] = as_vector(q, "q", self._n)
        mujoco.mj_kinematics(self._m, d)
        return (d.site_xpos[i] if i >= 0 else d.xpos[-1 - i]).copy()

    def frame_jacobian_at(self, q: npt.ArrayLike, frame: str = "ee") -> np.ndarray:
        """World-aligned Jacobian of ``frame`` at ``q``, shape (6, n); the state is unchanged."""
        i = check_frame(frame, self._frames)
        m, d = self._m, self._scratch
        d.qpos[:] = as_vector(q, "q", self._n)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)  # mj_jac reads cdof and subtree_com
        p, body = (d.site_xpos[i], int(m.site_bodyid[i])) if i >= 0 else (d.xpos[-1 - i], -1 - i)
        J = np.zeros((6, self._n))
        mujoco.mj_jac(m, d, J[:3], J[3:], p, body)
        return J

    def __repr__(self) -> str:
        return f"MujocoModel(dof={self._n}, frames={len(self._frames)})"
