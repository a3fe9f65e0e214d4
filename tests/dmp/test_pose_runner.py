"""The pose DMP stepped online: equals its rollout, couples per part, refuses bad input."""

from __future__ import annotations

import numpy as np
import pytest
from dmp_support import min_jerk
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation, Slerp

from primitives.dmp import PoseDMP, PoseRunner, QuaternionRunner
from primitives.dmp.pose_runner import start_pose
from primitives.errors import InvalidParameterError, ShapeError

GOAL_P = np.array([0.2, 0.9, -0.4])
GOAL_Q = Rotation.from_rotvec([0.9, 0.3, -0.6]).as_quat(scalar_first=True)


@pytest.fixture(scope="module")
def fitted():
    t = np.linspace(0, 1, 200)
    y, _, _ = min_jerk(t, [0.0, 0.0, 0.0], [0.5, 0.4, 0.3])
    y[:, 2] += 0.1 * np.sin(np.pi * t) ** 2
    key = Rotation.from_rotvec([[0, 0, 0], [0.3, -1.2, 0.8]])
    u = 10 * t**3 - 15 * t**4 + 6 * t**5
    wig = Rotation.from_rotvec(0.2 * np.sin(np.pi * t)[:, None] ** 2 * [1.0, 0.0, 0.0])
    R = (wig * Slerp([0, 1], key)(u)).as_matrix()
    return PoseDMP.discrete(n_basis=30).fit(t, y, R)


def _step_on(run, times, **coupling):
    p, q, v, w = [run.position], [run.quaternion], [run.velocity], [run.angular_velocity]
    for dt in np.diff(times):
        pi, qi = run.step(float(dt), **coupling)
        p.append(pi)
        q.append(qi)
        v.append(run.velocity)
        w.append(run.angular_velocity)
    return np.array(p), np.array(q), np.array(v), np.array(w)


def test_stepping_on_the_grid_equals_the_pose_rollout(fitted):
    times = np.arange(0.0, 2.2, 2e-3)
    kw = {"goal_position": GOAL_P, "goal_orientation": GOAL_Q, "tau": 1.4, "t0": 0.2}
    batch = fitted.rollout(times, **kw)
    run = fitted.start(time=0.0, **kw)
    assert isinstance(run, PoseRunner)
    p, q, v, w = _step_on(run, times)
    assert np.abs(p - batch.position.positions).max() < 1e-9
    assert np.abs(v - batch.position.velocities).max() < 1e-9
    assert np.abs(q - batch.orientation.quaternion(times)).max() < 1e-9
    assert np.abs(w - batch.orientation.angular_velocity(times)).max() < 1e-9
    # one clock and one phase for both parts, the rollout's
    assert run.time == pytest.approx(times[-1], abs=1e-12)
    assert run.orientation_runner.time == run.position_runner.time
    assert run.phase == pytest.approx(batch.phases[-1], abs=1e-12)
    # the new goals are reached (the goals differ from the demonstration's)
    assert np.allclose(p[-1], GOAL_P, atol=1e-3)
    assert abs(abs(float(q[-1] @ GOAL_Q)) - 1.0) < 1e-5


def _coupled_pose_ode(dmp, times, goal_p, tau, cp, co, window):
    """Independent truth: solve_ivp of the pose DMP with coupling terms.

    ``cp``, ``co``: constant (3,) or callables ``(y, dy, q, omega) -> (3,)`` (feedback).

    tau^2 y'' = K (g - y) - D tau y' + f_p + C_p;  tau eta' = K rotvec(g q^-1) - D eta + f_o
    + C_o;  q' = 1/2 (0, eta / tau) q  (world axes, scipy's rotations for the log map).
    The orientation runs from the demonstration's start to its goal (scale matrix = I).
    """
    k, az = dmp.position.transformation.stiffness, dmp.position.alpha_z
    ori = dmp.orientation
    y0, q0, g_q = dmp.position.demo_start, ori.demo_start, ori.demo_goal
    g_rot = Rotation.from_quat(g_q, scalar_first=True)

    def rhs(t, x):
        y, dy, q, eta = x[:3], x[3:6], x[6:10], x[10:]
        fp = dmp.position.forcing(np.array([t]), start=y0, goal=goal_p, tau=tau,
                                  forcing_window=window)[0]
        s = dmp.canonical.phase(np.array([t]), tau)
        fo = ori.forcing_term(s, ori.weights)[0] if t <= tau or not window else np.zeros(3)
        om = eta / tau
        c_p = cp(y, dy, q, om) if callable(cp) else cp
        c_o = co(y, dy, q, om) if callable(co) else co
        ddy = (k * (goal_p - y) - az * tau * dy + fp + c_p) / tau**2
        e = (g_rot * Rotation.from_quat(q, scalar_first=True).inv()).as_rotvec()
        deta = (k * e - az * eta + fo + c_o) / tau
        w_, v_ = q[0], q[1:]
        dq = 0.5 * np.concatenate([[-om @ v_], w_ * om + np.cross(om, v_)])
        return np.concatenate([dy, ddy, dq, deta])

    x = np.concatenate([y0, np.zeros(3), q0, np.zeros(3)])
    out = []
    for a, b in ((0.0, tau), (tau, float(times[-1]))):
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-11, atol=1e-13,
                        dense_output=True, max_step=tau / 200)
        sel = (times >= a) & ((times < b) if b < times[-1] else (times <= b))
        out.append(sol.sol(times[sel]).T)
        x = sol.y[:, -1]
    xs = np.concatenate(out)
    return xs[:, :3], xs[:, 6:10] / np.linalg.norm(xs[:, 6:10], axis=1, keepdims=True)


def test_constant_couplings_match_an_ode_solve_of_the_coupled_pose(fitted):
    # forcing terms left on past t0 + tau: both parts stay smooth, so the comparison
    # measures the coupling and the integrators, not where a step meets the window's end
    tau = 1.3
    times = np.linspace(0.0, 2.0, 801)
    cp = np.array([3.0, -2.0, 1.5])
    co = np.array([-4.0, 2.5, 6.0])
    kw = {"goal_position": GOAL_P, "tau": tau, "forcing_window": False}
    run = start_pose(fitted, **kw)
    p, q, _, _ = _step_on(run, times, coupling_position=cp, coupling_orientation=co)
    p_ref, q_ref = _coupled_pose_ode(fitted, times, GOAL_P, tau, cp, co, window=False)
    q_ref *= np.sign(np.sum(q_ref * q, axis=1))[:, None]
    # position: the forcing term is linear over each 2.5 ms step (measured 1.8e-6);
    # orientation: RK4 substeps (measured 1.7e-8)
    assert np.abs(p - p_ref).max() < 4e-6
    assert np.abs(q - q_ref).max() < 1e-7
    # and the couplings matter: the free pose is far from the coupled one
    free = fitted.rollout(times, **kw)
    assert np.abs(free.position.positions - p).max() > 1e-2
    assert np.abs(free.orientation.quaternion(times) - q).max() > 1e-2
    # a coupling on one part leaves the other part as the free rollout
    run = start_pose(fitted, **kw)
    p1, q1, _, _ = _step_on(run, times, coupling_orientation=co)
    assert np.abs(p1 - free.position.positions).max() < 1e-9
    assert np.abs(q1 - q).max() < 1e-9


def test_feedback_couplings_held_per_step_converge_to_the_continuous_solution(fitted):
    # couplings computed from the runner's state each step (a spring pulling the position
    # towards a point, extra rotational damping), held over the step: first order in dt
    tau = 1.3
    pull = np.array([0.6, -0.2, 0.1])

    def c_p(y, dy, q, om):
        return 30.0 * (pull - y)

    def c_o(y, dy, q, om):
        return -3.0 * tau * om

    kw = {"goal_position": GOAL_P, "tau": tau, "forcing_window": False}
    errors = []
    for n in (201, 401):
        times = np.linspace(0.0, 1.5, n)
        run = start_pose(fitted, **kw)
        p, q = [run.position], [run.quaternion]
        for dt in np.diff(times):
            pi, qi = run.step(float(dt), coupling_position=c_p(run.position, run.velocity,
                                                                run.quaternion,
                                                                run.angular_velocity),
                              coupling_orientation=c_o(None, None, None, run.angular_velocity))
            p.append(pi)
            q.append(qi)
        p_ref, q_ref = _coupled_pose_ode(fitted, times, GOAL_P, tau, c_p, c_o, window=False)
        q_arr = np.array(q)
        q_ref *= np.sign(np.sum(q_ref * q_arr, axis=1))[:, None]
        errors.append((np.abs(np.array(p) - p_ref).max(), np.abs(q_arr - q_ref).max()))
    (ep1, eq1), (ep2, eq2) = errors
    assert ep2 < 1.2e-3 and eq2 < 4e-4  # measured 7.8e-4, 2.3e-4 at dt = 3.75 ms
    # halving dt halves the error (zero-order hold of the coupling; measured 2.00, 2.00)
    assert 1.8 < ep1 / ep2 < 2.2
    assert 1.8 < eq1 / eq2 < 2.2
    # the feedback matters: the free pose is far from the coupled one
    free = fitted.rollout(times, **kw)
    assert np.abs(free.position.positions - np.array(p)).max() > 20 * ep2
    assert np.abs(free.orientation.quaternion(times) - q_arr).max() > 20 * eq2


def test_quaternion_dmp_start_is_the_quaternion_runner(fitted):
    run = fitted.orientation.start(goal=GOAL_Q, tau=1.2)
    assert isinstance(run, QuaternionRunner)
    times = np.arange(0.0, 1.0, 5e-3)
    for dt in np.diff(times):
        run.step(float(dt))
    ref = fitted.orientation.rollout(times, goal=GOAL_Q, tau=1.2).quaternion(times)[-1]
    assert np.abs(run.quaternion - ref).max() < 1e-9


def test_bad_inputs_raise_errors_naming_the_argument(fitted):
    run = fitted.start()
    with pytest.raises(InvalidParameterError, match="dt"):
        run.step(0.0)
    with pytest.raises(ShapeError, match="coupling_position"):
        run.step(1e-3, coupling_position=[1.0, 2.0])
    with pytest.raises(InvalidParameterError, match="coupling_orientation"):
        run.step(1e-3, coupling_position=[1.0, 2.0, 3.0],
                 coupling_orientation=[0.0, np.nan, 0.0])
    # a refused step moves neither part
    assert run.time == 0.0 and run.orientation_runner.time == 0.0
    assert np.array_equal(run.position, fitted.position.demo_start)
    with pytest.raises(ShapeError, match="start_orientation"):
        fitted.start(start_orientation=np.eye(2))
    with pytest.raises(ShapeError, match="goal_position"):
        fitted.start(goal_position=[1.0, 2.0])
    with pytest.raises(InvalidParameterError, match="angular_velocity"):
        fitted.start(angular_velocity=[0.0, np.inf, 0.0])
    with pytest.raises(InvalidParameterError, match="tau"):
        fitted.start(tau=-1.0)
    with pytest.raises(InvalidParameterError, match="t0"):
        fitted.start(t0=np.nan)
    with pytest.raises(InvalidParameterError, match="dmp"):
        start_pose(fitted.orientation)  # type: ignore[arg-type]
