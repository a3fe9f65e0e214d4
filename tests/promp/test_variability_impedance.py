"""The variability-shaped impedance, on the simulated Panda (real MuJoCo, real Pinocchio)."""

import functools

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import primitives as pm
from primitives.actions import FunctionAction
from primitives.errors import InvalidParameterError, ShapeError, UnknownNameError
from primitives.promp import ProMP, VariabilityImpedance, stiffness_from_covariance

T, K_MIN, K_MAX = 3.0, 100.0, 2000.0
F_PUSH = np.array([0.0, 10.0, 0.0])  # [N], world y


def test_stiffness_formula_on_principal_axes():
    R = Rotation.from_rotvec([0.3, -0.5, 0.9]).as_matrix()
    sig = np.array([1e-4, 0.01, 0.05])
    K, root = stiffness_from_covariance(R @ np.diag(sig**2) @ R.T, (K_MIN, K_MAX), 0.01)
    k = K_MIN + (K_MAX - K_MIN) / (1 + sig**2 / 0.01**2)
    assert np.allclose(K, R @ np.diag(k) @ R.T)
    assert np.allclose(root @ root, K)
    assert np.allclose(np.linalg.eigvalsh(K), np.sort(k))


def test_stiffness_is_bounded_spd_even_for_degenerate_covariances():
    covs = np.array([np.zeros((3, 3)), 1e6 * np.eye(3), np.diag([0, 1, -1e-18])])
    K, _ = stiffness_from_covariance(covs, (K_MIN, K_MAX), 0.02)
    lam = np.linalg.eigvalsh(K)
    assert lam.min() >= K_MIN - 1e-9 and lam.max() <= K_MAX + 1e-9


@functools.cache
def _setup():
    panda = pm.robots.load("panda")
    p_home = panda.forward_kinematics(panda.home, frame="ee")
    rng = np.random.default_rng(0)
    demos = []
    for _ in range(10):  # reach along x; the demonstrators disagree in y mid-way only
        t = np.sort(rng.uniform(0, T, 200))
        t[0], t[-1] = 0.0, T
        s = t / T
        x = 0.15 * (10 * s**3 - 15 * s**4 + 6 * s**5)
        y = 0.04 * rng.standard_normal() * np.sin(np.pi * s) ** 2
        p = p_home + np.column_stack([x, y, 0 * s])
        demos.append((t, p + 5e-4 * rng.standard_normal(p.shape)))
    promp = ProMP(3, 15).fit(demos)
    z = VariabilityImpedance(promp, stiffness=(K_MIN, K_MAX), mass=3.0)
    Z = z + pm.eda.JointDamping(1.0) + pm.eda.GravityCompensation()

    def push(robot, t):
        on = t <= 0.4 or 1.1 <= t <= 1.9
        return robot.jacobian("ee")[:3].T @ F_PUSH if on else np.zeros(robot.dof)

    free = panda.simulation().run(Z, duration=T, q=panda.home)
    pushed = panda.simulation().run(Z + FunctionAction(push), duration=T, q=panda.home)
    return panda, promp, z, free, pushed


def test_stiffness_signal_is_recorded_bounded_and_spd():
    _, _, z, free, _ = _setup()
    S = free.signals["stiffness"]
    assert S.shape == (len(free.t), 3, 3)
    assert np.allclose(S, np.swapaxes(S, 1, 2))
    lam = np.linalg.eigvalsh(S)
    assert lam.min() >= K_MIN and lam.max() <= K_MAX
    assert np.allclose(S, z.stiffness(free.t))


def test_stiff_where_demonstrations_agree_compliant_where_they_vary():
    _, _, z, free, _ = _setup()
    S = free.signals["stiffness"]
    start, mid = free.t < 0.3, np.abs(free.t - 1.5) < 0.2
    assert S[start, 1, 1].min() > 0.9 * K_MAX
    assert S[mid, 1, 1].max() < 0.25 * K_MAX
    assert S[:, 0, 0].min() > 0.95 * K_MAX and S[:, 2, 2].min() > 0.95 * K_MAX  # x, z agree


def test_free_motion_tracks_the_mean():
    _, promp, _, free, _ = _setup()
    err = np.linalg.norm(free.p - promp.mean(free.t), axis=1)
    assert err.max() < 2e-3  # [m]


def test_a_push_deflects_by_force_over_stiffness_more_where_demos_vary():
    _, promp, _, _, run = _setup()
    S = run.signals["stiffness"]
    dy = run.p[:, 1] - promp.mean(run.t)[:, 1]
    out = []
    for a, b in [(0.35, 0.4), (1.85, 1.9)]:  # the end of each push, once settled
        m = (run.t > a) & (run.t < b)
        static = F_PUSH[1] / S[m, 1, 1].mean()  # the spring's static deflection F / K [m]
        assert dy[m].mean() == pytest.approx(static, rel=0.25)
        out.append(dy[m].mean())
    assert out[1] > 4 * out[0]


def test_bound_form_equals_the_direct_torque():
    panda, _, z, _, _ = _setup()
    robot = panda.model
    times = np.linspace(0, T, 31)
    bound = z.bind(robot, times)
    rng = np.random.default_rng(1)
    for k in (0, 10, 20):
        robot.update(panda.home + 0.1 * rng.standard_normal(7), rng.standard_normal(7))
        assert np.allclose(bound.torque(k, times[k]), z.torque(robot, times[k]))


def test_bad_arguments():
    _, promp, _, _, _ = _setup()
    with pytest.raises(ShapeError, match="3 dimensions"):
        VariabilityImpedance(ProMP(2))
    with pytest.raises(InvalidParameterError, match="k_min <= k_max"):
        VariabilityImpedance(promp, stiffness=(500, 100))
    with pytest.raises(InvalidParameterError, match="pair"):
        VariabilityImpedance(promp, stiffness=100)
    with pytest.raises(UnknownNameError, match="frame"):
        VariabilityImpedance(promp, frame="tool").bind(pm.robots.load("panda").model,
                                                       np.zeros(2))
