"""A run never reports what did not happen: MuJoCo's guards, applied torques, sizes, records."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import primitives as pm
from primitives.errors import ControllerError, InvalidParameterError, SimulationDiverged


def test_a_torque_mujoco_would_drop_stops_the_run_before_it_is_applied() -> None:
    # MuJoCo zeroes every control above 1e10 (mjWARN_BADCTRL): the arm would not move at all.
    arm = pm.robots.load("planar2")
    with pytest.raises(ControllerError, match=r"1\.e\+12.*t = 0\.0000 s.*refuses") as info:
        arm.simulation().run(pm.eda.JointImpedance(1e12, 0, virtual=[1, 1]), 0.2, q=[0, 0])
    assert info.value.time == 0.0 and len(info.value.record) == 0
    # the same torque switched on later: the record keeps every step before it, as applied
    with pytest.raises(ControllerError) as info:
        arm.simulation().run(lambda r, t: np.full(2, 1e12 if t >= 0.05 else 0.1), 0.2, q=[0, 0])
    rec = info.value.record
    assert len(rec) == 50 and np.all(rec.tau == 0.1) and "BADCTRL" in rec.stopped


def test_states_mujoco_would_reset_are_refused() -> None:
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(InvalidParameterError, match=r"q\[0\] = 1e\+11.*resets"):
        sim.run(pm.eda.JointImpedance(1e12, 0, virtual=[1, 1]), 0.2, q=[1e11, 0])
    with pytest.raises(InvalidParameterError, match=r"dq\[1\].*max_velocity"):
        sim.run(lambda r, t: np.zeros(2), 0.2, q=[0, 0], dq=[0, 2e4])


def test_an_acceleration_mujoco_resets_is_a_divergence_with_the_steps_before_it() -> None:
    # 9e9 N m is below MuJoCo's control bound but gives |ddq| > 1e10: MuJoCo would reset the
    # state (mjWARN_BADQACC) and carry on from q0 as if nothing happened.
    arm = pm.robots.load("planar2")
    with pytest.raises(SimulationDiverged, match=r"t = 0\.0300 s.*BADQACC") as info:
        arm.simulation().run(lambda r, t: np.array([0.0, 9e9 if t >= 0.03 else 0.0]), 0.2,
                             q=[0.1, 0.2])
    rec = info.value.record
    assert len(rec) == 30 and np.all(rec.q == [0.1, 0.2]) and np.all(rec.tau == 0.0)
    np.testing.assert_array_equal(info.value.q, [0.1, 0.2])  # the last good state, not q0


def test_the_recorded_torque_is_the_one_mujoco_applied_after_its_control_range() -> None:
    # The Panda's motors are limited to the URDF efforts (87 and 12 N m): a stiff joint
    # impedance asks for more. Independent truth: Pinocchio's dynamics from rest with the
    # recorded torque gives the velocity MuJoCo reached after the first step (MuJoCo's Euler
    # treats the joint damping D implicitly: (M + dt D) ddq = tau - G).
    arm = pm.robots.load("panda")
    q0 = arm.home
    run = arm.simulation().run(pm.eda.JointImpedance(2e3, 0, virtual=q0 + 0.5), 0.01, q=q0)
    limits = arm.model.torque_limits
    requested = run.signals["tau_requested"]
    np.testing.assert_array_equal(run.tau, np.clip(requested, -limits, limits))
    assert np.abs(requested).max() > 900 and np.all(np.abs(run.tau) <= limits)
    model = arm.model.pinocchio_model
    data = model.createData()
    M = pin.crba(model, data, q0)
    M = np.triu(M) + np.triu(M, 1).T
    G = pin.computeGeneralizedGravity(model, data, q0)
    ddq = np.linalg.solve(M + 1e-3 * np.diag(arm.mj_model.dof_damping), run.tau[0] - G)
    np.testing.assert_allclose(run.dq[1], 1e-3 * ddq, rtol=1e-7)
    # unclipped runs carry no request: the applied torque is the request, bit for bit
    free = arm.simulation().run(pm.eda.JointImpedance(10, 1, virtual=q0), 0.01, q=q0 + 0.01)
    assert "tau_requested" not in free.signals


def test_a_torque_limit_shows_in_the_record() -> None:
    arm = pm.robots.load("planar2")
    Z = pm.eda.TorqueLimit(pm.eda.JointImpedance(20, 8, virtual=[0.5, -0.5]), limits=2.0)
    run = arm.simulation().run(Z, 4.0, q=[0, 0])
    assert np.abs(run.tau).max() == 2.0
    assert run.signals["saturated"][0] == 1.0 and run.signals["saturated"][-1] == 0.0


def test_decimated_records_are_rows_of_the_full_record() -> None:
    arm = pm.robots.load("planar2")
    Z = pm.eda.JointImpedance(50, 5, virtual=[1.0, -0.5])
    full = arm.simulation().run(Z, 0.5, q=[0, 0])
    tenth = arm.simulation().run(Z, 0.5, q=[0, 0], record_every=10)
    assert len(tenth) == 50 and tenth.meta["record_every"] == 10
    for name in ("t", "q", "dq", "tau", "p", "R"):
        np.testing.assert_array_equal(getattr(tenth, name), getattr(full, name)[::10])
    with pytest.raises(InvalidParameterError, match="record_every"):
        arm.simulation().run(Z, 0.5, record_every=0)


def test_frames_may_be_one_name_or_none() -> None:
    sim = pm.robots.load("planar2").simulation()
    one = sim.run(lambda r, t: np.zeros(2), 0.01, q=[0.1, 0.2], frames="link1")
    none = sim.run(lambda r, t: np.zeros(2), 0.01, q=[0.1, 0.2], frames=())
    assert list(one.frames) == ["link1"] and not none.frames
    np.testing.assert_allclose(one.frames["link1"][0], [0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_array_equal(one.q, none.q)


def test_a_run_too_large_for_memory_is_refused_with_its_size_and_the_way_out() -> None:
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(InvalidParameterError, match=r"1e\+09 s.*GiB.*record_every"):
        sim.run(lambda r, t: np.zeros(2), duration=1e9)


def test_a_diverging_run_found_by_the_block_check_stops_at_the_first_fast_row() -> None:
    # The speed limit is checked on the record in blocks: the record must still end exactly at
    # the first row above it, as a check at every step would. Truth: the same run without
    # the limit (a huge max_velocity) shows where |dq| first exceeds it.
    arm = pm.robots.load("planar2")

    def ctrl(r: object, t: float) -> np.ndarray:
        return np.array([2000.0, 0.0])

    free = arm.simulation(max_velocity=1e9).run(ctrl, 0.5, q=[0, 0])
    first = int(np.argmax(np.abs(free.dq).max(axis=1) > 100.0))
    with pytest.raises(SimulationDiverged) as info:
        arm.simulation(max_velocity=100.0).run(ctrl, 0.5, q=[0, 0])
    assert len(info.value.record) == first
    assert info.value.time == pytest.approx(first * 1e-3)
    np.testing.assert_array_equal(info.value.record.q, free.q[:first])


def test_a_record_prints_as_a_summary_and_stores_each_array_once(tmp_path: Path) -> None:
    arm = pm.robots.load("planar2")
    run = arm.simulation().run(pm.eda.EnergyLimited(
        pm.eda.JointImpedance(20, 5, virtual=[0.5, 0.5]), max_energy=1.0), 0.2, q=[0, 0])
    text = repr(run)
    assert len(text) < 300 and "200 steps" in text and "ee" in text and "lambda" in text
    assert "full duration" in text and "array" not in text
    path = run.save(tmp_path / "r.npz")
    with np.load(path) as f:
        stored = set(f.files) - {"format", "version", "meta"}
    expected = {"t", "q", "dq", "tau", "frame:ee", "rotation:ee"} | {
        f"signal:{k}" for k in run.signals}
    assert stored == expected
    back = pm.Record.load(path)
    assert np.array_equal(back.p, run.p) and back.signals.keys() == run.signals.keys()


def _edited(edit) -> pm.robots.RobotArm:
    """planar2 simulated with a model ``edit`` changes (a copy, or one it compiles itself)."""
    import copy

    from primitives.robots.library import with_mujoco_model

    arm = pm.robots.load("planar2")
    m = copy.deepcopy(arm.mj_model)
    return with_mujoco_model(arm, edit(m) or m)


def _rk4(m) -> None:
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4


def _no_actuation(m) -> None:
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_ACTUATION


def _gravcomp(m) -> mujoco.MjModel:
    from primitives.robots.library import _asset

    xml = _asset("planar2.xml").read_text()
    xml = xml.replace('gravity="0 0 0"', 'gravity="0 -9.81 0"')  # in the arm's plane
    xml = xml.replace('<body name="link2" pos="1 0 0">', '<body name="link2" pos="1 0 0" '
                      'gravcomp="1">')
    return mujoco.MjModel.from_xml_string(xml)


@pytest.mark.parametrize(("edit", "why"), [
    (_rk4, "RK4"), (_no_actuation, "disables actuation"), (_gravcomp, "body 'link2'")])
def test_models_the_controllers_would_misread_are_refused_on_both_engines(edit, why) -> None:
    arm = _edited(edit)
    Z = pm.eda.JointImpedance(50.0, 5.0, arm.home + 0.3)
    with pytest.raises(InvalidParameterError, match=why):
        arm.simulation(control_model="mujoco")
    pytest.importorskip("numba", reason="the native path needs numba (the native extra)")
    from primitives import native

    with pytest.raises(InvalidParameterError, match=why):
        native.run(arm, Z, 0.05)
    with pytest.raises(InvalidParameterError, match=why):
        native.unsupported_reason(arm, Z)


def test_gravity_compensation_that_cannot_load_the_arm_is_not_refused() -> None:
    import copy

    from primitives.robots.library import _asset, with_mujoco_model

    arm = pm.robots.load("planar2")
    off = _gravcomp(copy.deepcopy(arm.mj_model))
    off.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_GRAVITY  # nothing to compensate
    with_mujoco_model(arm, off).simulation(control_model="mujoco")
    xml = _asset("planar2_box.xml").read_text().replace('gravity="0 0 0"', 'gravity="0 -9.81 0"')
    xml = xml.replace('<body name="box" mocap="true"', '<body name="box" mocap="true" gravcomp="1"')
    assert 'gravcomp="1"' in xml
    box = mujoco.MjModel.from_xml_string(xml)  # a mocap box: no joint carries its weight
    d = mujoco.MjData(box)
    mujoco.mj_forward(box, d)
    assert np.all(d.qfrc_gravcomp == 0.0)  # MuJoCo's own reading: the arm feels nothing
    with_mujoco_model(pm.robots.load("planar2-box"), box).simulation(control_model="mujoco")


def test_auto_refuses_models_that_describe_different_arms_and_the_others_take_them() -> None:
    def heavier(m) -> None:
        m.body_mass[2] *= 2.0  # link2, in MuJoCo only: the controller's model is wrong
    arm = _edited(heavier)
    with pytest.raises(InvalidParameterError, match=r"mass matrix.*'mujoco'.*'pinocchio'"):
        arm.simulation()
    Z = pm.eda.JointImpedance(50.0, 5.0, arm.home + 0.3)
    # a model error on purpose: the two explicit choices run, and the plant is the heavier arm
    light = pm.robots.load("planar2").simulation(control_model="mujoco").run(Z, 0.2)
    for cm in ("mujoco", "pinocchio"):
        run = arm.simulation(control_model=cm).run(Z, 0.2)
        assert np.abs(run.q[-1] - light.q[-1]).max() > 1e-3


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_loaded_arms_and_a_copy_of_their_mujoco_model_agree(name: str) -> None:
    import copy

    from primitives.robots.library import disagreement, with_mujoco_model

    arm = pm.robots.load(name)
    same = with_mujoco_model(arm, copy.deepcopy(arm.mj_model))
    assert disagreement(same) is None  # computed, and the models are the same arm
    same.simulation()  # auto takes it


@pytest.mark.parametrize("control_model", ["pinocchio", "mujoco", "auto"])
def test_a_free_body_in_the_scene_is_refused_by_its_joint_kind(control_model: str) -> None:
    from primitives.robots.library import _asset, with_mujoco_model

    xml = _asset("planar2.xml").read_text().replace(
        "  </worldbody>", '    <body name="ball" pos="0 2 0"><freejoint/>'
        '<geom type="sphere" size="0.1" mass="0.1"/></body>\n  </worldbody>')
    arm = with_mujoco_model(pm.robots.load("planar2"), mujoco.MjModel.from_xml_string(xml))
    assert arm.mj_model.nq == arm.mj_model.nv + 1  # a free joint: 7 positions, 6 velocities
    with pytest.raises(InvalidParameterError, match="free or ball joint"):
        arm.simulation(control_model=control_model)
