"""Renamed names: the new ones work, the old ones keep working with a DeprecationWarning."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import primitives as pm
from primitives.errors import InvalidParameterError


@pytest.fixture(scope="module")
def planar2():
    return pm.robots.load("planar2")


def _no_warning(fn):
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        return fn()


def test_rotational_impedance_takes_virtual_like_task_impedance():
    R0 = Rotation.from_rotvec([0.1, -0.2, 0.3]).as_matrix()
    new = _no_warning(lambda: pm.eda.RotationalImpedance(80, 8, virtual=R0, frame="ee"))
    positional = _no_warning(lambda: pm.eda.RotationalImpedance(80, 8, R0))
    with pytest.warns(DeprecationWarning, match="virtual_orientation.*virtual="):
        old = pm.eda.RotationalImpedance(80, 8, virtual_orientation=R0, frame="ee")
    for z in (new, positional, old):
        np.testing.assert_array_equal(z.virtual.rotation(0.7), R0)
        assert z.virtual is z.virtual_orientation
    assert "virtual=" in repr(new) and "virtual_orientation" not in repr(new)
    with pytest.raises(InvalidParameterError, match="not both"):
        pm.eda.RotationalImpedance(80, 8, virtual=R0, virtual_orientation=R0)
    with pytest.raises(InvalidParameterError, match="virtual is required"):
        pm.eda.RotationalImpedance(80, 8)
    with pytest.raises(InvalidParameterError, match="virtual"):
        pm.eda.RotationalImpedance(80, 8, virtual=2 * np.eye(3))


def test_rotational_impedance_torque_is_unchanged_by_the_keyword(planar2):
    model = planar2.model
    q = np.array([0.3, 0.9])
    model.update(q, np.array([0.2, -0.1]))
    R0 = Rotation.from_rotvec([0.0, 0.0, 0.4]).as_matrix()
    with pytest.warns(DeprecationWarning):
        old = pm.eda.RotationalImpedance(50, 5, virtual_orientation=R0)
    new = pm.eda.RotationalImpedance(50, 5, virtual=R0)
    np.testing.assert_array_equal(old.torque(model, 0.0), new.torque(model, 0.0))


def test_frame_pose_beside_forward_kinematics(planar2):
    q = np.array([0.4, -1.1])
    p, R = planar2.frame_pose(q, "ee")
    np.testing.assert_allclose(p, planar2.forward_kinematics(q, "ee"), atol=1e-15)
    # planar arm about z: the end effector's rotation is the sum of the joint angles
    np.testing.assert_allclose(R, Rotation.from_rotvec([0, 0, q.sum()]).as_matrix(), atol=1e-12)
    planar2.model.update(q, np.zeros(2))
    np.testing.assert_allclose(R, planar2.model.frame_rotation("ee"), atol=1e-15)


def test_dmp_demo_start_and_goal_replace_start_and_goal_position():
    t = np.linspace(0.0, 1.0, 101)
    y = np.stack([t**2, 1 - t], axis=1)
    dmp = _no_warning(lambda: pm.dmp.DMP.discrete(2, 20).fit(t, y))
    np.testing.assert_array_equal(dmp.demo_start, y[0])
    np.testing.assert_array_equal(dmp.demo_goal, y[-1])
    with pytest.warns(DeprecationWarning, match="DMP.start_position"):
        np.testing.assert_array_equal(dmp.start_position, y[0])
    with pytest.warns(DeprecationWarning, match="DMP.goal_position"):
        np.testing.assert_array_equal(dmp.goal_position, y[-1])
    parts = (dmp.canonical, dmp.forcing_term, dmp.transformation, dmp.weights, dmp.tau)
    with pytest.warns(DeprecationWarning, match="deprecated"):
        old = pm.dmp.DMP(*parts, start_position=y[0], goal_position=y[-1])
    new = pm.dmp.DMP(*parts, demo_start=y[0], demo_goal=y[-1])
    times = np.linspace(0, 1, 50)
    np.testing.assert_array_equal(old.rollout(times).positions, new.rollout(times).positions)
    with pytest.raises(InvalidParameterError, match="start_position"), \
            pytest.warns(DeprecationWarning):
        pm.dmp.DMP(*parts, start_position=[1.0, 2.0, 3.0])


def test_quaternion_dmp_demo_start_and_goal():
    q0, g = np.array([1.0, 0, 0, 0]), Rotation.from_rotvec([0, 0.5, 0]).as_quat()[[3, 0, 1, 2]]
    qd = pm.dmp.QuaternionDMP.discrete(10)
    parts = (qd.canonical, qd.forcing_term, qd.transformation, qd.weights, 1.0)
    new = _no_warning(lambda: pm.dmp.QuaternionDMP(*parts, demo_start=q0, demo_goal=g))
    with pytest.warns(DeprecationWarning, match="deprecated"):
        old = pm.dmp.QuaternionDMP(*parts, start_orientation=q0, goal_orientation=g)
    np.testing.assert_array_equal(old.demo_goal, new.demo_goal)
    with pytest.warns(DeprecationWarning, match="QuaternionDMP.start_orientation"):
        np.testing.assert_array_equal(new.start_orientation, q0)


def test_plotting_example_figure_is_the_paper_one_with_a_deprecation_warning() -> None:
    import primitives.paper
    import primitives.plotting

    with pytest.warns(DeprecationWarning, match="primitives.paper.example_figure"):
        old = primitives.plotting.example_figure
    assert old is primitives.paper.example_figure
