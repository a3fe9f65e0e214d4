import math
import os

import numpy as np
import pytest
from dmp_support import dmp_ode, min_jerk
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from primitives.dmp import DMP, DMPRollout, FirstOrderGoal, GoalSchedule, SecondOrderGoal
from primitives.errors import FileFormatError, InvalidParameterError, ShapeError
from primitives.trajectory import SampledTrajectory, Trajectory

TIMES = np.arange(0.0, 3.0, 1e-3)


def test_imitation_lstsq_reproduces_the_minimum_jerk_demo(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(n_dims=2, n_basis=50, alpha_z=10, beta_z=2.5, alpha_s=1)
    fitted = dmp.fit(t, y, dy, ddy)
    assert fitted is not dmp and np.all(dmp.weights == 0)
    ref = fitted.rollout(TIMES, start=[0, 0], goal=[1, 1], tau=1.0, t0=0.3)
    truth = min_jerk(TIMES, [0, 0], [1, 1], 1.0, 0.3)[0]
    assert np.abs(ref.positions - truth).max() < 1e-3
    assert isinstance(ref, SampledTrajectory) and isinstance(ref, Trajectory)
    assert np.allclose(ref.position(0.3 + t), min_jerk(t, [0, 0], [1, 1])[0], atol=1e-3)


def test_imitation_lwr_reproduces_the_minimum_jerk_demo(paper_demo):
    # The paper's LWR (locally constant models, N = 50, P = 100) carries a smoothing bias:
    # 1.27e-3 of the amplitude at t = 0.78 s, against 2e-5 for least squares. The issue asks
    # for 1e-3; the paper's own equation does not reach it, so the bound here is 1.5e-3.
    t, y, dy, ddy = paper_demo
    fitted = DMP.discrete(2).fit(t, y, dy, ddy, method="lwr")
    ref = fitted.rollout(TIMES, start=[0, 0], goal=[1, 1], tau=1.0)
    assert np.abs(ref.positions - min_jerk(TIMES, [0, 0], [1, 1])[0]).max() < 1.5e-3


def test_lwr_weights_are_the_papers_equation(paper_demo):
    t, y, dy, ddy = paper_demo
    fitted = DMP.discrete(2).fit(t, y, dy, ddy, method="lwr")
    s = np.exp(-t)
    a = s * 1.0
    f = 1.0 * ddy[:, 0] + 10 * dy[:, 0] + 25 * (y[:, 0] - 1.0)
    c, h = fitted.forcing_term.centers, fitted.forcing_term.widths
    for i in (0, 17, 49):
        phi = np.exp(-h[i] * (s - c[i]) ** 2)
        assert fitted.weights[0, i] == pytest.approx((a * phi) @ f / ((a * phi) @ a), rel=1e-10)


def test_numerical_derivatives_when_not_given(paper_demo):
    t, y, *_ = paper_demo
    ref = DMP.discrete(2).fit(t, y).rollout(TIMES, start=[0, 0], goal=[1, 1])
    assert np.abs(ref.positions - min_jerk(TIMES, [0, 0], [1, 1])[0]).max() < 5e-3


def test_hold_before_t0_and_forcing_switched_off_after(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    r = dmp.rollout(TIMES, start=[0, 0], goal=[1, 1], t0=0.3)
    before = TIMES < 0.3
    assert np.all(r.positions[before] == 0) and np.all(r.velocities[before] == 0)
    assert np.all(r.forcing[TIMES > 1.3 + 1e-9] == 0)
    on = dmp.rollout(TIMES, start=[0, 0], goal=[1, 1], t0=0.3, forcing_window=False)
    assert np.any(on.forcing[TIMES > 1.31] != 0)


def test_temporal_scaling(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    fast = dmp.rollout(np.arange(0, 3, 1e-3), start=[0, 0], goal=[1, 1], tau=1.0)
    slow = dmp.rollout(np.arange(0, 6, 1e-3), start=[0, 0], goal=[1, 1], tau=2.0)
    # equal up to the discretisation of the input (first-order hold on a 1 ms vs 2 ms scale)
    assert np.abs(slow.positions[::2] - fast.positions).max() < 1e-6
    assert np.abs(2 * slow.velocities[::2] - fast.velocities).max() < 1e-5


def test_spatial_scaling(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    base = dmp.rollout(TIMES, start=[0, 0], goal=[1, 1])
    new = dmp.rollout(TIMES, start=[0.5, -1], goal=[2.5, 0.5])
    # the formulation is linear in (y0, g): y = y0 + (g - y0) * shape, per dimension
    assert np.allclose(new.positions, [0.5, -1] + base.positions * [2.0, 1.5], atol=1e-12)


def test_degenerate_dimension_start_equals_goal():
    t = np.linspace(0, 1, 100)
    y0 = min_jerk(t, [0.0], [1.0])
    bump = np.sin(np.pi * t) ** 2  # starts and ends at 0
    dbump = np.pi * np.sin(2 * np.pi * t)
    ddbump = 2 * np.pi**2 * np.cos(2 * np.pi * t)
    y = np.column_stack([y0[0][:, 0], bump])
    dy = np.column_stack([y0[1][:, 0], dbump])
    ddy = np.column_stack([y0[2][:, 0], ddbump])
    for method in ("lstsq", "lwr"):
        dmp = DMP.discrete(2).fit(t, y, dy, ddy, method=method)
        assert np.array_equal(dmp.scaled, [True, False])
        assert np.all(np.isfinite(dmp.weights))
        r = dmp.rollout(TIMES[:1000])
        assert np.all(np.isfinite(r.positions))
        assert np.abs(r.positions[:, 0] - min_jerk(TIMES[:1000], [0], [1])[0][:, 0]).max() < 2e-3
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    r = dmp.rollout(TIMES[:1000])
    assert np.abs(r.positions[:, 1] - np.sin(np.pi * TIMES[:1000]) ** 2).max() < 2e-3
    # the degenerate dimension keeps its absolute shape under a new start and goal
    moved = dmp.rollout(TIMES[:1000], start=[0, 2.0], goal=[1, 2.0])
    assert np.allclose(moved.positions[:, 1], 2.0 + r.positions[:, 1], atol=1e-12)


@pytest.mark.parametrize("n_basis, widths", [(40, None), (50, 125.0)])
def test_rhythmic_reproduces_a_sinusoid(n_basis, widths):
    q_i, q_a = np.array([0.5, 0.5]), np.array([0.1, 0.3])
    t = np.linspace(0, 2, 100)
    y = q_i + q_a * np.sin(np.pi * t)[:, None]
    dy = q_a * np.pi * np.cos(np.pi * t)[:, None]
    ddy = -q_a * np.pi**2 * np.sin(np.pi * t)[:, None]
    dmp = DMP.rhythmic(2, n_basis=n_basis, widths=widths).fit(t, y, dy, ddy, period=2.0)
    assert dmp.tau == pytest.approx(1 / np.pi)
    assert np.allclose(dmp.demo_goal, q_i)
    times = np.arange(0, 12, 1e-3)
    r = dmp.rollout(times, start=q_i)
    after = times >= 2.0
    truth = q_i + q_a * np.sin(np.pi * times)[:, None]
    assert np.abs(r.positions[after] - truth[after]).max() < 1e-3 * q_a.max()


def test_rhythmic_period_is_estimated():
    t = np.linspace(0, 6, 600)
    y = np.sin(np.pi * t)[:, None]
    dmp = DMP.rhythmic(1).fit(t, y)
    assert 2 * np.pi * dmp.tau == pytest.approx(2.0, rel=2e-3)
    one = np.linspace(0, 2, 100)
    dmp = DMP.rhythmic(1).fit(one, np.sin(np.pi * one)[:, None])
    assert 2 * np.pi * dmp.tau == pytest.approx(2.0, rel=1e-9)


def test_rhythmic_goal_from_second_order_system():
    t = np.linspace(0, 2, 100)
    q_a = 0.1
    dmp = DMP.rhythmic(1, widths=125.0).fit(t, 0.5 + q_a * np.sin(np.pi * t)[:, None],
                                            period=2.0)
    times = np.arange(0, 10, 1e-3)
    sched = GoalSchedule.steps([0.5], (3.5, [1.5]), (8.5, [0.5]))
    r = dmp.rollout(times, start=[0.5], goal=sched,
                    goal_filter=SecondOrderGoal(10.0, 2.5, tau=1 / np.pi))
    assert np.all(np.isfinite(r.positions))
    late = (times > 6.0) & (times < 8.5)
    assert np.abs(r.positions[late, 0] - (1.5 + q_a * np.sin(np.pi * times[late]))).max() < 1e-3


def test_runner_matches_rollout_and_sequencing(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    r = dmp.rollout(TIMES, start=[0, 0], goal=[1, 1], t0=0.3)
    run = dmp.start(start=[0, 0], goal=[1, 1], t0=0.3)
    out = [run.position.copy()]
    for _ in range(TIMES.shape[0] - 1):
        out.append(run.step(1e-3).copy())
    assert np.abs(np.array(out) - r.positions).max() < 1e-9
    assert np.allclose(run.acceleration, r.accelerations[-1], atol=1e-9)


def test_rollout_acceleration_is_consistent_with_velocity(paper_demo):
    t, y, dy, ddy = paper_demo
    r = DMP.discrete(2).fit(t, y, dy, ddy).rollout(TIMES, start=[0, 0], goal=[1, 1])
    fd = np.gradient(r.velocities, TIMES, axis=0)
    assert np.abs(fd[5:990] - r.accelerations[5:990]).max() < 1e-2


def test_batch_fit_equals_single_fits(paper_demo):
    t, y, dy, ddy = paper_demo
    rng = np.random.default_rng(0)
    ys = y[None] * rng.uniform(0.5, 2, (5, 1, 2)) + rng.normal(size=(5, 1, 2))
    batch = DMP.discrete(2).fit_batch(t, ys)
    for k in range(5):
        one = DMP.discrete(2).fit(t, ys[k])
        assert np.allclose(batch[k].weights, one.weights, rtol=1e-9, atol=1e-9)
        assert np.array_equal(batch[k].demo_goal, ys[k, -1])


demo_strategy = st.tuples(
    st.integers(5, 40),  # basis
    st.floats(2.0, 40.0),  # alpha_z
    st.lists(st.floats(-2, 2), min_size=3, max_size=3),  # polynomial coefficients
    st.floats(-3, 3), st.floats(0.3, 3.0),  # goal offset, tau
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(demo_strategy)
def test_property_discrete_rollouts_are_finite_and_converge(params):
    n_basis, alpha_z, coef, offset, tau = params
    t = np.linspace(0, 1, 60)
    y = np.column_stack([np.polyval(coef + [0.0], t), offset * t**2])
    dmp = DMP.discrete(2, n_basis=n_basis, alpha_z=alpha_z).fit(t, y, method="lwr")
    times = np.arange(0, 30 * tau + 20 / alpha_z * tau, 5e-3)
    r = dmp.rollout(times, tau=tau, goal=dmp.demo_goal + 0.3)
    assert np.all(np.isfinite(r.positions))
    assert np.allclose(r.positions[-1], dmp.demo_goal + 0.3, atol=1e-6)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(8, 40), st.floats(5.0, 30.0), st.floats(0.1, 1.0), st.floats(-1, 1))
def test_property_rhythmic_rollouts_are_periodic(n_basis, alpha_z, amp2, phase):
    t = np.linspace(0, 2, 80)
    y = np.column_stack([np.sin(np.pi * t + phase), amp2 * np.cos(2 * np.pi * t)])
    dmp = DMP.rhythmic(2, n_basis=n_basis, alpha_z=alpha_z).fit(t, y, period=2.0)
    times = np.arange(0, 16, 2e-3)
    r = dmp.rollout(times)
    assert np.all(np.isfinite(r.positions))
    late = times >= 12.0
    per = int(round(2.0 / 2e-3))
    idx = np.flatnonzero(late)[: -per]
    assert np.abs(r.positions[idx] - r.positions[idx + per]).max() < 1e-6


def test_bad_inputs_name_the_argument(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2)
    bad = y.copy()
    bad[3, 1] = np.nan
    with pytest.raises(InvalidParameterError, match="y must be finite"):
        dmp.fit(t, bad)
    with pytest.raises(InvalidParameterError, match="t needs at least"):
        dmp.fit(t[:2], y[:2])
    with pytest.raises(InvalidParameterError, match="y needs at least"):
        dmp.fit(t[:20], y[:20])
    with pytest.raises(InvalidParameterError, match="t must be strictly increasing"):
        dmp.fit(t[::-1], y)
    with pytest.raises(ShapeError, match="y must have shape"):
        dmp.fit(t, y[:, :1])
    with pytest.raises(ShapeError, match="dy"):
        dmp.fit(t, y, dy[:-1])
    with pytest.raises(InvalidParameterError, match="method"):
        dmp.fit(t, y, method="gpr")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="tau"):
        dmp.rollout(TIMES, tau=0.0)
    with pytest.raises(InvalidParameterError, match="tau"):
        dmp.rollout(TIMES, tau=-1.0)
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        DMP.discrete(2, alpha_z=-1)
    with pytest.raises(InvalidParameterError, match="beta_z"):
        DMP.discrete(2, beta_z=0.0)
    with pytest.raises(InvalidParameterError, match="alpha_s"):
        DMP.discrete(2, alpha_s=0.0)
    with pytest.raises(InvalidParameterError, match="n_dims"):
        DMP.discrete(0)
    with pytest.raises(ShapeError, match="start"):
        dmp.rollout(TIMES, start=[0, 0, 0])
    with pytest.raises(InvalidParameterError, match="times"):
        dmp.rollout(TIMES[::-1])
    with pytest.raises(InvalidParameterError, match="period"):
        DMP.rhythmic(2).fit(t, y, period=-2.0)
    with pytest.raises(InvalidParameterError, match="dt"):
        dmp.start().step(-1e-3)


def test_rollout_is_readonly_and_dmp_is_immutable(paper_demo):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    with pytest.raises(ValueError):
        dmp.weights[0, 0] = 1.0
    with pytest.raises(AttributeError):
        dmp.tau = 2.0  # type: ignore[misc]
    r = dmp.rollout(TIMES)
    assert isinstance(r, DMPRollout)
    with pytest.raises(ValueError):
        r.positions[0, 0] = 1.0


def test_save_load_round_trip_bit_for_bit(tmp_path, paper_demo):
    t, y, dy, ddy = paper_demo
    for dmp in (DMP.discrete(2).fit(t, y, dy, ddy),
                DMP.rhythmic(2, widths=125.0).fit(t, y, period=1.0)):
        path = dmp.save(tmp_path / "reach.dmp.npz")
        back = DMP.load(path)
        for name in ("weights", "demo_start", "demo_goal", "amplitude", "scaled"):
            assert np.array_equal(getattr(back, name), getattr(dmp, name))
        assert np.array_equal(back.forcing_term.centers, dmp.forcing_term.centers)
        assert np.array_equal(back.forcing_term.widths, dmp.forcing_term.widths)
        assert (back.tau, back.alpha_z, back.beta_z, back.alpha_s, back.kind) == (
            dmp.tau, dmp.alpha_z, dmp.beta_z, dmp.alpha_s, dmp.kind)
        assert np.array_equal(back.rollout(TIMES).positions, dmp.rollout(TIMES).positions)
    with np.load(path, allow_pickle=False) as z:
        assert int(z["version"]) == 1


def test_load_rejects_other_versions_and_truncated_files(tmp_path, paper_demo):
    t, y, dy, ddy = paper_demo
    path = DMP.discrete(2).fit(t, y, dy, ddy).save(tmp_path / "a.npz")
    raw = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(FileFormatError):
        DMP.load(tmp_path / "cut.npz")
    with np.load(path) as z:
        d = dict(z)
    d["version"] = np.array(99)
    np.savez(tmp_path / "v99.npz", **d)
    with pytest.raises(FileFormatError, match="version 99"):
        DMP.load(tmp_path / "v99.npz")
    np.savez(tmp_path / "other.npz", x=np.ones(3))
    with pytest.raises(FileFormatError, match="not a"):
        DMP.load(tmp_path / "other.npz")


@pytest.mark.parametrize("fail", ["replace", "write"])
def test_interrupted_save_leaves_the_old_file_intact(tmp_path, monkeypatch, paper_demo, fail):
    t, y, dy, ddy = paper_demo
    old = DMP.discrete(2).fit(t, y, dy, ddy)
    path = old.save(tmp_path / "reach.dmp.npz")
    before = path.read_bytes()
    new = DMP.discrete(2).fit(t, 2 * y)

    def boom(*args, **kwargs):
        raise OSError("disk full")

    if fail == "replace":
        monkeypatch.setattr(os, "replace", boom)
    else:  # the disk fills up while the arrays are being written
        monkeypatch.setattr(np.lib.format, "write_array", boom)
    with pytest.raises(OSError, match="disk full"):
        new.save(path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["reach.dmp.npz"]
    assert np.array_equal(DMP.load(path).weights, old.weights)


def test_usage_snippet_4_dmp_part(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    t = np.linspace(0, 1, 100)
    p, v, a = min_jerk(t, [0, 0], [1, 1])
    dmp = DMP.discrete(n_dims=2, n_basis=50, alpha_z=10, beta_z=2.5, alpha_s=1)
    dmp = dmp.fit(t, p, v, a)
    ref = dmp.rollout(np.arange(0, 3, 1e-3), start=[0, 0], goal=[1, 1], tau=1.0, t0=0.3)
    assert ref.position(0.3).shape == (2,) and ref.velocity(np.array([0.5, 1.0])).shape == (2, 2)
    dmp.save("reach.dmp.npz")
    assert np.array_equal(DMP.load("reach.dmp.npz").weights, dmp.weights)
    slow = dmp.rollout(np.arange(0, 6, 1e-3), start=[0, 0], goal=[2, 0.5], tau=2.0)
    assert np.allclose(slow.position(5.99), [2, 0.5], atol=1e-3)
    assert math.isfinite(float(slow.acceleration(1.0)[0]))


def test_fit_without_derivatives_equals_numpy_gradient_path(paper_demo):
    t, y, *_ = paper_demo
    dy = np.gradient(y, t, axis=0, edge_order=2)
    ddy = np.gradient(dy, t, axis=0, edge_order=2)
    for method in ("lstsq", "lwr"):
        a = DMP.discrete(2).fit(t, y, method=method)
        b = DMP.discrete(2).fit(t, y, dy, ddy, method=method)
        assert np.allclose(a.weights, b.weights, rtol=1e-9, atol=1e-9)
    r = DMP.rhythmic(2).fit(t, y, period=1.0)
    r2 = DMP.rhythmic(2).fit(t, y, dy, ddy, period=1.0)
    assert np.allclose(r.weights, r2.weights, rtol=1e-9, atol=1e-9)


def test_runner_landing_exactly_on_t0_starts_from_the_forcing_at_t0(paper_demo):
    # a step that ends exactly on t0 must leave "forcing now" = f(t0), not the 0 of the rest
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    dt, t0 = 2.0**-10, 0.5  # the clock hits t0 exactly
    times = np.arange(0.0, 2.0, dt)
    truth = dmp_ode(dmp, times, [0, 0], [1, 1], t0=t0)
    run = dmp.start(start=[0, 0], goal=[1, 1], t0=t0)
    out = [run.position.copy()] + [run.step(dt).copy() for _ in range(times.shape[0] - 1)]
    assert np.abs(np.array(out) - truth).max() < 2e-6  # was 9.0e-4
    run = dmp.start(start=[0, 0], goal=[1, 1], t0=t0)
    run.step(0.5)
    p = run.step(0.01)
    assert np.abs(p - dmp_ode(dmp, [0.0, 0.51], [0, 0], [1, 1], t0=t0)[1]).max() < 2e-6
    # rollout with a coupling term steps online by np.diff(times), landing on t0
    times = np.arange(0.0, 2.0, 1e-3)
    on = dmp.rollout(times, start=[0, 0], goal=[1, 1], t0=t0, coupling=lambda t, p, v: [0, 0])
    truth = dmp_ode(dmp, times, [0, 0], [1, 1], t0=t0)
    assert np.abs(on.positions - truth).max() < 2e-6  # was 9.2e-4


@pytest.mark.parametrize("times, t0", [
    (np.arange(0.6, 3.0, 1e-3), 0.0),  # starts 0.6 s after t0 (was 0.159 off)
    (np.arange(0.3, 3.0, 1e-3), 0.0),  # (was 4.5e-3)
    (np.arange(0.0, 3.0, 0.1), 0.0),  # coarse (was 5.4e-3)
    (np.arange(0.0, 3.0, 0.1), 0.25),  # coarse, t0 between samples
    (np.sort(np.random.default_rng(0).uniform(0.0, 3.0, 60)), 0.2),  # non-uniform (was 7e-3)
    (np.array([0.2, 1.7]), 0.0),  # two samples
])
def test_rollout_is_as_accurate_on_any_grid(paper_demo, times, t0):
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    r = dmp.rollout(times, start=[0, 0], goal=[1, 1], t0=t0)
    truth = dmp_ode(dmp, times, [0, 0], [1, 1], t0=t0)
    assert np.abs(r.positions - truth).max() < 1e-5
    fine = dmp.rollout(np.arange(0.0, 3.0, 1e-3), start=[0, 0], goal=[1, 1], t0=t0)
    assert np.allclose(r.velocities, fine.velocity(times), atol=2e-4)
    # away from the jumps of the forcing window (t0, t0 + tau)
    smooth = (np.abs(times - t0) > 0.01) & (np.abs(times - t0 - 1.0) > 0.01)
    assert np.allclose(r.accelerations[smooth], fine.acceleration(times[smooth]), atol=2e-2)


def test_rhythmic_rollout_on_a_coarse_grid():
    t = np.linspace(0, 2, 100)
    dmp = DMP.rhythmic(1, widths=125.0).fit(t, 0.3 * np.sin(np.pi * t)[:, None], period=2.0)
    times = np.arange(0.0, 4.0, 0.05)
    r = dmp.rollout(times, start=[0.0])
    truth = dmp_ode(dmp, times, [0.0], dmp.demo_goal, tau=dmp.tau, window=False)
    assert np.abs(r.positions - truth).max() < 1e-5


@pytest.mark.parametrize("goal_filter", [FirstOrderGoal(1.0), SecondOrderGoal(10.0)])
def test_runner_and_rollout_agree_when_a_filtered_goal_switches_before_t0(paper_demo,
                                                                           goal_filter):
    # the filter runs while the system rests, and both paths scale the forcing term with the
    # filtered goal at t0 (was: frozen filter and the raw goal, 0.33 and 0.41 apart)
    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    dt, t0 = 2.0**-10, 0.5
    times = np.arange(0.0, 2.5, dt)
    sched = GoalSchedule.steps([1.0, 0.5], (0.25, [2.0, 1.0]))
    r = dmp.rollout(times, start=[0, 0], goal=sched, goal_filter=goal_filter, t0=t0)
    g_t0 = goal_filter.filtered(sched, dmp.tau).position(t0)
    assert np.allclose(r.goals[times == t0][0], g_t0, atol=1e-12)
    assert np.all(np.abs(g_t0 - [1.0, 0.5]) > 0.1)  # the filter has moved by t0
    # truth: the ODE with the filter's closed form as the attractor, scaled by g(t0) - y0
    goal_fn = goal_filter.filtered(sched, dmp.tau).position
    truth = dmp_ode(dmp, times, [0, 0], g_t0, t0=t0, goal_fn=goal_fn, breaks=(0.25,))
    assert np.abs(r.positions - truth).max() < 2e-6
    run = dmp.start(start=[0, 0], goal=sched, goal_filter=goal_filter, t0=t0)
    pos, goals = [run.position.copy()], [run.goal]
    for _ in range(times.shape[0] - 1):
        pos.append(run.step(dt).copy())
        goals.append(run.goal)
    assert np.abs(np.array(goals) - r.goals).max() < 1e-12
    assert np.abs(np.array(pos) - r.positions).max() < 1e-6
    online = dmp.rollout(times, start=[0, 0], goal=sched, goal_filter=goal_filter, t0=t0,
                         coupling=lambda t, p, v: [0.0, 0.0])
    assert np.abs(online.positions - r.positions).max() < 1e-6
    # a goal commanded online while resting counts the same as a scheduled one
    run = dmp.start(start=[0, 0], goal=[1.0, 0.5], goal_filter=goal_filter, t0=t0)
    pos = [run.position.copy()]
    for i in range(1, times.shape[0]):
        pos.append(run.step(dt, goal=[2.0, 1.0] if times[i - 1] == 0.25 else None).copy())
    assert np.abs(np.array(pos) - r.positions).max() < 1e-6


def test_runner_step_validates_the_coupling_term(paper_demo):
    t, y, dy, ddy = paper_demo
    run = DMP.discrete(2).fit(t, y, dy, ddy).start(start=[0, 0], goal=[1, 1])
    run.step(1e-3, coupling=np.array([0.1, -0.1]))
    before = (run.time, run.position.copy(), run.velocity.copy())
    bad = [np.array([np.nan, 0.0]), np.array([np.inf, -np.inf]), [0.0, np.nan],
           lambda t, p, v: np.array([0.0, np.nan])]
    for c in bad:
        with pytest.raises(InvalidParameterError, match="coupling must be finite"):
            run.step(1e-3, coupling=c)
    for c in (np.zeros(3), np.zeros((2, 1)), [1.0], lambda t, p, v: np.zeros(3)):
        with pytest.raises(ShapeError, match=r"coupling must have shape \(2,\)"):
            run.step(1e-3, coupling=c)
    with pytest.raises(InvalidParameterError, match="coupling must be numeric"):
        run.step(1e-3, coupling=["a", "b"])
    assert run.time == before[0]  # a rejected step leaves the state as it was
    assert np.array_equal(run.position, before[1]) and np.array_equal(run.velocity, before[2])
    huge = np.array([1e300, -1e300])  # finite: accepted (the cheap check falls back)
    run.step(1e-3, coupling=huge)
    assert np.allclose(run.forcing - run.dmp.forcing([run.time], start=[0, 0], goal=[1, 1])[0],
                       huge, rtol=1e-12)


def test_online_rollout_builds_the_step_matrix_once_per_step_size(paper_demo, monkeypatch):
    # np.diff of a uniform grid differs in the last bits: each step rebuilt (and copied) the
    # step matrix
    from primitives.dmp import runner as dmp_module

    t, y, dy, ddy = paper_demo
    dmp = DMP.discrete(2).fit(t, y, dy, ddy)
    times = np.arange(0.0, 3.0, 1e-3)
    assert np.unique(np.diff(times)).size > 1
    calls = []
    swap = dmp_module._swap_forcing_columns
    monkeypatch.setattr(dmp_module, "_swap_forcing_columns",
                        lambda m, nx: calls.append(1) or swap(m, nx))
    c = lambda t, p, v: np.zeros(2)  # noqa: E731
    on = dmp.rollout(times, start=[0, 0], goal=[1, 1], t0=0.3, coupling=c)
    assert len(calls) <= 2  # the grid's step (and none per step)
    off = dmp.rollout(times, start=[0, 0], goal=[1, 1], t0=0.3)
    assert np.abs(on.positions - off.positions).max() < 1e-9
    run = dmp.start()
    with pytest.raises(InvalidParameterError, match="dt"):
        run.step(float("nan"))
    with pytest.raises(InvalidParameterError, match="dt"):
        run.step(0.0)


@pytest.mark.parametrize("field, value", [
    ("tau", np.array([1.0, 2.0])),  # was TypeError
    ("alpha_z", np.array("ten")),  # was ValueError
    ("weights", np.array([["a"] * 50] * 2)),
    ("kind", np.array("wavy")),
    ("goal_position", np.ones(3)),
])
def test_load_rejects_malformed_fields_as_file_format_errors(tmp_path, paper_demo, field,
                                                             value):
    t, y, dy, ddy = paper_demo
    path = DMP.discrete(2).fit(t, y, dy, ddy).save(tmp_path / "a.npz")
    with np.load(path) as z:
        d = dict(z)
    d[field] = value
    np.savez(tmp_path / "bad.npz", **d)
    with pytest.raises(FileFormatError, match="not a valid DMP file"):
        DMP.load(tmp_path / "bad.npz")


def test_the_fit_cache_is_documented_and_never_changes_a_result(paper_demo):
    t, y, *_ = paper_demo
    assert "_cache" in DMP.__doc__ and "never changes a result beyond rounding" in DMP.__doc__
    proto = DMP.discrete(2)
    assert proto._cache == {}
    for method in ("lstsq", "lwr"):
        cold = proto.fit(t, y, method=method)  # fills the cache
        assert proto._cache
        warm = proto.fit(t, y, method=method)  # uses it (the derivative-folded path)
        fresh = DMP.discrete(2).fit(t, y, method=method)
        scale = np.abs(cold.weights).max()
        assert np.abs(warm.weights - cold.weights).max() < 1e-11 * scale
        assert np.array_equal(fresh.weights, cold.weights)
        assert cold._cache == {} and cold._cache is not proto._cache
    for k in range(12):  # bounded
        proto.fit(t * (1 + 0.1 * k), y)
    assert len(proto._cache) <= 8
    assert "_cache" not in repr(proto)
    with pytest.raises(TypeError):
        DMP(proto.canonical, proto.forcing_term, proto.transformation, proto.weights,
            _cache={})  # type: ignore[call-arg]
