"""What cannot run natively runs on the Python path, with a warning that says why."""

from __future__ import annotations

import ctypes

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives import native
from primitives.eda import JointDamping, RotationalImpedance, TaskImpedance, TorqueLimit
from primitives.errors import ShapeError, UnknownNameError
from primitives.native import NativeFallbackWarning

pytest.importorskip("numba", reason="the native path needs numba (the dev extra installs it)")


@pytest.fixture(scope="module")
def planar2() -> pm.robots.RobotArm:
    return pm.robots.load("planar2")


def _python(arm, action, duration=0.3):
    return pm.Simulation(arm, control_model="mujoco").run(action, duration)


@pytest.mark.parametrize("make, part", [
    (lambda p: RotationalImpedance(5, 1, np.eye(3)), "RotationalImpedance"),
    (lambda p: TaskImpedance(100, 10, p) + pm.actions.FunctionAction(lambda r, t: -r.dq),
     "FunctionAction"),
    (lambda p: TaskImpedance(100, 10, p) + TorqueLimit(JointDamping(1.0), 2.0), "TorqueLimit"),
])
def test_an_unsupported_part_falls_back_with_a_warning_naming_it(planar2, make, part):
    action = make(planar2.forward_kinematics(planar2.home))
    with pytest.warns(NativeFallbackWarning, match=part):
        rec = native.run(planar2, action, 0.3)
    assert rec.meta["engine"] == "python"
    np.testing.assert_array_equal(rec.q, _python(planar2, action).q)
    assert native.unsupported_reason(planar2, action) is not None
    with pytest.warns(NativeFallbackWarning, match=part):
        recs = native.run_batch(planar2, [JointDamping(1.0), action], 0.3)
    np.testing.assert_array_equal(recs[1].q, rec.q)


def test_a_plain_function_falls_back(planar2):
    with pytest.warns(NativeFallbackWarning, match="FunctionAction"):
        rec = native.run(planar2, lambda robot, t: -robot.dq, 0.3, dq=[1.0, 0.0])
    assert rec.dq[-1, 0] < rec.dq[0, 0]


def test_without_numba_the_python_path_runs(planar2, monkeypatch):
    from primitives.native import _engine

    monkeypatch.setattr(_engine, "available", lambda: False)
    with pytest.warns(NativeFallbackWarning, match="numba is not installed"):
        rec = native.run(planar2, JointDamping(1.0), 0.3, dq=[1.0, 0.0])
    np.testing.assert_array_equal(rec.q, pm.Simulation(planar2, control_model="mujoco").run(
        JointDamping(1.0), 0.3, dq=[1.0, 0.0]).q)


def test_a_foreign_control_callback_is_not_displaced(planar2):
    calls = []

    @ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
    def foreign(m, d):
        calls.append(1)

    mujoco.set_mjcb_control(foreign)
    try:
        with pytest.warns(NativeFallbackWarning, match="already installed"):
            native.run(planar2, JointDamping(1.0), 0.01)
        assert mujoco.get_mjcb_control() is foreign
        assert calls  # the Python path stepped with the user's callback in place
    finally:
        mujoco.set_mjcb_control(None)


def test_supported_actions_do_not_warn(planar2, recwarn):
    rec = native.run(planar2, JointDamping(1.0), 0.3)
    assert rec.meta["engine"] == "native"
    assert not [w for w in recwarn if issubclass(w.category, NativeFallbackWarning)]
    assert native.unsupported_reason(planar2, JointDamping(1.0)) is None


def test_bad_input_raises_as_the_python_path_does(planar2):
    p = planar2.forward_kinematics(planar2.home)
    with pytest.raises(UnknownNameError, match="tool"):
        native.run(planar2, TaskImpedance(100, 10, p, frame="tool"), 0.3)
    with pytest.raises(ShapeError, match="3 dimensions"):
        native.run(planar2, pm.eda.JointImpedance(1, 1, [0, 0, 0]), 0.3)
    with pytest.raises(pm.InvalidParameterError, match="duration"):
        native.run(planar2, JointDamping(1.0), 0.0005)
    with pytest.raises(ShapeError, match="q"):
        native.run(planar2, JointDamping(1.0), 0.3, q=[0.0, 0.0, 0.0])
    with pytest.raises(ShapeError, match="3 rows for 2 actions"):
        native.run_batch(planar2, [JointDamping(1.0)] * 2, 0.3, q=np.zeros((3, 2)))
    for frames in ([["ee"]], [None]):  # not names: refused by name, as the Python path does
        with pytest.raises(pm.InvalidParameterError, match="frames must be a frame name"):
            native.run(planar2, JointDamping(1.0), 0.01, frames=frames)
        with pytest.raises(pm.InvalidParameterError, match="frames must be a frame name"):
            pm.Simulation(planar2, control_model="mujoco").run(JointDamping(1.0), 0.01,
                                                               frames=frames)


def _in_a_fresh_interpreter(*statements: str) -> None:
    """Run ``statements`` (each a line) in a new Python, after the imports every case needs."""
    import subprocess
    import sys

    code = "\n".join(("import sys, warnings", "import numpy as np", "import primitives as pm",
                      "from primitives import native") + statements)
    subprocess.run([sys.executable, "-c", code], check=True)


def test_numba_is_imported_by_the_first_native_run_only():
    _in_a_fresh_interpreter(
        "arm = pm.robots.load('planar2')",
        "assert native.unsupported_reason(arm, pm.eda.JointDamping(1.0)) is None",
        "assert 'numba' not in sys.modules, 'numba imported early'",
        "native.run(arm, pm.eda.JointDamping(1.0), 0.01)",
        "assert 'numba' in sys.modules")


def test_a_native_run_with_the_robots_torque_limits_needs_no_pinocchio():
    # the limits come from MuJoCo's actuators, as the Python path's MuJoCo model reads them;
    # on the Panda (URDF effort limits) they equal Pinocchio's reading
    _in_a_fresh_interpreter(
        "arm = pm.robots.load('panda')",
        "Z = pm.eda.TorqueLimit(pm.eda.JointImpedance(5e3, 10.0, arm.home + 1.0))",
        "rec = native.run(arm, Z, 0.05)",
        "assert 'pinocchio' not in sys.modules, 'pinocchio imported'",
        "lim = np.asarray(arm.model.torque_limits)",
        "assert np.isfinite(lim).all()",
        "assert np.array_equal(np.abs(rec.tau[0]), lim), (rec.tau[0], lim)")  # all saturate


def test_a_run_that_falls_back_imports_no_numba():
    # the fallback is decided while translating, before the compiled part is loaded
    _in_a_fresh_interpreter(
        "arm = pm.robots.load('planar2')",
        "warnings.simplefilter('ignore')",
        "rec = native.run(arm, lambda robot, t: [0.0, 0.0], 0.01)",
        "assert rec.meta['engine'] == 'python', rec.meta",
        "assert 'numba' not in sys.modules, 'numba imported by a fallback'")


def test_a_geared_motor_falls_back_and_moves_the_arm_as_the_python_path(planar2):
    import copy

    from primitives.eda import JointImpedance
    from primitives.robots.library import with_mujoco_model

    m = copy.deepcopy(planar2.mj_model)
    m.actuator_gear[:, 0] = 2.0  # a control of 1 is 2 N m: MuJoCo scales what it is given
    geared = with_mujoco_model(planar2, m)
    Z = JointImpedance(50.0, 5.0, planar2.home + 0.3)
    assert "gear" in native.unsupported_reason(geared, Z)
    with pytest.warns(NativeFallbackWarning, match="gear"):
        rec = native.run(geared, Z, 0.2)
    np.testing.assert_array_equal(rec.q, _python(geared, Z, 0.2).q)
    # the torque asked for is the torque applied, whatever the gear: the arm moves as the
    # unit-gear arm does (writing the torque as the control would double it: 0.05 rad off)
    np.testing.assert_allclose(rec.q, _python(planar2, Z, 0.2).q, rtol=0, atol=1e-12)
    m.actuator_gainprm[:, 0] = 0.5  # gear x gain = 1, but the force range is in force units
    m.actuator_forcelimited[:], m.actuator_forcerange[:] = 1, [-3.0, 1.0]
    halved = with_mujoco_model(planar2, m)
    with pytest.warns(NativeFallbackWarning, match="gear and gain of 1"):
        rec = native.run(halved, Z, 0.2)
    # pushed one way all along: gear x the force range's top, 2 N m, not the top's 1 N m
    assert np.all(rec.tau == 2.0) and np.all(rec.signals["tau_requested"] > 2.0)
    m.actuator_dyntype[0] = mujoco.mjtDyn.mjDYN_FILTER  # not a plain motor: refused by name
    with pytest.raises(pm.errors.InvalidParameterError, match="plain motor"):
        native.run(with_mujoco_model(planar2, m), Z, 0.2)
