"""The native closed loop against the Python path: same records to 1e-12, same errors.

The independent truth is the Python path (``Simulation.run``), which computes every term with
NumPy from the MuJoCo backend (``control_model="mujoco"``) or from Pinocchio (the default); the
native path computes them in compiled code inside ``mj_step``.
"""

from __future__ import annotations

import threading

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives import native
from primitives.eda import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Repeller,
    Submovement,
    TaskImpedance,
    TorqueLimit,
)
from primitives.errors import ControllerError, ShapeError, SimulationDiverged

pytest.importorskip("numba", reason="the native path needs numba (the dev extra installs it)")

TOL = 1e-12


def _planar2_actions(arm: pm.robots.RobotArm) -> dict[str, pm.Action]:
    q0 = np.array([0.3, 1.2])
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.3, 0.2, 0.0], duration=0.6, t0=0.05)
    qsub = Submovement(start=q0, goal=q0 + [0.4, -0.3], duration=0.5)
    obstacle = p0 + [0.15, 0.12, 0.0]
    return {
        "joint impedance": JointImpedance([50, 30], [5, 4], qsub),
        "task impedance": TaskImpedance(800, 40, sub),
        "joint damping": JointDamping(0.7),
        "repeller": Repeller(obstacle, k=2e-5, n=6),
        "gravity": GravityCompensation() + TaskImpedance(300, 20, p0),
        "task + repeller": TaskImpedance([800, 600, 0], 40, sub) + Repeller(obstacle, k=2e-5, n=6),
        "weighted sum": 0.5 * JointImpedance(60, 6, qsub) + 2.0 * JointDamping([0.3, 0.2])
        + TaskImpedance(400, 30, sub) - 0.25 * TaskImpedance(100, 5, p0, frame="link2"),
        "torque limit": TorqueLimit(TaskImpedance(800, 40, sub) + JointDamping(0.5), 4.0),
    }


def _assert_same(a: pm.Record, b: pm.Record) -> None:
    assert len(a) == len(b)
    np.testing.assert_array_equal(a.t, b.t)
    for name in ("q", "dq"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=TOL)
    scale = max(1.0, float(np.abs(b.tau).max()))
    np.testing.assert_allclose(a.tau, b.tau, rtol=0, atol=TOL * scale)
    assert set(a.frames) == set(b.frames) and set(a.signals) == set(b.signals)
    for f in b.frames:
        np.testing.assert_allclose(a.frames[f], b.frames[f], rtol=0, atol=TOL)
        np.testing.assert_allclose(a.rotations[f], b.rotations[f], rtol=0, atol=TOL)
    for s in b.signals:
        if s == "tau_requested":  # a torque, computed by each path: equal to rounding
            req = max(1.0, float(np.abs(b.signals[s]).max()))
            np.testing.assert_allclose(a.signals[s], b.signals[s], rtol=0, atol=TOL * req)
            continue
        np.testing.assert_array_equal(np.asarray(a.signals[s], float),
                                      np.asarray(b.signals[s], float))


@pytest.fixture(scope="module")
def planar2() -> pm.robots.RobotArm:
    return pm.robots.load("planar2")


@pytest.mark.parametrize("case", list(_planar2_actions(pm.robots.load("planar2"))))
def test_every_supported_action_equals_the_python_path(planar2, case):
    action = _planar2_actions(planar2)[case]
    q0 = [0.3, 1.2]
    frames = ("ee", "link2")
    rec = native.run(planar2, action, 0.8, q=q0, dq=[0.1, -0.2], frames=frames)
    assert rec.meta["engine"] == "native" and rec.stopped is None
    for model in ("mujoco", "pinocchio"):
        ref = pm.Simulation(planar2, control_model=model).run(action, 0.8, q=q0, dq=[0.1, -0.2],
                                                              frames=frames)
        _assert_same(rec, ref)


def test_the_torque_limit_saturates_and_reports_it(planar2):
    action = _planar2_actions(planar2)["torque limit"]
    rec = native.run(planar2, action, 0.8, q=[0.3, 1.2])
    sat = rec.signals["saturated"]
    assert 0 < sat.sum() < len(sat)  # the limit acts on some ticks, not all
    assert np.abs(rec.tau).max() == pytest.approx(4.0)


@pytest.mark.parametrize("name", ["panda", "ur5", "planar5"])
def test_gravity_task_and_damping_on_the_spatial_arms(name):
    arm = pm.robots.load(name)
    q0 = np.asarray(arm.home) + 0.05
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.1, 0.05, -0.05], duration=0.4)
    action = TaskImpedance(500, 30, sub) + JointDamping(2.0) + GravityCompensation()
    rec = native.run(arm, action, 0.6, q=q0)
    for model in ("mujoco", "pinocchio"):
        _assert_same(rec, pm.Simulation(arm, control_model=model).run(action, 0.6, q=q0))


def test_gravity_compensation_alone_holds_the_panda_still():
    arm = pm.robots.load("panda")  # gravity on: without compensation the arm falls
    rec = native.run(arm, GravityCompensation(), 0.3)
    assert np.abs(rec.q - arm.home).max() < 1e-9
    fall = native.run(arm, JointDamping(0.0), 0.3)
    assert np.abs(fall.q - arm.home).max() > 1e-3


def test_gravity_compensation_with_gravity_disabled_applies_nothing_as_on_the_python_path():
    import copy

    from primitives.robots.library import with_mujoco_model

    arm = pm.robots.load("panda")
    m = copy.deepcopy(arm.mj_model)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_GRAVITY  # gravity stays in opt.gravity
    off = with_mujoco_model(arm, m)
    rec = native.run(off, GravityCompensation(), 0.2)
    assert np.all(rec.tau == 0.0) and np.abs(rec.q - arm.home).max() < 1e-12  # nothing pulls
    action = GravityCompensation() + JointImpedance(20.0, 2.0, np.asarray(arm.home) + 0.1)
    _assert_same(native.run(off, action, 0.2),
                 pm.Simulation(off, control_model="mujoco").run(action, 0.2))


def test_a_record_holds_the_torque_mujoco_applied_after_its_ranges_as_the_python_path():
    import copy

    from primitives.robots.library import with_mujoco_model

    arm = pm.robots.load("planar2")
    m = copy.deepcopy(arm.mj_model)
    m.actuator_ctrllimited[:], m.actuator_ctrlrange[:] = 1, [[-2.0, 3.0], [-4.0, 4.0]]
    m.actuator_forcelimited[1], m.actuator_forcerange[1] = 1, [-3.5, 2.5]
    m.jnt_actfrclimited[0], m.jnt_actfrcrange[0] = 1, [-1.5, 9.0]
    limited = with_mujoco_model(arm, m)
    Z = JointImpedance(400.0, 5.0, np.asarray(arm.home) + [0.4, -0.4])  # asks for 160 N m
    nat = native.run(limited, Z, 0.3)
    ref = pm.Simulation(limited, control_model="mujoco").run(Z, 0.3)  # MuJoCo's qfrc_actuator
    _assert_same(nat, ref)  # tau and tau_requested included
    assert np.abs(nat.signals["tau_requested"]).max() > 100.0
    # and the data is left as the Python loop leaves it: ctrl holds the last request
    sims = [pm.Simulation(limited, control_model="mujoco") for _ in range(2)]
    sims[0].run(Z, 0.3, engine="native")
    sims[1].run(Z, 0.3)
    np.testing.assert_allclose(sims[0].mj_data.ctrl, sims[1].mj_data.ctrl, rtol=0, atol=1e-9)
    assert np.abs(sims[0].mj_data.ctrl).max() > 50.0  # the request, beyond the ranges
    assert nat.tau.min(axis=0).tolist() >= [-1.5, -3.5] and nat.tau.max(axis=0).tolist() <= [
        3.0, 2.5]
    panda = pm.robots.load("panda")  # its wrist motors stop at 12 N m
    Z = JointImpedance(2000.0, 10.0, np.asarray(panda.home) + 0.3)
    nat = native.run(panda, Z, 0.05)
    _assert_same(nat, pm.Simulation(panda, control_model="mujoco").run(Z, 0.05))
    np.testing.assert_array_equal(np.abs(nat.tau[0, 4:]), [12.0, 12.0, 12.0])


def test_a_batch_equals_one_run_per_action_on_any_number_of_threads(planar2):
    q0 = np.array([0.3, 1.2])
    p0 = planar2.forward_kinematics(q0)
    actions = [TaskImpedance(800, 40, Submovement(
        start=p0, goal=p0 + [0.2 * np.cos(a), 0.2 * np.sin(a), 0.0], duration=0.5))
        for a in np.linspace(0.0, 6.0, 7)]
    starts = q0 + 0.05 * np.arange(7)[:, None]
    one = native.run_batch(planar2, actions, 0.6, q=starts, threads=1)
    two = native.run_batch(planar2, actions, 0.6, q=starts, threads=2)
    for e, (a, b) in enumerate(zip(one, two)):
        np.testing.assert_array_equal(a.q, b.q)  # the thread count changes nothing
        ref = pm.Simulation(planar2, control_model="mujoco").run(actions[e], 0.6, q=starts[e])
        _assert_same(b, ref)


def test_a_batch_whose_seventh_action_cannot_bind_is_refused_whatever_the_threads(planar2):
    # the error of episode 6 is the batch's, whatever the thread count, and nothing is left
    # registered or installed after it
    good = [JointImpedance(50.0, 5.0, [0.3 * k, 0.2]) for k in range(9)]
    bad = list(good)
    bad[6] = JointImpedance(np.eye(3) * 50.0, 5.0, [0.0, 0.0, 0.0])  # 3 joints, the arm has 2
    messages = []
    for threads in (1, 2):
        with pytest.raises(ShapeError) as exc:
            native.run_batch(planar2, bad, 0.2, threads=threads)
        messages.append(str(exc.value))
    assert messages[0] == messages[1]
    recs = native.run_batch(planar2, good, 0.2, threads=2)  # and the pool is usable after it
    assert [len(r) for r in recs] == [200] * 9
    _assert_clean()


@pytest.mark.parametrize("coefficients", [
    (0.0, 0.0, 0.0, 10.0, -15.0, 6.0),               # minimum jerk
    (0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0),  # minimum snap
])
def test_a_submovements_grid_force_equals_the_closed_form(coefficients):
    # the program's K x0 + B dx0 of a submovement, against the profile's polynomial written
    # out here: x0 = start + s(u) (goal - start), dx0 = s'(u) / D (goal - start), held at
    # the ends (u = (t - t0) / D clipped to [0, 1])
    from primitives.native._program import _grid_force

    profile = "minimum_jerk" if len(coefficients) == 6 else "minimum_snap"
    poly = np.polynomial.Polynomial(coefficients)
    rng = np.random.default_rng(7)
    for _ in range(40):
        n = int(rng.integers(1, 8))
        start, goal = rng.normal(size=n), rng.normal(size=n)
        D, t0 = float(rng.uniform(0.05, 2.0)), float(rng.uniform(-0.5, 1.0))
        sub = Submovement(start=start, goal=goal, duration=D, t0=t0, profile=profile)
        t = np.arange(int(rng.integers(2, 2500))) * float(rng.choice([5e-4, 1e-3, 2e-3]))
        K, B = 500.0 * rng.normal(size=(n, n)), 30.0 * rng.normal(size=(n, n))
        u = np.clip((t - t0) / D, 0.0, 1.0)
        x0 = start + np.outer(poly(u), goal - start)
        dx0 = np.outer(poly.deriv()(u) / D, goal - start)
        ref = x0 @ K.T + dx0 @ B.T
        got = _grid_force(sub, K, B, t)
        assert got.shape == ref.shape
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_episodes_that_start_alike_share_their_start_and_only_those(planar2):
    # starts 0 and 2 are equal, 3 differs from them only in its velocity: each episode's
    # record equals its own run
    Z = JointImpedance(200.0, 5.0, [0.6, 0.9])
    q = np.array([[0.3, 1.2], [0.1, 1.0], [0.3, 1.2], [0.3, 1.2]])
    dq = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.5]])
    batch = native.run_batch(planar2, [Z] * 4, 0.2, q=q, dq=dq, threads=1)
    for e in range(4):
        one = native.run(planar2, Z, 0.2, q=q[e], dq=dq[e])
        np.testing.assert_array_equal(batch[e].q, one.q)
        np.testing.assert_array_equal(batch[e].dq, one.dq)
    assert not np.array_equal(batch[0].q, batch[3].q)


def test_the_robots_torque_limits_are_mujocos_as_for_the_python_paths_mujoco_model(planar2):
    # an arm whose Pinocchio model has limits of its own (5 N m) on motors MuJoCo leaves
    # unlimited: the native run is the "mujoco" control model's run, unclipped; the
    # "pinocchio" control model clips at 5 N m
    from primitives.robots.library import RobotArm
    from primitives.robots.pinocchio_model import PinocchioModel

    own = RobotArm("planar2-own-limits",
                   PinocchioModel(planar2.model.pinocchio_model, torque_limits=[5.0, 5.0],
                                  frames=dict(planar2.model._frames)),
                   planar2.mj_model, planar2.home)
    Z = TorqueLimit(JointImpedance(500.0, 10.0, planar2.home + 1.0))
    nat = native.run(own, Z, 0.05)
    _assert_same(nat, pm.Simulation(own, control_model="mujoco").run(Z, 0.05))
    assert np.abs(nat.tau[0]).min() > 100.0
    pin = pm.Simulation(own, control_model="pinocchio").run(Z, 0.05)
    np.testing.assert_array_equal(np.abs(pin.tau[0]), [5.0, 5.0])


def test_divergence_stops_at_the_same_step_as_the_python_path(planar2):
    stiff = JointImpedance(4e6, 0.0, [1.0, 1.0])  # explicit Euler at 1 ms cannot hold this
    with pytest.raises(SimulationDiverged) as nat:
        native.run(planar2, stiff, 0.5, max_velocity=50.0)
    with pytest.raises(SimulationDiverged) as ref:
        pm.Simulation(planar2, control_model="mujoco", max_velocity=50.0).run(stiff, 0.5)
    assert nat.value.time == pytest.approx(ref.value.time)
    _assert_same(nat.value.record, ref.value.record)
    # the last good state is the record's last row, in both paths
    np.testing.assert_array_equal(nat.value.q, ref.value.record.q[-1])
    np.testing.assert_array_equal(ref.value.q, ref.value.record.q[-1])
    assert "diverged" in nat.value.record.stopped
    _assert_clean()


def test_a_bad_acceleration_stops_at_the_same_step_as_the_python_path(planar2):
    stiff = JointImpedance(4e6, 0.0, [1.0, 1.0])
    with pytest.raises(SimulationDiverged, match="BADQACC") as nat:
        native.run(planar2, stiff, 0.5, max_velocity=1e150)  # only MuJoCo's own check acts
    with pytest.raises(SimulationDiverged, match="BADQACC") as ref:
        pm.Simulation(planar2, control_model="mujoco", max_velocity=1e150).run(stiff, 0.5)
    assert nat.value.time == pytest.approx(ref.value.time)
    _assert_same(nat.value.record, ref.value.record)


def test_a_diverging_episode_leaves_the_others_of_its_batch_alone(planar2):
    stiff, calm = JointImpedance(4e6, 0.0, [1.0, 1.0]), JointImpedance(50, 10, [0.5, 0.5])
    with pytest.raises(SimulationDiverged) as exc:
        native.run_batch(planar2, [calm, stiff, calm, stiff], 0.4, threads=2, max_velocity=50.0)
    recs = exc.value.records
    assert [r.stopped is None for r in recs] == [True, False, True, False]
    assert exc.value.record is recs[1]
    ref = pm.Simulation(planar2, control_model="mujoco").run(calm, 0.4)
    for r in (recs[0], recs[2]):
        _assert_same(r, ref)
    _assert_clean()


def test_a_non_finite_torque_is_a_controller_error(planar2):
    p = planar2.forward_kinematics([0.3, 1.2])
    # |F| ~ 1e100 N: finite, but above MuJoCo's bound on a control (1e10), which it would zero
    huge = Repeller(p + [0.0, 1e-4, 0.0], k=1e150, n=6, epsilon=0.0)
    with pytest.raises(ControllerError) as nat:
        native.run(planar2, huge, 0.1, q=[0.3, 1.2])
    with pytest.raises(ControllerError) as ref:
        pm.Simulation(planar2, control_model="mujoco").run(huge, 0.1, q=[0.3, 1.2])
    assert nat.value.time == ref.value.time == 0.0
    assert len(nat.value.record) == len(ref.value.record) == 0
    assert "1e+10" in str(nat.value) and "1e+10" in str(ref.value)
    _assert_clean()


def _assert_clean() -> None:
    """No registry row and no callback left behind."""
    from primitives.native import _kernel

    _, registry = _kernel.compiled()
    assert not registry.any()
    assert mujoco.get_mjcb_control() is None


def test_concurrent_runs_in_threads_each_get_their_own_result(planar2):
    acts = _planar2_actions(planar2)
    cases = ["task impedance", "joint impedance", "weighted sum", "task + repeller"]
    serial = {c: native.run(planar2, acts[c], 1.0, q=[0.3, 1.2]) for c in cases}
    python = pm.Simulation(planar2, control_model="mujoco").run(acts["repeller"], 1.0)
    results: dict[str, pm.Record] = {}
    errors: list[BaseException] = []

    def work(case: str) -> None:
        try:
            for _ in range(3):
                if case == "python":  # a Python-path run steps while the callback is installed
                    results[case] = pm.Simulation(planar2, control_model="mujoco").run(
                        acts["repeller"], 1.0)
                else:
                    results[case] = native.run(planar2, acts[case], 1.0, q=[0.3, 1.2])
        except BaseException as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(c,)) for c in [*cases, "python"]]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for c in cases:
        np.testing.assert_array_equal(results[c].q, serial[c].q)
        np.testing.assert_array_equal(results[c].tau, serial[c].tau)
    np.testing.assert_array_equal(results["python"].q, python.q)
    _assert_clean()


def test_the_cached_kernel_names_the_digest_of_the_modules_compiled_into_it():
    # numba re-compiles the cached interpreter when _kernel.py changes, not when the layout
    # or the intrinsics it compiles in do; the digest ties them to _kernel.py's text
    import hashlib
    from pathlib import Path

    from primitives.native import _kernel

    folder = Path(_kernel.__file__).parent
    h = hashlib.blake2b(digest_size=8)
    for name in ("_layout.py", "_linalg.py", "_intrinsics.py"):
        h.update((folder / name).read_bytes())
    assert _kernel.SOURCES_DIGEST == h.hexdigest(), (
        "a module compiled into the native kernel changed: set SOURCES_DIGEST in "
        f"native/_kernel.py to {h.hexdigest()!r} (numba then compiles the kernel again)")
