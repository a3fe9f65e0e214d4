"""JointPD: the formula, gains, regulation in simulation, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import minimum_jerk, ticks

import primitives as pm
from primitives.control import JointPD


def test_torque_is_K_error_plus_B_velocity_error(planar2, rng):
    ref = minimum_jerk([0, 0], [1, -0.5], 0.0, 1.0, ticks(1.0))
    K = np.array([[50.0, 5.0], [5.0, 40.0]])
    B = np.array([30.0, 20.0])
    pd = JointPD(K, B, ref)
    model = planar2.model
    q, dq = rng.uniform(-1, 1, (2, 2))
    model.update(q, dq)
    t = 0.4
    truth = K @ (ref.position(t) - q) + np.diag(B) @ (ref.velocity(t) - dq)
    assert np.allclose(pd.torque(model, t), truth)
    assert np.allclose(pd.bind(model, ticks(1.0)).torque(400, 0.4), truth)


def test_regulates_to_a_posture(planar2):
    # overdamped (slowest mode about K/B = 1.7 /s): 5 s to settle within 1 mrad
    run = planar2.simulation().run(JointPD(50, 30, [0.5, -0.4]), 5.0, q=[0, 0])
    assert np.allclose(run.q[-1], [0.5, -0.4], atol=1e-3)
    assert np.allclose(run.signals["q_error"][-1], [0.5, -0.4] - run.q[-1])


def test_bad_gains_and_trajectories_name_the_argument(planar2):
    with pytest.raises(pm.InvalidParameterError, match="stiffness"):
        JointPD(-1.0, 30, [0, 0])
    with pytest.raises(pm.InvalidParameterError, match="damping"):
        JointPD(50, [[1.0, 2.0], [0.0, 1.0]], [0, 0])
    with pytest.raises(pm.ShapeError, match="stiffness"):
        planar2.simulation().run(JointPD([1.0, 2.0, 3.0], 1.0, [0, 0]), 0.01)
    with pytest.raises(pm.ShapeError, match="trajectory"):
        planar2.simulation().run(JointPD(1.0, 1.0, [0, 0, 0]), 0.01)
    assert repr(JointPD(50, 30, [0, 0])).startswith("JointPD(50, 30, Constant(")
