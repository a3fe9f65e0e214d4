"""Learning by trial on an arm of one's own: what a user's review found (each failed before).

Truths: the Python path with MuJoCo's own dynamics (mj_rne) against the native engine; a
posture held against gravity; errors raised when a task is made, not as every episode's.
"""

from __future__ import annotations

import copy
import warnings

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives.learn.library import make_task
from primitives.native import NativeFallbackWarning
from primitives.robots import PinocchioModel, RobotArm

ARM = """<mujoco><worldbody>
  <body name="upper"><joint name="shoulder" axis="0 -1 0" damping="0.1"/>
    <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.03" mass="1.5"/>
    <body name="fore" pos="0.4 0 0"><joint name="elbow" axis="0 -1 0" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.025" mass="0.8"/>
      <site name="ee" pos="0.3 0 0"/></body></body></worldbody>
  <actuator><motor joint="shoulder"/><motor joint="elbow"/></actuator></mujoco>"""


@pytest.fixture
def own(tmp_path):
    path = tmp_path / "arm.xml"
    path.write_text(ARM)
    mj = mujoco.MjModel.from_xml_path(str(path))
    return RobotArm("my-arm", PinocchioModel.from_file(path), mj, [0.3, 0.6]), path


def test_edited_masses_without_mj_setconst_run_natively_only_if_correct(own) -> None:
    arm, path = own
    heavy = copy.deepcopy(arm.mj_model)
    heavy.body_mass[heavy.body("fore").id] += 1.0  # MuJoCo's subtree masses are now stale
    mine = RobotArm("heavy", PinocchioModel.from_file(path), heavy, arm.home)
    Z = pm.eda.JointImpedance(50.0, 5.0, arm.home) + pm.eda.GravityCompensation()
    python = mine.simulation(control_model="mujoco").run(Z, 0.3)
    with pytest.warns(NativeFallbackWarning, match="mj_setConst"):
        native = mine.simulation(control_model="mujoco").run(Z, 0.3, engine="native")
    np.testing.assert_array_equal(native.tau, python.tau)  # the Python path's, not wrong
    mujoco.mj_setConst(heavy, mujoco.MjData(heavy))  # as the message says: then it compiles
    with warnings.catch_warnings():
        warnings.simplefilter("error", NativeFallbackWarning)
        fixed = mine.simulation(control_model="mujoco").run(Z, 0.3, engine="native")
    np.testing.assert_allclose(fixed.tau, python.tau, atol=1e-9)


def test_a_payload_the_mujoco_controller_reads_gives_one_cost_on_both_engines() -> None:
    # the payload changes the arm's masses: natively, gravity compensation reads MuJoCo's
    # subtree masses, which must be derived again (it ran with the unloaded ones)
    urdf = pm.robots.example_robot_data_path() / "xarm_description/urdf/xarm7.urdf"
    arm = pm.robots.from_urdf(urdf, "link7", home=[0.0, -0.5, 0.0, 0.8, 0.0, 1.3, 0.0])
    p = arm.forward_kinematics(arm.home)
    policy = pm.learn.ImpedancePolicy(pm.dmp.DMP.discrete(n_dims=3, n_basis=3), p, p + 0.05,
                                      0.3, stiffness=800.0, mass=1.0,
                                      extra=pm.eda.GravityCompensation())
    dist = pm.learn.Disturbance(payload=3.0, frame="link7")
    costs = []
    for engine in ("python", "native"):
        task = pm.learn.Task(arm, policy, lambda r: float(np.abs(r.q[-1] - arm.home).sum()),
                             0.5, disturbance=dist, control_model="mujoco", engine=engine)
        with warnings.catch_warnings():
            warnings.simplefilter("error", NativeFallbackWarning)  # natively, not a fallback
            costs.append(task.evaluate(policy.parameters, [4]).cost)
    assert np.isfinite(costs[0]) and costs[0] == pytest.approx(costs[1], rel=1e-9)


def test_a_pinocchio_model_wrong_on_purpose_is_not_replaced_by_mujocos(own) -> None:
    arm, path = own
    wrong = copy.deepcopy(arm.mj_model)
    wrong.body_mass[wrong.body("fore").id] *= 2.0
    mujoco.mj_setConst(wrong, mujoco.MjData(wrong))
    belief = PinocchioModel.from_file(path)  # the controller believes the lighter arm
    mine = RobotArm("wrong", belief, wrong, arm.home)
    Z = pm.eda.JointImpedance(50.0, 5.0, arm.home) + pm.eda.GravityCompensation()
    python = mine.simulation(control_model="pinocchio").run(Z, 0.5)
    with pytest.warns(NativeFallbackWarning, match="Pinocchio model.*differs"):
        native = mine.simulation(control_model="pinocchio").run(Z, 0.5, engine="native")
    np.testing.assert_array_equal(native.q, python.q)
    truth = mine.simulation(control_model="mujoco").run(Z, 0.5)
    assert np.abs(truth.q[-1] - python.q[-1]).max() > 1e-3  # the belief does matter


def test_extra_terms_hold_an_arm_with_gravity_and_run_natively() -> None:
    urdf = pm.robots.example_robot_data_path() / "xarm_description/urdf/xarm7.urdf"
    arm = pm.robots.from_urdf(urdf, "link7", home=[0.0, -0.5, 0.0, 0.8, 0.0, 1.3, 0.0])
    p = arm.forward_kinematics(arm.home)
    dmp = pm.dmp.DMP.discrete(n_dims=3, n_basis=3)
    bare = pm.learn.ImpedancePolicy(dmp, p, p, 0.3, stiffness=800.0, mass=1.0)
    held = pm.learn.ImpedancePolicy(dmp, p, p, 0.3, stiffness=800.0, mass=1.0,
                                    extra=pm.eda.GravityCompensation() + pm.eda.JointDamping(2.0))
    drift = []
    for policy in (bare, held):
        task = pm.learn.Task(arm, policy, lambda r: float(np.linalg.norm(r.p[-1] - p)), 0.5)
        drift.append(task.rollout(policy.parameters).q)
    assert np.abs(drift[0][-1] - arm.home).max() > 0.05  # the hand alone: the arm sags
    assert np.abs(drift[1][-1] - arm.home).max() < 1e-3  # compensated and damped: it holds
    theta = held.parameters + 0.01
    assert held.with_parameters(theta).extra is held.extra  # fixed, not learned
    costs = [pm.learn.Task(arm, held, lambda r: float(np.linalg.norm(r.p[-1] - p)), 0.5,
                           engine=e).episode(theta).cost for e in ("python", "native")]
    assert costs[0] == pytest.approx(costs[1], abs=1e-9)


def test_a_task_refuses_frames_it_cannot_use_when_it_is_made(own) -> None:
    arm, path = own
    task = make_task("reach").task
    p = arm.forward_kinematics(arm.home)
    policy = pm.learn.ImpedancePolicy(pm.dmp.DMP.discrete(n_dims=3, n_basis=3), p, p, 0.3,
                                      frame="nope")
    with pytest.raises(pm.errors.UnknownNameError, match="policy frame 'nope'"):
        pm.learn.Task(arm, policy, task.cost, 0.3)
    no_ee = mujoco.MjModel.from_xml_string(ARM.replace('name="ee"', 'name="tip"'))
    handless = RobotArm("handless", arm.model, no_ee, arm.home)
    with pytest.raises(pm.errors.UnknownNameError, match="frame .*'ee'"):
        pm.learn.Task(handless, task.policy, task.cost, 0.3)


def test_a_per_tick_cost_of_the_wrong_length_is_said_so() -> None:
    task = make_task("reach").task
    short = pm.learn.Task(task.robot, task.policy, lambda r: np.ones(10), 0.2)
    ep = short.episode(task.policy.parameters)
    assert ep.cost == np.inf and "10 per-tick values for an episode of 200 ticks" in ep.error
    right = pm.learn.Task(task.robot, task.policy, lambda r: np.ones(len(r.t)), 0.2)
    assert right.episode(task.policy.parameters).cost == 200.0


def test_a_pulse_window_after_the_episode_is_refused() -> None:
    task = make_task("reach").task
    late = pm.learn.Disturbance(force=5.0, window=(2.0, 3.0))
    with pytest.raises(pm.errors.InvalidParameterError, match=r"window \(2.0, 3.0\) starts after"):
        pm.learn.Task(task.robot, task.policy, task.cost, 1.5, disturbance=late)
