r"""Energy-limited impedance: the spring is scaled by ``lambda`` to bound the robot's energy.

The paper's modulation (Lachner et al.; paper Eq. of the modulated task-space impedance): with
the kinetic energy ``T = 1/2 dq^T M(q) dq`` and the elastic energy ``U = 1/2 dx^T K dx`` of the
displacement ``dx = x0 - x``,

.. math:: \lambda = \begin{cases} 1 & T + U \le L_{max} \\
          \max(0, (L_{max} - T) / U) & \text{otherwise} \end{cases}

The total energy ``T + lambda U`` is then at most ``L_max`` whenever ``T`` alone is.

What ``lambda`` scales is a choice. The paper scales stiffness *and* damping,
``lambda (K dx + B (v0 - v))`` (``modulate_damping=True``); when ``T >= L_max`` that is no
torque at all, and an arm that is moving with more than ``L_max`` coasts, undamped, for ever.
The default scales only the parts that can inject energy, as energy-tank methods do:
``lambda (K dx + B v0) - B v``. The dissipative ``-B v`` always acts, so the arm is never left
undamped, and at rest away from the virtual point (``T = 0``) ``lambda = min(1, L_max / U) > 0``,
so the spring still pulls: the only rest state for a fixed virtual point, without external
forces, is the virtual point itself, where ``lambda`` is 1 again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import nonnegative, positive
from ..actions import Action, BoundAction, BoundTaskAction
from ..errors import InvalidParameterError
from ..robots.protocol import Robot
from .impedance import JointImpedance, TaskImpedance, check_dof, check_frame

__all__ = ["EnergyLimited", "energy_modulation"]


def energy_modulation(kinetic: float, potential: float, max_energy: float) -> float:
    r"""Return the modulation factor ``lambda`` in [0, 1] from ``T``, ``U`` and ``L_max`` [J].

    .. math:: \lambda = 1 \text{ if } T + U \le L_{max}, \text{ else }
              \max\big(0, (L_{max} - T) / U\big)

    With ``U = 0`` (a zero stiffness, or exactly at the virtual point) and ``T > L_max`` the
    quotient is ``-inf`` and the ``max`` gives 0: no stiffness can lower the kinetic energy.

    Raises
    ------
    InvalidParameterError
        An energy that is not a finite non-negative number, or ``max_energy`` not positive.
    """
    return _modulation(nonnegative(kinetic, "kinetic"), nonnegative(potential, "potential"),
                       positive(max_energy, "max_energy"))


def _modulation(kinetic: float, potential: float, max_energy: float) -> float:
    # energy_modulation without the checks, for the control tick (the values are computed)
    if kinetic + potential <= max_energy:
        return 1.0
    if potential <= 0.0:
        return 0.0
    return max(0.0, (max_energy - kinetic) / potential)


_SIGNALS = ("lambda", "energy", "kinetic", "potential")


@dataclass(frozen=True, eq=False)
class EnergyLimited(Action):
    r"""An impedance whose spring is scaled by ``lambda`` in [0, 1] to bound the energy.

    .. math:: \tau = \lambda (K \Delta x + B \dot x_0) - B \dot x \quad \text{(default)},
              \qquad \tau = \lambda (K \Delta x + B (\dot x_0 - \dot x))
              \quad \text{(paper, } \texttt{modulate\_damping=True)}

    (mapped by ``J_v^T`` for a task-space impedance). Guaranteed at every tick, both ways:
    ``0 <= lambda <= 1``, and ``T + lambda U <= L_max`` whenever ``T <= L_max``. By default the
    dissipative damping ``-B dx/dt`` is never scaled: with ``T > L_max`` the action is pure
    damping, and at rest away from the virtual point the spring still pulls (``lambda =
    min(1, L_max / U) > 0``), so the arm comes to rest only at a fixed virtual point, where
    ``lambda`` is 1. The approach can be slow when ``L_max`` is far below the spring's energy:
    the pull is then about ``2 L_max / |dx|`` for a scalar ``K``. Not guaranteed: a bound on
    ``T`` itself (an external push adds energy the controller does not control).

    With ``modulate_damping=True`` (the paper's formula, used to reproduce its example) the
    damping is scaled as well: once ``T >= L_max`` no torque acts, and an arm moving with more
    than ``L_max`` coasts, undamped.

    Signals, every tick: ``"lambda"`` (the factor), ``"kinetic"`` (``T`` [J]),
    ``"potential"`` (the unscaled elastic energy ``U`` [J]) and ``"energy"`` (``T + lambda U``
    [J], the total energy the limit bounds).

    Parameters
    ----------
    impedance : TaskImpedance or JointImpedance
        The impedance to modulate; its damping is the base damping.
    max_energy : float
        ``L_max`` [J] > 0.
    modulate_damping : bool
        Scale the damping too (the paper's formula); False by default.
    """

    impedance: TaskImpedance | JointImpedance
    max_energy: float
    modulate_damping: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.modulate_damping, bool):
            raise InvalidParameterError(
                f"modulate_damping must be True or False; got {self.modulate_damping!r}")
        if not isinstance(self.impedance, TaskImpedance | JointImpedance):
            raise InvalidParameterError(
                "impedance must be a TaskImpedance or a JointImpedance; "
                f"got {type(self.impedance).__name__}")
        object.__setattr__(self, "max_energy", positive(self.max_energy, "max_energy"))

    def evaluate(self, robot: Robot, t: float) -> tuple[np.ndarray, dict[str, float]]:
        """Joint torques [N m], shape (n,), and the signals, at the robot's state and ``t``."""
        z = self.impedance
        if isinstance(z, TaskImpedance):
            dx, dv = z.displacement(robot, t)
        else:
            check_dof(robot, z.virtual.n_dims, "virtual")
            dx, dv = z.virtual.position(t) - robot.q, z.virtual.velocity(t) - robot.dq
        Kdx = z.stiffness @ dx
        U = 0.5 * float(dx @ Kdx)
        T = 0.5 * float(robot.dq @ robot.mass_matrix() @ robot.dq)
        lam = _modulation(T, U, self.max_energy)
        if self.modulate_damping:  # the paper's formula: lambda (K dx + B dv)
            f = lam * (Kdx + z.damping @ dv)
        else:  # lambda (K dx + B v0) - B v: the dissipative -B v always acts
            v = (z.virtual.velocity(t) - dv)
            f = lam * (Kdx + z.damping @ z.virtual.velocity(t)) - z.damping @ v
        tau = robot.jacobian(z.frame)[:3].T @ f if isinstance(z, TaskImpedance) else f
        return tau, {"lambda": lam, "energy": T + lam * U, "kinetic": T, "potential": U}

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Joint torques [N m], shape (n,)."""
        return self.evaluate(robot, t)[0]

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Sample the virtual trajectory; a task-space impedance stays a task-space term."""
        z = self.impedance
        if isinstance(z, TaskImpedance):
            check_frame(robot, z.frame)
            return _BoundEnergyTask(self, robot, times)
        check_dof(robot, z.virtual.n_dims, "virtual")
        return _BoundEnergyJoint(self, robot, times)

    def __repr__(self) -> str:
        paper = ", modulate_damping=True" if self.modulate_damping else ""
        return f"EnergyLimited({self.impedance!r}, max_energy={self.max_energy:g}{paper})"


class _EnergyBase:
    def _setup(self, e: EnergyLimited, robot: Robot, times: np.ndarray) -> None:
        z = e.impedance
        s = z.virtual.sample(times)
        self.robot, self.L, self.modulate_damping = robot, e.max_energy, e.modulate_damping
        self.K, self.B = np.array(z.stiffness), np.array(z.damping)
        self.x0, self.v0 = s.positions, s.velocities
        self.Bv0 = s.velocities @ self.B.T
        self.signals: dict[str, float | np.ndarray] = dict.fromkeys(_SIGNALS, 0.0)
        self.signals["lambda"] = 1.0

    def _modulated(self, k: int, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        r = self.robot
        dx = self.x0[k] - x
        Kdx = self.K.dot(dx)
        U = 0.5 * float(dx.dot(Kdx))
        T = r.kinetic_energy()
        lam = _modulation(T, U, self.L)
        s = self.signals
        s["lambda"], s["energy"], s["kinetic"], s["potential"] = lam, T + lam * U, T, U
        if self.modulate_damping:  # the paper's formula: lambda (K dx + B dv)
            return lam * (Kdx + self.B.dot(self.v0[k] - v))
        return lam * (Kdx + self.Bv0[k]) - self.B.dot(v)  # -B v, the dissipative part, always


class _BoundEnergyTask(_EnergyBase, BoundTaskAction):
    def __init__(self, e: EnergyLimited, robot: Robot, times: np.ndarray) -> None:
        self._setup(e, robot, times)
        assert isinstance(e.impedance, TaskImpedance)  # EnergyLimited.bind checked
        self.frame = e.impedance.frame
        self._out = np.zeros(6)

    def force(self, k: int, t: float) -> np.ndarray:
        r, f = self.robot, self.frame
        self._out[:3] = self._modulated(k, r.frame_position(f), r.jacobian(f)[:3].dot(r.dq))
        return self._out


class _BoundEnergyJoint(_EnergyBase, BoundAction):
    def __init__(self, e: EnergyLimited, robot: Robot, times: np.ndarray) -> None:
        self._setup(e, robot, times)

    def torque(self, k: int, t: float) -> np.ndarray:
        return self._modulated(k, self.robot.q, self.robot.dq)
