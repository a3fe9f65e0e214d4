"""Variable impedance: bounded schedules, positive gains at every tick, damping from inertia."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.eda import JointDamping, Submovement, TaskImpedance
from primitives.eda.variable import Schedule, VariableTaskImpedance
from primitives.errors import InvalidParameterError, ShapeError
from primitives.trajectory import SampledTrajectory

Q0 = np.array([np.pi / 12, 5 * np.pi / 6])


def test_schedule_stays_within_bounds_for_any_weights(rng: np.random.Generator) -> None:
    t = np.linspace(-0.5, 2.5, 301)
    for _ in range(50):
        w = rng.uniform(-500, 3000, 6)
        s = Schedule(6, bounds=(20.0, 1000.0), weights=w, t0=0.2, duration=1.5)
        K = s(t)
        assert K.min() >= 20.0 - 1e-12 and K.max() <= 1000.0 + 1e-12
        lo, hi = np.clip(w, 20, 1000).min(), np.clip(w, 20, 1000).max()
        assert K.min() >= lo - 1e-9 and K.max() <= hi + 1e-9  # a convex combination
        assert np.allclose(s.activations(t).sum(axis=1), 1.0)


def test_schedule_is_held_outside_its_span_and_constant_for_equal_weights() -> None:
    s = Schedule(5, value=300.0, bounds=(20, 1000), t0=0.2, duration=1.0)
    assert np.allclose(s(np.linspace(0, 2, 50)), 300.0)
    r = s.with_weights([10, 20, 30, 40, 2000])
    assert np.array_equal(r.weights, [20, 20, 30, 40, 1000])
    assert r(0.0) == r(0.2) and r(5.0) == r(1.2)


def _normalised_basis(t: np.ndarray, n: int, t0: float, duration: float) -> np.ndarray:
    # the docstring's formula, written out independently of the class
    c = np.array([t0 + duration * i / (n - 1) for i in range(n)])
    sigma = 0.5 * duration / (n - 1)
    tc = np.minimum(np.maximum(t, t0), t0 + duration)
    phi = np.exp(-0.5 * ((tc[:, None] - c[None, :]) / sigma) ** 2)
    return phi / phi.sum(axis=1, keepdims=True)


def test_schedule_on_long_grids_equals_its_formula_whichever_grid_or_span_came_before() -> None:
    # long grids keep their basis for the process: a grid of the same length, or the same
    # grid under another span, must not be served another grid's values
    a = np.arange(1500) * 1e-3
    b = a + 0.0005
    for n, t0, dur, grid in ((8, 0.2, 1.0, a), (8, 0.2, 1.0, b), (8, 0.3, 1.0, a),
                             (8, 0.2, 0.8, a), (5, 0.2, 1.0, a), (8, 0.2, 1.0, a)):
        s = Schedule(n, bounds=(20.0, 1000.0), weights=np.linspace(50, 900, n), t0=t0,
                     duration=dur)
        expected = _normalised_basis(grid, n, t0, dur)
        got = s.activations(grid)
        assert np.allclose(got, expected, rtol=1e-12, atol=1e-15)
        assert np.allclose(s(grid), expected @ s.weights, rtol=1e-12)
        assert not got.flags.writeable  # shared between calls: nobody may change it
    short = np.linspace(0.0, 1.5, 40)
    got = Schedule(8, t0=0.2).activations(short)
    assert np.allclose(got, _normalised_basis(short, 8, 0.2, 1.0), rtol=1e-12, atol=1e-15)
    assert not got.flags.writeable  # the same on every path


@pytest.mark.parametrize("bad", [(0.0, 10.0), (10.0, 5.0), (-1.0, 1.0), "ab"])
def test_schedule_refuses_bad_bounds(bad: object) -> None:
    with pytest.raises(InvalidParameterError, match="bounds"):
        Schedule(4, 1.0, bad)  # type: ignore[arg-type]


def _virtual(arm: pm.robots.RobotArm) -> Submovement:
    p_i = arm.forward_kinematics(Q0)
    return Submovement(start=p_i, goal=p_i + [0.0, 1.2, 0.0], duration=1.0, t0=0.2)


def test_constant_schedule_with_mass_equals_the_constant_impedance() -> None:
    # An independent implementation: TaskImpedance with K and B = 2 zeta sqrt(m K).
    arm = pm.robots.load("planar2")
    v = _virtual(arm)
    K, m, zeta = 250.0, 1.5, 0.8
    a = arm.simulation().run(VariableTaskImpedance(Schedule(6, K, (20, 1000)), v,
                                                   damping_ratio=zeta, mass=m), 1.5, q=Q0)
    b = arm.simulation().run(TaskImpedance(K, 2 * zeta * np.sqrt(m * K), v), 1.5, q=Q0)
    assert np.allclose(a.q, b.q, atol=1e-10)
    assert np.allclose(a.signals["stiffness"], K)
    assert np.allclose(a.signals["damping"], 2 * zeta * np.sqrt(m * K))


def test_recorded_gains_follow_the_schedule_and_the_inertia() -> None:
    arm = pm.robots.load("planar2")
    s = Schedule(8, bounds=(20, 1000), weights=[100, 900, 50, 400, 30, 1000, 200, 20],
                 t0=0.2, duration=1.0)
    run = arm.simulation().run(VariableTaskImpedance(s, _virtual(arm), inertia_every=1),
                               1.5, q=Q0)
    assert np.allclose(run.signals["stiffness"], s(run.t))
    # B = 2 sqrt(k) Lambda^{1/2}, Lambda = pinv(J M^-1 J^T) from MuJoCo's own model
    mj = arm.mujoco_model()
    for k in (0, 400, 777, 1499):
        mj.update(run.q[k], run.dq[k])
        J = mj.jacobian("ee")[:3]
        lam = np.linalg.pinv(J @ np.linalg.solve(mj.mass_matrix(), J.T), rcond=1e-9)
        B = run.signals["damping"][k]  # the PSD square root is unique: check B B = 4 k Lambda
        target = 4 * run.signals["stiffness"][k] * lam
        assert np.allclose(B, B.T) and np.all(np.linalg.eigvalsh(B) > -1e-9)
        assert np.allclose(B @ B, target, atol=1e-6 * np.abs(target).max())


def test_gains_that_lose_positivity_on_the_grid_are_refused_naming_the_time() -> None:
    arm = pm.robots.load("planar2")
    t = np.linspace(0, 1, 11)
    k = SampledTrajectory(t, np.linspace(100.0, -100.0, 11))
    with pytest.raises(InvalidParameterError, match=r"stiffness .* t = 0\.5"):
        arm.simulation().run(VariableTaskImpedance(k, _virtual(arm), mass=1.0), 1.0, q=Q0)
    full = SampledTrajectory(t, np.tile([100, 0, 0, 0, -1, 0, 0, 0, 100], (11, 1)))
    with pytest.raises(InvalidParameterError, match="positive definite"):
        arm.simulation().run(VariableTaskImpedance(full, _virtual(arm), mass=1.0), 1.0, q=Q0)


def test_bad_arguments_are_refused() -> None:
    v = [0.0, 1.0, 0.0]
    with pytest.raises(InvalidParameterError, match="isotropic"):
        VariableTaskImpedance(SampledTrajectory([0, 1], np.ones((2, 3))), v)
    with pytest.raises(ShapeError, match="1, 3 or 9"):
        VariableTaskImpedance(SampledTrajectory([0, 1], np.ones((2, 2))), v, mass=1.0)
    with pytest.raises(InvalidParameterError, match="stiffness"):
        VariableTaskImpedance("stiff", v)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="inertia_every"):
        VariableTaskImpedance(100.0, v, inertia_every=0)


def test_variable_impedance_adds_up_with_other_actions() -> None:
    arm = pm.robots.load("planar2")
    z = VariableTaskImpedance(Schedule(4, 300.0, (20, 1000)), _virtual(arm), mass=2.0)
    r = arm.model
    r.update(Q0 + 0.1, [0.3, -0.2])
    total = (z + JointDamping(3.0)).torque(r, 0.5)
    assert np.allclose(total, z.torque(r, 0.5) - 3.0 * np.array([0.3, -0.2]))
    assert "VariableTaskImpedance" in repr(z)
