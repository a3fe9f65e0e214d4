"""`PinocchioModel` built from a file means what MuJoCo simulates: its gravity, its frame names.

Every expected number is MuJoCo's own (``mj_forward``: ``qfrc_bias``, ``site_xpos``, ...) for the
same file, never a value of the code under test.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives.eda import GravityCompensation
from primitives.robots import PinocchioModel
from primitives.robots.library import RobotArm, example_robot_data_path

# A 3-D two-link arm: non-parallel hinge axes, so every gravity direction loads both joints.
_ARM = """<mujoco model="arm3d">
  <compiler angle="radian" autolimits="true"/>
  {option}
  <worldbody>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="1 0 1"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1 1 1"/>
      <body name="link2" pos="1 0 0">
        <joint name="joint2" type="hinge" axis="0 1 0"/>
        <inertial pos="0.5 0.1 0" mass="1.5" diaginertia="1 1 1"/>
        <site name="ee" pos="1 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint1"/>
    <motor joint="joint2"/>
  </actuator>
</mujoco>
"""


def _write(tmp_path: Path, text: str, name: str = "arm.xml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _mujoco_bias(mj: mujoco.MjModel, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """MuJoCo's ``C(q, dq) dq + G(q)`` (``G(q)`` at ``dq = 0``), with the model's own options."""
    data = mujoco.MjData(mj)
    data.qpos[:], data.qvel[:] = q, dq
    mujoco.mj_forward(mj, data)
    return data.qfrc_bias.copy()


# --- gravity: from_file reads what MuJoCo simulates --------------------------------------------
GRAVITY_OPTIONS = {
    "no gravity": '<option gravity="0 0 0"/>',
    "tilted gravity": '<option gravity="1.5 -2 -4"/>',
    "gravity disabled": '<option gravity="0 0 -9.81"><flag gravity="disable"/></option>',
    "MuJoCo's default": "",
}


@pytest.mark.parametrize("option", GRAVITY_OPTIONS.values(), ids=GRAVITY_OPTIONS.keys())
def test_from_file_mjcf_gravity_is_mujocos(tmp_path: Path, option: str,
                                           rng: np.random.Generator) -> None:
    path = _write(tmp_path, _ARM.format(option=option))
    mj = mujoco.MjModel.from_xml_path(str(path))
    model = PinocchioModel.from_file(path)
    # the standard gravity (the old default) loads the arm: a wrong gravity shows in G
    standard = mujoco.MjModel.from_xml_path(str(path))
    standard.opt.gravity[:] = (0.0, 0.0, -9.81)
    standard.opt.disableflags = 0
    for _ in range(5):
        q, dq = rng.uniform(-np.pi, np.pi, 2), rng.standard_normal(2)
        assert np.abs(_mujoco_bias(standard, q, np.zeros(2))).max() > 0.5
        model.update(q, dq)
        np.testing.assert_allclose(model.gravity(), _mujoco_bias(mj, q, np.zeros(2)),
                                   atol=1e-9)
        np.testing.assert_allclose(model.bias_forces(), _mujoco_bias(mj, q, dq), atol=1e-9)


@pytest.mark.parametrize("option", [GRAVITY_OPTIONS["no gravity"],
                                    GRAVITY_OPTIONS["gravity disabled"]],
                         ids=["no gravity", "gravity disabled"])
def test_gravity_compensation_holds_in_a_gravity_free_mjcf(tmp_path: Path, option: str) -> None:
    # the reviewer's symptom: compensating a gravity MuJoCo does not simulate drove the arm away
    path = _write(tmp_path, _ARM.format(option=option))
    mj = mujoco.MjModel.from_xml_path(str(path))
    home = [0.3, 0.7]
    arm = RobotArm("arm3d", PinocchioModel.from_file(path), mj, home)
    record = arm.simulation(control_model="pinocchio", progress=False).run(
        GravityCompensation(), 0.2)
    assert np.abs(record.tau).max() < 1e-9
    assert np.abs(record.q[-1] - home).max() < 1e-9


EXPLICIT = {  # (the file's option, the gravity passed)
    "over option": (GRAVITY_OPTIONS["no gravity"], (0.0, 0.0, -9.81)),
    "over disable flag": (GRAVITY_OPTIONS["gravity disabled"], (2.0, 0.0, -3.0)),
    "over MuJoCo's default": ("", (0.0, 0.0, 0.0)),
}


@pytest.mark.parametrize(("option", "gravity"), EXPLICIT.values(), ids=EXPLICIT.keys())
def test_from_file_explicit_gravity_wins(tmp_path: Path, option: str,
                                         gravity: tuple[float, float, float],
                                         rng: np.random.Generator) -> None:
    path = _write(tmp_path, _ARM.format(option=option))
    model = PinocchioModel.from_file(path, gravity=gravity)
    mj = mujoco.MjModel.from_xml_path(str(path))  # MuJoCo simulating the given gravity
    mj.opt.gravity[:] = gravity
    mj.opt.disableflags = 0
    for _ in range(3):
        q = rng.uniform(-np.pi, np.pi, 2)
        model.update(q, np.zeros(2))
        np.testing.assert_allclose(model.gravity(), _mujoco_bias(mj, q, np.zeros(2)),
                                   atol=1e-9)


_URDF = """<robot name="arm">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/>
      <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/>
      <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/>
    <axis xyz="0 1 0"/><limit effort="10" lower="-3" upper="3" velocity="1"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/><axis xyz="1 0 1"/>
    <limit effort="10" lower="-3" upper="3" velocity="1"/></joint>
</robot>
"""


def test_from_file_urdf_gravity_is_standard(tmp_path: Path, rng: np.random.Generator) -> None:
    path = _write(tmp_path, _URDF, "arm.urdf")
    model = PinocchioModel.from_file(path)
    mj = mujoco.MjModel.from_xml_path(str(path))  # MuJoCo's default gravity: 0 0 -9.81
    np.testing.assert_array_equal(mj.opt.gravity, [0.0, 0.0, -9.81])
    for _ in range(3):
        q = rng.uniform(-3, 3, 2)
        model.update(q, np.zeros(2))
        expected = _mujoco_bias(mj, q, np.zeros(2))
        assert np.abs(expected).max() > 0.5
        np.testing.assert_allclose(model.gravity(), expected, atol=1e-9)


def test_from_file_mjcf_mujoco_cannot_compile(tmp_path: Path) -> None:
    # Pinocchio reads it; MuJoCo, whose gravity the default reads, does not (unknown material)
    bad = _ARM.format(option="").replace('<site name="ee" pos="1 0 0"/>',
                                         '<geom type="box" size="0.1 0.1 0.1" material="no"/>')
    path = _write(tmp_path, bad)
    with pytest.raises(pm.errors.FileFormatError, match="pass gravity= explicitly"):
        PinocchioModel.from_file(path)
    model = PinocchioModel.from_file(path, gravity=(0.0, 0.0, -1.0))
    np.testing.assert_array_equal(model.pinocchio_model.gravity.linear, [0.0, 0.0, -1.0])


# --- frames: a name shared by a site and a body (or a joint) means the site, as in MuJoCo -------
# Site "b" in link "a" named like the child body "b"; site "j2" in "a" named like the joint of
# body "b"; site "tip" 0.8 m along body "b" and a body "tip" at its end (the reviewer's case).
# Body "a" shares its name with its joint, placed off the body's origin.
_SHARED = """<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="a">
      <joint name="a" type="hinge" axis="0 1 0" pos="0.1 0 0"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1 1 1"/>
      <site name="b" pos="0.3 0 0.05"/>
      <body name="b" pos="1 0 0" euler="0 0 0.5">
        <joint name="j2" type="hinge" axis="1 0 1"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="1 1 1"/>
        <site name="tip" pos="0.8 0 0" euler="0.3 0 0"/>
        <body name="tip" pos="1 0 0"/>
      </body>
      <site name="j2" pos="0.4 0 0.1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="a"/>
    <motor joint="j2"/>
  </actuator>
</mujoco>
"""


def _mj_data(mj: mujoco.MjModel, q: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(mj)
    data.qpos[:] = q
    mujoco.mj_forward(mj, data)
    return data


def test_shared_names_mean_the_site(tmp_path: Path, rng: np.random.Generator) -> None:
    path = _write(tmp_path, _SHARED)
    mj = mujoco.MjModel.from_xml_path(str(path))
    model = PinocchioModel.from_file(path)
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 2)
        data = _mj_data(mj, q)
        model.update(q, np.zeros(2))
        for name in ("b", "j2", "tip"):
            site = mj.site(name).id
            jac = np.zeros((6, 2))
            mujoco.mj_jacSite(mj, data, jac[:3], jac[3:], site)
            np.testing.assert_allclose(model.frame_position(name), data.site_xpos[site],
                                       atol=1e-12, err_msg=name)
            np.testing.assert_allclose(model.frame_rotation(name),
                                       data.site_xmat[site].reshape(3, 3), atol=1e-12,
                                       err_msg=name)
            np.testing.assert_allclose(model.jacobian(name), jac, atol=1e-12, err_msg=name)
            p, _ = model.frame_pose(q, name)
            np.testing.assert_allclose(p, data.site_xpos[site], atol=1e-12, err_msg=name)
        # no site "a": the body, not the joint (whose anchor is 0.1 m off the body's origin)
        body = mj.body("a").id
        np.testing.assert_allclose(model.frame_position("a"), data.xpos[body], atol=1e-12)
        assert np.linalg.norm(data.xanchor[mj.joint("a").id] - data.xpos[body]) > 0.05


def test_shared_name_controller_reads_the_recorded_site(tmp_path: Path) -> None:
    # the reviewer's symptom: under control_model="pinocchio" the controller read another point
    path = _write(tmp_path, _SHARED)
    mj = mujoco.MjModel.from_xml_path(str(path))
    home = np.array([0.4, -0.6])
    arm = RobotArm("shared", PinocchioModel.from_file(path), mj, home)
    read: dict[str, np.ndarray] = {}

    def controller(robot: pm.robots.Robot, t: float) -> np.ndarray:
        read.setdefault("tip", robot.frame_position("tip").copy())
        return np.zeros(2)

    record = arm.simulation(control_model="pinocchio", progress=False).run(
        controller, 0.004, frames=("tip",))
    site = _mj_data(mj, home).site_xpos[mj.site("tip").id]
    assert np.linalg.norm(site - _mj_data(mj, home).xpos[mj.body("tip").id]) > 0.1
    np.testing.assert_allclose(record.frames["tip"][0], site, atol=1e-12)
    np.testing.assert_allclose(read["tip"], site, atol=1e-12)


# --- the bundled robots: every frame name still means the point MuJoCo has by that name --------
_URDFS = {"panda": "panda_description/urdf/panda.urdf", "ur5": "ur_description/urdf/ur5_robot.urdf"}


def _fixed_joint_children(name: str) -> dict[str, str]:
    """Joint name -> child link, from the robot's URDF (MuJoCo keeps no fixed joints)."""
    if name not in _URDFS:
        return {}
    root = ET.parse(example_robot_data_path() / _URDFS[name]).getroot()
    return {j.get("name", ""): j.find("child").get("link", "")  # type: ignore[union-attr]
            for j in root.findall("joint")}  # the robot's joints (not a transmission's)


def _mujoco_frame(mj: mujoco.MjModel, data: mujoco.MjData, name: str,
                  children: dict[str, str]) -> tuple[np.ndarray, np.ndarray | None]:
    """MuJoCo's position (and rotation, but for a joint) of what ``name`` names."""
    if name == "universe":
        return np.zeros(3), np.eye(3)
    if mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, name) >= 0:
        i = mj.site(name).id
        return data.site_xpos[i], data.site_xmat[i].reshape(3, 3)
    if mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, name) >= 0:
        i = mj.body(name).id
        return data.xpos[i], data.xmat[i].reshape(3, 3)
    if mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0:
        return data.xanchor[mj.joint(name).id], None
    i = mj.body(children[name]).id  # a URDF joint MuJoCo dropped: its child link's frame
    return data.xpos[i], data.xmat[i].reshape(3, 3)


@pytest.mark.parametrize("name", ["planar2", "planar5", "panda", "ur5"])
def test_bundled_robot_frames_are_mujocos(name: str, rng: np.random.Generator) -> None:
    arm = pm.robots.load(name)
    mj = arm.mj_model
    children = _fixed_joint_children(name)
    # the arm's frames, and the default frames of the same Pinocchio model (built from the
    # MJCF, or from the URDF with "ee" added as an operational frame)
    models = [arm.model, PinocchioModel(arm.model.pinocchio_model)]
    assert set(arm.model.frames) <= set(models[1].frames)
    for _ in range(3):
        q = arm.home + 0.5 * rng.standard_normal(arm.dof)
        data = _mj_data(mj, q)
        for model in models:
            model.update(q, np.zeros(arm.dof))
            for frame in model.frames:
                p, R = _mujoco_frame(mj, data, frame, children)
                np.testing.assert_allclose(model.frame_position(frame), p, atol=1e-9,
                                           err_msg=f"{name} {frame}")
                if R is not None:
                    np.testing.assert_allclose(model.frame_rotation(frame), R, atol=1e-9,
                                               err_msg=f"{name} {frame}")


def test_a_one_joint_model_has_jacobians_of_one_column_as_mujoco(tmp_path: Path) -> None:
    # the bindings hand a 6 x 1 Jacobian back as a vector: the model keeps it a matrix
    path = tmp_path / "one.xml"
    path.write_text("""<mujoco><worldbody><body name="l"><joint name="j" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
      <site name="tip" pos="0.3 0 0"/></body></worldbody>
      <actuator><motor joint="j"/></actuator></mujoco>""")
    pin = PinocchioModel.from_file(path)
    mj = pm.robots.MujocoModel(mujoco.MjModel.from_xml_path(str(path)))
    for m in (pin, mj):
        m.update([0.4], [1.0])
    assert pin.jacobian("tip").shape == (6, 1)
    np.testing.assert_allclose(pin.jacobian("tip"), mj.jacobian("tip"), atol=1e-12)
    np.testing.assert_allclose(pin.frame_jacobian_at([0.4], "tip"), mj.jacobian("tip"),
                               atol=1e-12)
    np.testing.assert_allclose(pin.frame_velocity("tip"), mj.jacobian("tip") @ [1.0],
                               atol=1e-12)
