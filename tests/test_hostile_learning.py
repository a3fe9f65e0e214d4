"""A hostile new user of ProMPs, demonstrations and pushes, working from the docs alone.

Two tables. ``REFUSED``: bad input that must raise our own error (``primitives.errors``), with a
message naming the argument and what was wrong. ``ACCEPTED``: awkward but legitimate input
(noisy, irregular, long, a single demonstration, the public LASA recordings) that must give a
correct result, checked against an independent truth (the data's own statistics, F / K).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives import demonstrations as dm
from primitives import promp as pp
from primitives.errors import (
    FileFormatError,
    InvalidParameterError,
    MissingFileError,
    PrimitivesError,
    ShapeError,
    SimulationDiverged,
    UnknownNameError,
)

NAN = float("nan")
T = np.linspace(0.0, 1.0, 100)
Y = np.column_stack([T, T**2])
P2 = pp.ProMP(2, 10)
FITTED = P2.fit([(T, Y), (T, Y + 0.01 * np.sin(3 * T)[:, None])])
P3 = pp.ProMP(3, 5)
ARM = pm.robots.load("planar2")


def _csv(tmp: Path, name: str, text: str) -> Path:
    f = tmp / name
    f.write_text(text)
    return f


def _in(folder: Path, call: Callable[[], object]) -> object:
    with contextlib.chdir(folder):  # MuJoCo writes MUJOCO_LOG.TXT where it runs
        return call()


ROWS: list[tuple[str, Callable[[Path], object], type[Exception], str]] = [
    # getting demonstrations in
    ("fit no demonstrations", lambda _: P2.fit([]), InvalidParameterError,
     r"demos needs at least 1"),
    ("fit NaN sample", lambda _: P2.fit([(T, np.where(T[:, None] > 0.5, NAN, Y))]),
     InvalidParameterError, r"demos\[0\]: positions must be finite"),
    ("fit inf time", lambda _: P2.fit([(np.r_[T[:-1], np.inf], Y)]), InvalidParameterError,
     r"demos\[0\]: times must be finite"),
    ("fit duplicate time stamps", lambda _: P2.fit([(np.r_[T[:50], T[49:-1]], Y)]),
     InvalidParameterError, r"demos\[0\]: times must be strictly increasing"),
    ("fit time running backwards", lambda _: P2.fit([(T[::-1], Y)]), InvalidParameterError,
     r"demos\[0\]: times must be strictly increasing"),
    ("fit one sample", lambda _: P2.fit([(T[:1], Y[:1])]), InvalidParameterError,
     r"demos\[0\]: times needs at least 2"),
    ("fit wrong dimension", lambda _: P2.fit([(T, np.column_stack([Y, T]))]), ShapeError,
     r"demos\[0\] has 3 dimensions; expected 2"),
    ("fit rows != times", lambda _: P2.fit([(T, Y[:-1])]), ShapeError,
     r"demos\[0\]: positions must have shape \(100, n\)"),
    ("fit dimensions disagree", lambda _: pp.ProMP(1, 5).fit([(T, T), (T, Y)]), ShapeError,
     r"demos\[1\] has 2 dimensions"),
    ("fit 2-D time column", lambda _: P2.fit([(T[:, None], Y)]), ShapeError,
     r"demos\[0\]: times must be a 1-D array"),
    ("fit a stacked array", lambda _: P2.fit(np.stack([Y, Y])), InvalidParameterError,
     r"demos must be a sequence"),
    ("fit a string", lambda _: P2.fit("demo.csv"), InvalidParameterError,
     r"demos must be a sequence"),
    ("fit a dict", lambda _: P2.fit({"a": (T, Y)}), InvalidParameterError,
     r"demos must be a sequence"),
    ("fit a triple", lambda _: P2.fit([(T, Y, Y)]), InvalidParameterError,
     r"demos\[0\] must be a Demonstration or a \(t, y\) pair"),
    ("fit method", lambda _: P2.fit([(T, Y)], method="EM"), InvalidParameterError,
     r"method must be one of"),
    ("fit negative ridge", lambda _: P2.fit([(T, Y)], ridge=-1), InvalidParameterError,
     r"ridge must be finite and non-negative"),
    ("fit EM no iterations", lambda _: P2.fit([(T, Y), (T, Y + 1)], method="em", iterations=0),
     InvalidParameterError, r"iterations must be"),
    ("fit EM NaN tol", lambda _: P2.fit([(T, Y), (T, Y + 1)], method="em", tol=NAN),
     InvalidParameterError, r"tol must be finite"),
    # the ProMP's own parameters and queries
    ("ProMP negative duration", lambda _: pp.ProMP(2, duration=-1.0), InvalidParameterError,
     r"duration must be finite and positive"),
    ("with_duration negative", lambda _: FITTED.with_duration(-2.0), InvalidParameterError,
     r"duration must be finite and positive"),
    ("ProMP one basis function", lambda _: pp.ProMP(2, 1), InvalidParameterError,
     r"n_basis must be an integer >= 2"),
    ("ProMP no dimensions", lambda _: pp.ProMP(0), InvalidParameterError, r"n_dims must be"),
    ("ProMP covariance not PSD", lambda _: pp.ProMP(1, 2, covariance=[[1, 0], [0, -1]]),
     InvalidParameterError, r"covariance must be positive semi-definite"),
    ("ProMP covariance asymmetric", lambda _: pp.ProMP(1, 2, covariance=[[1, 2], [0, 1]]),
     InvalidParameterError, r"covariance must be symmetric"),
    ("mean at NaN", lambda _: FITTED.mean(NAN), InvalidParameterError, r"t must be finite"),
    ("mean order 3", lambda _: FITTED.mean(0.5, 3), InvalidParameterError,
     r"order must be 0, 1 or 2"),
    ("sample none", lambda _: FITTED.sample(0, T), InvalidParameterError,
     r"n must be a positive integer"),
    ("sample seed text", lambda _: FITTED.sample(2, T, seed="a"), InvalidParameterError,
     r"seed must be None, an integer or a numpy Generator"),
    # conditioning
    ("condition NaN time", lambda _: FITTED.condition(t=NAN, position=[0, 0]),
     InvalidParameterError, r"t must be finite"),
    ("condition std 0", lambda _: FITTED.condition(t=0.5, position=[0, 0], std=0),
     InvalidParameterError, r"std must be finite and positive"),
    ("condition velocity_std 0",
     lambda _: FITTED.condition(t=0.5, velocity=[0, 0], velocity_std=0),
     InvalidParameterError, r"velocity_std must be finite and positive"),
    ("condition wrong shape", lambda _: FITTED.condition(t=0.5, position=[0, 0, 0]),
     ShapeError, r"position must have shape \(2,\)"),
    ("condition fewer rows than times",
     lambda _: FITTED.condition(t=[0.2, 0.5], position=[[0, 0]]), ShapeError,
     r"position must have shape \(2,\) or \(2, 2\)"),
    ("condition all free", lambda _: FITTED.condition(t=0.5, position=[NAN, NAN]),
     InvalidParameterError, r"every via-point value is NaN"),
    ("condition on nothing", lambda _: FITTED.condition(t=0.5), InvalidParameterError,
     r"give a position, a velocity or both"),
    ("condition no times", lambda _: FITTED.condition(t=[], position=np.zeros((0, 2))),
     InvalidParameterError, r"t needs at least 1"),
    # combining, and the variability-shaped impedance
    ("coactivate other basis", lambda _: pp.coactivate([FITTED, pp.ProMP(2, 5)]), ShapeError,
     r"promps\[1\] .* does not share the basis"),
    ("coactivate negative", lambda _: pp.coactivate([FITTED, FITTED], [-1, 1]),
     InvalidParameterError, r"activations must be 2 finite values >= 0"),
    ("VariabilityImpedance 2-D", lambda _: pp.VariabilityImpedance(FITTED), ShapeError,
     r"promp must have 3 dimensions"),
    ("VariabilityImpedance k_min 0", lambda _: pp.VariabilityImpedance(P3, stiffness=(0, 100)),
     InvalidParameterError, r"0 < k_min <= k_max"),
    ("VariabilityImpedance swapped",
     lambda _: pp.VariabilityImpedance(P3, stiffness=(1000, 100)), InvalidParameterError,
     r"0 < k_min <= k_max"),
    ("VariabilityImpedance t0 text", lambda _: pp.VariabilityImpedance(P3, t0="a"),
     InvalidParameterError, r"t0 must be a real number"),
    ("VariabilityImpedance frame",
     lambda _: ARM.simulation().run(pp.VariabilityImpedance(P3, frame="tool"), 0.01),
     UnknownNameError, r"frame 'tool'"),
    ("ProMP.load not a zip", lambda d: pp.ProMP.load(_csv(d, "x.npz", "text")), FileFormatError,
     r"not a primitives.ProMP file"),
    ("ProMP.load missing", lambda d: pp.ProMP.load(d / "none.npz"), MissingFileError,
     r"no such file"),
    # demonstration helpers
    ("Demonstration velocities", lambda _: dm.Demonstration([0, 1], [0, 1], [[0, 0], [1, 1]]),
     ShapeError, r"velocities must have shape \(2, 1\)"),
    ("retimed negative", lambda _: dm.Demonstration([0, 1], [0, 1]).retimed(0, -1),
     InvalidParameterError, r"duration must be finite and positive"),
    ("retimed start text", lambda _: dm.Demonstration([0, 1], [0, 1]).retimed("0"),
     InvalidParameterError, r"start_time must be a real number"),
    ("select nothing", lambda _: dm.Demonstration([0, 1], [0, 1]).select([]),
     InvalidParameterError, r"times needs at least 2"),
    ("resample one sample", lambda _: dm.resample((T, Y), n_samples=1), InvalidParameterError,
     r"n_samples must be an integer >= 2"),
    ("resample NaN times", lambda _: dm.resample((T, Y), [0, NAN]), InvalidParameterError,
     r"times must be finite"),
    ("trim a rest", lambda _: dm.trim_rest((T, np.ones((100, 2)))), InvalidParameterError,
     r"never moves faster than"),
    ("trim negative margin", lambda _: dm.trim_rest((T, Y), margin=-1), InvalidParameterError,
     r"margin must be finite and non-negative"),
    ("stack nothing", lambda _: dm.stack([]), InvalidParameterError, r"demos needs at least 1"),
    ("lasa unknown shape", lambda _: dm.lasa("Circle"), UnknownNameError,
     r"unknown LASA shape 'Circle'; available: \['Angle'"),
    ("lasa unit", lambda _: dm.lasa("Angle", units="cm"), UnknownNameError, r"unit 'cm'"),
    ("read_csv missing", lambda d: dm.read_csv(d / "none.csv"), MissingFileError,
     r"no such file"),
    ("read_csv NaN", lambda d: dm.read_csv(_csv(d, "a.csv", "t,x\n0,1\n1,nan\n")),
     FileFormatError, r"positions must be finite"),
    ("read_csv duplicate times", lambda d: dm.read_csv(_csv(d, "a.csv", "t,x\n0,1\n0,2\n1,3\n")),
     FileFormatError, r"times must be strictly increasing"),
    ("read_csv time_scale 0",
     lambda d: dm.read_csv(_csv(d, "a.csv", "t,x\n0,1\n1,2\n"), time_scale=0),
     InvalidParameterError, r"time_scale must be finite and positive"),
    ("read_csv unknown column",
     lambda d: dm.read_csv(_csv(d, "a.csv", "t,x\n0,1\n1,2\n"), columns=["z"]),
     UnknownNameError, r"column 'z'; available: \['t', 'x'\]"),
    # pushes
    ("push unknown frame", lambda _: ARM.simulation().push("tool", [0, 0, 1], 0, 1),
     UnknownNameError, r"frame 'tool'"),
    ("push t1 < t0", lambda _: ARM.simulation().push("ee", [0, 0, 1], 1, 0.5),
     InvalidParameterError, r"t1 \(0.5\) must be after t0 \(1.0\)"),
    ("push t1 = t0", lambda _: ARM.simulation().push("ee", [0, 0, 1], 1, 1),
     InvalidParameterError, r"t1 \(1.0\) must be after t0"),
    ("push negative t0", lambda _: ARM.simulation().push("ee", [0, 0, 1], -1, 1),
     InvalidParameterError, r"t0 must be finite and non-negative"),
    ("push NaN t0", lambda _: ARM.simulation().push("ee", [0, 0, 1], NAN, 1),
     InvalidParameterError, r"t0 must be finite"),
    ("push force shape", lambda _: ARM.simulation().push("ee", [0, 1], 0, 1), ShapeError,
     r"force must have shape \(3,\)"),
    ("push NaN force", lambda _: ARM.simulation().push("ee", [0, NAN, 1], 0, 1),
     InvalidParameterError, r"force must be finite"),
    ("push torque shape", lambda _: ARM.simulation().push("ee", [0, 0, 1], 0, 1, torque=[1]),
     ShapeError, r"torque must have shape \(3,\)"),
    ("push the world", lambda _: ARM.simulation().push("world", [0, 0, 1], 0, 1),
     InvalidParameterError, r"frame 'world' is fixed in the world"),
    ("push hard enough to diverge",
     lambda d: _in(d, lambda: ARM.simulation().push("ee", [0, 1e9, 0], 0, 1).run(
         pm.eda.JointDamping(1.0), 0.5)),
     SimulationDiverged, r"diverged at t = 0.0010 s"),
]


@pytest.mark.parametrize(("call", "error", "pattern"), [r[1:] for r in ROWS],
                         ids=[r[0] for r in ROWS])
def test_bad_input_is_refused_with_our_error(call: Callable[[Path], object],
                                              error: type[Exception], pattern: str,
                                              tmp_path: Path) -> None:
    with pytest.raises(error, match=pattern) as info:
        call(tmp_path)
    assert isinstance(info.value, PrimitivesError)


# --- awkward but legitimate input: a correct result ------------------------------------------
def _noisy_irregular(rng: np.random.Generator, n: int, m: int, noise: float) -> list:
    demos = []
    for _ in range(n):
        dur = 1.0 + 0.2 * rng.random()
        t = np.sort(np.r_[0.0, rng.uniform(0.0, dur, m - 2), dur])
        s = t / dur
        y = np.column_stack([np.sin(np.pi * s), s**2]) + noise * rng.standard_normal((m, 2))
        demos.append((t, y))
    return demos


def test_one_demonstration_gives_its_own_shape_and_no_spread() -> None:
    p = P2.fit([(T, Y)])
    assert np.allclose(p.mean(T), Y, atol=2e-3)  # 10 Gaussians follow t and t^2
    assert np.all(p.std(T) < 1e-4 * np.ptp(Y, axis=0))


def test_two_samples_and_more_basis_functions_than_samples_stay_finite_and_bounded() -> None:
    p = P2.fit([(T[[0, -1]], Y[[0, -1]])])
    m = p.mean(np.linspace(0, 1, 51))
    assert np.isfinite(m).all() and m.min() >= -1e-6 and m.max() <= 1 + 1e-6


def test_noisy_irregular_long_demonstrations_give_the_generating_mean() -> None:
    rng = np.random.default_rng(3)
    demos = _noisy_irregular(rng, 6, 20_000, 2e-3)  # long, irregular, 2 mm of noise
    p = pp.ProMP(2, 15).fit(demos)
    s = np.linspace(0, 1, 41)
    truth = np.column_stack([np.sin(np.pi * s), s**2])
    assert np.abs(p.mean(s * p.duration) - truth).max() < 5e-3
    assert np.allclose(np.sqrt(p.noise), 2e-3, rtol=0.1)  # the residual is the sensor noise


def test_lasa_demonstrations_the_mean_and_spread_match_the_recordings() -> None:
    demos = dm.lasa("Angle")
    p = pp.ProMP(2, 25).fit(demos)
    s = np.linspace(0.05, 0.95, 19)
    samples = np.stack([dm.resample(d.normalized(), s).positions for d in demos])
    assert np.abs(p.mean(s * p.duration) - samples.mean(axis=0)).max() < 1.5e-3  # 3 % of 5 cm
    ratio = p.std(s * p.duration) / samples.std(axis=0, ddof=1)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.15)


def test_a_via_point_at_the_ends_of_the_range_is_met() -> None:
    rng = np.random.default_rng(5)
    p = pp.ProMP(2, 12).fit([(T, Y + 0.05 * rng.standard_normal(2)) for _ in range(6)])
    for tv in (0.0, p.duration):
        new = p.condition(t=tv, position=[0.3, 0.7], std=1e-4)
        assert np.allclose(new.mean(tv), [0.3, 0.7], atol=1e-3)


def test_a_via_point_after_the_end_constrains_the_held_end_position() -> None:
    rng = np.random.default_rng(6)
    p = pp.ProMP(2, 12).fit([(T, Y + 0.05 * rng.standard_normal(2)) for _ in range(6)])
    late = p.condition(t=5.0, position=[0.3, 0.7], std=1e-3)  # held after the end
    end = p.condition(t=p.duration, position=[0.3, 0.7], std=1e-3)
    assert np.allclose(late.weight_mean, end.weight_mean)
    assert np.allclose(late.mean(p.duration), [0.3, 0.7], atol=3e-3)


def test_a_velocity_after_the_end_cannot_be_met_and_says_so() -> None:
    with pytest.warns(pp.ConditioningWarning, match=r"misses a via-point value"):
        FITTED.condition(t=5.0, velocity=[1.0, 0.0], std=1e-3)


def test_a_via_point_the_demonstrations_rule_out_warns_instead_of_silently_missing() -> None:
    # both demonstrations start exactly at (0, 0): the prior there is nearly certain
    with pytest.warns(pp.ConditioningWarning, match=r"misses a via-point value by"):
        new = FITTED.condition(t=0.0, position=[0.3, 0.7], std=1e-4)
    assert np.abs(new.mean(0.0)).max() < 0.01  # the Gaussian answer: it stays at the prior


def test_a_push_after_the_run_ends_does_nothing_and_is_recorded_as_zero() -> None:
    hold = pm.eda.JointImpedance(50, 5, virtual=[0.3, 0.5])
    run = ARM.simulation().push("ee", [0, 5, 0], 5, 6).run(hold, 0.3, q=[0.3, 0.5])
    plain = ARM.simulation().run(hold, 0.3, q=[0.3, 0.5])
    assert np.array_equal(run.q, plain.q) and not run.signals["push_force"].any()
