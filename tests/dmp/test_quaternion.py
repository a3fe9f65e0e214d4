"""The quaternion DMP and the pose DMP, checked against independent truths.

Truths: the minimum-jerk slerp demonstration in closed form (scipy's Rotation, not our
quaternion code), finite differences of the rolled-out rotations, the closed-form geodesic goal
filter, frame equivariance (a world rotation of start and goal rotates the whole movement).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation as Rot

from primitives.dmp import (
    DMP,
    PoseDMP,
    PoseRollout,
    QuaternionDMP,
    QuaternionRollout,
    quaternion_from_rotation,
    rotation_from_quaternion,
)
from primitives.errors import FileFormatError, InvalidParameterError, ShapeError

R_START = Rot.from_euler("xyz", [0.3, -0.5, 1.0])
R_GOAL = Rot.from_euler("xyz", [-1.2, 0.8, 2.5])
TIMES = np.arange(0.0, 3.0, 1e-3)


def min_jerk_profile(t, duration=1.0, t0=0.0):
    u = np.clip((np.asarray(t, float) - t0) / duration, 0.0, 1.0)
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    dds = (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return s, ds, dds


def slerp_demo(t, start=R_START, goal=R_GOAL, duration=1.0, t0=0.0):
    """R(t) = R_s exp(s(t) r), r = log(R_s^T R_g); omega = ds R_s r (world axes)."""
    r = (start.inv() * goal).as_rotvec()
    s, ds, dds = min_jerk_profile(t, duration, t0)
    R = (start * Rot.from_rotvec(s[:, None] * r)).as_matrix()
    axis = start.apply(r)
    return R, ds[:, None] * axis, dds[:, None] * axis


def angle_between(Ra, Rb):
    """Rotation angle of Ra Rb^T [rad], shape (m,)."""
    return np.linalg.norm(Rot.from_matrix(np.einsum("mij,mkj->mik", Ra, Rb)).as_rotvec(), axis=1)


def wxyz(rot):
    return np.roll(rot.as_quat(), 1, axis=-1)


@pytest.fixture(scope="module")
def demo():
    t = np.linspace(0.0, 1.0, 100)
    R, w, dw = slerp_demo(t)
    return t, R, w, dw


@pytest.fixture(scope="module")
def fitted(demo):
    t, R, w, dw = demo
    return QuaternionDMP.discrete(n_basis=50, alpha_z=10.0, beta_z=2.5, alpha_s=1.0).fit(
        t, R, w, dw)


# --- reproduction --------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["lstsq", "lwr"])
def test_reproduces_the_minimum_jerk_slerp_demo(demo, method):
    t, R, w, dw = demo
    dmp = QuaternionDMP.discrete(n_basis=50, alpha_z=10.0, beta_z=2.5).fit(t, R, w, dw,
                                                                           method=method)
    assert dmp.tau == 1.0
    ro = dmp.rollout(TIMES, t0=0.5)
    truth, w_true, _ = slerp_demo(TIMES, t0=0.5)
    err = angle_between(ro.rotation(TIMES), truth)
    assert err.max() < 1e-3 if method == "lstsq" else 1e-4  # lstsq: 5.6e-5 rad
    # LWR carries the smoothing bias of the position DMP's (1.27e-3 of the amplitude there):
    # bound it relative to the 2.41 rad turn, as tests/dmp/test_dmp.py does
    assert err.max() < 1.5e-3 * (R_START.inv() * R_GOAL).magnitude()
    assert np.abs(ro.angular_velocity(TIMES) - w_true).max() < 2e-2
    assert angle_between(ro.rotation(TIMES[-1:]), R_GOAL.as_matrix()[None])[0] < 1e-4


def test_numerical_derivatives_when_not_given(demo):
    t, R, *_ = demo
    ro = QuaternionDMP.discrete().fit(t, R).rollout(TIMES)
    assert angle_between(ro.rotation(TIMES), slerp_demo(TIMES)[0]).max() < 1e-3


def test_quaternions_and_matrices_and_sign_flips_give_the_same_fit(demo, fitted):
    t, R, w, dw = demo
    q = wxyz(Rot.from_matrix(R))
    rng = np.random.default_rng(0)
    flipped = q * rng.choice([-1.0, 1.0], size=(len(q), 1))  # hemisphere jumps
    other = QuaternionDMP.discrete(n_basis=50, alpha_z=10.0, beta_z=2.5).fit(t, flipped, w, dw)
    s0 = np.sign(other.demo_start @ fitted.demo_start)
    np.testing.assert_allclose(other.weights, fitted.weights, atol=1e-9)
    np.testing.assert_allclose(s0 * other.demo_goal, fitted.demo_goal, atol=1e-12)
    np.testing.assert_allclose(rotation_from_quaternion(q), R, atol=1e-12)
    assert np.allclose(np.abs(quaternion_from_rotation(R) @ q.T).diagonal(), 1.0)


def test_unit_norm_is_preserved_and_quaternions_are_continuous(fitted):
    goal = Rot.from_euler("zyx", [2.0, -1.0, 0.5]).as_matrix()
    ro = fitted.rollout(TIMES, goal=goal, tau=0.7, t0=0.2)
    assert np.abs(np.linalg.norm(ro.quaternions, axis=1) - 1.0).max() < 1e-12
    assert np.abs(np.linalg.norm(ro.quaternion(TIMES[:-1] + 4e-4), axis=1) - 1.0).max() < 1e-12
    assert np.all((ro.quaternions[1:] * ro.quaternions[:-1]).sum(axis=1) > 0.99)
    R = ro.rotation(TIMES)
    assert np.abs(np.einsum("mij,mkj->mik", R, R) - np.eye(3)).max() < 1e-12


# --- kinematic consistency ---------------------------------------------------------------------
def test_angular_velocity_and_acceleration_match_finite_differences(fitted):
    ro = fitted.rollout(TIMES, t0=0.5, goal=Rot.from_euler("x", 2.0).as_matrix())
    R = ro.rotation(TIMES)
    h = TIMES[1] - TIMES[0]
    # central difference of the rotations: log(R_{k+1} R_{k-1}^T) / (2 h), world axes
    fd = Rot.from_matrix(np.einsum("mij,mkj->mik", R[2:], R[:-2])).as_rotvec() / (2 * h)
    w = ro.angular_velocity(TIMES)
    k = (TIMES[1:-1] > 0.5 + 2 * h) & (np.abs(TIMES[1:-1] - 1.5) > 2 * h)  # away from kinks
    assert np.abs(fd[k] - w[1:-1][k]).max() < 1e-5 * max(1.0, np.abs(w).max())
    dw = np.gradient(w, TIMES, axis=0)
    a = ro.angular_acceleration(TIMES)
    assert np.abs(dw[1:-1][k] - a[1:-1][k]).max() < 2e-3 * max(1.0, np.abs(a).max())
    # between the samples the interpolant stays consistent with the samples
    tm = TIMES[:-1] + 0.5 * h
    assert angle_between(ro.rotation(tm), R[:-1]).max() < 1.01 * np.abs(w).max() * h


def test_rest_before_t0_and_forcing_off_outside_the_window(fitted):
    ro = fitted.rollout(TIMES, t0=0.4)
    before = TIMES < 0.4
    assert np.array_equal(ro.quaternions[before], np.broadcast_to(fitted.demo_start,
                                                                  (before.sum(), 4)))
    assert np.all(ro.angular_velocities[before] == 0) and np.all(ro.forcing[before] == 0)
    assert np.all(ro.forcing[TIMES > 1.4] == 0) and np.abs(ro.forcing[TIMES < 1.4]).max() > 0
    assert np.all(ro.phases[before] == 1.0)
    np.testing.assert_allclose(ro.phases[~before], np.exp(-(TIMES[~before] - 0.4)))
    classic = fitted.rollout(TIMES, t0=0.4, forcing_window=False)
    assert np.abs(classic.forcing[TIMES > 1.5]).max() > 0
    # the forcing term decays with s only: the classic DMP settles later, on the same goal
    late = np.arange(0.0, 12.0, 1e-2)
    classic = fitted.rollout(late, t0=0.4, forcing_window=False)
    assert angle_between(classic.rotation(late[-1:]), R_GOAL.as_matrix()[None])[0] < 1e-3


def test_temporal_scaling(fitted):
    slow = fitted.rollout(2 * TIMES, tau=2.0)
    fast = fitted.rollout(TIMES, tau=1.0)
    assert angle_between(slow.rotation(2 * TIMES), fast.rotation(TIMES)).max() < 1e-9
    np.testing.assert_allclose(slow.angular_velocities, fast.angular_velocities / 2, atol=1e-9)
    np.testing.assert_allclose(slow.angular_accelerations, fast.angular_accelerations / 4,
                               atol=1e-8)


# --- goals -----------------------------------------------------------------------------------
def test_goal_change_reaches_the_new_goal(fitted):
    new = Rot.from_euler("yz", [1.0, -0.7]) * R_GOAL
    ro = fitted.rollout(TIMES, goal=new.as_matrix())
    assert angle_between(ro.rotation(TIMES[-1:]), new.as_matrix()[None])[0] < 1e-5
    assert np.abs(ro.angular_velocity(TIMES[-1])).max() < 1e-3
    # quaternion goal with the "wrong" sign is the same goal
    other = fitted.rollout(TIMES, goal=-wxyz(new))
    assert angle_between(other.rotation(TIMES), ro.rotation(TIMES)).max() < 1e-12


def test_goal_changes_during_the_movement_jump_or_follow_the_geodesic_filter(fitted):
    g1 = Rot.from_euler("x", 1.2) * R_GOAL
    g2 = Rot.from_euler("z", -0.8) * R_START
    long = np.arange(0.0, 6.0, 1e-3)
    jump = fitted.rollout(long, goal_changes=[(0.5, g1.as_matrix()), (1.8, wxyz(g2))])
    assert angle_between(jump.rotation([1.79]), g1.as_matrix()[None])[0] < 0.1
    assert angle_between(jump.rotation(long[-1:]), g2.as_matrix()[None])[0] < 1e-4
    assert np.array_equal(jump.goals[long >= 1.8], np.broadcast_to(
        jump.goals[-1], ((long >= 1.8).sum(), 4)))
    filt = fitted.rollout(TIMES, goal_changes=[(0.5, g1.as_matrix())], alpha_g=2.0)
    # closed form: the goal turns along the geodesic, its angle to g1 decaying exp(-2 t / tau)
    dist0 = angle_between(R_GOAL.as_matrix()[None], g1.as_matrix()[None])[0]
    goals = rotation_from_quaternion(filt.goals)
    after = TIMES >= 0.5
    expect = dist0 * np.exp(-2.0 * (TIMES[after] - 0.5))
    np.testing.assert_allclose(angle_between(goals[after], np.broadcast_to(
        g1.as_matrix(), (after.sum(), 3, 3))), expect, atol=1e-9)
    assert angle_between(goals[~after], np.broadcast_to(R_GOAL.as_matrix(), (
        (~after).sum(), 3, 3))).max() < 1e-12
    filt = fitted.rollout(long, goal_changes=[(0.5, g1.as_matrix())], alpha_g=2.0)
    assert angle_between(filt.rotation(long[-1:]), g1.as_matrix()[None])[0] < 1e-3


def test_spatial_scaling_is_frame_equivariant(fitted):
    # a world rotation Q about an axis normal to the start-to-goal rotation rotates the whole
    # movement: R'(t) = Q R(t) (the similarity scaling is then exactly Q)
    e0 = (R_GOAL * R_START.inv()).as_rotvec()
    n = np.cross(e0, [0.0, 0.0, 1.0])
    Q = Rot.from_rotvec(0.9 * n / np.linalg.norm(n))
    base = fitted.rollout(TIMES)
    moved = fitted.rollout(TIMES, start=(Q * R_START).as_matrix(), goal=(Q * R_GOAL).as_matrix())
    Rq = np.einsum("ij,mjk->mik", Q.as_matrix(), base.rotation(TIMES))
    assert angle_between(moved.rotation(TIMES), Rq).max() < 1e-9
    np.testing.assert_allclose(moved.angular_velocities, Q.apply(np.array(base.angular_velocities)),
                               atol=1e-9)


def test_degenerate_demo_that_returns_to_its_start(demo):
    t = np.linspace(0.0, 1.0, 200)
    s, ds, dds = min_jerk_profile(t)
    bump = np.sin(np.pi * s)  # out and back about one axis
    axis = np.array([0.0, 0.6, 0.8])
    R = (R_START * Rot.from_rotvec(0.5 * bump[:, None] * axis)).as_matrix()
    dmp = QuaternionDMP.discrete().fit(t, R)
    ro = dmp.rollout(TIMES)
    assert np.all(np.isfinite(ro.quaternions))
    truth = (R_START * Rot.from_rotvec(0.5 * np.sin(np.pi * min_jerk_profile(TIMES)[0])[:, None]
                                       * axis)).as_matrix()
    assert angle_between(ro.rotation(TIMES), truth).max() < 2e-3
    # a new goal: the learned shape is kept unscaled, the attractor goes to the new goal
    g = Rot.from_euler("x", 0.5) * R_START
    far = dmp.rollout(TIMES, goal=g.as_matrix())
    assert angle_between(far.rotation(TIMES[-1:]), g.as_matrix()[None])[0] < 1e-4


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.integers(5, 60), st.floats(4.0, 40.0), st.floats(0.3, 3.0))
def test_property_rollouts_are_unit_finite_and_converge(seed, n_basis, alpha_z, tau):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, 80)
    a, b = Rot.random(2, random_state=seed)
    R = slerp_demo(t, a, b)[0]
    noise = Rot.from_rotvec(0.05 * np.sin(np.outer(np.pi * t, rng.normal(size=3))))
    dmp = QuaternionDMP.discrete(n_basis=n_basis, alpha_z=alpha_z).fit(
        t, (noise * Rot.from_matrix(R)).as_matrix(), method="lwr")
    g = Rot.random(random_state=seed + 1)
    times = np.linspace(0.0, 8.0 * tau, 2000)
    ro = dmp.rollout(times, goal=g.as_matrix(), tau=tau)
    assert np.all(np.isfinite(ro.quaternions)) and np.all(np.isfinite(ro.angular_velocities))
    assert np.abs(np.linalg.norm(ro.quaternions, axis=1) - 1).max() < 1e-12
    assert angle_between(ro.rotation(times[-1:]), g.as_matrix()[None])[0] < 1e-3


# --- persistence and validation ---------------------------------------------------------------
def test_save_load_round_trip_bit_for_bit(tmp_path, fitted):
    path = fitted.save(tmp_path / "turn.qdmp.npz")
    back = QuaternionDMP.load(path)
    for name in ("weights", "demo_start", "demo_goal"):
        assert np.array_equal(getattr(back, name), getattr(fitted, name))
    assert np.array_equal(back.forcing_term.centers, fitted.forcing_term.centers)
    assert np.array_equal(back.forcing_term.widths, fitted.forcing_term.widths)
    assert (back.tau, back.alpha_z, back.beta_z, back.alpha_s, back.scaling) == (
        fitted.tau, fitted.alpha_z, fitted.beta_z, fitted.alpha_s, fitted.scaling)
    assert np.array_equal(back.rollout(TIMES).quaternions, fitted.rollout(TIMES).quaternions)
    with np.load(path, allow_pickle=False) as z:
        assert int(z["version"]) == 1 and str(z["format"]) == "primitives.dmp.quaternion"


def test_load_rejects_truncated_foreign_and_other_version_files(tmp_path, fitted, demo):
    path = fitted.save(tmp_path / "a.npz")
    raw = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(FileFormatError):
        QuaternionDMP.load(tmp_path / "cut.npz")
    with np.load(path) as z:
        d = dict(z)
    d["version"] = np.array(7)
    np.savez(tmp_path / "v7.npz", **d)
    with pytest.raises(FileFormatError, match="version 7"):
        QuaternionDMP.load(tmp_path / "v7.npz")
    t, R, *_ = demo
    position = DMP.discrete(2).fit(t, np.zeros((100, 2)) + t[:, None]).save(tmp_path / "p.npz")
    with pytest.raises(FileFormatError, match="not a primitives.dmp.quaternion file"):
        QuaternionDMP.load(position)
    with pytest.raises(FileNotFoundError):
        QuaternionDMP.load(tmp_path / "missing.npz")


def test_bad_inputs_name_the_argument(demo, fitted):
    t, R, w, dw = demo
    dmp = QuaternionDMP.discrete()
    skew = R.copy()
    skew[5] *= 1.1
    with pytest.raises(InvalidParameterError, match=r"orientations\[5\] is not a rotation"):
        dmp.fit(t, skew)
    mirror = R.copy()
    mirror[7] = -mirror[7]
    with pytest.raises(InvalidParameterError, match=r"orientations\[7\] is not a rotation"):
        dmp.fit(t, mirror)
    nan = R.copy()
    nan[3, 1, 1] = np.nan
    with pytest.raises(InvalidParameterError, match="orientations must be finite"):
        dmp.fit(t, nan)
    q = wxyz(Rot.from_matrix(R))
    with pytest.raises(InvalidParameterError, match=r"orientations\[0\] is not a unit"):
        dmp.fit(t, 2 * q)
    with pytest.raises(ShapeError, match="orientations must have shape"):
        dmp.fit(t, q[:, :3])
    with pytest.raises(ShapeError, match="orientations must have shape"):
        dmp.fit(t, R[:-1])
    with pytest.raises(ShapeError, match="angular_velocities"):
        dmp.fit(t, R, w[:, :2])
    bad_w = w.copy()
    bad_w[0, 0] = np.inf
    with pytest.raises(InvalidParameterError, match="angular_velocities must be finite"):
        dmp.fit(t, R, bad_w)
    with pytest.raises(InvalidParameterError, match="t must be strictly increasing"):
        dmp.fit(t[::-1], R)
    with pytest.raises(InvalidParameterError, match="t needs at least"):
        dmp.fit(t[:2], R[:2])
    with pytest.raises(InvalidParameterError, match="orientations needs at least"):
        dmp.fit(t[:20], R[:20])
    with pytest.raises(InvalidParameterError, match="method"):
        dmp.fit(t, R, method="gpr")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="tau"):
        fitted.rollout(TIMES, tau=0.0)
    with pytest.raises(ShapeError, match="goal must be"):
        fitted.rollout(TIMES, goal=np.eye(4))
    with pytest.raises(InvalidParameterError, match="start is not a rotation"):
        fitted.rollout(TIMES, start=2 * np.eye(3))
    with pytest.raises(InvalidParameterError, match="times"):
        fitted.rollout(TIMES[::-1])
    with pytest.raises(InvalidParameterError, match="alpha_g"):
        fitted.rollout(TIMES, alpha_g=-1.0)
    with pytest.raises(InvalidParameterError, match="goal_changes"):
        fitted.rollout(TIMES, goal_changes=[(1.0, np.eye(3)), (0.5, np.eye(3))])
    with pytest.raises(InvalidParameterError, match="scaling"):
        QuaternionDMP.discrete(scaling="diagonal")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="n_basis"):
        QuaternionDMP.discrete(n_basis=0)
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        QuaternionDMP.discrete(alpha_z=-1.0)


def test_immutable_and_readonly(fitted):
    with pytest.raises(ValueError):
        fitted.weights[0, 0] = 1.0
    with pytest.raises(AttributeError):
        fitted.tau = 2.0  # type: ignore[misc]
    ro = fitted.rollout(TIMES)
    assert isinstance(ro, QuaternionRollout)
    with pytest.raises(ValueError):
        ro.quaternions[0, 0] = 1.0
    assert ro.rotation(0.3).shape == (3, 3) and ro.quaternion(0.3).shape == (4,)
    assert ro.angular_velocity(0.3).shape == (3,) and ro.angular_acceleration([0.1, 0.2]).shape \
        == (2, 3)


# --- one time base for position and orientation --------------------------------------------------
@pytest.fixture(scope="module")
def pose_demo(demo):
    t, R, w, dw = demo
    s, ds, dds = min_jerk_profile(t)
    a, b = np.array([0.3, -0.2, 0.5]), np.array([0.5, 0.2, 0.4])
    p = a + s[:, None] * (b - a)
    return t, p, ds[:, None] * (b - a), dds[:, None] * (b - a), R, w, dw


def test_pose_dmp_shares_one_canonical_system_and_one_phase(pose_demo):
    t, p, dp, ddp, R, w, dw = pose_demo
    pose = PoseDMP.discrete(n_basis=50, alpha_z=10.0, beta_z=2.5, alpha_s=1.0).fit(
        t, p, R, dp, ddp, w, dw)
    assert pose.position.canonical is pose.orientation.canonical
    assert pose.position.tau == pose.orientation.tau == pose.tau == 1.0
    ro = pose.rollout(TIMES, t0=0.5)
    assert isinstance(ro, PoseRollout)
    assert np.array_equal(ro.position.phases, ro.orientation.phases)
    assert np.array_equal(ro.phases, pose.canonical.phase(TIMES, 1.0, 0.5))
    # both reproduce their demonstrations on that one time base
    s = min_jerk_profile(TIMES, 1.0, 0.5)[0]
    p_true = p[0] + s[:, None] * (p[-1] - p[0])
    assert np.abs(ro.position.positions - p_true).max() < 1e-3
    assert angle_between(ro.orientation.rotation(TIMES), slerp_demo(TIMES, t0=0.5)[0]).max() < 1e-3
    pos, rot = ro.pose(1.0)
    assert pos.shape == (3,) and rot.shape == (3, 3)


def test_pose_temporal_scaling_stretches_position_and_orientation_together(pose_demo):
    t, p, dp, ddp, R, w, dw = pose_demo
    pose = PoseDMP.discrete().fit(t, p, R, dp, ddp, w, dw)
    t0 = 0.25
    base = pose.rollout(TIMES, t0=t0)
    slow = pose.rollout(t0 + 2 * (TIMES - t0), tau=2 * pose.tau, t0=t0)
    assert np.array_equal(slow.position.phases, slow.orientation.phases)
    np.testing.assert_allclose(slow.phases, base.phases, rtol=0, atol=1e-15)
    np.testing.assert_allclose(slow.position.positions, base.position.positions, atol=1e-9)
    assert angle_between(slow.orientation.rotation(slow.times),
                         base.orientation.rotation(base.times)).max() < 1e-9
    # the movement of both ends at t0 + 2 tau: speeds of both vanish there together
    k = np.searchsorted(slow.times, t0 + 2.0)
    assert np.abs(slow.position.velocities[k:]).max() < 1e-2
    assert np.abs(slow.orientation.angular_velocities[k:]).max() < 1e-2


def test_pose_dmp_refuses_two_time_bases():
    pos = DMP.discrete(3, alpha_s=1.0)
    with pytest.raises(InvalidParameterError, match="alpha_s"):
        PoseDMP(pos, QuaternionDMP.discrete(alpha_s=2.0))
    with pytest.raises(InvalidParameterError, match="tau"):
        PoseDMP(pos, QuaternionDMP.discrete(tau=2.0))
    with pytest.raises(InvalidParameterError, match="position must be a discrete 3-D DMP"):
        PoseDMP(DMP.discrete(2), QuaternionDMP.discrete())
    with pytest.raises(InvalidParameterError, match="orientation must be a QuaternionDMP"):
        PoseDMP(pos, pos)  # type: ignore[arg-type]


def test_dmp_package_imports_neither_eda_nor_the_backends():
    code = ("import sys, primitives.dmp\n"
            "bad = [m for m in sys.modules if m.startswith(('primitives.eda', 'mujoco', "
            "'pinocchio'))]\n"
            "assert not bad, bad\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


@pytest.mark.parametrize("field, value", [("tau", np.array([1.0, 2.0])),
                                          ("alpha_z", np.array("ten"))])
def test_load_rejects_malformed_fields_as_file_format_errors(tmp_path, fitted, field, value):
    path = fitted.save(tmp_path / "a.npz")
    with np.load(path) as z:
        d = dict(z)
    d[field] = value
    np.savez(tmp_path / "bad.npz", **d)
    with pytest.raises(FileFormatError, match="not a valid quaternion DMP file"):
        QuaternionDMP.load(tmp_path / "bad.npz")
