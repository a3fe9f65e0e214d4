"""Impedances: closed-form torques, superposition laws, bound = unbound, singularities, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import primitives as pm
from primitives.actions import Superposition
from primitives.eda import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Oscillation,
    Repeller,
    RotationalImpedance,
    Submovement,
    TaskImpedance,
    TorqueLimit,
    rotation_from_rotvec,
    rotvec_from_rotation,
)
from primitives.errors import InvalidParameterError, ShapeError, UnknownNameError

TIMES = np.arange(0.0, 2.0, 1e-3)


@pytest.fixture(scope="module")
def planar2():
    return pm.robots.load("planar2").model


@pytest.fixture(scope="module")
def panda():
    return pm.robots.load("panda").model


def _fk2(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form tip position and linear Jacobian of the unit 2-link arm."""
    c1, s1 = np.cos(q[0]), np.sin(q[0])
    c12, s12 = np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
    p = np.array([c1 + c12, s1 + s12, 0.0])
    J = np.array([[-s1 - s12, -s12], [c1 + c12, c12], [0.0, 0.0]])
    return p, J


def _task_terms():
    p0 = Submovement(start=[0.0, 0.5, 0.0], goal=[0.3, 1.7, 0.0], duration=1.0, t0=0.3)
    return [
        TaskImpedance(60, 20, virtual=p0),
        TaskImpedance([[50, 5, 0], [5, 40, 0], [0, 0, 10]], [10, 20, 30],
                      virtual=p0 + Oscillation.circle([0, 0, 0], 0.1, np.pi)),
        Repeller([-0.001, 1.1176381, 0.0], k=0.1, n=6),
        JointImpedance(150, [50, 40], virtual=Submovement(start=0, goal=[1, 1], duration=1.0)),
        JointDamping(5.0),
        GravityCompensation(),
    ]


def _random_state(robot, rng):
    robot.update(rng.uniform(-2, 2, robot.dof), rng.uniform(-3, 3, robot.dof))


def test_task_impedance_matches_the_closed_form(planar2, rng) -> None:
    p0 = Submovement(start=[0.0, 0.5, 0.0], goal=[0.3, 1.7, 0.0], duration=1.0, t0=0.3)
    K = np.array([[50.0, 5.0, 0.0], [5.0, 40.0, 0.0], [0.0, 0.0, 10.0]])
    Z = TaskImpedance(K, 20, virtual=p0)
    for _ in range(20):
        q, dq, t = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2), rng.uniform(0, 2)
        planar2.update(q, dq)
        p, J = _fk2(q)
        f = K @ (p0.position(t) - p) + 20 * (p0.velocity(t) - J @ dq)
        np.testing.assert_allclose(Z(planar2, t), J.T @ f, atol=1e-10)


def test_joint_impedance_and_damping_match_the_formula(panda, rng) -> None:
    q0 = Submovement(start=0, goal=np.ones(7), duration=1.0)
    K, B = np.diag(np.arange(1.0, 8.0)), 3.0 * np.eye(7)
    for _ in range(5):
        _random_state(panda, rng)
        t = rng.uniform(0, 2)
        expected = K @ (q0.position(t) - panda.q) + B @ (q0.velocity(t) - panda.dq)
        np.testing.assert_allclose(JointImpedance(np.arange(1.0, 8.0), 3.0, q0)(panda, t),
                                   expected, atol=1e-12)
        np.testing.assert_allclose(JointDamping(2.0)(panda, t), -2.0 * panda.dq, atol=1e-14)
        np.testing.assert_allclose(GravityCompensation()(panda, t), panda.gravity())


def test_superposition_is_exact_for_random_states(planar2, rng) -> None:
    terms = _task_terms()
    Z = sum(terms)
    assert isinstance(Z, Superposition) and len(Z) == len(terms)
    bound_sum = Z.bind(planar2, TIMES)
    bound_terms = [z.bind(planar2, TIMES) for z in terms]
    for _ in range(50):
        _random_state(planar2, rng)
        k = int(rng.integers(len(TIMES)))
        t = TIMES[k]
        parts = sum(z(planar2, t) for z in terms)
        np.testing.assert_allclose(Z(planar2, t), parts, atol=1e-9)
        # the bound (run) form agrees with the unbound one, term by term and in the sum
        np.testing.assert_allclose(bound_sum.torque(k, t), parts, atol=1e-9)
        for z, b in zip(terms, bound_terms, strict=True):
            np.testing.assert_allclose(b.torque(k, t), z(planar2, t), atol=1e-9)


_weights = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None)
@given(i=st.integers(0, 5), j=st.integers(0, 5), l=st.integers(0, 5), a=_weights, b=_weights,
       seed=st.integers(0, 2**32 - 1))
def test_algebra_laws(planar2, i: int, j: int, l: int, a: float, b: float, seed: int) -> None:
    terms = _task_terms()
    x, y, z = terms[i], terms[j], terms[l]
    rng = np.random.default_rng(seed)
    _random_state(planar2, rng)
    t = float(rng.uniform(0, 2))

    def tau(action):
        return action(planar2, t)

    tol = dict(rtol=1e-9, atol=1e-8)
    np.testing.assert_allclose(tau((x + y) + z), tau(x + (y + z)), **tol)  # associative
    np.testing.assert_allclose(tau(x + y), tau(y + x), **tol)  # commutative
    np.testing.assert_allclose(tau(a * (x + y)), tau(a * x + a * y), **tol)  # distributive
    np.testing.assert_allclose(tau((a + b) * x), tau(a * x + b * x), **tol)
    np.testing.assert_allclose(tau(a * x), a * tau(x), **tol)  # scaling
    np.testing.assert_allclose(tau(x + Superposition()), tau(x), **tol)  # zero element
    np.testing.assert_allclose(tau(0 * x), np.zeros(2), atol=0)
    np.testing.assert_allclose(tau(x - x), np.zeros(2), atol=1e-9)
    np.testing.assert_allclose(tau(sum([x, y, z])), tau(x) + tau(y) + tau(z), **tol)
    # the bound form obeys the same laws
    k = int(t / 1e-3)
    b_sum = (a * x + y).bind(planar2, TIMES).torque(k, TIMES[k])
    np.testing.assert_allclose(b_sum, a * tau_at(x, planar2, k) + tau_at(y, planar2, k), **tol)


def tau_at(action, robot, k: int) -> np.ndarray:
    return action(robot, TIMES[k])


def test_a_sum_reads_the_jacobian_once_per_frame(planar2, rng) -> None:
    calls = []

    class Counting:
        def __init__(self, robot):
            self._r = robot

        def __getattr__(self, name):
            return getattr(self._r, name)

        def jacobian(self, frame):
            calls.append(frame)
            return self._r.jacobian(frame)

    robot = Counting(planar2)
    _random_state(planar2, rng)
    p0 = [0.0, 1.0, 0.0]
    Z = TaskImpedance(60, 20, p0) + Repeller([0.5, 0.5, 0.0], 0.1, 6)
    Z = Z + 2.0 * TaskImpedance(1, 1, p0)
    Z.bind(robot, TIMES).torque(10, TIMES[10])
    assert calls.count("ee") <= 3  # impedance velocities read J; the J^T product is shared
    calls.clear()
    Z.bind(robot, TIMES)
    assert calls == []  # binding reads no kinematics


def test_sums_iterate_and_print_readably() -> None:
    p0 = Submovement(start=[0.0, 0.5, 0.0], goal=[0.0, 1.7, 0.0], duration=1.0, t0=0.3)
    Z = TaskImpedance(60, 20, virtual=p0) + Repeller([-0.001, 1.1176381, 0], k=0.1, n=6)
    Z = Z + 0.5 * JointDamping([1.0, 2.0])
    assert [type(z).__name__ for z in Z] == ["TaskImpedance", "Repeller", "JointDamping"]
    text = repr(Z)
    assert text.startswith("TaskImpedance(stiffness=60, damping=20, virtual=Submovement(")
    assert "Repeller([-0.001, 1.11764, 0], k=0.1, n=6, frame='ee')" in text
    assert "0.5 * (JointDamping([1, 2]))" in text


def test_task_impedance_is_finite_at_and_through_the_singularity(planar2) -> None:
    # fully stretched: J has rank 1, no inverse exists; the impedance needs none
    Z = TaskImpedance(60, 20, virtual=[0.0, 2.0, 0.0])
    for q2 in (0.0, 1e-12, -1e-9):
        planar2.update([np.pi / 2, q2], [0.3, -0.2])
        tau = Z(planar2, 0.0)
        p, J = _fk2(np.array([np.pi / 2, q2]))
        np.testing.assert_allclose(tau, J.T @ (60 * ([0, 2, 0] - p) - 20 * J @ [0.3, -0.2]),
                                   atol=1e-9)
    # a run to the full stretch (the singular case of example 2) stays finite and arrives
    arm = pm.robots.load("planar2")
    q_init = [np.pi / 12, 5 * np.pi / 6]
    p_i = arm.forward_kinematics(q_init)
    p0 = Submovement(start=p_i, goal=[0.0, 2.0, 0.0], duration=1.0)
    run = arm.simulation().run(TaskImpedance(60, 20, virtual=p0), duration=3.0, q=q_init)
    assert np.isfinite(run.tau).all() and np.abs(run.tau).max() < 100
    assert np.linalg.norm(run.p - [0, 2, 0], axis=1).min() < 0.02
    assert np.abs(run.q[:, 1]).min() < 0.2  # it does pass near the stretch


def test_repeller_is_finite_at_and_near_the_obstacle(planar2) -> None:
    o = np.array([1.0, 1.0, 0.0])  # the tip at q = (0, pi/2)
    rep = Repeller(o, k=0.1, n=6)
    for dq2 in (0.0, 1e-9, 1e-6, 1e-3, 1e-2):
        planar2.update([0.0, np.pi / 2 + dq2], [0.0, 0.0])
        f = rep.force(planar2, 0.0)
        assert np.isfinite(f).all()
        bound = 0.1 * 1e-3 ** (1 - 6) * 5**2.5 / 6**3  # documented maximum
        assert np.linalg.norm(f) <= bound * (1 + 1e-9)
    # far away it is the paper's formula, pushing away from the obstacle
    planar2.update([0.0, 0.0], [0.0, 0.0])
    p = planar2.frame_position("ee")
    d = p - o
    np.testing.assert_allclose(rep.force(planar2, 0.0)[:3], 0.1 * d / np.linalg.norm(d) ** 6,
                               rtol=1e-5)
    exact = Repeller(o, k=0.1, n=6, epsilon=0.0)
    np.testing.assert_allclose(exact.force(planar2, 0.0)[:3], 0.1 * d / np.linalg.norm(d) ** 6,
                               rtol=1e-14)


def test_rotational_impedance_uses_the_so3_error(panda, rng) -> None:
    _random_state(panda, rng)
    R = panda.frame_rotation("ee")
    for angle in (0.3, 2.0, np.pi - 1e-3):
        axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
        R0 = rotation_from_rotvec(angle * axis) @ R  # the virtual frame, rotated in world axes
        Z = RotationalImpedance(80, 8, virtual=R0, frame="ee")
        m = Z.force(panda, 0.0)
        w = panda.jacobian("ee")[3:] @ panda.dq
        np.testing.assert_allclose(m[:3], 0.0)
        np.testing.assert_allclose(m[3:], 80 * angle * axis - 8 * w, atol=1e-8)
        np.testing.assert_allclose(Z(panda, 0.0), panda.jacobian("ee")[3:].T @ m[3:], atol=1e-9)
        b = Z.bind(panda, TIMES)
        np.testing.assert_allclose(b.torque(0, 0.0), Z(panda, 0.0), atol=1e-9)
    assert np.linalg.norm(rotvec_from_rotation(R.T @ R)) == 0.0


def test_torque_limit_saturates_and_reports(planar2) -> None:
    planar2.update([0.0, 0.0], [0.0, 0.0])
    Z = TorqueLimit(JointImpedance(100, 0, virtual=[1.0, 0.01]), limits=[5.0, 5.0])
    np.testing.assert_allclose(Z(planar2, 0.0), [5.0, 1.0])
    b = Z.bind(planar2, TIMES)
    assert b.signals == {"saturated": False}
    np.testing.assert_allclose(b.torque(0, 0.0), [5.0, 1.0])
    assert b.signals["saturated"] is True
    planar2.update([0.99, 0.0], [0.0, 0.0])
    b.torque(1, 1e-3)
    assert b.signals["saturated"] is False
    # with the robot's limits (the Panda's are finite)
    arm = pm.robots.load("panda")
    run = arm.simulation().run(TorqueLimit(JointImpedance(1e4, 10, virtual=arm.home + 0.5)),
                               duration=0.05, q=arm.home)
    assert (np.abs(run.tau) <= arm.model.torque_limits + 1e-12).all()
    assert run.signals["saturated"].any()


def test_bad_inputs_raise_our_errors_naming_the_argument(planar2) -> None:
    p0 = [0.0, 1.0, 0.0]
    with pytest.raises(ShapeError, match="stiffness"):
        TaskImpedance(np.eye(2), 20, virtual=p0)
    with pytest.raises(ShapeError, match="damping"):
        JointImpedance(10, [1, 2, 3], virtual=[0, 0])
    with pytest.raises(InvalidParameterError, match="stiffness must be symmetric positive"):
        TaskImpedance(np.diag([1.0, -0.2, 1.0]), 20, virtual=p0)
    with pytest.raises(InvalidParameterError, match="damping must be symmetric"):
        TaskImpedance(1, [[1, 2, 0], [0, 1, 0], [0, 0, 1]], virtual=p0)
    with pytest.raises(InvalidParameterError, match="stiffness must be finite"):
        JointImpedance([1.0, np.nan], 1.0, virtual=[0, 0])
    with pytest.raises(InvalidParameterError, match="damping"):
        JointDamping(-1.0)
    with pytest.raises(ShapeError, match="virtual"):
        TaskImpedance(1, 1, virtual=[0.0, 1.0])
    with pytest.raises(InvalidParameterError, match="virtual must be finite"):
        TaskImpedance(1, 1, virtual=[0.0, np.nan, 0.0])
    with pytest.raises(InvalidParameterError, match="k must be"):
        Repeller(p0, k=0.0, n=6)
    with pytest.raises(InvalidParameterError, match="n must be"):
        Repeller(p0, k=0.1, n=np.nan)
    with pytest.raises(InvalidParameterError, match="limits"):
        TorqueLimit(JointDamping(1.0), limits=[-1.0, 1.0])
    # frames and dimensions the robot does not have
    with pytest.raises(UnknownNameError, match=r"unknown frame 'tool'; available: \[.*'ee'"):
        TaskImpedance(1, 1, virtual=p0, frame="tool").bind(planar2, TIMES)
    with pytest.raises(UnknownNameError, match="tool"):
        Repeller(p0, 0.1, 6, frame="tool")(planar2, 0.0)
    with pytest.raises(UnknownNameError, match="tool"):
        RotationalImpedance(1, 1, np.eye(3), frame="tool").bind(planar2, TIMES)
    with pytest.raises(ShapeError, match="virtual has 3 dimensions; the robot has 2 joints"):
        JointImpedance(1, 1, virtual=[0, 0, 0]).bind(planar2, TIMES)
    with pytest.raises(ShapeError, match="damping"):
        JointDamping([1.0, 2.0, 3.0]).bind(planar2, TIMES)


def test_impedances_are_immutable_values() -> None:
    Z = TaskImpedance(60, 20, virtual=[0.0, 1.0, 0.0])
    with pytest.raises(ValueError):
        Z.stiffness[0, 0] = 1.0
    with pytest.raises(AttributeError):
        Z.frame = "link1"  # type: ignore[misc]
    np.testing.assert_array_equal(Z.stiffness, 60 * np.eye(3))


def test_rotational_impedance_follows_an_orientation_submovement(panda, rng) -> None:
    from primitives.eda import OrientationSubmovement

    _random_state(panda, rng)
    R = panda.frame_rotation("ee")
    R0 = OrientationSubmovement(R, R @ rotation_from_rotvec([np.pi / 2, 0, 0]), 1.0, t0=0.5)
    Z = RotationalImpedance([80, 60, 40], 8, virtual=R0) + JointDamping(1.0)
    b = Z.bind(panda, TIMES)
    for k in (0, 700, 1000, 1999):
        np.testing.assert_allclose(b.torque(k, TIMES[k]), Z(panda, TIMES[k]), atol=1e-9)


def test_eda_does_not_import_backends_or_dmp() -> None:
    import subprocess
    import sys

    code = ("import sys, primitives.eda; "
            "print([m for m in ('mujoco', 'pinocchio', 'primitives.dmp') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
