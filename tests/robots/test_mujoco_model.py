"""The MuJoCo backend's own readings of a model: the torque its motors can apply."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives.eda import JointImpedance, TorqueLimit
from primitives.robots.library import with_mujoco_model
from primitives.robots.mujoco_model import actuator_limits


def _applied(model: mujoco.MjModel, sign: float) -> np.ndarray:
    """The joint torque MuJoCo applies for a control far beyond any range (its truth)."""
    data = mujoco.MjData(model)
    data.ctrl[:] = sign * 1e9
    mujoco.mj_forward(model, data)
    return data.qfrc_actuator.copy()


def _motors(gear: float = 1.0, gain: float = 1.0, ctrl: float | None = None,
            force: float | None = None, joint: float | None = None) -> mujoco.MjModel:
    m = copy.deepcopy(pm.robots.load("planar2").mj_model)
    m.actuator_gear[:, 0] = gear
    m.actuator_gainprm[:, 0] = gain
    if ctrl is not None:
        m.actuator_ctrllimited[:] = 1
        m.actuator_ctrlrange[:] = [-ctrl, ctrl]
    if force is not None:
        m.actuator_forcelimited[:] = 1
        m.actuator_forcerange[:] = [-force, force]
    if joint is not None:  # the first joint only
        m.jnt_actfrclimited[0] = 1
        m.jnt_actfrcrange[0] = [-joint, joint]
    return m


@pytest.mark.parametrize(("motors", "expected"), [
    (dict(gear=2.0, ctrl=10.0), [20.0, 20.0]),  # a control of 10 is 20 N m
    (dict(gear=2.0, gain=3.0, ctrl=1.0), [6.0, 6.0]),
    (dict(gear=2.0, ctrl=10.0, force=6.0), [12.0, 12.0]),  # the force range binds first
    (dict(gear=2.0, ctrl=10.0, force=6.0, joint=9.0), [9.0, 12.0]),  # then the joint's
    (dict(gear=0.5, force=4.0), [2.0, 2.0]),  # no control range: the force range alone
])
def test_the_limits_are_the_torque_mujoco_applies_at_saturation(motors, expected) -> None:
    m = _motors(**motors)
    limits = actuator_limits(m)
    np.testing.assert_allclose(limits, expected, rtol=1e-12)  # worked out by hand
    np.testing.assert_allclose(_applied(m, +1.0), limits, rtol=1e-12)
    np.testing.assert_allclose(_applied(m, -1.0), -limits, rtol=1e-12)


def test_motors_without_ranges_leave_the_joints_unlimited() -> None:
    m = _motors(gear=2.0)
    assert np.all(np.isinf(actuator_limits(m)))
    assert np.all(np.abs(_applied(m, 1.0)) == pytest.approx(2e9))


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_the_loaded_arms_limits_are_their_descriptions_efforts(name: str) -> None:
    arm = pm.robots.load(name)
    np.testing.assert_array_equal(actuator_limits(arm.mj_model), arm.model.torque_limits)
    np.testing.assert_allclose(_applied(arm.mj_model, 1.0), arm.model.torque_limits)


def test_a_torque_limit_on_a_geared_arm_uses_the_whole_range_of_its_motors() -> None:
    planar2 = pm.robots.load("planar2")
    geared = with_mujoco_model(planar2, _motors(gear=2.0, ctrl=10.0))
    Z = TorqueLimit(JointImpedance(2000.0, 10.0, planar2.home + 1.0))  # asks for ~2000 N m
    run = pm.Simulation(geared, control_model="mujoco").run(Z, 0.01)
    # the motors give 20 N m; a limit read off the control range alone would stop at 10
    np.testing.assert_allclose(np.abs(run.tau[0]), [20.0, 20.0], rtol=1e-12)


def test_inverse_dynamics_counts_the_armature_as_mujocos_own_inverse_does(rng) -> None:
    from primitives.robots import MujocoModel

    m = _motors()
    m.dof_armature[:] = [0.5, 0.3]  # rotor inertia: in M, and in the torque ddq needs
    model = MujocoModel(m)
    data = mujoco.MjData(m)
    for _ in range(3):
        q, dq, ddq = rng.standard_normal((3, 2))
        data.qpos[:], data.qvel[:], data.qacc[:] = q, dq, ddq
        mujoco.mj_inverse(m, data)  # no damping, springs or contacts: M ddq + b exactly
        np.testing.assert_allclose(model.inverse_dynamics(q, dq, ddq), data.qfrc_inverse,
                                   rtol=1e-12, atol=1e-12)
        model.update(q, dq)
        np.testing.assert_allclose(model.mass_matrix() @ ddq + model.bias_forces(),
                                   data.qfrc_inverse, rtol=1e-12, atol=1e-12)


def test_an_uneven_range_limits_both_directions_to_its_smaller_side() -> None:
    m = _motors(ctrl=5.0)
    m.actuator_ctrlrange[0] = [-1.0, 5.0]  # MuJoCo applies -1 .. 5 N m on the first joint
    limits = actuator_limits(m)
    np.testing.assert_allclose(limits, [1.0, 5.0], rtol=1e-12)
    np.testing.assert_allclose(_applied(m, -1.0), [-1.0, -5.0], rtol=1e-12)
    np.testing.assert_allclose(_applied(m, +1.0), [5.0, 5.0], rtol=1e-12)
    assert np.all(np.abs(_applied(m, -1.0)) >= limits) and np.all(_applied(m, 1.0) >= limits)


def test_a_model_that_does_not_clamp_controls_is_limited_by_its_force_range_only() -> None:
    m = _motors(ctrl=2.0, force=7.0)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL  # the control range is ignored
    np.testing.assert_allclose(actuator_limits(m), [7.0, 7.0], rtol=1e-12)
    np.testing.assert_allclose(_applied(m, 1.0), [7.0, 7.0], rtol=1e-12)
    m.actuator_forcelimited[:] = 0
    assert np.all(np.isinf(actuator_limits(m))) and np.all(_applied(m, 1.0) == 1e9)


def test_ranges_that_do_not_overlap_and_zero_gains_limit_what_mujoco_lets_through() -> None:
    m = _motors(ctrl=2.0, force=3.0)
    m.actuator_ctrlrange[0] = [-2.0, -1.0]  # the force range [1, 3] then always gives +1
    m.actuator_forcerange[0] = [1.0, 3.0]
    m.actuator_gainprm[1, 0] = 0.0  # no force at all
    np.testing.assert_array_equal(actuator_limits(m), [0.0, 0.0])
    np.testing.assert_allclose(_applied(m, 1.0), [1.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(_applied(m, -1.0), [1.0, 0.0], rtol=1e-12)
    from primitives.errors import InvalidParameterError
    from primitives.robots.mujoco_model import torque_motors

    with pytest.raises(InvalidParameterError, match=r"actuator .* gain 0"):
        torque_motors(m)  # a simulation refuses it by name, before dividing by it


def test_a_motor_with_activation_dynamics_is_bounded_by_its_force_range_alone() -> None:
    from primitives.robots.library import _asset

    xml = _asset("planar2.xml").read_text()
    for j in (1, 2):  # force = gain * act, and act integrates the control: past its range
        xml = xml.replace(f'<motor name="motor{j}" joint="joint{j}"/>',
                          f'<general name="motor{j}" joint="joint{j}" dyntype="integrator" '
                          f'gainprm="1" ctrlrange="-1 1" ctrllimited="true"/>')
    m = mujoco.MjModel.from_xml_string(xml)
    assert np.all(np.isinf(actuator_limits(m)))
    data = mujoco.MjData(m)
    data.ctrl[:] = 1.0
    for _ in range(2000):
        mujoco.mj_step(m, data)
    assert np.all(np.abs(data.qfrc_actuator) > 1.5)  # past the control range's 1 N m
    m.actuator_forcelimited[:], m.actuator_forcerange[:] = 1, [-0.5, 0.5]
    np.testing.assert_allclose(actuator_limits(m), [0.5, 0.5], rtol=1e-12)
    mujoco.mj_forward(m, data)
    np.testing.assert_allclose(np.abs(data.qfrc_actuator), [0.5, 0.5], rtol=1e-12)
