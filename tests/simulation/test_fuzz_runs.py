"""Random gains, states and durations: a run either succeeds with a record of what MuJoCo
applied, or raises our error carrying the record so far; never another exception."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import primitives as pm
from primitives.errors import PrimitivesError

ARM = pm.robots.load("planar2")

magnitudes = st.floats(-13, 13).map(lambda e: 10.0**e)
values = st.one_of(st.floats(-1e12, 1e12, allow_nan=False), st.sampled_from([0.0, 1e11, -3e10]))


def _mass(q: np.ndarray) -> np.ndarray:
    c = np.cos(q[1])
    return np.array([[3.5 + c, 1.25 + 0.5 * c], [1.25 + 0.5 * c, 1.25]])


def _bias(q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    h = 0.5 * np.sin(q[1])
    return np.array([-h * (2 * dq[0] * dq[1] + dq[1] ** 2), h * dq[0] ** 2])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(K=magnitudes, B=magnitudes, q=st.tuples(values, values), dq=st.tuples(values, values),
       target=st.tuples(values, values), duration=st.floats(0.002, 0.05))
def test_random_runs_succeed_truthfully_or_raise_our_error_with_the_record(
        K: float, B: float, q: tuple[float, float], dq: tuple[float, float],
        target: tuple[float, float], duration: float) -> None:
    Z = pm.eda.JointImpedance(K, B, virtual=list(target))
    try:
        run = ARM.simulation().run(Z, duration, q=list(q), dq=list(dq))
    except PrimitivesError as exc:
        record = getattr(exc, "record", None)
        if record is not None:  # a run error: the record so far is finite and consistent
            _check(record)
        return
    _check(run)


def _check(run: pm.Record) -> None:
    assert np.all(np.isfinite(run.q)) and np.all(np.isfinite(run.tau))
    assert np.all(np.abs(run.tau) <= 1e10)
    # the recorded torque is the one that moved the arm: one semi-implicit Euler step of the
    # closed-form dynamics from each recorded state lands on the next recorded velocity
    for k in range(min(len(run) - 1, 5)):
        q, dq = run.q[k], run.dq[k]
        ddq = np.linalg.solve(_mass(q), run.tau[k] - _bias(q, dq))
        expected = dq + 1e-3 * ddq
        assert np.allclose(run.dq[k + 1], expected, rtol=1e-7,
                           atol=1e-9 * max(1.0, float(np.abs(expected).max())))
