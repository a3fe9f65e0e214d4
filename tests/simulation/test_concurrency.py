"""Simulations of one robot object in several threads and processes give the sequential results."""

from __future__ import annotations

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

import primitives as pm

Q_INIT = [np.pi / 12, 5 * np.pi / 6]
GAINS = [(40.0, 8.0), (60.0, 20.0), (120.0, 25.0), (20.0, 4.0)]


def _controller(gain: tuple[float, float]) -> pm.Action:
    # a task impedance (Pinocchio kinematics every tick) plus a joint term, per gain pair
    k, b = gain
    p_i = pm.robots.load("planar2").forward_kinematics(Q_INIT)
    virtual = pm.eda.Submovement(start=p_i, goal=p_i + [0.3, 0.6, 0.0], duration=0.6)
    return (pm.eda.TaskImpedance(k, b, virtual=virtual, frame="ee")
            + pm.eda.JointDamping(0.1 * b))


def _episode(arm: pm.robots.RobotArm, gain: tuple[float, float],
             control_model: str = "auto") -> np.ndarray:
    run = arm.simulation(control_model=control_model).run(_controller(gain), 0.8, q=Q_INIT)
    return np.hstack([run.q, run.dq, run.tau, run.p])


def test_a_loaded_arm_pickles_small_and_runs_as_the_original() -> None:
    arm = pm.robots.load("planar2")
    data = pickle.dumps(arm)
    back = pickle.loads(data)
    assert len(data) < 1000 and back.name == "planar2" and back.model is not arm.model
    assert np.array_equal(_episode(back, GAINS[0]), _episode(arm, GAINS[0]))
    model = pickle.loads(pickle.dumps(arm.model))  # the Pinocchio backend alone, too
    model.update(Q_INIT, [0.0, 0.0])
    np.testing.assert_array_equal(model.frame_position("ee"), arm.forward_kinematics(Q_INIT))


@pytest.mark.parametrize("control_model", ["auto", "pinocchio", "mujoco"])
def test_threads_on_one_arm_give_the_sequential_results_bit_for_bit(control_model: str) -> None:
    arm = pm.robots.load("planar2")
    sequential = [_episode(arm, g, control_model) for g in GAINS]
    with ThreadPoolExecutor(len(GAINS)) as pool:
        threaded = list(pool.map(_episode, [arm] * len(GAINS), GAINS,
                                 [control_model] * len(GAINS)))
    for a, b in zip(sequential, threaded):
        assert np.array_equal(a, b)
    # and the runs differ from each other: the comparison could fail
    assert not np.array_equal(sequential[0], sequential[1])


def test_processes_on_one_arm_give_the_sequential_results_bit_for_bit() -> None:
    arm = pm.robots.load("planar2")
    sequential = [_episode(arm, g) for g in GAINS]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(2, mp_context=context) as pool:
        parallel = list(pool.map(_episode, [arm] * len(GAINS), GAINS))
    for a, b in zip(sequential, parallel):
        assert np.array_equal(a, b)
