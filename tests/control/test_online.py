"""OnlineTaskInverseDynamics: a DMP integrated during the run, coupled to the measured state."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives import control, dmp, eda
from primitives.errors import InvalidParameterError, SingularityError

Q_INIT = np.array([np.pi / 12, 5 * np.pi / 6])


def _reach(goal_y: float) -> tuple[pm.robots.RobotArm, dmp.DMP, np.ndarray, np.ndarray]:
    arm = pm.robots.load("planar2")
    p_i = arm.forward_kinematics(Q_INIT)[:2]
    goal = np.array([0.0, goal_y])
    t = np.linspace(0, 1, 100)
    demo = eda.Submovement(start=p_i, goal=goal, duration=1.0)
    model = dmp.DMP.discrete(n_dims=2, n_basis=50).fit(t, demo.position(t), demo.velocity(t),
                                                       demo.acceleration(t))
    return arm, model, p_i, goal


def test_without_coupling_it_follows_the_offline_rollout() -> None:
    arm, model, p_i, goal = _reach(1.7176381)
    ctrl = control.OnlineTaskInverseDynamics(model, start={"start": p_i, "goal": goal,
                                                           "tau": 1.0})
    run = arm.simulation().run(ctrl, duration=2.0, q=Q_INIT)
    offline = model.rollout(run.t, start=p_i, goal=goal, tau=1.0)
    # the runner and the one-pass rollout discretise the forcing window's end differently
    np.testing.assert_allclose(run.signals["p_ref"], offline.positions, atol=1e-5)
    assert np.abs(run.p[:, :2] - run.signals["p_ref"]).max() < 5e-3
    assert np.linalg.norm(run.p[-1, :2] - goal) < 5e-3


def test_the_coupling_term_sees_the_measured_state_and_steers_around() -> None:
    arm, model, p_i, goal = _reach(1.7176381)
    o = np.array([-0.001, 1.1176381])
    seen = []

    def coupling(t: float, p: np.ndarray, dp: np.ndarray) -> np.ndarray:
        seen.append(p.copy())
        return dmp.ObstacleCoupling(o, gamma=300.0, beta=3.0, theta_factor=False,
                                    rotation=[[0.0, 1.0], [-1.0, 0.0]])(t, p, dp)

    ctrl = control.OnlineTaskInverseDynamics(model, coupling=coupling,
                                             start={"start": p_i, "goal": goal, "tau": 1.0})
    run = arm.simulation().run(ctrl, duration=2.0, q=Q_INIT)
    np.testing.assert_allclose(np.array(seen), run.p[:, :2], atol=1e-12)  # the measured tip
    assert np.linalg.norm(run.p[:, :2] - o, axis=1).min() > 0.2


def test_the_stretched_arm_stops_the_exact_inverse() -> None:
    arm, model, p_i, goal = _reach(2.0)
    ctrl = control.OnlineTaskInverseDynamics(model, start={"start": p_i, "goal": goal,
                                                           "tau": 1.0})
    with pytest.raises(SingularityError, match="singular at t = 0.9") as info:
        arm.simulation().run(ctrl, duration=2.0, q=Q_INIT)
    assert np.all(np.isfinite(info.value.record.q))


def test_bad_arguments_are_named() -> None:
    with pytest.raises(InvalidParameterError, match="dmp must have a start"):
        control.OnlineTaskInverseDynamics("dmp")  # type: ignore[arg-type]
    _, model, _, _ = _reach(1.7)
    with pytest.raises(InvalidParameterError, match="coupling"):
        control.OnlineTaskInverseDynamics(model, coupling=3.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="inverse"):
        control.OnlineTaskInverseDynamics(model, inverse="pinv")
