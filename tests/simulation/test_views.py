"""The robot a controller reads in a run: the three control models give the same run."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm


def _reach(arm: pm.robots.RobotArm) -> pm.Action:
    p0 = arm.forward_kinematics(arm.home)
    virtual = pm.eda.Submovement(start=p0, goal=p0 + [0.1, 0.1, -0.1], duration=0.5)
    return (pm.eda.TaskImpedance(800, 80, virtual=virtual, frame="ee")
            + pm.eda.JointDamping(5.0) + pm.eda.GravityCompensation())


@pytest.mark.parametrize("name", ["panda", "planar2"])
def test_auto_mujoco_and_pinocchio_control_models_give_the_same_run(name: str) -> None:
    arm = pm.robots.load(name)
    runs = {cm: arm.simulation(control_model=cm).run(_reach(arm), 0.6)
            for cm in ("auto", "pinocchio", "mujoco")}
    ref = runs["pinocchio"]
    for cm, run in runs.items():
        assert run.meta["control_model"] == cm
        np.testing.assert_allclose(run.q, ref.q, atol=1e-9, err_msg=cm)
        np.testing.assert_allclose(run.tau, ref.tau, atol=1e-6, err_msg=cm)
    assert np.linalg.norm(ref.p[-1] - ref.p[0]) > 0.05  # it moved


def test_auto_reads_every_frame_of_the_arm_and_matches_pinocchio_on_each() -> None:
    # Frames MuJoCo lacks (URDF joint frames) come from Pinocchio; the others from MuJoCo's
    # step. Truth for both: Pinocchio's forward kinematics at the recorded state.
    arm = pm.robots.load("panda")
    seen: dict[str, np.ndarray] = {}

    def reader(robot: pm.robots.Robot, t: float) -> np.ndarray:
        if t == 0.0:
            for f in arm.frames:
                seen[f] = np.array(robot.frame_position(f))
                assert robot.jacobian(f).shape == (6, 7)
        return robot.gravity()

    run = arm.simulation().run(reader, 0.01)
    assert set(seen) == set(arm.frames)
    model = arm.model.fresh()
    for f, p in seen.items():
        np.testing.assert_allclose(p, model.forward_kinematics(run.q[0], f), atol=1e-9,
                                   err_msg=f)


def test_a_quantity_read_once_is_not_computed_for_the_rest_of_the_run() -> None:
    # The simulated robot pre-fills what the controller read at the previous tick; a frame
    # read at the first tick only must drop out again (it is relearned every 256 ticks).
    arm = pm.robots.load("panda")
    sim = arm.simulation()
    sizes = []

    def reader(robot: pm.robots.Robot, t: float) -> np.ndarray:
        if t == 0.0:
            for f in arm.frames:
                robot.jacobian(f)
        sizes.append(len(robot._jacobians))  # type: ignore[attr-defined]
        return robot.gravity()

    sim.run(reader, 0.6)
    assert max(sizes[:2]) == len(arm.frames)     # all pre-filled after the reading tick
    assert max(sizes[300:]) == 0                 # and dropped after the next relearning


def test_a_second_run_binds_its_controller_at_its_own_start_state() -> None:
    # bind() may read the robot: it must see the new run's initial state, not the last one's
    arm = pm.robots.load("planar2")
    sim = arm.simulation()
    seen = []

    class Probe(pm.Action):
        def torque(self, robot, t):  # type: ignore[no-untyped-def]
            return np.zeros(2)

        def bind(self, robot, times):  # type: ignore[no-untyped-def]
            seen.append((np.array(robot.q), np.array(robot.frame_position("ee"))))
            return super().bind(robot, times)

    sim.run(Probe(), 0.05, q=[0.3, 0.2], dq=[1.0, 0.0])
    sim.run(Probe(), 0.05, q=[-0.4, 0.9])
    np.testing.assert_array_equal(seen[1][0], [-0.4, 0.9])
    np.testing.assert_allclose(seen[1][1], arm.forward_kinematics([-0.4, 0.9]), atol=1e-12)


def test_an_event_that_raises_stops_the_run_with_the_record() -> None:
    sim = pm.robots.load("planar2").simulation()
    sim.at(0.02, lambda s: 1 / 0)
    with pytest.raises(pm.errors.ControllerError, match=r"event.*t = 0\.0200") as info:
        sim.run(lambda r, t: np.zeros(2), 0.1)
    assert len(info.value.record) == 20
