"""Fuzzing: random and extreme parameters give finite values or our error, never NaN or a crash.

NumPy warnings are errors in this suite (``filterwarnings`` in pyproject.toml), so an overflow
or an invalid operation inside the library fails these tests as well.
"""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import primitives as pm
from primitives import dmp, eda
from primitives.errors import PrimitivesError

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
log_uniform = st.floats(min_value=-6, max_value=6).map(lambda e: 10.0**e)
ARM = pm.robots.load("planar2")


def _finite_or_ours(call) -> object:
    try:
        out = call()
    except PrimitivesError:
        return None
    arrays = [out] if isinstance(out, np.ndarray) else [
        getattr(out, name) for name in ("positions", "velocities", "accelerations")
        if hasattr(out, name)]
    for a in arrays:
        assert np.all(np.isfinite(a)), "a non-finite value escaped"
    return out


@SETTINGS
@given(n_dims=st.integers(1, 3), n_basis=st.integers(1, 60), samples=st.integers(2, 150),
       alpha_z=log_uniform, alpha_s=log_uniform, duration=log_uniform, scale=log_uniform,
       method=st.sampled_from(["lstsq", "lwr"]), seed=st.integers(0, 2**16),
       same_goal=st.booleans())
def test_discrete_fit_and_rollout_are_finite_or_refused(n_dims, n_basis, samples, alpha_z,
                                                        alpha_s, duration, scale, method, seed,
                                                        same_goal) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, duration, samples)
    y = np.cumsum(rng.standard_normal((samples, n_dims)), axis=0) * scale
    if same_goal:
        y[-1] = y[0]
    model = _finite_or_ours(lambda: dmp.DMP.discrete(n_dims=n_dims, n_basis=n_basis,
                                                     alpha_z=alpha_z, alpha_s=alpha_s))
    if model is None:
        return
    fitted = _finite_or_ours(lambda: model.fit(t, y, method=method))
    if fitted is None:
        return
    assert np.all(np.isfinite(fitted.weights))
    times = np.linspace(0.0, 2 * duration, 200)
    _finite_or_ours(lambda: fitted.rollout(times, tau=duration * rng.uniform(0.1, 10)))
    _finite_or_ours(lambda: fitted.rollout(times, goal=y[-1] + scale * rng.standard_normal(n_dims)))


@SETTINGS
@given(n_basis=st.integers(1, 60), width=log_uniform, period=log_uniform, scale=log_uniform,
       seed=st.integers(0, 2**16))
def test_rhythmic_fit_and_rollout_are_finite_or_refused(n_basis, width, period, scale,
                                                        seed) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, period, 64)
    phase = 2 * np.pi * t / period
    y = scale * (np.sin(phase) + 0.3 * rng.standard_normal() * np.cos(2 * phase))[:, None]
    model = _finite_or_ours(lambda: dmp.DMP.rhythmic(n_dims=1, n_basis=n_basis, widths=width))
    if model is None:
        return
    fitted = _finite_or_ours(lambda: model.fit(t, y, period=period))
    if fitted is not None:
        _finite_or_ours(lambda: fitted.rollout(np.linspace(0, 3 * period, 300)))


@SETTINGS
@given(k=log_uniform, b=log_uniform, k2=log_uniform, n=st.integers(1, 8),
       q=st.lists(st.floats(-10, 10), min_size=2, max_size=2),
       dq=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2),
       weight=st.floats(-1e6, 1e6), obstacle_offset=st.floats(0, 1e-3))
def test_impedance_algebra_is_finite_or_refused(k, b, k2, n, q, dq, weight,
                                                obstacle_offset) -> None:
    model = ARM.model
    model.update(q, dq)
    p = model.frame_position("ee")
    virtual = eda.Submovement(start=p, goal=p + [0.3, -0.2, 0.0], duration=1.0)
    Z = (eda.TaskImpedance(k, b, virtual=virtual)
         + weight * eda.JointImpedance(k2, b, virtual=q)
         + eda.Repeller(p + [obstacle_offset, 0, 0], k=k2, n=n)   # at or next to the tip
         + eda.JointDamping(b))
    for t in (0.0, 0.5, 2.0):
        tau = _finite_or_ours(lambda t=t: Z.torque(model, t))
        if tau is not None:
            assert tau.shape == (2,)
    bound = _finite_or_ours(lambda: Z.bind(model, np.arange(5) * 1e-3))
    if bound is not None:
        _finite_or_ours(lambda: bound.torque(2, 2e-3))
    limited = eda.EnergyLimited(eda.TaskImpedance(k, b, virtual=virtual), max_energy=k2)
    _finite_or_ours(lambda: limited.torque(model, 0.5))
