"""The quaternion DMP stepped online equals its batch rollout; a coupling term acts on it."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from primitives.dmp import QuaternionDMP
from primitives.dmp.quaternion_runner import start_quaternion
from primitives.errors import InvalidParameterError


@pytest.fixture(scope="module")
def fitted():
    t = np.linspace(0, 1, 200)
    key = Rotation.from_rotvec([[0, 0, 0], [0.3, -1.2, 0.8]])
    u = 10 * t**3 - 15 * t**4 + 6 * t**5
    R = Slerp([0, 1], key)(u).as_matrix()
    wig = Rotation.from_rotvec(0.2 * np.sin(np.pi * t)[:, None] ** 2 * [1.0, 0.0, 0.0])
    return QuaternionDMP.discrete(n_basis=40).fit(t, (wig * Rotation.from_matrix(R))
                                                  .as_matrix())


@pytest.mark.parametrize("kw", [{}, {"t0": 0.3, "tau": 1.5},
                                {"goal": Rotation.from_rotvec([1.0, 0.2, -0.4]).as_quat(
                                    scalar_first=True), "forcing_window": False}])
def test_stepping_on_the_grid_equals_the_batch_rollout(fitted, kw):
    times = np.arange(0, 2.5, 2e-3)
    batch = fitted.rollout(times, **kw)
    run = start_quaternion(fitted, time=0.0, **kw)
    q = [run.quaternion.copy()]
    w = [run.angular_velocity.copy()]
    for dt in np.diff(times):
        q.append(run.step(float(dt)))
        w.append(run.angular_velocity.copy())
    # to round-off while the forcing window is on; past the window, with the forcing term
    # left on, the phase is below every centre and the truncated basis evaluation of
    # ForcingTerm.evaluate_fast depends on the batch of phases it is given (about 1e-7)
    tol = 1e-9 if kw.get("forcing_window", True) else 1e-6
    assert np.abs(np.array(q) - batch.quaternion(times)).max() < tol
    assert np.abs(np.array(w) - batch.angular_velocity(times)).max() < tol


def test_a_constant_coupling_adds_to_the_forcing_term(fitted):
    # a pure coupling on a DMP with zero weights: rotating about z from rest at the goal,
    # tau d(eta)/dt = -alpha_z eta + C at start -> initial angular acceleration C / tau^2
    run = start_quaternion(fitted, start=fitted.demo_goal, goal=fitted.demo_goal,
                           t0=0.0, forcing_window=True)
    free = start_quaternion(fitted, start=fitted.demo_goal,
                            goal=fitted.demo_goal)
    run.step(1e-4, coupling=[0.0, 0.0, 5.0])
    free.step(1e-4)
    dw = (run.angular_velocity - free.angular_velocity) / 1e-4
    assert dw == pytest.approx([0.0, 0.0, 5.0 / fitted.tau**2], rel=1e-2, abs=1e-6)


def test_bad_step_is_refused(fitted):
    run = start_quaternion(fitted)
    with pytest.raises(InvalidParameterError, match="dt"):
        run.step(0.0)
    with pytest.raises(InvalidParameterError, match="coupling"):
        run.step(1e-3, coupling=[1.0, 2.0])
