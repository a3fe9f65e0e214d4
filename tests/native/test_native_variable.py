"""Variable impedances, pushes and the end state on the native path, against the Python path.

The independent truth is ``Simulation.run`` (NumPy and LAPACK on the MuJoCo backend, or
Pinocchio); the native path computes the same law in compiled code inside ``mj_step``, the
task-space inertia with its own solve and 3 x 3 eigensolver.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives import native
from primitives.eda import JointDamping, Submovement, TaskImpedance, TorqueLimit
from primitives.eda.variable import Schedule, VariableTaskImpedance

pytest.importorskip("numba", reason="the native path needs numba (the dev extra installs it)")

TOL = 1e-12
Q0 = np.array([0.3, 1.2])


@pytest.fixture(scope="module")
def planar2() -> pm.robots.RobotArm:
    return pm.robots.load("planar2")


def _variable_actions(arm: pm.robots.RobotArm) -> dict[str, pm.Action]:
    p0 = arm.forward_kinematics(Q0)
    sub = Submovement(start=p0, goal=p0 + [0.1, 0.05, 0.0], duration=0.5, t0=0.05)
    k = Schedule(6, bounds=(20.0, 1000.0), weights=np.linspace(200.0, 700.0, 6), duration=0.6)
    diag = pm.trajectory.as_trajectory([300.0, 500.0, 100.0], "stiffness", 3)
    return {
        "damping from the inertia": VariableTaskImpedance(k, sub),
        "inertia every tick": VariableTaskImpedance(k, sub, damping_ratio=0.7, inertia_every=1),
        "damping from a mass": VariableTaskImpedance(k, sub, mass=2.0),
        "damping schedule": VariableTaskImpedance(k, sub, damping=Schedule(4, value=30.0)),
        "diagonal stiffness": VariableTaskImpedance(diag, sub, mass=1.5),
        "in a sum": 0.5 * VariableTaskImpedance(k, sub) + VariableTaskImpedance(400.0, p0, mass=1.0)
        + TaskImpedance(100, 10, p0) + JointDamping(0.3),
        "in a torque limit": TorqueLimit(VariableTaskImpedance(k, sub), 3.0),
    }


def _assert_close(a: pm.Record, b: pm.Record) -> None:
    assert len(a) == len(b) and a.meta["engine"] == "native"
    for name in ("q", "dq"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=TOL)
    np.testing.assert_allclose(a.tau, b.tau, rtol=0, atol=TOL * max(1.0, np.abs(b.tau).max()))
    np.testing.assert_allclose(a.p, b.p, rtol=0, atol=TOL)
    assert list(a.signals) == list(b.signals)
    for s, ref in b.signals.items():
        ref = np.asarray(ref, dtype=float)
        assert np.shape(a.signals[s]) == ref.shape, s
        np.testing.assert_allclose(np.asarray(a.signals[s], float), ref, rtol=0,
                                   atol=TOL * max(1.0, np.abs(ref).max()), err_msg=s)


@pytest.mark.parametrize("case", list(_variable_actions(pm.robots.load("planar2"))))
def test_a_variable_impedance_and_its_signals_equal_the_python_path(planar2, case):
    action = _variable_actions(planar2)[case]
    assert native.unsupported_reason(planar2, action) is None
    rec = native.run(planar2, action, 0.7, q=Q0, dq=[0.1, -0.2])
    for model in ("mujoco", "pinocchio"):
        ref = pm.Simulation(planar2, control_model=model).run(action, 0.7, q=Q0, dq=[0.1, -0.2])
        _assert_close(rec, ref)
    if case == "in a torque limit":
        assert 0 < rec.signals["saturated"].sum() < len(rec)


def test_the_inertia_damping_is_held_between_evaluations(planar2):
    rec = native.run(planar2, _variable_actions(planar2)["damping from the inertia"], 0.1, q=Q0)
    B = rec.signals["damping"]
    c = 2.0 * np.sqrt(rec.signals["stiffness"])
    root = B / c[:, None, None]  # Lambda^(1/2): changes only every 10 ticks
    np.testing.assert_allclose(root[10:20], np.broadcast_to(root[10], (10, 3, 3)), rtol=1e-14)
    assert np.abs(root[10] - root[9]).max() > 0
    np.testing.assert_array_equal(B[:, 2], 0.0)  # the planar arm has no inertia along z


def test_the_inertia_damping_on_a_spatial_arm():
    arm = pm.robots.load("panda")
    q0 = np.asarray(arm.home) + 0.05
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.05, 0.05, -0.05], duration=0.3)
    action = VariableTaskImpedance(Schedule(4, value=400.0), sub) + JointDamping(2.0) \
        + pm.eda.GravityCompensation()
    rec = native.run(arm, action, 0.4, q=q0)
    _assert_close(rec, pm.Simulation(arm, control_model="mujoco").run(action, 0.4, q=q0))


def _pushed(arm, engine):
    sim = pm.Simulation(arm, control_model="mujoco")
    sim.push("ee", [3.0, -2.0, 0.5], 0.1, 0.25)
    sim.push("link2", [1.0, 1.0, 0.0], 0.2, 0.3, torque=[0.0, 0.0, 0.2])
    action = _variable_actions(arm)["damping from the inertia"]
    return sim, sim.run(action, 0.5, q=Q0, engine=engine)


def test_pushes_run_natively_and_equal_the_python_loop(planar2):
    _, rec = _pushed(planar2, "native")
    _, ref = _pushed(planar2, "python")
    _assert_close(rec, ref)
    assert np.abs(rec.signals["push_force"]).max() > 0
    quiet = native.run(planar2, _variable_actions(planar2)["damping from the inertia"], 0.5, q=Q0)
    assert np.abs(quiet.q - rec.q).max() > 1e-4  # the pushes moved the arm


def test_a_native_simulation_run_leaves_its_data_at_the_end_state(planar2):
    sim, _ = _pushed(planar2, "native")
    ref, _ = _pushed(planar2, "python")
    d, r = sim.mj_data, ref.mj_data
    assert d.time == r.time
    for name in ("qpos", "qvel", "ctrl", "xfrc_applied"):
        np.testing.assert_allclose(getattr(d, name), getattr(r, name), rtol=0, atol=TOL,
                                   err_msg=name)
    state = np.empty(mujoco.mj_stateSize(sim.mj_model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(sim.mj_model, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    assert np.all(np.isfinite(state))
    # its poses are those of the end state (not left zero): the hand where Pinocchio puts it
    sid = mujoco.mj_name2id(sim.mj_model, mujoco.mjtObj.mjOBJ_SITE, "ee")
    np.testing.assert_allclose(d.site_xpos[sid], planar2.forward_kinematics(d.qpos, "ee"),
                               rtol=0, atol=1e-12)


def test_noise_and_a_controller_model_of_its_own(planar2):
    from primitives.native._engine import _native

    action = _variable_actions(planar2)["damping from the inertia"]
    steps = 400
    noise = np.random.default_rng(3).normal(0.0, 1e-3, (steps, 2, 2))
    recs, why = _native(planar2, [action], steps, Q0[None], np.zeros((1, 2)), ("ee",), 1, 1e4,
                        noise=[noise])
    assert recs is not None, why
    quiet = native.run(planar2, action, steps * 1e-3, q=Q0)
    assert 1e-7 < np.abs(recs[0].q - quiet.q).max() < 1e-2  # the controller heard the noise


def test_the_timer_is_replaced_only_during_a_run_and_a_users_timer_is_kept(planar2):
    assert mujoco.get_mjcb_time() is None
    native.run(planar2, JointDamping(1.0), 0.01)
    assert mujoco.get_mjcb_time() is None and mujoco.get_mjcb_control() is None
    clock = iter(range(10**9))
    own = lambda: float(next(clock))  # noqa: E731 - a user's timer (a Python callable)
    mujoco.set_mjcb_time(own)
    try:
        rec = native.run(planar2, JointDamping(1.0), 0.01)
        assert rec.meta["engine"] == "native"
        assert mujoco.get_mjcb_time() is own
    finally:
        mujoco.set_mjcb_time(None)
