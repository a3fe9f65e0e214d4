"""A small learning task on the real planar arm: short episodes, so many fit in a test."""

from __future__ import annotations

import numpy as np

import primitives as pm

Q0 = np.array([np.pi / 12, 5 * np.pi / 6])


def small_task(*, disturbed: bool = False, cost=None, duration: float = 0.3) -> pm.learn.Task:
    arm = pm.robots.load("planar2")
    p_i = arm.forward_kinematics(Q0)
    goal = p_i + [0.0, 0.3, 0.0]
    policy = pm.learn.ImpedancePolicy(
        pm.dmp.DMP.discrete(n_dims=3, n_basis=3), p_i, goal, duration=0.2, t0=0.02,
        stiffness=pm.learn.Schedule(n_basis=3, value=300.0, bounds=(20.0, 1000.0)), mass=1.0)
    if cost is None:
        def cost(run):
            return np.linalg.norm(run.p[-1] - goal - [0.05, 0, 0]) + 1e-4 * run.signals[
                "stiffness"].mean()
    dist = pm.learn.Disturbance(force=5.0, pulses=2, pulse_duration=0.05, sensor_noise=1e-3,
                                payload=0.3) if disturbed else None
    return pm.learn.Task(arm, policy, cost, duration=duration, q=Q0, disturbance=dist,
                         repeats=2 if disturbed else 1)
