"""`load()` compiles MuJoCo only: Pinocchio is imported and built on the first read of `model`.

Each check of what a cold start imports runs in a fresh interpreter (this one has imported
everything long ago). The arm built lazily must be the arm built eagerly: the same dynamics as
MuJoCo's, the same limits as Pinocchio reads from the URDF, the same pickles, one model per arm
however many threads ask for it first.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import primitives as pm

HEAVY = ("pinocchio", "scipy", "matplotlib", "cffi", "pycparser")


def _fresh(code: str) -> dict:
    """Run ``code`` in a fresh interpreter; it sets ``out`` (a JSON-able dict), which is returned.

    ``loaded()`` in the code lists the heavy packages imported so far (and pyGLFW, if its code
    has run).
    """
    prelude = (
        "import sys, json\n"
        "def loaded():\n"
        "    from primitives import _startup\n"
        f"    names = [m for m in {HEAVY!r} if m in sys.modules]\n"
        "    glfw = 'glfw' in sys.modules and not _startup.is_deferred('glfw')\n"
        "    return names + ['glfw'] * glfw\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    proc = subprocess.run([sys.executable, "-c", prelude + code + "\nprint(json.dumps(out))"],
                          env=env, check=True, capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_import_primitives_imports_no_numpy_and_no_backend() -> None:
    out = _fresh("import primitives\n"
                 f"out = {{'mods': [m for m in ('numpy', 'mujoco', *{HEAVY!r}) "
                 "if m in sys.modules]}")
    assert out["mods"] == []


@pytest.mark.parametrize("name", ["planar2", "panda"])
def test_load_imports_no_pinocchio_and_the_dynamics_then_equal_mujocos(name: str) -> None:
    out = _fresh(f"""
import numpy as np, primitives as pm
arm = pm.robots.load({name!r})
after_load = loaded()
props = [arm.name, arm.dof, repr(arm), arm.home.tolist(), arm.mj_model.nv]
rng = np.random.default_rng(3)
q, dq = arm.home + 0.3 * rng.normal(size=arm.dof), rng.normal(size=arm.dof)
mj = arm.mujoco_model()
mj.update(q, dq)
arm.model.update(q, dq)
gaps = [float(np.max(np.abs(getattr(arm.model, f)() - getattr(mj, f)())))
        for f in ("mass_matrix", "bias_forces", "gravity")]
gaps.append(float(np.max(np.abs(arm.model.jacobian('ee') - mj.jacobian('ee')))))
gaps.append(float(np.max(np.abs(arm.forward_kinematics(q) - mj.frame_position('ee')))))
out = {{'after_load': after_load, 'after_model': loaded(), 'props': props, 'gaps': gaps,
        'frames': list(arm.frames), 'dof': arm.model.dof}}
""")
    assert out["after_load"] == []
    assert "pinocchio" in out["after_model"]  # the model is Pinocchio's, built on first use
    arm = pm.robots.load(name)
    assert out["props"] == [arm.name, arm.dof, repr(arm), arm.home.tolist(), arm.mj_model.nv]
    assert out["dof"] == arm.dof and out["frames"] == list(arm.frames)
    assert max(out["gaps"]) < 1e-9, out["gaps"]


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_the_motor_limits_read_from_the_urdf_are_pinocchios_torque_limits(name: str) -> None:
    # MuJoCo's motors are limited before Pinocchio is imported: by MuJoCo's reading of the URDF
    arm = pm.robots.load(name)
    lo, hi = arm.mj_model.actuator_ctrlrange.T
    assert np.array_equal(hi, arm.model.torque_limits) and np.array_equal(lo, -hi)
    assert arm.mujoco_model().joint_names == arm.model.joint_names


def test_threads_reading_a_fresh_arms_model_get_one_model() -> None:
    out = _fresh("""
import threading, primitives as pm
arm, other = pm.robots.load('panda'), pm.robots.load('panda')
barrier = threading.Barrier(8)
seen = []
def read():
    barrier.wait()
    seen.append(arm.model)
threads = [threading.Thread(target=read) for _ in range(8)]
for t in threads: t.start()
for t in threads: t.join()
out = {'ids': len({id(m) for m in seen}), 'n': len(seen), 'same': arm.model is seen[0],
       'own': other.model is not arm.model,
       'shared': other.model.pinocchio_model is arm.model.pinocchio_model}
""")
    assert out == {"ids": 1, "n": 8, "same": True, "own": True, "shared": True}


def test_a_loaded_arm_pickles_by_name_before_and_after_its_model_is_built() -> None:
    out = _fresh("""
import pickle, primitives as pm
arm = pm.robots.load('planar2')
small = len(pickle.dumps(arm))
back = pickle.loads(pickle.dumps(arm))
before = loaded()
arm.model
out = {'small': small, 'after': len(pickle.dumps(arm)), 'before': before,
       'home': back.home.tolist(), 'dof': back.dof}
""")
    assert out["small"] < 1000 and out["after"] < 1000
    assert out["before"] == []  # unpickling loads by name: still no Pinocchio
    assert out["home"] == [0.0, 0.0] and out["dof"] == 2


def test_an_arm_with_another_mujoco_model_pickles_by_value() -> None:
    import mujoco

    arm = pm.robots.load("planar2")
    other = dataclasses.replace(arm, _mj_model=mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint/><geom size='.1'/></body><body><joint/>"
        "<geom size='.1'/></body></worldbody></mujoco>"))
    data = pickle.dumps(other)
    back = pickle.loads(data)
    assert back.mj_model.nbody == 3 and back.dof == 2
    assert len(data) > len(pickle.dumps(arm)) + 1000  # the models travel
    assert np.array_equal(back.forward_kinematics([0.3, 0.4]), arm.forward_kinematics([0.3, 0.4]))


def test_an_arm_pickled_with_a_home_keeps_it_and_checks_it() -> None:
    arm = pm.robots.load("planar2")
    moved = dataclasses.replace(arm, home=np.array([0.1, 0.2]))
    back = pickle.loads(pickle.dumps(moved))
    assert back.home.tolist() == [0.1, 0.2] and not back.home.flags.writeable
    assert back.mj_model is arm.mj_model  # by name: the compiled model is shared
    with pytest.raises(pm.ShapeError, match=r"home must have shape \(2,\)"):
        pm.robots.RobotArm("x", arm.model, arm.mj_model, [0.0, 0.0, 0.0])


def test_a_missing_attribute_is_the_usual_attribute_error() -> None:
    arm = pm.robots.load("planar2")
    with pytest.raises(AttributeError, match="'RobotArm' object has no attribute 'modle'"):
        arm.modle  # noqa: B018
    assert not hasattr(arm, "_no_such")


def test_a_mujoco_model_simulation_runs_without_pinocchio() -> None:
    # control_model="mujoco" reads MuJoCo alone: the run must not build the Pinocchio model,
    # and its torque must still be the law's (joint damping: tau = -B dq, recorded as applied)
    out = _fresh("""
import numpy as np, primitives as pm
arm = pm.robots.load("planar2")
run = arm.simulation(control_model="mujoco").run(pm.eda.JointDamping(2.0), 0.05,
                                                  dq=[1.0, -0.5])
err = float(np.abs(run.tau + 2.0 * run.dq).max())
out = {"mods": loaded(), "err": err}
""")
    assert "pinocchio" not in out["mods"]
    assert out["err"] < 1e-12
