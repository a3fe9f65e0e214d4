"""The fused tick: a bound sum of the library's impedances run as one function gives the run of
the bound terms called one by one (``bound.torque``, which reads the robot), bit for bit."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import primitives as pm
import primitives.simulation.fused as fused
from primitives import eda

Q_PLANAR = np.array([np.pi / 12, 5 * np.pi / 6])
OBSTACLE = [-0.001, 1.1176381, 0.0]


def _actions(arm: pm.robots.RobotArm) -> dict[str, pm.Action]:
    q0 = Q_PLANAR if arm.dof == 2 else arm.home
    p0 = arm.forward_kinematics(q0)
    reach = eda.Submovement(start=p0, goal=p0 + [0.1, 0.2, 0.0], duration=0.4, t0=0.05)
    task = eda.TaskImpedance(300, 30, virtual=reach)
    body = "link2" if arm.dof == 2 else "panda_link5"
    return {
        "task + repeller": task + eda.Repeller(p0 + [0.0, 0.25, 0.0], k=1e-3, n=4),
        "task + damping + gravity": task + eda.JointDamping(2.0) + eda.GravityCompensation(),
        "weighted, joint, rotation, two frames": (
            0.5 * task + eda.JointImpedance(20, 2, virtual=q0 + 0.1) - 0.3 * eda.JointDamping(1)
            + eda.RotationalImpedance(2, 0.2, virtual=np.eye(3))
            + eda.TaskImpedance(10, 1, virtual=p0, frame=body)),  # a MuJoCo body: mj_jacBody
        "torque limit": eda.TorqueLimit(task + eda.GravityCompensation(), 2.0),
        "one task term": eda.TaskImpedance(200, 20, virtual=p0 + [0.0, 0.1, 0.0]),
        "one gravity term": 0.9 * eda.GravityCompensation(),
    }


def _run(arm: pm.robots.RobotArm, action: pm.Action, control_model: str, every: int = 1,
         seen: list | None = None) -> pm.Record:
    sim = arm.simulation(control_model=control_model)
    if seen is not None:  # what an event sees of the robot: the previous tick's state
        sim.at(0.0, 0.3, lambda s: seen.append((s.time, np.array(s.robot.q),
                                                np.array(s.robot.jacobian("ee")))))
    sim.push("ee", force=[1.0, -2.0, 0.0], t0=0.1, t1=0.2)
    q = Q_PLANAR if arm.dof == 2 else None
    return sim.run(action, 0.3, q=q, record_every=every)


def _assert_same(a: pm.Record, b: pm.Record) -> None:
    for name in ("t", "q", "dq", "tau"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.frames.keys() == b.frames.keys() and a.signals.keys() == b.signals.keys()
    for f in a.frames:
        np.testing.assert_array_equal(a.frames[f], b.frames[f])
        np.testing.assert_array_equal(a.rotations[f], b.rotations[f])
    for s in a.signals:
        np.testing.assert_array_equal(a.signals[s], b.signals[s], err_msg=s)


@pytest.mark.parametrize("control_model", ["auto", "mujoco"])
@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_a_fused_run_is_the_run_of_the_bound_terms_bit_for_bit(
        name: str, control_model: str, monkeypatch: pytest.MonkeyPatch) -> None:
    arm = pm.robots.load(name)
    actions = _actions(arm)
    runs = {key: [_run(arm, Z, control_model, every) for every in (1, 3)]
            for key, Z in actions.items()}
    calls: list[bool] = []
    real = fused.fuse
    monkeypatch.setattr(fused, "fuse", lambda *a: calls.append(real(*a) is not None))
    for key, Z in actions.items():  # fuse() answers None: the loop calls bound.torque
        for every, run in zip((1, 3), runs[key], strict=True):
            _assert_same(run, _run(arm, Z, control_model, every))
    assert all(calls) and len(calls) == 2 * len(actions)  # every action here was fused
    assert np.abs(runs["task + repeller"][0].tau).max() > 0.1


@pytest.mark.parametrize("every", [1, 4])
def test_events_see_the_robot_of_the_previous_tick_as_without_fusion(
        every: int, monkeypatch: pytest.MonkeyPatch) -> None:
    arm = pm.robots.load("panda")
    Z = _actions(arm)["task + damping + gravity"]
    seen: list = []
    run = _run(arm, Z, "auto", every, seen)
    monkeypatch.setattr(fused, "fuse", lambda *a: None)
    seen_unfused: list = []
    _assert_same(run, _run(arm, Z, "auto", every, seen_unfused))
    assert len(seen) == len(seen_unfused) > 100
    for (t, q, J), (t2, q2, J2) in zip(seen, seen_unfused, strict=True):
        assert t == t2
        np.testing.assert_array_equal(q, q2)
        np.testing.assert_array_equal(J, J2)
    if every == 1:  # the state of the tick before the event's: the record's previous row
        np.testing.assert_array_equal(seen[10][1], run.q[9])


def test_after_a_run_the_robot_holds_the_last_tick_as_without_fusion(
        monkeypatch: pytest.MonkeyPatch) -> None:
    arm = pm.robots.load("planar2")
    Z = _actions(arm)["task + repeller"]
    sim = arm.simulation()
    run = sim.run(Z, 0.2, q=Q_PLANAR)
    np.testing.assert_array_equal(sim.robot.q, run.q[-1])
    np.testing.assert_array_equal(sim.robot.dq, run.dq[-1])
    np.testing.assert_array_equal(sim.robot.frame_position("ee"), run.p[-1])
    sim.run(Z, 0.2, q=Q_PLANAR, record_every=7)
    after = np.array(sim.robot.q), np.array(sim.robot.jacobian("ee"))
    monkeypatch.setattr(fused, "fuse", lambda *a: None)
    sim.run(Z, 0.2, q=Q_PLANAR, record_every=7)
    np.testing.assert_array_equal(after[0], sim.robot.q)
    np.testing.assert_array_equal(after[1], sim.robot.jacobian("ee"))


@pytest.mark.parametrize("every", [1, 3])
def test_after_a_run_that_stops_the_robot_holds_what_it_holds_without_fusion(
        every: int, monkeypatch: pytest.MonkeyPatch) -> None:
    # a torque MuJoCo refuses stops the run on its warning; the robot then holds the last
    # tick's state, as the unfused loop leaves it
    arm = pm.robots.load("planar2")
    p0 = arm.forward_kinematics(Q_PLANAR)
    Z = eda.TaskImpedance(1e150, 0.0, virtual=p0 + [0.0, 0.1, 0.0])
    held = []
    for fuse in (True, False):
        if not fuse:
            monkeypatch.setattr(fused, "fuse", lambda *a: None)
        sim = arm.simulation(control_model="mujoco")
        with pytest.raises(pm.PrimitivesError):
            sim.run(Z, 0.2, q=Q_PLANAR, record_every=every)
        held.append((np.array(sim.robot.q), np.array(sim.robot.dq)))
    assert held[0][0].shape == held[0][1].shape == (2,)
    np.testing.assert_array_equal(held[0][0], held[1][0])
    np.testing.assert_array_equal(held[0][1], held[1][1])


def test_what_cannot_be_fused_runs_the_actions_own_torque() -> None:
    # a term of the user's, a frame only Pinocchio has, a term with signals, another robot
    arm = pm.robots.load("panda")
    p0 = arm.forward_kinematics(arm.home)
    task = eda.TaskImpedance(100, 10, virtual=p0)
    joint_frame = "panda_joint4"  # a URDF joint frame: MuJoCo has no such site or body
    for Z, control_model in (
            (task + pm.actions.FunctionAction(lambda r, t: -r.dq), "auto"),
            (task + eda.TaskImpedance(1, 1, virtual=p0, frame=joint_frame), "auto"),
            (eda.EnergyLimited(task, max_energy=1.0) + eda.JointDamping(1.0), "auto"),
            (task + eda.GravityCompensation(), "pinocchio")):
        sim = arm.simulation(control_model=control_model)
        bound = Z.bind(sim.robot, np.arange(3) * 0.001)
        is_view = control_model != "pinocchio"
        assert not is_view or fused.fuse(bound, sim.robot, sim.mj_model, sim.mj_data) is None
        run = sim.run(Z, 0.05, q=arm.home + 0.1, dq=np.linspace(-0.5, 0.5, arm.dof))
        assert np.abs(run.tau[0]).max() > 0.1  # a torque to compare, not zeros
        # the first applied torque is the action's own, computed on a Pinocchio model of the
        # arm at the same state (another backend, no simulation loop)
        model = arm.model.fresh()
        model.update(run.q[0], run.dq[0])
        expected = Z.bind(model, np.arange(3) * 0.001).torque(0, 0.0)
        np.testing.assert_allclose(run.tau[0], expected, rtol=1e-9, atol=1e-9)
        assert np.isfinite(run.tau).all() and len(run.t) == 50


@pytest.mark.parametrize("offset, n, epsilon", [
    (0.0, 6.0, 0.0),      # at the obstacle with no regularisation: no direction, zero force
    (1e-30, 40.0, 0.0),   # r2**-n/2 overflows: the force is capped at MAX_FORCE
    (1e-5, 12.0, 1e-6),   # beyond the plain formula's safe range: the scale in log space
    (0.3, 6.0, 1e-3)])
def test_the_fused_repeller_takes_the_same_branches_as_the_bound_one(
        offset: float, n: float, epsilon: float) -> None:
    arm = pm.robots.load("planar2")
    sim = arm.simulation()
    m, d = sim.mj_model, sim.mj_data
    d.qpos[:], d.qvel[:] = Q_PLANAR, [0.3, -0.2]
    mujoco.mj_forward(m, d)
    sim.robot.update(Q_PLANAR, [0.3, -0.2])
    p = arm.forward_kinematics(Q_PLANAR)
    Z = eda.Repeller(p + [offset, 0.0, 0.0], k=2.0, n=n, epsilon=epsilon) + 0.5 * eda.Repeller(
        p - [0.0, offset, 0.0], k=1.0, n=n, epsilon=epsilon)
    bound = Z.bind(sim.robot, np.array([0.0, 0.001]))
    tick = fused.fuse(bound, sim.robot, m, d)
    assert tick is not None
    expected = bound.torque(0, 0.0)
    np.testing.assert_array_equal(tick(0, 0.0), expected)
    assert np.isfinite(expected).all()
