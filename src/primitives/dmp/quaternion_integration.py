"""Goal changes and the integrator of the quaternion DMP's rollout.

The goal ``g(t)`` of a rollout is piecewise: constant, jumps at given times, or each jump
filtered along the geodesic. The system is nonlinear on the unit sphere, so it is integrated
by classical Runge-Kutta, written out for scalars: for one orientation (7 states) a loop over
Python floats is several times faster than NumPy on arrays of 4 and 3.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import InvalidParameterError
from ..rotations import _align, _conj, _exp_half, _log2, _orientation, _qmul

__all__ = ["parse_goal_changes", "GoalFunction", "integrate", "substeps", "MAX_STEP"]

#: Integration step limit, as a fraction of ``tau`` (RK4; output grids finer than this are
#: integrated on the grid itself).
MAX_STEP = 1.0 / 400.0


def parse_goal_changes(changes: Sequence[tuple[float, npt.ArrayLike]], g0: np.ndarray
                  ) -> tuple[tuple[float, ...], tuple[np.ndarray, ...]]:
    """Validate ``(time, orientation)`` goal changes; each goal takes the sign nearest the last."""
    try:
        items = list(changes)
    except TypeError as exc:
        raise InvalidParameterError(
            f"goal_changes must be a sequence of (time, orientation); got {changes!r}") from exc
    times: list[float] = []
    goals: list[np.ndarray] = []
    prev = g0
    for i, item in enumerate(items):
        if not isinstance(item, tuple | list) or len(item) != 2:
            raise InvalidParameterError(
                f"goal_changes[{i}] must be a (time, orientation) pair; got {item!r}")
        try:
            ti = float(item[0])
        except (TypeError, ValueError) as exc:
            raise InvalidParameterError(
                f"goal_changes[{i}] time must be a real number; got {item[0]!r}") from exc
        if not math.isfinite(ti) or (times and ti <= times[-1]):
            raise InvalidParameterError(
                f"goal_changes times must be finite and strictly increasing; got {ti!r} "
                f"at goal_changes[{i}]")
        gi = _align(_orientation(item[1], f"goal_changes[{i}] orientation"), prev)
        times.append(ti)
        goals.append(gi)
        prev = gi
    return tuple(times), tuple(goals)


class GoalFunction:
    """Piecewise goal ``g(t)``: constant, jumps, or the geodesic first-order filter."""

    def __init__(self, g0: np.ndarray, times: tuple[float, ...], goals: tuple[np.ndarray, ...],
                 alpha_g: float | None, tau: float) -> None:
        self.times = np.array(times, dtype=float)
        self.targets = np.array((g0,) + goals)
        self.alpha_g, self.tau = alpha_g, tau
        # v_i = log(g(t_i^-) * conj(G_i)): the filter's offset at the start of segment i
        self.offsets = np.zeros((len(times) + 1, 4))
        self.offsets[:, 0] = 1.0
        if alpha_g is not None:
            for i in range(1, len(times) + 1):
                if i == 1:
                    before = g0
                else:
                    before = self(np.array([times[i - 1]]), np.array([i - 1]))[0]
                # the target's sign nearest the filtered goal, so g(t) stays continuous
                self.targets[i] = _align(self.targets[i], before)
                self.offsets[i] = _qmul(before, _conj(self.targets[i]))

    def segment(self, t: float) -> int:
        """Index of the goal segment that holds the time ``t``."""
        return int(np.searchsorted(self.times, t, side="right"))

    def segments(self, t: np.ndarray) -> np.ndarray:
        """Indices of the goal segments of the times ``t``."""
        return np.searchsorted(self.times, t, side="right")

    def __call__(self, t: np.ndarray, seg: np.ndarray) -> np.ndarray:
        """Goal quaternions (m, 4) at the times ``t`` in the segments ``seg``."""
        g = self.targets[seg]
        if self.alpha_g is None or not self.times.shape[0]:
            return g.copy()
        start = np.concatenate(([-np.inf], self.times))[seg]
        c = np.where(seg > 0, np.exp(-self.alpha_g * np.maximum(t - start, 0.0) / self.tau), 0.0)
        r = _log2(self.offsets[seg]) * c[:, None]
        return _qmul(_exp_half(r), g)


def integrate(q0: np.ndarray, eta0: np.ndarray, hs: np.ndarray, fs: np.ndarray, gs: np.ndarray,
               az: float, k: float, tau: float) -> np.ndarray:
    """RK4 on ``(q, eta)`` over the substeps ``hs``; returns the states (J + 1, 7)."""
    out = np.empty((hs.shape[0] + 1, 7))
    qw, qx, qy, qz = (float(v) for v in q0)
    ex, ey, ez = (float(v) for v in eta0)
    out[0] = (qw, qx, qy, qz, ex, ey, ez)
    inv = 1.0 / tau
    atan2, sqrt = math.atan2, math.sqrt

    def deriv(qw: float, qx: float, qy: float, qz: float, ex: float, ey: float, ez: float,
              g: Any, f: Any) -> tuple[float, ...]:
        gw, gx, gy, gz = g
        # p = g * conj(q)
        pw = gw * qw + gx * qx + gy * qy + gz * qz
        px = qw * gx - gw * qx - (gy * qz - gz * qy)
        py = qw * gy - gw * qy - (gz * qx - gx * qz)
        pz = qw * gz - gw * qz - (gx * qy - gy * qx)
        n = sqrt(px * px + py * py + pz * pz)
        c = 2.0 * atan2(n, pw) / n if n > 1e-9 else 2.0 / pw
        dex = (k * c * px - az * ex + f[0]) * inv
        dey = (k * c * py - az * ey + f[1]) * inv
        dez = (k * c * pz - az * ez + f[2]) * inv
        # dq = 1/2 (0, eta) * q / tau
        hw = -0.5 * inv
        h = 0.5 * inv
        dqw = hw * (ex * qx + ey * qy + ez * qz)
        dqx = h * (qw * ex + ey * qz - ez * qy)
        dqy = h * (qw * ey + ez * qx - ex * qz)
        dqz = h * (qw * ez + ex * qy - ey * qx)
        return dqw, dqx, dqy, dqz, dex, dey, dez

    fl, gl = fs.tolist(), gs.tolist()
    for j, dt in enumerate(hs.tolist()):
        fj, gj = fl[j], gl[j]
        d = 0.5 * dt
        k1 = deriv(qw, qx, qy, qz, ex, ey, ez, gj[0], fj[0])
        k2 = deriv(qw + d * k1[0], qx + d * k1[1], qy + d * k1[2], qz + d * k1[3],
                   ex + d * k1[4], ey + d * k1[5], ez + d * k1[6], gj[1], fj[1])
        k3 = deriv(qw + d * k2[0], qx + d * k2[1], qy + d * k2[2], qz + d * k2[3],
                   ex + d * k2[4], ey + d * k2[5], ez + d * k2[6], gj[1], fj[1])
        k4 = deriv(qw + dt * k3[0], qx + dt * k3[1], qy + dt * k3[2], qz + dt * k3[3],
                   ex + dt * k3[4], ey + dt * k3[5], ez + dt * k3[6], gj[2], fj[2])
        s = dt / 6.0
        qw += s * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0])
        qx += s * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1])
        qy += s * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
        qz += s * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3])
        ex += s * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4])
        ey += s * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5])
        ez += s * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6])
        nq = 1.0 / sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        qw, qx, qy, qz = qw * nq, qx * nq, qy * nq, qz * nq
        out[j + 1] = (qw, qx, qy, qz, ex, ey, ez)
    return out



def substeps(grid: np.ndarray, breakpoints: list[float], h_max: float
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """RK4 substeps over ``grid`` (from ``t0`` on) and the breakpoints, at most ``h_max`` long.

    Returns the start ``a`` and length ``hs`` of every substep, and for each time of ``grid``
    the index of the state that ends on it (0 for the initial state).
    """
    nodes = np.unique(np.concatenate([grid, breakpoints]))
    h = np.diff(nodes)
    nsub = np.maximum(np.ceil(h / h_max - 1e-9).astype(int), 1)
    a = np.repeat(nodes[:-1], nsub)
    hs = np.repeat(h / nsub, nsub)
    a = a + hs * (np.arange(a.shape[0]) - np.repeat(np.cumsum(nsub) - nsub, nsub))
    # the output samples are the ends of the substeps that land on grid times
    ends = np.cumsum(nsub)  # substep index (1-based) ending at nodes[1:]
    node_of_grid = np.searchsorted(nodes, grid)
    return a, hs, np.concatenate(([0], ends))[node_of_grid]
