"""Energy: passivity of constant-virtual impedances, and the energy bound of EnergyLimited."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.eda import (
    EnergyLimited,
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Submovement,
    TaskImpedance,
    energy_modulation,
)
from primitives.errors import InvalidParameterError


def _kinetic(arm, run) -> np.ndarray:
    """T = 1/2 dq^T M(q) dq along a record, from the robot model (not from the controller)."""
    m = arm.model
    out = np.empty(len(run.t))
    for i, (q, dq) in enumerate(zip(run.q, run.dq, strict=True)):
        m.update(q, dq)
        out[i] = 0.5 * dq @ m.mass_matrix() @ dq
    return out


def _elastic(d: np.ndarray, K: np.ndarray) -> np.ndarray:
    return 0.5 * np.einsum("ij,jk,ik->i", d, K, d)


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_constant_virtual_with_damping_never_gains_energy(name: str) -> None:
    # Closed loop with constant p0: dE/dt = -dp^T B dp - dq^T Bq dq <= 0 for
    # E = T + 1/2 (p0 - p)^T K (p0 - p) (gravity, on the Panda, is compensated).
    arm = pm.robots.load(name)
    q = arm.home if name == "panda" else np.array([0.3, 1.0])
    dq = np.linspace(-1.0, 1.0, arm.dof) if name == "panda" else np.array([2.0, -1.0])
    p0 = arm.forward_kinematics(q) + [0.1, -0.1, 0.05]
    K = np.array([[300.0, 20.0, 0.0], [20.0, 200.0, 0.0], [0.0, 0.0, 250.0]])
    Z = TaskImpedance(K, [20.0, 10.0, 15.0], virtual=p0) + JointDamping(2.0)
    if name == "panda":
        Z = Z + GravityCompensation()
    run = arm.simulation().run(Z, duration=2.0, q=q, dq=dq)
    E = _kinetic(arm, run) + _elastic(p0 - run.p, K)
    assert np.diff(E).max() <= 1e-6 * E[0]  # to integrator error
    assert E[-1] < 0.05 * E[0]  # and the damping does dissipate


def test_joint_impedance_with_constant_virtual_is_passive() -> None:
    arm = pm.robots.load("planar5")
    q0 = np.full(5, 0.4)
    Z = JointImpedance([40, 30, 20, 10, 5], 3.0, virtual=q0)
    run = arm.simulation().run(Z, duration=2.0, q=np.zeros(5), dq=np.ones(5))
    d = q0 - run.q
    E = _kinetic(arm, run) + 0.5 * np.einsum("ij,j,ij->i", d, [40, 30, 20, 10, 5], d)
    assert np.diff(E).max() <= 1e-6 * E[0]


def test_modulation_factor_formula() -> None:
    assert energy_modulation(0.5, 1.0, 2.5) == 1.0
    assert energy_modulation(1.0, 3.0, 2.5) == pytest.approx(0.5)
    assert energy_modulation(3.0, 1.0, 2.5) == 0.0  # kinetic alone above the limit
    assert energy_modulation(3.0, 0.0, 1.0) == 0.0  # no elastic energy to take away: 0, not 1/0
    with pytest.raises(InvalidParameterError, match="max_energy"):
        EnergyLimited(TaskImpedance(1, 1, [0, 0, 0]), max_energy=0.0)
    with pytest.raises(InvalidParameterError, match="impedance"):
        EnergyLimited(JointDamping(1.0), max_energy=1.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("paper", [True, False], ids=["paper formula", "default"])
def test_energy_limited_task_impedance_bounds_the_energy_during_contact(paper: bool) -> None:
    arm = pm.robots.load("planar2-box")
    q_init = [np.pi / 12, 5 * np.pi / 6]
    p_i = arm.forward_kinematics(q_init)
    p0 = Submovement(start=p_i, goal=p_i + [0, 1.2, 0], duration=1.0, t0=0.3)
    L = 2.5
    Z = EnergyLimited(TaskImpedance(60, 20, virtual=p0), max_energy=L, modulate_damping=paper)
    sim = arm.simulation()
    sim.at(1.0, 2.0, lambda s: s.move_body("box", dx=[-0.0005, 0, 0]))
    run = sim.run(Z, duration=3.0, q=q_init)
    # independent truth: energies recomputed from the record and the model
    T = _kinetic(arm, run)
    U = _elastic(p0.position(run.t) - run.p, 60 * np.eye(3))
    np.testing.assert_allclose(run.signals["kinetic"], T, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(run.signals["potential"], U, rtol=1e-9, atol=1e-12)
    # the paper's rule, written out here rather than taken from the library
    lam = np.where(T + U <= L, 1.0, np.maximum(0.0, (L - T) / np.maximum(U, 1e-300)))
    np.testing.assert_allclose(run.signals["lambda"], lam, atol=1e-12)
    below = T <= L
    assert below.all()
    assert (T + lam * U)[below].max() <= L * (1 + 1e-12)
    np.testing.assert_allclose(run.signals["energy"], T + lam * U, rtol=1e-9, atol=1e-12)
    # the contact really happened: the full spring would have stored more than L_max
    assert U.max() > 2 * L and run.signals["lambda"].min() < (0.1 if paper else 0.2)
    # and after the box slid away the arm reached the goal
    assert np.linalg.norm(run.p[-1] - (p_i + [0, 1.2, 0])) < 0.02


def _joint_case(paper: bool, duration: float):
    arm = pm.robots.load("planar2")
    q0 = Submovement(start=[0, 0], goal=[1.5, -1.0], duration=0.5)
    Z = EnergyLimited(JointImpedance(400, 20, virtual=q0), max_energy=2.0, modulate_damping=paper)
    return arm, q0, arm.simulation().run(Z, duration=duration, q=[0, 0])


def test_default_energy_limit_keeps_the_damping_and_reaches_the_goal() -> None:
    # The limit (2 J) is far below the spring's energy (U ~ 650 J at the end of the virtual
    # movement), the case where the paper's formula locks up (next test).
    arm, q0, run = _joint_case(paper=False, duration=10.0)
    T = _kinetic(arm, run)
    U = _elastic(q0.position(run.t) - run.q, 400 * np.eye(2))
    lam = np.where(T + U <= 2.0, 1.0, np.maximum(0.0, (2.0 - T) / np.maximum(U, 1e-300)))
    # the torque is lambda (K dq + B dq0/dt) - B dq/dt, recomputed from the record
    tau = (lam[:, None] * (400 * (q0.position(run.t) - run.q) + 20 * q0.velocity(run.t))
           - 20 * run.dq)
    np.testing.assert_allclose(run.tau, tau, atol=1e-9)
    assert T.max() <= 2.0                              # the arm never held more than L_max
    np.testing.assert_allclose(run.q[-1], [1.5, -1.0], atol=1e-3)   # it reached the goal
    assert T[-1] < 1e-6 and run.signals["lambda"][-1] == 1.0         # at rest, lambda back to 1
    # energy balance on the simulated arm (no gravity, no passive forces on this model): the
    # kinetic energy changes by the work of the recorded torques (trapezoidal in the velocity)
    work = np.concatenate([[0.0], np.cumsum(np.einsum(
        "ij,ij->i", run.tau[:-1], 0.5 * (run.dq[1:] + run.dq[:-1]))) * 1e-3])
    assert np.abs(T - T[0] - work).max() < 1e-3


def test_paper_formula_leaves_a_fast_arm_undamped_as_documented() -> None:
    # With modulate_damping=True, T >= L_max gives lambda = 0 and no torque at all: the arm
    # coasts past its goal. This is the failure mode the default avoids.
    arm, _, run = _joint_case(paper=True, duration=4.0)
    T = _kinetic(arm, run)
    coasting = T >= 2.0 - 1e-6
    assert np.linalg.norm(run.q[-1] - [1.5, -1.0]) > 1.0
    assert T[-1] > 1.0 and run.signals["lambda"][-1] < 1e-3
    np.testing.assert_allclose(run.tau[coasting], 0.0, atol=1e-6)


def test_unlimited_impedance_exceeds_the_bound_in_the_same_contact() -> None:
    arm = pm.robots.load("planar2-box")
    q_init = [np.pi / 12, 5 * np.pi / 6]
    p_i = arm.forward_kinematics(q_init)
    p0 = Submovement(start=p_i, goal=p_i + [0, 1.2, 0], duration=1.0, t0=0.3)
    run = arm.simulation().run(TaskImpedance(60, 20, virtual=p0), duration=1.5, q=q_init)
    E = _kinetic(arm, run) + _elastic(p0.position(run.t) - run.p, 60 * np.eye(3))
    assert E.max() > 2.5


def test_energy_limited_joint_impedance_and_unbound_form() -> None:
    arm = pm.robots.load("planar2")
    q0 = Submovement(start=[0, 0], goal=[1.5, -1.0], duration=0.5)
    Z = EnergyLimited(JointImpedance(400, 20, virtual=q0), max_energy=1.0)
    run = arm.simulation().run(Z, duration=1.0, q=[0, 0])
    T = _kinetic(arm, run)
    U = _elastic(q0.position(run.t) - run.q, 400 * np.eye(2))
    lam = run.signals["lambda"]
    ok = T <= 1.0
    assert ok.any() and (T + lam * U)[ok].max() <= 1.0 + 1e-12
    assert lam.min() < 1.0
    # the unbound form (tau = Z(robot, t)) gives the same torques as the run's bound form
    m = arm.model
    for k in (0, 100, 400, 900):
        m.update(run.q[k], run.dq[k])
        np.testing.assert_allclose(Z(m, run.t[k]), run.tau[k], atol=1e-9)


@pytest.mark.parametrize("paper", [True, False], ids=["paper formula", "default"])
def test_energy_limit_with_zero_stiffness_does_not_divide_by_zero(paper: bool) -> None:
    # K = 0 (allowed: positive semi-definite) makes U = 0; fast motion puts T above the limit
    arm = pm.robots.load("planar2")
    Z = EnergyLimited(JointImpedance(0.0, 10.0, virtual=[0.0, 0.0]), max_energy=0.1,
                      modulate_damping=paper)
    run = arm.simulation().run(Z, duration=0.2, q=[0.0, 0.0], dq=[3.0, 3.0])
    assert run.stopped is None
    assert np.all(run.signals["lambda"][run.signals["kinetic"] > 0.1] == 0.0)
    if paper:
        np.testing.assert_allclose(run.tau, 0.0)  # lambda = 0 removes the damping too
    else:
        np.testing.assert_allclose(run.tau, -10.0 * run.dq, atol=1e-12)  # the damping stays
