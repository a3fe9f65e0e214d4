"""Inverse kinematics and TaskSpaceInverseDynamics: closed forms, finite differences, the
paper's singular stretch in simulation."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import DT, Q_INIT, minimum_jerk, ticks

import primitives as pm
from primitives.control import (
    TaskSpaceInverseDynamics,
    joint_reference,
    numerical_ik,
    planar2_ik,
)
from primitives.control._common import jacobian_dot_dq_at


def fk2(q, l1=1.0, l2=1.0):
    q = np.atleast_2d(q)
    return np.stack([l1 * np.cos(q[:, 0]) + l2 * np.cos(q[:, 0] + q[:, 1]),
                     l1 * np.sin(q[:, 0]) + l2 * np.sin(q[:, 0] + q[:, 1])], axis=1)


def test_planar2_ik_is_setups_convention_and_inverts_pinocchio_fk(planar2, rng):
    q = np.column_stack([rng.uniform(-np.pi, np.pi, 50), rng.uniform(0.05, np.pi - 0.05, 50)])
    p = np.array([planar2.forward_kinematics(qi) for qi in q])
    got = planar2_ik(p)
    assert np.allclose(np.angle(np.exp(1j * (got - q))), 0, atol=1e-9)
    x, y = p[:, 0], p[:, 1]  # SETUP.md's formula, literally
    q2 = np.pi - np.arccos(np.clip((2 - x**2 - y**2) / 2, -1, 1))
    assert np.allclose(got, np.column_stack([np.arctan2(y, x) - q2 / 2, q2]), atol=1e-12)
    p_i = planar2.forward_kinematics(Q_INIT)
    assert np.allclose(p_i, [0, 0.5176381, 0], atol=1e-7)
    assert np.allclose(planar2_ik(p_i), Q_INIT, atol=1e-12)
    assert np.allclose(planar2_ik([0, 2.5]), [np.pi / 2, 0])  # out of reach: pointing at it


def test_planar2_ik_with_other_link_lengths(rng):
    q = np.column_stack([rng.uniform(-3, 3, 20), rng.uniform(0.1, 3.0, 20)])
    p = fk2(q, 0.7, 0.4)
    assert np.allclose(fk2(planar2_ik(p, (0.7, 0.4)), 0.7, 0.4), p, atol=1e-12)


def test_analytic_and_numerical_ik_agree_away_from_singularities(planar2, rng):
    r = rng.uniform(0.3, 1.9, 30)
    a = rng.uniform(-np.pi, np.pi, 30)
    for p in np.column_stack([r * np.cos(a), r * np.sin(a)]):
        q_true = planar2_ik(p)
        q = numerical_ik(planar2.model, p, q_true + rng.uniform(-0.2, 0.2, 2))
        assert np.allclose(q, q_true, atol=1e-8)


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_numerical_ik_reaches_3d_targets(name, rng):
    arm = pm.robots.load(name)
    model = arm.model
    q_true = arm.home + rng.uniform(-0.3, 0.3, model.dof)
    p = model.forward_kinematics(q_true)
    q = numerical_ik(model, p, q_true + rng.uniform(-0.1, 0.1, model.dof))
    assert np.linalg.norm(model.forward_kinematics(q) - p) < 1e-10


def test_numerical_ik_out_of_reach(planar2):
    with pytest.raises(pm.InvalidParameterError, match="position"):
        numerical_ik(planar2.model, [0, 2.5], [1.0, 0.5])
    q = numerical_ik(planar2.model, [0, 2.5], [1.0, 0.5], strict=False, max_iter=300)
    assert np.allclose(planar2.forward_kinematics(q)[:2], [0, 2], atol=1e-4)
    with pytest.raises(pm.ShapeError, match="position"):
        numerical_ik(planar2.model, [0, 1, 2, 3], [1.0, 0.5])


@pytest.mark.parametrize("ik", ["planar2", "numerical"])
def test_inverse_jacobian_rates_match_finite_differences_of_ik(planar2, ik):
    h = 1e-5
    centres = np.array([0.2, 0.45, 0.7, 0.9])
    times = np.sort(np.concatenate([centres - h, centres, centres + h]))
    task = minimum_jerk([0, 0.5176381], [0.3, 1.6], 0.0, 1.0, times)
    ref = joint_reference(planar2.model, task, times, Q_INIT, ik=ik)
    q, dq, ddq = (a.reshape(-1, 3, 2) for a in (ref.positions, ref.velocities,
                                                 ref.accelerations))
    assert np.allclose(dq[:, 1], (q[:, 2] - q[:, 0]) / (2 * h), rtol=1e-6, atol=1e-6)
    assert np.allclose(ddq[:, 1], (dq[:, 2] - dq[:, 0]) / (2 * h), rtol=1e-5, atol=1e-5)
    assert np.allclose(fk2(q.reshape(-1, 2)), task.positions, atol=1e-9)


@pytest.mark.parametrize("name", ["planar5", "panda"])
def test_dJ_dq_at_a_state_matches_the_models_analytic_value(name, rng):
    arm = pm.robots.load(name)
    model = arm.model
    q, dq = arm.home + rng.uniform(-0.5, 0.5, model.dof), rng.uniform(-2, 2, model.dof)
    rows = np.arange(3)
    got = jacobian_dot_dq_at(model, q, dq, "ee", rows)
    model.update(q, dq)
    assert np.allclose(got, model.jacobian_dot_dq("ee")[:3], atol=1e-8)
    # the MuJoCo backend's Jacobian at a configuration, which the IK reads, is Pinocchio's
    assert np.allclose(arm.mujoco_model().frame_jacobian_at(q, "ee"),
                       model.frame_jacobian_at(q, "ee"), atol=1e-10)


@pytest.fixture(scope="module")
def p_i(planar2):
    return planar2.forward_kinematics(Q_INIT)


@pytest.mark.parametrize("ik", ["planar2", "numerical"])
def test_exact_task_space_dmp_tracks_a_regular_reach(planar2, p_i, ik):
    task = minimum_jerk(p_i, p_i + [0, 1.2, 0], 0.0, 1.0, ticks(3.0))
    run = planar2.simulation().run(TaskSpaceInverseDynamics(task, ik=ik), 3.0, q=Q_INIT)
    assert run.stopped is None
    assert np.abs(run.p - task.positions).max() < 1e-3
    assert np.allclose(run.signals["p_error"], task.positions[:, :2] - run.p[:, :2], atol=1e-12)
    assert run.signals["sigma_ratio"].min() > 0.05


def test_stretched_arm_stops_with_a_singularity_error(planar2, p_i):
    """The paper's singular case: goal (0, 2.0), halted near 0.99 s."""
    task = minimum_jerk(p_i, [0, 2.0, 0], 0.0, 1.0, ticks(3.0))
    with pytest.raises(pm.SingularityError, match=r"t = 0\.99\d\d s.*q_des") as info:
        planar2.simulation().run(TaskSpaceInverseDynamics(task, ik="planar2"), 3.0, q=Q_INIT)
    exc = info.value
    assert 0.985 <= exc.time <= 0.995
    assert 0 < exc.q[1] < 0.01 and exc.q[0] == pytest.approx(np.pi / 2 - exc.q[1] / 2)
    rec = exc.record
    assert rec is not None and rec.stopped.startswith("SingularityError")
    assert len(rec.t) == round(exc.time / DT)
    assert np.isfinite(rec.q).all() and np.isfinite(rec.tau).all()
    assert np.abs(rec.p - task.positions[: len(rec.t)]).max() < 5e-3  # tracked until then
    # the numerical IK reaches the same verdict at the same tick
    with pytest.raises(pm.SingularityError) as info2:
        planar2.simulation().run(TaskSpaceInverseDynamics(task), 3.0, q=Q_INIT)
    assert info2.value.time == exc.time


def test_damped_inverse_with_joint_pd_passes_the_stretch(planar2, p_i):
    task = minimum_jerk(p_i, [0, 2.0, 0], 0.0, 1.0, ticks(3.0))
    ctrl = TaskSpaceInverseDynamics(task, ik="planar2", inverse="damped", damping=0.1,
                                    pd=(50, 30))
    run = planar2.simulation().run(ctrl, 3.0, q=Q_INIT)
    assert run.stopped is None and np.isfinite(run.tau).all()
    assert np.linalg.norm(run.p[-1] - [0, 2.0, 0]) < 0.01
    assert run.signals["sigma_ratio"][-1] < 1e-6  # the reference sits at the stretch


def test_joint_reference_raises_at_the_singular_time(planar2, p_i):
    task = minimum_jerk(p_i, [0, 2.0, 0], 0.0, 1.0, ticks(1.5))
    with pytest.raises(pm.SingularityError) as info:
        joint_reference(planar2.model, task, ticks(1.5), Q_INIT, ik="planar2")
    assert 0.985 <= info.value.time <= 0.995


def test_bad_input_names_the_argument(planar2, planar5, p_i):
    task = minimum_jerk(p_i, p_i + [0, 1, 0], 0.0, 1.0, ticks(1.0))
    for kwargs, word in [({"inverse": "pinv"}, "inverse"), ({"damping": 0.0}, "damping"),
                         ({"threshold": -1.0}, "threshold"), ({"axes": "xw"}, "axes"),
                         ({"ik": "fabrik"}, "ik"), ({"pd": (1.0,)}, "pd"),
                         ({"pd": (-1.0, 1.0)}, "pd stiffness")]:
        with pytest.raises(pm.InvalidParameterError, match=word):
            TaskSpaceInverseDynamics(task, **kwargs)
    with pytest.raises(pm.InvalidParameterError, match="trajectory"):
        TaskSpaceInverseDynamics([0, 1])
    with pytest.raises(pm.ShapeError, match="joint"):
        planar5.simulation().run(TaskSpaceInverseDynamics(task), 0.01)
    four = minimum_jerk(np.zeros(4), np.ones(4), 0.0, 1.0, ticks(1.0))
    with pytest.raises(pm.ShapeError, match="trajectory"):
        planar2.simulation().run(TaskSpaceInverseDynamics(four), 0.01)
    with pytest.raises(pm.InvalidParameterError, match="ik"):
        planar5.simulation().run(TaskSpaceInverseDynamics(task, ik="planar2", inverse="damped"),
                                 0.01)


_LIMITED = """<robot name="limited">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="5"/></joint>
  <joint name="elbow" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.2" upper="2.5" effort="50" velocity="5"/></joint>
</robot>"""


def _limited(tmp_path):
    path = tmp_path / "limited.urdf"
    path.write_text(_LIMITED)
    return pm.robots.from_urdf(path, "l2", ee_offset=[1.0, 0.0, 0.0], home=[0.0, 1.0])


def test_numerical_ik_keeps_the_joints_within_their_limits(tmp_path):
    import warnings

    from primitives.errors import InvalidParameterError, JointLimitWarning

    arm = _limited(tmp_path)
    model = arm.model
    # a target of an almost straight arm (elbow 0.1 or -0.1: both beyond the lower limit 0.2)
    target = model.forward_kinematics([0.5, 0.1])
    with pytest.raises(InvalidParameterError, match=r"joints \[1\] are at their limits"):
        numerical_ik(model, target[:2], [0.5, 0.5], axes="xy")
    free = numerical_ik(model, target[:2], [0.5, 0.5], axes="xy", limits=False)
    assert abs(free[1]) < 0.2  # what the solver finds without them: a posture the arm cannot take
    # a target inside the limits: the same answer as without them
    inside = model.forward_kinematics([0.3, 1.2])
    np.testing.assert_array_equal(numerical_ik(model, inside[:2], [0.2, 1.0], axes="xy"),
                                  numerical_ik(model, inside[:2], [0.2, 1.0], axes="xy",
                                               limits=False))
    # a task path that stretches the arm straight needs the elbow below 0.2: the reference
    # holds the limit and says from when
    p0, p1 = model.forward_kinematics([0.0, 1.0]), np.array([1.999, 0.0, 0.0])
    path = pm.eda.Submovement(start=p0, goal=p1, duration=1.0)
    t = np.arange(0.0, 1.0, 1e-2)
    with pytest.warns(JointLimitWarning, match=r"at t = 0\.\d+ s: joints \[1\] hold their"):
        ref = pm.control.joint_reference(model, path, t, [0.0, 1.0], axes="xy",
                                         inverse="damped")
    assert ref.position(t)[:, 1].min() >= 0.2 - 1e-12
    with warnings.catch_warnings():  # a path inside the limits: no warning
        warnings.simplefilter("error", JointLimitWarning)
        short = pm.eda.Submovement(start=p0, goal=p0 + [0.1, 0.1, 0.0], duration=1.0)
        pm.control.joint_reference(model, short, t, [0.0, 1.0], axes="xy")
