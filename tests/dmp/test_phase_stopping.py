"""Phase stopping: a blocked arm's DMP waits, and resumes when the block is removed (MuJoCo)."""

from __future__ import annotations

import numpy as np
import pytest

import primitives as pm
from primitives.actions import Action
from primitives.dmp import DMP
from primitives.dmp.phase_stopping import PhaseStopping
from primitives.errors import InvalidParameterError

Q_INIT = np.array([np.pi / 12, 5 * np.pi / 6])


def reach(start, goal, duration=1.0):
    t = np.linspace(0, duration, 200)
    u = (t / duration)[:, None]
    y = start + (goal - start) * (10 * u**3 - 15 * u**4 + 6 * u**5)
    return DMP.discrete(2, n_basis=30).fit(t, y)


class TrackOnline(Action):
    """Task-space PD on an online DMP reference, phase-stopped by the measured position."""

    def __init__(self, dmp, alpha_e, start, goal):
        self.model, self.alpha_e, self.start, self.goal = dmp, alpha_e, start, goal
        self.run = None
        self.clock = []

    def torque(self, robot, t):
        p = robot.frame_position("ee")[:2]
        J = robot.jacobian("ee")[:2]
        dp = J @ robot.dq
        if self.run is None:
            self.run = PhaseStopping(self.model, self.alpha_e).start(
                start=self.start, goal=self.goal, tau=1.0, time=t)
        p_des, v_des = self.run.position.copy(), self.run.velocity.copy()
        self.run.step(1e-3, measured=p)
        self.clock.append((t, self.run.dmp_time))
        return J.T @ (400.0 * (p_des - p) + 40.0 * (v_des - dp))


@pytest.mark.parametrize("alpha_e", [1e4])
def test_blocked_arm_waits_then_resumes_and_reaches_the_goal(alpha_e):
    arm = pm.robots.load("planar2-box")
    p_i = arm.forward_kinematics(Q_INIT, frame="ee")[:2]
    goal = p_i + [0.0, 1.2]
    ctrl = TrackOnline(reach(p_i, goal), alpha_e, p_i, goal)
    sim = arm.simulation()
    # the box stands in the way until 2 s, then is carried 1 m aside within 0.2 s
    sim.at(2.0, 2.2, lambda s: s.move_body("box", dx=[-0.005, 0.0, 0.0]))
    run = sim.run(ctrl, duration=4.5, q=Q_INIT)
    clock = np.array(ctrl.clock)
    at = lambda time: np.interp(time, clock[:, 0], clock[:, 1])  # noqa: E731
    # blocked: the DMP's clock nearly stops (it would advance 0.8 s in real time)
    assert at(2.0) - at(1.2) < 0.1
    assert at(1.2) < 0.9                          # the block came before the end
    # after the block: the clock runs again and the arm reaches the goal
    assert at(4.5) - at(2.2) > 1.0
    assert np.linalg.norm(run.p[-1, :2] - goal) < 0.01


def test_without_error_the_run_equals_the_dmp_run():
    dmp = reach(np.zeros(2), np.ones(2))
    a, b = dmp.start(), PhaseStopping(dmp, alpha_e=1e4).start()
    for _ in range(500):
        a.step(2e-3)
        b.step(2e-3, measured=b.position)       # tracking perfectly: no slowing
    assert np.allclose(a.position, b.position, atol=1e-12) and b.rate == 1.0


def test_error_slows_the_clock_by_the_closed_form_factor():
    dmp = reach(np.zeros(2), np.ones(2))
    run = PhaseStopping(dmp, alpha_e=100.0).start()
    run.step(1e-3, measured=run.position + [0.1, 0.0])      # e^2 = 0.01: rate 1 / 2
    assert run.rate == pytest.approx(0.5) and run.dmp_time == pytest.approx(5e-4)
    with pytest.raises(InvalidParameterError, match="alpha_e"):
        PhaseStopping(dmp, alpha_e=-1.0)
