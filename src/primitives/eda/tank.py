r"""An energy tank: a passivity guard for variable impedance (Ferraguti et al. 2013, 2015).

Changing a stiffness while the spring is stretched injects energy no physical spring would.
The tank splits the force of a :class:`~primitives.eda.VariableTaskImpedance` into a passive
part (the constant spring ``K_min`` and the damping ``B(t)``) and an active part (the rest of
the stiffness) whose power is paid from a virtual energy store ``E``:

.. math::

    F = K_{min} \tilde x + B(t) \dot{\tilde x} + \gamma\, (K(t) - K_{min}) \tilde x,
    \qquad \tilde x = p_0 - p, \qquad P_a = \big((K(t) - K_{min}) \tilde x\big) \cdot v

    E_{k+1} = \min\big(E_{max},\ E_k + \Delta t\, (\dot{\tilde x}^T B \dot{\tilde x}
              - \gamma P_a)\big)

The tank collects the energy the damping dissipates and pays for the active power. The factor
``gamma`` in [0, 1] is the largest that keeps ``E_{k+1} >= E_min`` (the tank's energy never
falls below its minimum; Ferraguti et al. 2013 switch the active part off when the tank is
empty) and ``|gamma P_a| <= P_max`` (the controller's power is bounded, Ferraguti et al. 2015).
With a constant virtual point the storage ``T + 1/2 x~^T K_min x~ + E`` of the closed loop then
never grows but by what the environment does on the robot.

Signals: ``"tank"`` (``E_k`` [J]), ``"tank_scale"`` (``gamma``), ``"tank_power"``
(``gamma P_a`` [W]), with the impedance's ``"stiffness"`` and ``"damping"``.

References
----------
Ferraguti, Secchi, Fantuzzi, "A tank-based approach to impedance control with variable
stiffness", ICRA 2013. Ferraguti et al., "An energy tank-based interactive control
architecture for autonomous and teleoperated robotic surgery", IEEE T-RO 31(5), 2015.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import nonnegative, positive
from ..actions import Action, BoundTaskAction
from ..errors import InvalidParameterError
from ..robots.protocol import Robot
from .impedance import check_frame
from .variable import VariableTaskImpedance, _BoundVariable

__all__ = ["EnergyTank"]


@dataclass(frozen=True, eq=False)
class EnergyTank(Action):
    """A variable task impedance whose non-passive power is drawn from an energy tank.

    Parameters
    ----------
    impedance : VariableTaskImpedance
        The guarded impedance.
    initial : float
        ``E_0`` [J], the tank's energy at the start of a run.
    minimum : float
        ``E_min`` [J] > 0, below which the tank never goes.
    maximum : float
        ``E_max`` [J] >= ``initial``: dissipated energy beyond it is not stored.
    max_power : float
        ``P_max`` [W], bound on the power of the active part.
    passive_stiffness : float, optional
        ``K_min`` [N/m] (times the identity); by default the smallest stiffness of the run
        (of an isotropic schedule; the smallest eigenvalue of the gains otherwise).
    """

    impedance: VariableTaskImpedance
    initial: float = 1.0
    minimum: float = 0.1
    maximum: float = 10.0
    max_power: float = math.inf
    passive_stiffness: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.impedance, VariableTaskImpedance):
            raise InvalidParameterError(
                f"impedance must be a VariableTaskImpedance; got {type(self.impedance).__name__}")
        for name in ("initial", "minimum", "maximum"):
            object.__setattr__(self, name, positive(getattr(self, name), name))
        p = float(self.max_power)
        if not p > 0.0:  # inf is allowed: no power bound
            raise InvalidParameterError(f"max_power must be positive (or inf); got {p!r}")
        object.__setattr__(self, "max_power", p)
        if not self.minimum <= self.initial <= self.maximum:
            raise InvalidParameterError(
                f"the tank needs minimum <= initial <= maximum; got {self.minimum:g}, "
                f"{self.initial:g}, {self.maximum:g}")
        if self.passive_stiffness is not None:
            object.__setattr__(self, "passive_stiffness",
                               nonnegative(self.passive_stiffness, "passive_stiffness"))

    @property
    def frame(self) -> str:
        """The impedance's frame."""
        return self.impedance.frame

    def torque(self, robot: Robot, t: float) -> np.ndarray:  # pragma: no cover - stateful
        """Not defined outside a run: the tank's state lives in the bound form."""
        raise InvalidParameterError("EnergyTank has state; use it in Simulation.run")

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Bind the impedance on the grid and fill the tank."""
        check_frame(robot, self.frame)
        return _BoundTank(self, robot, times)

    def __repr__(self) -> str:
        return (f"EnergyTank({self.impedance!r}, initial={self.initial:g}, "
                f"minimum={self.minimum:g}, maximum={self.maximum:g}, "
                f"max_power={self.max_power:g})")


class _BoundTank(BoundTaskAction):
    def __init__(self, e: EnergyTank, robot: Robot, times: np.ndarray) -> None:
        self.z = _BoundVariable(e.impedance, robot, times)
        self.robot, self.frame = robot, e.frame
        Kall = self.z.K
        kmin = float(np.linalg.eigvalsh(Kall).min()) if e.passive_stiffness is None \
            else float(e.passive_stiffness)
        self.Kmin = kmin
        self.Ka = Kall - kmin * np.eye(3)  # the active stiffness, per tick
        self.dt = float(times[1] - times[0]) if times.shape[0] > 1 else 0.0
        self.E, self.Emin, self.Emax, self.Pmax = e.initial, e.minimum, e.maximum, e.max_power
        self.signals = dict(self.z.signals)
        self.signals.update(tank=self.E, tank_scale=1.0, tank_power=0.0)
        self._out = np.zeros(6)

    def force(self, k: int, t: float) -> np.ndarray:
        r, f, z = self.robot, self.frame, self.z
        v = r.jacobian(f)[:3].dot(r.dq)
        dp = z.x0[k] - r.frame_position(f)
        dv = z.v0[k] - v
        B = z.current_damping(k)
        Bdv = B.dot(dv)
        Fa = self.Ka[k].dot(dp)
        Pa = float(Fa.dot(v))
        Pd = float(dv.dot(Bdv))  # >= 0: B is positive semi-definite
        E, dt = self.E, self.dt
        g = 1.0
        if Pa != 0.0:
            g = min(1.0, self.Pmax / abs(Pa))
            if Pa > 0.0 and dt > 0.0:
                g = min(g, max(0.0, (E + dt * Pd - self.Emin) / (dt * Pa)))
        self._out[:3] = self.Kmin * dp + Bdv + g * Fa
        s = self.signals
        s["tank"], s["tank_scale"], s["tank_power"] = E, g, g * Pa
        s["stiffness"], s["damping"] = z.K_signal[k], z.B_signal[k] \
            if z.B_signal is not None else B
        self.E = min(self.Emax, E + dt * (Pd - g * Pa))
        return self._out
