"""robots.from_urdf: an arm of one's own from a URDF, both backends read from the same file.

The independent truths: the two parsers (MuJoCo's and Pinocchio's) read the file separately and
must give the same dynamics; the efforts are read from the file here with ElementTree; the
physics is MuJoCo's (a posture held against gravity, a saturated motor's torque).
"""

from __future__ import annotations

import pickle
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

import primitives as pm
from primitives.errors import (
    FileFormatError,
    InvalidParameterError,
    MissingFileError,
    UnknownNameError,
)
from primitives.robots import from_urdf

ROBOTS = pm.robots.example_robot_data_path()
XARM = ROBOTS / "xarm_description/urdf/xarm7.urdf"
KINOVA = ROBOTS / "kinova_description/robots/kinova.urdf"
PENDULUM = ROBOTS / "double_pendulum_description/urdf/double_pendulum_continuous.urdf"
PANDA = ROBOTS / "panda_description/urdf/panda.urdf"
FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]

TWO = """<robot name="two">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
    {collision}
  </link>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.5"/>
      <inertia ixx="0.005" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="j2" type="{j2}"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="5"/>{mimic}</joint>
</robot>
"""


def _two(tmp_path: Path, collision: str = "", j2: str = "revolute", mimic: str = "") -> Path:
    path = tmp_path / "two.urdf"
    path.write_text(TWO.format(collision=collision, j2=j2, mimic=mimic))
    return path


def _efforts(path: Path, skip: tuple[str, ...] = ()) -> list[float]:
    root = ET.parse(path).getroot()
    return [float(j.find("limit").get("effort")) for j in root.findall("joint")
            if j.get("type") != "fixed" and j.get("name") not in skip]


def _both(arm: pm.robots.RobotArm, q: np.ndarray, dq: np.ndarray) -> dict[str, tuple]:
    pin, mj = arm.model.fresh(), arm.mujoco_model()
    pin.update(q, dq)
    mj.update(q, dq)
    return {f: (getattr(pin, f)(), getattr(mj, f)())
            for f in ("mass_matrix", "bias_forces", "gravity")} | {
        "ee": (pin.frame_position("ee"), mj.frame_position("ee")),
        "jacobian": (pin.jacobian("ee"), mj.jacobian("ee"))}


def test_an_arm_that_load_does_not_name_has_one_dynamics_in_both_readings() -> None:
    arm = from_urdf(XARM, "link7", ee_offset=[0.0, 0.0, 0.1])
    assert arm.dof == 7 and arm.name == "UF_ROBOT"
    np.testing.assert_array_equal(arm.model.torque_limits, _efforts(XARM))
    np.testing.assert_array_equal(pm.robots.actuator_limits(arm.mj_model), _efforts(XARM))
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, dq = rng.uniform(-1.5, 1.5, 7), rng.uniform(-2, 2, 7)
        for what, (a, b) in _both(arm, q, dq).items():
            np.testing.assert_allclose(a, b, atol=1e-9, err_msg=what)
        assert np.abs(_both(arm, q, dq)["gravity"][0]).max() > 1.0  # gravity on: not trivial
    # "ee" sits 0.1 m along link7's z axis
    p7, r7 = arm.frame_pose(q, "link7")
    np.testing.assert_allclose(arm.forward_kinematics(q), p7 + r7 @ [0, 0, 0.1], atol=1e-12)


def test_the_panda_from_its_urdf_is_the_loaded_panda() -> None:
    mine = from_urdf(PANDA, "panda_hand_tcp", locked=FINGERS,
                     home=pm.robots.load("panda").home, name="my-panda")
    ref = pm.robots.load("panda")
    q = ref.home + 0.2
    for f in ("mass_matrix", "gravity"):
        for a in (mine, ref):
            a.model.update(q, np.zeros(7))
        np.testing.assert_allclose(getattr(mine.model, f)(), getattr(ref.model, f)(), atol=1e-12)
    np.testing.assert_array_equal(mine.model.torque_limits, _efforts(PANDA, tuple(FINGERS)))


def test_the_urdf_arm_holds_a_posture_against_gravity_on_every_engine() -> None:
    arm = from_urdf(XARM, "link7", home=[0.0, -0.5, 0.0, 0.8, 0.0, 1.3, 0.0])
    Z = pm.eda.JointImpedance(200.0, 20.0, arm.home) + pm.eda.GravityCompensation()
    runs = [arm.simulation(control_model=cm).run(Z, 1.0)
            for cm in ("auto", "pinocchio", "mujoco")]
    runs.append(arm.simulation().run(Z, 1.0, engine="native"))
    for run in runs:
        assert np.abs(run.q - arm.home).max() < 1e-6  # gravity compensated: nothing moves
        assert np.abs(run.tau).max() > 1.0  # while the motors carry the arm's weight
    for run in runs[1:]:
        np.testing.assert_allclose(run.tau, runs[0].tau, atol=1e-6)  # roundoff, fed back
    # without compensation the same arm sags: the hold above is the compensation's
    sag = arm.simulation().run(pm.eda.JointImpedance(200.0, 20.0, arm.home), 1.0)
    assert np.abs(sag.q[-1] - arm.home).max() > 1e-3


def test_continuous_joints_have_one_angle_each_and_given_limits_are_the_motors() -> None:
    with pytest.raises(InvalidParameterError, match=r"no effort limit.*torque_limits"):
        from_urdf(PENDULUM, "link2")
    arm = from_urdf(PENDULUM, "link2", torque_limits=[3.0, 2.0])
    lo, hi = arm.model.joint_limits
    assert arm.dof == 2 and np.all(np.isinf(lo)) and np.all(np.isinf(hi))
    q = np.array([4.0, -5.0])  # beyond pi: no wrapping, no cos/sin pair
    for what, (a, b) in _both(arm, q, np.array([1.0, -2.0])).items():
        np.testing.assert_allclose(a, b, atol=1e-9, err_msg=what)
    # the motors apply the given limits, not the file's zero efforts
    d = mujoco.MjData(arm.mj_model)
    d.ctrl[:] = 1e6
    mujoco.mj_forward(arm.mj_model, d)
    np.testing.assert_allclose(d.qfrc_actuator, [3.0, 2.0])
    np.testing.assert_array_equal(pm.robots.actuator_limits(arm.mj_model), [3.0, 2.0])
    with pytest.raises(InvalidParameterError, match="torque_limits must be 2 positive"):
        from_urdf(PENDULUM, "link2", torque_limits=[3.0])


def test_mesh_paths_resolve_from_packages_folders_and_relative_paths(tmp_path: Path) -> None:
    copy = tmp_path / "xarm7.urdf"
    shutil.copy(XARM, copy)  # away from its package: package:// no longer resolves
    with pytest.raises(MissingFileError, match=r"no package 'example-robot-data'.*package_dirs"):
        from_urdf(copy, "link7")
    arm = from_urdf(copy, "link7", package_dirs={"example-robot-data": ROBOTS.parent})
    assert arm.mj_model.nmesh > 0
    assert from_urdf(copy, "link7", package_dirs=[ROBOTS.parents[1]]).mj_model.nmesh > 0
    # a relative mesh path is relative to the URDF
    mesh = next((ROBOTS / "xarm_description").rglob("*.stl"))
    shutil.copy(mesh, tmp_path / "part.stl")
    box = '<collision><geometry><mesh filename="part.stl"/></geometry></collision>'
    assert from_urdf(_two(tmp_path, box), "l2").mj_model.nmesh == 1
    missing = '<collision><geometry><mesh filename="gone.stl"/></geometry></collision>'
    with pytest.raises(MissingFileError, match=r"'gone.stl' of link 'l1'"):
        from_urdf(_two(tmp_path, missing), "l2")


def test_collision_meshes_mujoco_cannot_read_are_refused_unless_dropped() -> None:
    with pytest.raises(FileFormatError, match=r"\.dae.*of link .*collisions=False"):
        from_urdf(KINOVA, "j2s6s200_end_effector")
    arm = from_urdf(KINOVA, "j2s6s200_end_effector", collisions=False)
    assert arm.dof == 6 and arm.mj_model.ngeom == 0
    lo, hi = arm.model.joint_limits  # the default home is zero inside the joint ranges
    assert np.all((lo <= arm.home) & (arm.home <= hi)) and np.any(arm.home != 0.0)


def test_names_and_joints_the_arm_cannot_have_are_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(UnknownNameError, match=r"unknown link 'hand'.*'link7'"):
        from_urdf(XARM, "hand")
    with pytest.raises(UnknownNameError, match=r"unknown joint 'finger'.*'joint1'"):
        from_urdf(XARM, "link7", locked=["finger"])
    with pytest.raises(InvalidParameterError, match=r"'panda_finger_joint2' mimics"):
        from_urdf(PANDA, "panda_hand_tcp")
    with pytest.raises(InvalidParameterError, match=r"'j2' is 'floating'"):
        from_urdf(_two(tmp_path, j2="floating"), "l2")
    with pytest.raises(InvalidParameterError, match=r"'j2' mimics 'j1'"):
        from_urdf(_two(tmp_path, mimic='<mimic joint="j1"/>'), "l2")
    assert from_urdf(_two(tmp_path, mimic='<mimic joint="j1"/>'), "l1", locked=["j2"]).dof == 1
    with pytest.raises(FileFormatError, match=r"l2.*needs an <inertial>"):
        path = _two(tmp_path)
        path.write_text(path.read_text().replace(
            '<inertial><origin xyz="0.15 0 0"/><mass value="0.5"/>\n      <inertia '
            'ixx="0.005" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>', ""))
        from_urdf(path, "l2")


def test_files_that_are_not_urdfs_are_refused(tmp_path: Path) -> None:
    with pytest.raises(MissingFileError, match="does not exist"):
        from_urdf(tmp_path / "none.urdf", "ee")
    mjcf = tmp_path / "arm.xml"
    mjcf.write_text("<mujoco/>")
    with pytest.raises(FileFormatError, match="not a URDF"):
        from_urdf(mjcf, "ee")
    with pytest.raises(InvalidParameterError, match="path must be a file path"):
        from_urdf(3, "ee")  # type: ignore[arg-type]


def test_the_arm_pickles_whole_and_its_home_and_offset_are_checked(tmp_path: Path) -> None:
    arm = from_urdf(_two(tmp_path), "l2", ee_offset=[0.3, 0.0, 0.0], home=[0.2, -0.4])
    path = tmp_path / "two.urdf"
    path.unlink()  # the copy needs no file: it travels by value
    back = pickle.loads(pickle.dumps(arm))
    np.testing.assert_array_equal(back.home, [0.2, -0.4])
    np.testing.assert_allclose(back.forward_kinematics(back.home),
                               arm.forward_kinematics(arm.home), atol=1e-15)
    # the closed form of a 2-link arm about y: links of 0.4 and 0.3 m (the offset)
    x = 0.4 * np.cos(0.2) + 0.3 * np.cos(0.2 - 0.4)
    z = -(0.4 * np.sin(0.2) + 0.3 * np.sin(0.2 - 0.4))
    np.testing.assert_allclose(arm.forward_kinematics(arm.home), [x, 0.0, z], atol=1e-12)
    _two(tmp_path)
    with pytest.raises(InvalidParameterError, match="home"):
        from_urdf(path, "l2", home=[0.0])
    with pytest.raises(InvalidParameterError, match="ee_offset"):
        from_urdf(path, "l2", ee_offset=[0.0, np.nan, 0.0])
    with pytest.raises(InvalidParameterError, match="timestep"):
        from_urdf(path, "l2", timestep=-1e-3)
    with pytest.raises(InvalidParameterError, match="home"):
        from_urdf(path, "l2", home=[[0.0, 0.1]])  # one row is not a configuration


# --- what a review of URDFs found (each failed before its fix) ---------------------------------
def _urdf(tmp_path: Path, body: str, name: str = "arm.urdf", encoding: str = "utf-8") -> Path:
    path = tmp_path / name
    path.write_bytes(body.encode(encoding))
    return path


def _link(name: str, mass: float = 1.0) -> str:
    return (f'<link name="{name}"><inertial><origin xyz="0.1 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
            f'</link>')


def _joint(name: str, parent: str, child: str, kind: str = "revolute",
           limit: str = '<limit lower="-2" upper="2" effort="5" velocity="1"/>',
           x: float = 0.3, quote: str = '"') -> str:
    q = quote
    return (f"<joint name={q}{name}{q} type={q}{kind}{q}><parent link={q}{parent}{q}/>"
            f"<child link={q}{child}{q}/><origin xyz={q}{x} 0 0{q}/><axis xyz={q}0 1 0{q}/>"
            f"{limit}</joint>")


def test_position_limits_are_those_mujoco_simulates_in_both_models(tmp_path: Path) -> None:
    zero = '<limit lower="0" upper="0" effort="5" velocity="1"/>'  # CAD exports write this
    path = _urdf(tmp_path, f'<robot name="a"><link name="b"/>{_link("l1")}{_link("l2")}'
                 f'{_joint("j1", "b", "l1", x=0.0)}{_joint("j2", "l1", "l2", limit=zero)}'
                 f'</robot>')
    arm = from_urdf(path, "l2")
    lo, hi = arm.model.joint_limits
    mlo, mhi = arm.mujoco_model().joint_limits
    np.testing.assert_array_equal(lo, mlo)
    np.testing.assert_array_equal(hi, mhi)
    np.testing.assert_array_equal(lo, [-2.0, -np.inf])  # MuJoCo ignores the empty range
    # a continuous joint needs no <limit> at all: valid URDF, read by both
    free = _joint("j2", "l1", "l2", kind="continuous", limit="")
    path = _urdf(tmp_path, f'<robot name="a"><link name="b"/>{_link("l1")}{_link("l2")}'
                 f'{_joint("j1", "b", "l1", x=0.0)}{free}</robot>')
    arm = from_urdf(path, "l2", torque_limits=[5.0, 1.0])
    assert arm.model.joint_limits[1][1] == np.inf and arm.dof == 2
    with pytest.raises(FileFormatError, match=r"'j1' is revolute without a <limit>"):
        from_urdf(_urdf(tmp_path, path.read_text().replace(
            '<limit lower="-2" upper="2" effort="5" velocity="1"/>', "")), "l2")


def test_single_quotes_comments_and_a_mujoco_element_of_the_files_own(tmp_path: Path) -> None:
    mesh = next((ROBOTS / "xarm_description").rglob("*.stl"))
    (tmp_path / "meshes").mkdir()
    shutil.copy(mesh, tmp_path / "meshes" / "part.stl")
    col = "<collision><geometry><mesh filename='meshes/part.stl'/></geometry></collision>"
    links = _link("l1").replace("</link>", col + "</link>") + _link("l2") + _link("tip", 0.1)
    body = (f"<robot name='a'><!-- <mujoco> <robot --><mujoco><compiler balanceinertia='true'/>"
            f"</mujoco><link name='b'/>{links}"
            f"{_joint('j1', 'b', 'l1', x=0.0, quote=chr(39))}"
            f"<!-- <joint name='j2' type='continuous'> -->"
            f"{_joint('j2', 'l1', 'l2', kind='continuous', quote=chr(39))}"
            f"<joint name='fix' type='fixed'><parent link='l2'/><child link='tip'/>"
            f"<origin xyz='0.2 0 0'/></joint></robot>")
    arm = from_urdf(_urdf(tmp_path, body), "l2")
    assert arm.mj_model.nmesh == 1  # the single-quoted relative path, found
    assert "tip" in arm.mujoco_model().frames  # a link on a fixed joint stays a body
    np.testing.assert_allclose(arm.model.frame_pose(arm.home, "tip")[0],
                               [0.5, 0.0, 0.0], atol=1e-12)
    # a self-closing <mujoco/> of the file's own gets the settings as well
    arm = from_urdf(_urdf(tmp_path, body.replace(
        "<mujoco><compiler balanceinertia='true'/></mujoco>", "<mujoco/>")), "l2")
    assert "tip" in arm.mujoco_model().frames


def test_a_frame_name_means_the_link_in_both_models(tmp_path: Path) -> None:
    # joint "l1" moves link l2, link "l1" is another place: the name is the link's, in both
    path = _urdf(tmp_path, f'<robot name="a"><link name="b"/>{_link("l1")}{_link("l2")}'
                 f'{_joint("l0", "b", "l1", x=0.0)}{_joint("l1", "l1", "l2")}</robot>')
    arm = from_urdf(path, "l2")
    q = np.array([0.4, 0.7])
    np.testing.assert_allclose(arm.model.frame_pose(q, "l1")[0], [0, 0, 0], atol=1e-12)
    pin, mj = arm.model.fresh(), arm.mujoco_model()
    pin.update(q, np.zeros(2))
    mj.update(q, np.zeros(2))
    for f in set(pin.frames) & set(mj.frames):
        np.testing.assert_allclose(pin.frame_position(f), mj.frame_position(f), atol=1e-12)


def test_a_branching_tree_is_refused_with_what_to_lock(tmp_path: Path) -> None:
    body = (f'<robot name="a"><link name="b"/>{_link("zarm")}{_link("yfore")}{_link("acam")}'
            f'{_joint("zshoulder", "b", "zarm", x=0.0)}{_joint("yelbow", "zarm", "yfore")}'
            f'{_joint("acam", "b", "acam", x=0.1)}</robot>')
    path = _urdf(tmp_path, body)
    with pytest.raises(InvalidParameterError, match=r"orders the joints.*lock the joints"):
        from_urdf(path, "yfore")
    assert from_urdf(path, "yfore", locked=["acam"]).dof == 2


def test_a_one_joint_arm_runs_on_every_control_model(tmp_path: Path) -> None:
    path = _urdf(tmp_path, f'<robot name="a"><link name="b"/>{_link("l1")}'
                 f'{_joint("j1", "b", "l1", x=0.0)}</robot>')
    arm = from_urdf(path, "l1", ee_offset=[0.2, 0.0, 0.0], home=[0.3])
    assert arm.model.jacobian("ee").shape == (6, 1)
    assert arm.model.frame_jacobian_at(arm.home, "ee").shape == (6, 1)
    target = arm.forward_kinematics([0.5])
    Z = pm.eda.TaskImpedance(200.0, 20.0, target) + pm.eda.GravityCompensation()
    for cm in ("pinocchio", "mujoco", "auto"):
        run = arm.simulation(control_model=cm).run(Z, 2.0)
        assert abs(run.q[-1, 0] - 0.5) < 1e-3, cm


def test_arguments_are_checked_by_name(tmp_path: Path) -> None:
    path = _two(tmp_path)
    with pytest.raises(InvalidParameterError, match=r"locked must be a list.*locked=\['j2'\]"):
        from_urdf(path, "l2", locked="j2")
    with pytest.raises(InvalidParameterError, match="no joint is left"):
        from_urdf(path, "l2", locked=["j1", "j2"])
    for bad in (["a", "b"], [[1.0, 2.0]], [1.0, -1.0]):
        with pytest.raises(InvalidParameterError, match="torque_limits"):
            from_urdf(path, "l2", torque_limits=bad)
    with pytest.raises(InvalidParameterError, match=r"home puts joint 'j2' at 4.*\[-3, 3\]"):
        from_urdf(path, "l2", home=[0.0, 4.0])
    with pytest.raises(InvalidParameterError, match="collisions must be True or False"):
        from_urdf(path, "l2", collisions="no")  # type: ignore[arg-type]
    negative = path.read_text().replace('effort="5"', 'effort="-5"')
    with pytest.raises(FileFormatError, match=r"'j2' has effort='-5'"):
        from_urdf(_urdf(tmp_path, negative, "neg.urdf"), "l2")
    planar = path.read_text().replace('type="revolute"><parent link="l1"',
                                      'type="planar"><parent link="l1"')
    with pytest.raises(InvalidParameterError, match=r"'j2' is 'planar'"):
        from_urdf(_urdf(tmp_path, planar, "planar.urdf"), "l2", locked=["j2"])
    # one folder as package_dirs, a str or a Path
    copy = tmp_path / "xarm7.urdf"
    shutil.copy(XARM, copy)
    for folder in (str(ROBOTS.parent.parent), ROBOTS.parent.parent):
        assert from_urdf(copy, "link7", package_dirs=folder).dof == 7


def test_a_file_in_another_encoding_is_read_by_its_declaration(tmp_path: Path) -> None:
    body = TWO.format(collision="", j2="revolute", mimic="").replace(
        '<robot name="two">', '<?xml version="1.0" encoding="latin-1"?>\n<robot name="twö">')
    arm = from_urdf(_urdf(tmp_path, body, encoding="latin-1"), "l2")
    assert arm.name == "twö"


def test_what_a_second_review_found(tmp_path: Path) -> None:
    # the ee link named like a joint: the link is meant
    body = (f'<robot name="a"><link name="b"/>{_link("l1")}{_link("l2")}'
            f'{_joint("j1", "b", "l1", x=0.0)}{_joint("l2", "l1", "l2")}</robot>')
    arm = from_urdf(_urdf(tmp_path, body), "l2", ee_offset=[0.1, 0.0, 0.0])
    np.testing.assert_allclose(arm.forward_kinematics([0.0, 0.0]), [0.4, 0.0, 0.0], atol=1e-12)
    # the frames are the links and "ee", as MuJoCo's; no joint names
    assert set(arm.frames) == {"b", "l1", "l2", "ee"}
    # the file's own <option> is kept, and timestep= still wins
    opt = body.replace('<robot name="a">', '<robot name="a"><mujoco><option timestep="0.005" '
                       'integrator="implicitfast"/></mujoco>')
    arm = from_urdf(_urdf(tmp_path, opt, "opt.urdf"), "l2")
    assert arm.mj_model.opt.timestep == 0.005
    assert arm.mj_model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert from_urdf(_urdf(tmp_path, opt, "opt.urdf"), "l2", timestep=0.002) \
        .mj_model.opt.timestep == 0.002
    arm = from_urdf(_urdf(tmp_path, body, "plain.urdf"), "l2")
    assert arm.mj_model.opt.timestep == 0.001
    assert arm.mj_model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    # arguments of the wrong kind are named
    for bad in (5, [5], {"x": 5}):
        with pytest.raises(InvalidParameterError, match="package_dirs must be"):
            from_urdf(XARM, "link7", package_dirs=bad)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="locked must be a list"):
        from_urdf(XARM, "link7", locked=None)  # type: ignore[arg-type]


def test_what_the_files_own_mujoco_element_cannot_do_is_refused_up_front(tmp_path: Path) -> None:
    body = (f'<robot name="a"><mujoco>{{}}</mujoco><link name="b"/>{_link("l1")}{_link("l2")}'
            f'{_joint("j1", "b", "l1", x=0.0)}{_joint("j2", "l1", "l2")}</robot>')
    with pytest.raises(InvalidParameterError, match="RK4"):
        from_urdf(_urdf(tmp_path, body.format('<option integrator="RK4"/>')), "l2")
    with pytest.raises(InvalidParameterError, match=r"<option timestep> must be a positive"):
        from_urdf(_urdf(tmp_path, body.format('<option timestep="0"/>')), "l2")
    # gravity off in the file: off in both models (the check would refuse a mismatch)
    arm = from_urdf(_urdf(tmp_path, body.format('<option><flag gravity="disable"/></option>')),
                    "l2")
    arm.model.update([0.3, 0.2], [0.0, 0.0])
    np.testing.assert_array_equal(arm.model.gravity(), [0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="link named 'ee'"):
        from_urdf(_urdf(tmp_path, body.format("").replace('"l2"', '"ee"')), "l1")
