"""Pinocchio and MuJoCo agree on every quantity of the Robot protocol, at random states."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.robots import Robot

ROBOTS = ["planar2", "planar5", "panda", "ur5"]


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("name", ROBOTS)
def test_backends_agree_at_random_states(name: str, rng: np.random.Generator) -> None:
    arm = pm.robots.load(name)
    pin_model, mj_model = arm.model, arm.mujoco_model()
    assert isinstance(pin_model, Robot) and isinstance(mj_model, Robot)
    for _ in range(5):
        q = arm.home + 0.5 * rng.standard_normal(arm.dof)
        dq = rng.standard_normal(arm.dof)
        pin_model.update(q, dq)
        mj_model.update(q, dq)
        assert _rel(pin_model.mass_matrix(), mj_model.mass_matrix()) < 1e-8
        assert _rel(pin_model.bias_forces(), mj_model.bias_forces()) < 1e-8
        assert _rel(pin_model.gravity(), mj_model.gravity()) < 1e-8
        assert _rel(pin_model.frame_position("ee"), mj_model.frame_position("ee")) < 1e-8
        assert _rel(pin_model.frame_rotation("ee"), mj_model.frame_rotation("ee")) < 1e-8
        assert _rel(pin_model.jacobian("ee"), mj_model.jacobian("ee")) < 1e-8
        assert _rel(pin_model.jacobian_dot_dq("ee"), mj_model.jacobian_dot_dq("ee")) < 1e-8
        # MuJoCo's C comes from central differences of M: a looser, documented bound.
        assert _rel(pin_model.coriolis_matrix(), mj_model.coriolis_matrix()) < 1e-6
        ddq = rng.standard_normal(arm.dof)
        assert _rel(pin_model.inverse_dynamics(q, dq, ddq),
                    mj_model.inverse_dynamics(q, dq, ddq)) < 1e-8


def test_planar2_mass_matrix_closed_form(rng: np.random.Generator) -> None:
    model = pm.robots.load("planar2").model
    for q2 in rng.uniform(-np.pi, np.pi, 10):
        model.update([rng.uniform(-3, 3), q2], [0.0, 0.0])
        c = np.cos(q2)
        expected = np.array([[3.5 + c, 1.25 + 0.5 * c], [1.25 + 0.5 * c, 1.25]])
        np.testing.assert_allclose(model.mass_matrix(), expected, atol=1e-12)


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_jacobian_and_dJdq_match_finite_differences(name: str, rng: np.random.Generator) -> None:
    arm = pm.robots.load(name)
    model = arm.model
    q = arm.home + 0.3 * rng.standard_normal(arm.dof)
    dq = rng.standard_normal(arm.dof)
    h = 1e-6
    model.update(q, dq)
    J, dJdq = model.jacobian("ee").copy(), model.jacobian_dot_dq("ee").copy()
    p_plus = model.forward_kinematics(q + h * dq)
    p_minus = model.forward_kinematics(q - h * dq)
    np.testing.assert_allclose(J[:3] @ dq, (p_plus - p_minus) / (2 * h), atol=1e-7)
    model.update(q + h * dq, dq)
    Jp = model.jacobian("ee").copy()
    model.update(q - h * dq, dq)
    Jm = model.jacobian("ee").copy()
    np.testing.assert_allclose(dJdq[:3], ((Jp - Jm) / (2 * h) @ dq)[:3], atol=1e-6)


def test_planar_tip_position_closed_form(rng: np.random.Generator) -> None:
    arm = pm.robots.load("planar2")
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 2)
        expected = [np.cos(q[0]) + np.cos(q[0] + q[1]), np.sin(q[0]) + np.sin(q[0] + q[1]), 0.0]
        np.testing.assert_allclose(arm.forward_kinematics(q, frame="ee"), expected, atol=1e-12)
    np.testing.assert_allclose(arm.forward_kinematics([np.pi / 12, 5 * np.pi / 6]),
                               [0.0, 0.5176381, 0.0], atol=1e-7)


def test_cache_is_read_only_and_refreshed_on_update() -> None:
    model = pm.robots.load("planar2").model
    model.update([0.1, 0.2], [0.0, 0.0])
    J1 = model.jacobian("ee")
    assert model.jacobian("ee") is J1  # computed once per update
    with pytest.raises(ValueError):
        J1[0, 0] = 1.0
    model.update([0.3, 0.2], [0.0, 0.0])
    assert not np.allclose(model.jacobian("ee"), J1)


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_kinetic_energy_is_half_dq_M_dq_on_both_backends(name: str, rng: np.random.Generator
                                                         ) -> None:
    arm = pm.robots.load(name)
    for model in (arm.model, arm.mujoco_model()):
        q, dq = arm.home + 0.3 * rng.standard_normal(arm.dof), rng.standard_normal(arm.dof)
        model.update(q, dq)
        expected = 0.5 * dq @ model.mass_matrix() @ dq
        assert model.kinetic_energy() == pytest.approx(expected, rel=1e-12)
