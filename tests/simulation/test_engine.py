"""``Simulation.run(engine="native")``: the native engine behind the usual call, or a warning.

The independent truth is the Python loop with ``control_model="mujoco"``, which computes every
term with NumPy from MuJoCo's kinematics; the native engine computes them in compiled code
inside ``mj_step``.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import primitives as pm
from primitives.eda import GravityCompensation, JointDamping, Submovement, TaskImpedance
from primitives.errors import InvalidParameterError
from primitives.native import NativeFallbackWarning

pytest.importorskip("numba", reason="the native engine needs numba (the dev extra installs it)")

TOL = 1e-12


def _assert_same(a: pm.Record, b: pm.Record) -> None:
    assert len(a) == len(b)
    np.testing.assert_array_equal(a.t, b.t)
    for name in ("q", "dq"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=TOL)
    np.testing.assert_allclose(a.tau, b.tau, rtol=0, atol=TOL * max(1.0, np.abs(b.tau).max()))
    assert set(a.frames) == set(b.frames)
    for f in b.frames:
        np.testing.assert_allclose(a.frames[f], b.frames[f], rtol=0, atol=TOL)
        np.testing.assert_allclose(a.rotations[f], b.rotations[f], rtol=0, atol=TOL)


def _reach(arm: pm.robots.RobotArm, q0: np.ndarray) -> pm.Action:
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.1, 0.05, 0.0], duration=0.4, t0=0.05)
    return TaskImpedance(500, 30, sub) + JointDamping(1.0) + GravityCompensation()


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_the_native_engine_equals_the_python_loop(name):
    arm = pm.robots.load(name)
    q0 = np.asarray(arm.home, dtype=float) + 0.05
    action = _reach(arm, q0)
    sim = pm.Simulation(arm, control_model="mujoco")
    with warnings.catch_warnings():
        warnings.simplefilter("error", NativeFallbackWarning)  # it must not fall back
        nat = sim.run(action, 0.5, q=q0, engine="native")
    ref = sim.run(action, 0.5, q=q0)
    assert nat.meta["engine"] == "native" and ref.meta["engine"] == "python"
    _assert_same(nat, ref)
    assert np.abs(nat.q[-1] - nat.q[0]).max() > 1e-3  # the arm moved: not a trivial match


def test_pushes_run_natively_and_scripted_events_fall_back_with_a_warning_saying_so():
    arm = pm.robots.load("planar2")
    action = _reach(arm, np.asarray(arm.home, dtype=float))
    pushed = pm.Simulation(arm, control_model="mujoco").push("ee", [0, 5.0, 0], 0.1, 0.2)
    rec = pushed.run(action, 0.3, engine="native")
    assert rec.meta["engine"] == "native"
    ref = pushed.run(action, 0.3)
    np.testing.assert_allclose(rec.q, ref.q, rtol=0, atol=1e-12)  # the push acted alike
    np.testing.assert_array_equal(rec.signals["push_force"], ref.signals["push_force"])
    calls: list[float] = []
    scripted = pm.Simulation(arm).at(0.1, lambda sim: calls.append(sim.time))
    with pytest.warns(NativeFallbackWarning, match="scripted events"):
        scripted.run(action, 0.3, engine="native")
    assert calls == [pytest.approx(0.1)]


def test_other_runs_the_native_engine_cannot_take_fall_back_with_the_reason():
    arm = pm.robots.load("planar2")
    sim = pm.Simulation(arm, control_model="mujoco")
    with pytest.warns(NativeFallbackWarning, match="record_every"):
        rec = sim.run(JointDamping(1.0), 0.3, dq=[1.0, 0.0], record_every=10, engine="native")
    assert len(rec) == 30
    with pytest.warns(NativeFallbackWarning, match="FunctionAction"):
        sim.run(lambda robot, t: -robot.dq, 0.3, dq=[1.0, 0.0], engine="native")
    with pytest.raises(InvalidParameterError, match="engine"):
        sim.run(JointDamping(1.0), 0.3, engine="numba")
