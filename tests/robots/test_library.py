"""Loading robots by name; every bundled model compiles and steps without MuJoCo warnings."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives.errors import InvalidParameterError, ShapeError, UnknownNameError


@pytest.mark.parametrize("name", sorted(pm.robots.available()))
def test_every_robot_compiles_and_steps_without_warnings(name: str) -> None:
    arm = pm.robots.load(name)
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = arm.home
    for _ in range(200):
        d.ctrl[:] = 0.0
        mujoco.mj_step(m, d)
    assert all(w.number == 0 for w in d.warning)
    assert "ee" in arm.frames
    assert arm.model.dof == m.nv == m.nu


def test_panda_is_a_7dof_arm_with_gravity_and_limits() -> None:
    panda = pm.robots.load("panda")
    assert panda.dof == 7
    assert np.allclose(panda.mj_model.opt.gravity, [0, 0, -9.81])
    lo, hi = panda.model.joint_limits
    assert np.all(lo < panda.home) and np.all(panda.home < hi)
    np.testing.assert_allclose(panda.model.torque_limits, [87, 87, 87, 87, 12, 12, 12])


def test_unknown_robot_lists_the_names() -> None:
    with pytest.raises(UnknownNameError, match="planar2") as info:
        pm.robots.load("planar3")
    assert isinstance(info.value, LookupError)
    assert "unknown robot 'planar3'" in str(info.value)


def test_unknown_frame_lists_the_frames() -> None:
    arm = pm.robots.load("planar2")
    with pytest.raises(UnknownNameError, match="unknown frame 'tool'.*ee"):
        arm.forward_kinematics([0, 0], frame="tool")
    arm.model.update([0, 0], [0, 0])
    with pytest.raises(UnknownNameError, match="tool"):
        arm.model.jacobian("tool")


def test_bad_state_is_rejected_at_the_boundary() -> None:
    model = pm.robots.load("planar2").model
    with pytest.raises(ShapeError, match=r"q must have shape \(2,\)"):
        model.update([0, 0, 0], [0, 0])
    with pytest.raises(InvalidParameterError, match="dq must be finite"):
        model.update([0, 0], [np.nan, 0])


def test_example_robot_data_is_found_from_the_installed_distribution() -> None:
    root = pm.robots.example_robot_data_path()
    assert (root / "panda_description" / "urdf" / "panda.urdf").is_file()
