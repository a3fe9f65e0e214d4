"""The energy tank: its energy balance in a contact run on the simulated arm, and its bounds."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.eda.tank import EnergyTank
from primitives.eda.variable import VariableTaskImpedance
from primitives.errors import InvalidParameterError
from primitives.trajectory import SampledTrajectory

Q0 = np.array([np.pi / 12, 5 * np.pi / 6])
K_MIN = 20.0


def _contact_run(action_of, max_power: float = np.inf):
    """The paper's contact scene: the arm pushes on the box while its stiffness rises from 20
    to 300 N/m (injecting energy: the spring is stretched by ~0.8 m), then the box vanishes."""
    arm = pm.robots.load("planar2-box")
    goal = arm.forward_kinematics(Q0) + [0.0, 1.2, 0.0]
    t = np.linspace(0, 3, 301)
    K = SampledTrajectory(t, np.interp(t, [0, 0.4, 0.9, 3], [K_MIN, K_MIN, 300, 300]))
    Z = VariableTaskImpedance(K, goal, mass=1.0, damping_ratio=0.3)
    sim = arm.simulation()
    sim.at(1.2, lambda s: s.move_body("box", [5.0, 0.0, 0.0]))
    run = sim.run(action_of(Z), duration=2.5, q=Q0)
    m = arm.model
    T, v = np.empty(len(run.t)), np.empty((len(run.t), 3))
    for i, (q, dq) in enumerate(zip(run.q, run.dq, strict=True)):
        m.update(q, dq)  # independent of the controller: the model along the record
        T[i] = 0.5 * dq @ m.mass_matrix() @ dq
        v[i] = m.jacobian("ee")[:3] @ dq
    x = goal - run.p
    return run, T, v, x


def test_without_a_tank_the_stiffening_spring_injects_energy() -> None:
    run, T, _, x = _contact_run(lambda Z: Z)
    H = T + 0.5 * K_MIN * np.sum(x**2, axis=1)
    assert H.max() > 2.0 * H[0]  # what the tank must prevent


def test_tank_keeps_the_closed_loop_passive_and_its_energy_above_the_minimum() -> None:
    run, T, v, x = _contact_run(lambda Z: EnergyTank(Z, initial=1.0, minimum=0.1, maximum=5.0,
                                                     passive_stiffness=K_MIN))
    E = run.signals["tank"]
    assert E.min() >= 0.1 - 1e-12 and E.max() <= 5.0
    # storage T + 1/2 K_min |x~|^2 + E never exceeds its start (static box: passive contact)
    H = T + 0.5 * K_MIN * np.sum(x**2, axis=1) + E
    assert H.max() <= H[0] * (1 + 1e-3)
    assert run.signals["tank_scale"].min() < 0.5  # the guard did act
    # the tank's balance, recomputed from the record: dE = dt (dv^T B dv - gamma P_a)
    dt = run.t[1] - run.t[0]
    B = run.signals["damping"]  # (m,): B = 2 zeta sqrt(m K) on the diagonal
    harvested = B * np.sum(v**2, axis=1)
    expected = np.minimum(5.0, E[:-1] + dt * (harvested[:-1] - run.signals["tank_power"][:-1]))
    assert np.allclose(E[1:], expected, atol=1e-9)


def test_tank_bounds_the_power_of_the_active_part() -> None:
    run, *_ = _contact_run(lambda Z: EnergyTank(Z, initial=4.0, minimum=0.1, maximum=5.0,
                                                max_power=2.0, passive_stiffness=K_MIN))
    assert np.abs(run.signals["tank_power"]).max() <= 2.0 + 1e-9


def test_tank_refuses_inconsistent_levels() -> None:
    Z = VariableTaskImpedance(100.0, [0.0, 1.0, 0.0], mass=1.0)
    with pytest.raises(InvalidParameterError, match="minimum <= initial <= maximum"):
        EnergyTank(Z, initial=0.05, minimum=0.1)
    with pytest.raises(InvalidParameterError, match="max_power"):
        EnergyTank(Z, max_power=0.0)
    with pytest.raises(InvalidParameterError, match="VariableTaskImpedance"):
        EnergyTank(pm.eda.TaskImpedance(1, 1, [0, 0, 0]))  # type: ignore[arg-type]
