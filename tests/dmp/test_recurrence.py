"""The NumPy recurrence and matrix exponential of the exact rollout, and the first-DMP path."""

import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg

from primitives.dmp import DMP, TransformationSystem
from primitives.dmp import rollout_plan as plan_module
from primitives.dmp.recurrence import expm, hold_recurrence, linear_recurrence
from primitives.errors import InvalidParameterError


def _step_matrix(dt):
    return scipy.linalg.expm(np.array([[0.0, 1.0], [-25.0, -10.0]]) * dt)


# a DMP's step, and a step matrix far from the identity (the blocks hand it to the step-by-step
# fallback): both must be the plain loop
STEPS = {"dmp": lambda dt: _step_matrix(dt), "far": lambda dt: np.array([[0.5, 20.0], [0.0, 0.5]])}


@pytest.mark.parametrize("step", sorted(STEPS))
@pytest.mark.parametrize("k", [0, 1, 2, 31, 32, 33, 1025, 3000])
def test_linear_recurrence_is_the_sequential_loop(k, step):
    rng = np.random.default_rng(k)
    phi = STEPS[step](1e-3)
    x0, w = rng.normal(size=(2, 3)), rng.normal(size=(2, 3, k))
    ref = np.empty((2, 3, k + 1))
    ref[:, :, 0] = x0
    for j in range(k):
        ref[:, :, j + 1] = phi @ ref[:, :, j] + w[:, :, j]
    x = linear_recurrence(phi, x0, w)
    assert np.abs(x - ref).max() <= 1e-13 * np.abs(ref).max()


@pytest.mark.parametrize("step", sorted(STEPS))
@pytest.mark.parametrize("k", [1, 2, 31, 32, 33, 1025])
def test_hold_recurrence_is_the_sequential_loop(k, step):
    rng = np.random.default_rng(k)
    phi = STEPS[step](2e-3)
    b0, b1 = rng.normal(size=2), rng.normal(size=2)
    x0, u = rng.normal(size=(2, 4)), rng.normal(size=(4, k + 1))
    x = x0.copy()
    ref = []
    for j in range(k):
        x = phi @ x + np.outer(b0, u[:, j]) + np.outer(b1, u[:, j + 1])
        ref.append(x)
    ref = np.stack(ref, axis=-1)
    got = hold_recurrence(phi, b0, b1, x0, u)
    assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()


@pytest.mark.parametrize("scale", [1e-4, 1e-2, 1.0, 5.0])  # 5: scaling and squaring
def test_expm_agrees_with_scipy(scale):
    rng = np.random.default_rng(1)
    a = rng.normal(size=(6, 6)) * scale
    ref = scipy.linalg.expm(a)
    assert np.abs(expm(a) - ref).max() <= 1e-12 * np.abs(ref).max()


def _critically_damped_exp(scale):
    # exp(A) of A = scale [[0, 1], [-25, -10]]: a double eigenvalue l = -5 scale, so
    # exp(A) = e^l (I + A - l I), written out independently of any expm
    a = scale * np.array([[0.0, 1.0], [-25.0, -10.0]])
    lam = -5.0 * scale
    return a, np.exp(lam) * (np.eye(2) + a - lam * np.eye(2))


@pytest.mark.parametrize("case", [
    (*(np.diag([-200.0, 1.0]), np.diag([np.exp(-200.0), np.e])), 1e-12),  # SciPy's part
    (*_critically_damped_exp(1.0 / 1e-3 * 0.1), 1e-9),     # tau 1 ms, dt 0.1 s: many squarings
    (*_critically_damped_exp(1.0 / 100.0 * 1e-4), 1e-12),  # tau 100 s, dt 0.1 ms
], ids=["large-norm", "stiff-dmp-step", "slow-dmp-step"])
def test_expm_equals_the_closed_form_at_the_extremes(case):
    # the stiff step (a norm of 1000, handed to SciPy) is within 2.2e-10 of the closed form,
    # as SciPy's own expm is: its squarings lose digits; the others to rounding
    a, ref, tol = case
    assert np.abs(expm(a) - ref).max() <= tol * max(np.abs(ref).max(), 1e-300)


def test_a_long_fine_rollout_matches_a_long_double_recurrence():
    # 13 000 steps of 1 ms with tau = 10 s: the step matrix is within 1e-4 of the identity,
    # where a scalar second-order recurrence loses digits; the exact recurrence in extended
    # precision (the same exact discretisation, step by step) is the reference
    tr = TransformationSystem(10.0)
    tau, dt, k = 10.0, 1e-3, 13000
    times = np.arange(k + 1) * dt
    f = 20.0 * np.sin(times[:, None] * np.array([0.3, 1.1, 2.0]))
    goal = np.ones((k + 1, 3))
    y, _ = tr.propagate(times, f, np.zeros(3), np.zeros(3), tau, goal)
    kk = tr.stiffness / tau**2
    z = np.zeros((4, 4), dtype=np.longdouble)
    z[0, 1], z[1, 0], z[1, 1], z[1, 2], z[2, 3] = 1, -kk, -tr.alpha_z / tau, kk, 1
    e, term = np.eye(4, dtype=np.longdouble), np.eye(4, dtype=np.longdouble)
    for i in range(1, 30):
        term = term @ (z * dt) / i
        e = e + term
    phi, b1 = e[:2, :2], e[:2, 3] / dt
    b0 = e[:2, 2] - b1
    u = (f / tr.stiffness + goal).astype(np.longdouble)
    x = np.zeros((2, 3), dtype=np.longdouble)
    ref = [x[0]]
    for j in range(k):
        x = phi @ x + np.outer(b0, u[j]) + np.outer(b1, u[j + 1])
        ref.append(x[0])
    ref = np.array(ref, dtype=float)
    assert np.abs(y - ref).max() < 5e-12  # (scipy.signal.lfilter's recurrence: 4.7e-11)


def test_a_first_dmp_imports_no_scipy():
    code = ("import sys, numpy as np, primitives as pm; t = np.linspace(0, 1, 100); "
            "y = np.c_[t**2, np.sin(t)]; d = pm.dmp.DMP.discrete(n_dims=2, n_basis=50).fit(t, y); "
            "d.rollout(np.arange(0, 1, 1e-3)); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout.strip()
    assert out == "[]"


def test_dmps_built_alike_share_their_validated_parts():
    a, b = DMP.discrete(2, n_basis=20), DMP.discrete(3, n_basis=20)
    assert a.forcing_term is b.forcing_term and a.transformation is b.transformation
    c = DMP.discrete(2, n_basis=20, alpha_z=12.0)
    assert c.transformation is not a.transformation and c.alpha_z == 12.0
    ref = DMP(a.canonical, a.forcing_term, a.transformation, np.zeros((2, 20)))
    for name in ("weights", "demo_start", "demo_goal", "amplitude", "scaled"):
        assert np.array_equal(getattr(a, name), getattr(ref, name))
        assert getattr(a, name).dtype == getattr(ref, name).dtype
        assert not getattr(a, name).flags.writeable
    with pytest.raises(InvalidParameterError, match="n_basis"):
        DMP.discrete(2, n_basis=True)  # True == 1 must not hit a cached basis of one
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        DMP.discrete(2, alpha_z=-1.0)
    assert DMP.discrete(2, n_basis=np.int64(20)).n_basis == 20


def test_a_repeated_rollout_on_the_same_grid_equals_the_first_bit_for_bit(paper_demo):
    t, y, _, _ = paper_demo
    d = DMP.discrete(2, n_basis=30).fit(t, y)
    e = DMP.discrete(2, n_basis=30).fit(t, y[::-1].copy())  # other weights, same basis
    times = np.arange(0.0, 1.5, 1e-3)
    goal = np.array([2.0, -1.0])
    plan_module._BASIS.clear()
    plan_module.clear_plans()
    first = d.rollout(times)
    other_first = e.rollout(times, goal=goal)  # from the kept basis values
    assert len(plan_module._BASIS) == 1
    plan_module._BASIS.clear()
    plan_module.clear_plans()
    other_fresh = e.rollout(times, goal=goal)
    again = d.rollout(times)
    for name in ("positions", "velocities", "accelerations", "forcing"):
        assert np.array_equal(getattr(first, name), getattr(again, name))
        assert np.array_equal(getattr(other_first, name), getattr(other_fresh, name))
    assert not np.array_equal(first.positions, other_first.positions)


def test_every_public_name_of_dmp_resolves_lazily():
    # the lazy table, the TYPE_CHECKING imports and __all__ are three lists: a fresh
    # interpreter must find every name of __all__, and an unknown one must be an AttributeError
    code = ("import primitives.dmp as d\n"
            "missing = [n for n in d.__all__ if getattr(d, n, None) is None]\n"
            "assert not missing, missing\n"
            "assert not hasattr(d, 'no_such_name')\n"
            "print(len(d.__all__))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) > 20
