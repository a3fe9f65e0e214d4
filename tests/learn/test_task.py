"""Tasks: a loaded robot travels by name, others whole; disturbances do what they say."""

from __future__ import annotations

import cloudpickle as pickle
import numpy as np
import pytest
from learn_support import small_task

import primitives as pm
from primitives.errors import InvalidParameterError


def test_a_task_pickles_its_robot_by_name_and_evaluates_the_same_after() -> None:
    task = small_task(disturbed=True)
    blob = pickle.dumps(task)
    assert len(blob) < 50_000  # no compiled model inside
    back = pickle.loads(blob)
    assert back.robot.name == "planar2"
    th = task.policy.parameters
    assert back.evaluate(th, [1, 2]).cost == task.evaluate(th, [1, 2]).cost


def test_an_arm_of_ones_own_travels_whole_even_under_a_loaded_name(tmp_path) -> None:
    import copy

    from primitives.learn.executors import ProcessExecutor

    stock = small_task()
    arm = stock.robot
    heavy = copy.deepcopy(arm.mj_model)
    heavy.body_mass[1:] *= 3.0  # the mj_model docstring's recipe: edit a copy, make an arm of it
    heavy.body_inertia[1:] *= 3.0
    own = pm.robots.RobotArm(arm.name, arm.model, heavy, arm.home)
    task = pm.learn.Task(own, stock.policy, stock.cost, duration=stock.duration, q=stock.q)
    th = task.policy.parameters
    here = task.episode(th).cost
    assert here != stock.episode(th).cost  # the heavier arm does differ
    assert pickle.loads(pickle.dumps(task)).episode(th).cost == here
    with ProcessExecutor(2) as ex:  # real worker processes: not the stock arm of that name
        out = ex.map(task.episode, [th, th])
    assert [o.value.cost for o in out] == [here, here]
    urdf = pm.robots.example_robot_data_path() / "xarm_description/urdf/xarm7.urdf"
    mine = pm.robots.from_urdf(urdf, "link7")
    back = pickle.loads(pickle.dumps(pm.learn.Task(mine, _xarm_policy(mine), _cost, 0.05)))
    assert back.robot.name == mine.name and back.robot.dof == 7
    np.testing.assert_array_equal(back.robot.forward_kinematics(mine.home),
                                  mine.forward_kinematics(mine.home))


def _cost(run: pm.Record) -> float:
    return float(np.abs(run.q[-1]).sum())


def _xarm_policy(arm: pm.robots.RobotArm) -> pm.learn.ImpedancePolicy:
    p = arm.forward_kinematics(arm.home)
    return pm.learn.ImpedancePolicy(pm.dmp.DMP.discrete(n_dims=3, n_basis=3), p, p + 0.01,
                                    duration=0.05)


def _fresh_rollout(task: pm.learn.Task, theta: np.ndarray) -> pm.Record:
    policy = task.policy.with_parameters(theta)
    sim = task.robot.simulation(control_model=task.control_model, progress=False)
    return sim.run(policy.action(task.times), task.duration, q=task.q, dq=task.dq)


def _same_record(a: pm.Record, b: pm.Record) -> bool:
    arrays = [(a.t, b.t), (a.q, b.q), (a.dq, b.dq), (a.tau, b.tau)]
    arrays += [(a.frames[k], b.frames[k]) for k in a.frames]
    arrays += [(a.rotations[k], b.rotations[k]) for k in a.rotations]
    arrays += [(a.signals[k], b.signals[k]) for k in a.signals]
    return (a.frames.keys() == b.frames.keys() and a.signals.keys() == b.signals.keys()
            and all(np.array_equal(x, y) for x, y in arrays))


@pytest.mark.parametrize("control_model", ["pinocchio", "mujoco"])
def test_the_kept_simulation_gives_a_fresh_simulations_record_bit_for_bit(control_model) -> None:
    base = small_task()
    task = pm.learn.Task(base.robot, base.policy, base.cost, base.duration, q=base.q,
                         control_model=control_model)
    rng = np.random.default_rng(3)
    th = task.policy.parameters
    thetas = [th + 0.5 * rng.standard_normal(th.shape) for _ in range(3)] + [th]
    kept = [task.rollout(x) for x in thetas]  # one simulation, run four times
    assert task._simulation() is task._simulation()
    # a run that failed half-way leaves nothing behind either
    with pytest.raises(pm.errors.ControllerError):
        task._simulation().run(lambda robot, t: 1 / 0, 0.05, q=task.q)
    kept.append(task.rollout(thetas[0]))
    fresh = [_fresh_rollout(task, x) for x in thetas + [thetas[0]]]
    assert all(_same_record(a, b) for a, b in zip(kept, fresh))
    assert not _same_record(kept[0], kept[1])  # the parameters matter


def test_a_force_pulse_displaces_the_arm_by_about_force_over_stiffness() -> None:
    task = small_task(duration=1.0)
    dist = pm.learn.Disturbance(force=1.0, pulses=1, pulse_duration=0.5, window=(0.3, 0.3))
    t2 = pm.learn.Task(task.robot, task.policy, task.cost, 1.0, q=task.q, disturbance=dist)
    th = task.policy.parameters
    quiet, pushed = t2.rollout(th), t2.rollout(th, key=7)
    F = dist.draw(7, 1.0, 1000, 2)["forces"][0]
    k = np.searchsorted(quiet.t, 0.75)  # well into the pulse: the arm has settled
    dp = pushed.p[k] - quiet.p[k]
    assert np.allclose(dp[:2], F[:2] / 300.0, rtol=0.15, atol=2e-4)  # K = 300 N/m
    assert np.linalg.norm(pushed.p[-1] - quiet.p[-1]) < 0.3 * np.linalg.norm(dp)


def test_a_payload_changes_the_simulated_arm_only() -> None:
    task = small_task(duration=0.5)
    dist = pm.learn.Disturbance(payload=2.0)
    t2 = pm.learn.Task(task.robot, task.policy, task.cost, 0.5, q=task.q, disturbance=dist)
    masses = task.robot.mj_model.body_mass.copy()
    th = task.policy.parameters
    a, b = t2.rollout(th), t2.rollout(th, key=3)
    assert np.array_equal(task.robot.mj_model.body_mass, masses)
    assert np.abs(a.p - b.p).max() > 1e-3  # the heavier arm lags its virtual trajectory


def test_a_payload_arm_builds_no_pinocchio_model_until_read_and_then_its_own() -> None:
    # the controller of a payload it does not know computes with the nominal description; a
    # MuJoCo-only episode (control_model="mujoco", the native engine) needs no Pinocchio
    import subprocess
    import sys

    code = "\n".join((
        "import sys, numpy as np, primitives as pm",
        "from primitives.learn.task import _with_payload",
        "arm = pm.robots.load('planar2')",
        "heavy = _with_payload(arm, 'ee', 0.3)",
        "assert 'pinocchio' not in sys.modules, 'pinocchio imported by the payload'",
        "m0, m1 = arm.mj_model.body_mass.sum(), heavy.mj_model.body_mass.sum()",
        "assert abs(m1 - m0 - 0.3) < 1e-12, (m0, m1)",
        "q = np.array([0.3, 1.2])",
        "assert heavy.model is not arm.model  # a state of its own",
        "assert np.array_equal(heavy.forward_kinematics(q), arm.forward_kinematics(q))",
    ))
    subprocess.run([sys.executable, "-c", code], check=True)


def test_task_refuses_bad_arguments() -> None:
    task = small_task()
    with pytest.raises(InvalidParameterError, match="repeats"):
        pm.learn.Task(task.robot, task.policy, task.cost, 1.0, repeats=0)
    with pytest.raises(InvalidParameterError, match="RobotArm"):
        pm.learn.Task("planar2", task.policy, task.cost, 1.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="cost"):
        pm.learn.Task(task.robot, task.policy, 3.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="unknown option"):
        pm.learn.optimize(task, "pibb", updates=1, samples=3, bogus=1)


def test_a_disturbance_frame_is_checked_when_the_task_is_made_and_may_be_a_body() -> None:
    from primitives.learn.task import _with_payload

    stock = small_task()
    arm = stock.robot
    bad = pm.learn.Disturbance(payload=0.5, frame="hand")
    with pytest.raises(pm.errors.UnknownNameError, match=r"hand.*'ee'.*'link2'"):
        pm.learn.Task(arm, stock.policy, stock.cost, 0.3, disturbance=bad)
    # a body: the mass sits at its origin (the inertia about the body's new centre of mass)
    heavy = _with_payload(arm, "link2", 0.5).mj_model
    b = heavy.body("link2").id
    m0, c0 = arm.mj_model.body_mass[b], arm.mj_model.body_ipos[b]
    assert heavy.body_mass[b] == pytest.approx(m0 + 0.5)
    np.testing.assert_allclose(heavy.body_ipos[b], m0 * c0 / (m0 + 0.5), atol=1e-12)
    # and a task on it runs, natively as on the Python path, to the same cost
    dist = pm.learn.Disturbance(payload=0.5, frame="link2")
    costs = [pm.learn.Task(arm, stock.policy, stock.cost, 0.3, q=stock.q, disturbance=dist,
                           engine=e).evaluate(stock.policy.parameters, [3]).cost
             for e in ("python", "native")]
    assert np.isfinite(costs[0]) and costs[0] == pytest.approx(costs[1], abs=1e-9)
