"""One DMP from several demonstrations: time normalisation, alignment, per-demo residuals."""

from __future__ import annotations

import numpy as np
import pytest
from several_demos_support import via_point_demos

import primitives as pm
from primitives.dmp import DMP
from primitives.dmp.alignment import dtw_path
from primitives.errors import InvalidParameterError, ShapeError


def test_one_dmp_from_the_docs_eight_demonstrations_meets_their_mean_via_point():
    demos, vias = via_point_demos()

    dmp = pm.dmp.DMP.discrete(n_dims=2).fit_many(demos)
    ref = dmp.rollout(np.linspace(0, 1, 501), start=[0, 0], goal=[1, 0], tau=1.0)
    assert np.isfinite(ref.position(ref.times)).all()
    assert np.allclose(ref.position(0.5), np.mean(vias, axis=0), atol=0.01)
    assert dmp.fit_report.per_demonstration.shape == (8, 2)


def minimum_jerk(u):
    return 10 * u**3 - 15 * u**4 + 6 * u**5


def test_same_shape_at_different_paces_is_learned_exactly():
    # closed form: three recordings of one minimum-jerk reach, 0.8, 1 and 1.5 s long
    demos = []
    for T, m in ((0.8, 150), (1.0, 200), (1.5, 333)):
        t = np.linspace(0, T, m) + 3.0          # time stamps need not start at 0
        demos.append((t, np.column_stack([minimum_jerk((t - 3.0) / T), 2 - minimum_jerk(
            (t - 3.0) / T)])))
    dmp = DMP.discrete(2).fit_many(demos)
    assert dmp.tau == pytest.approx(np.mean([0.8, 1.0, 1.5]))
    u = np.linspace(0, 1, 101)
    r = dmp.rollout(u * 2.0, tau=2.0)
    assert np.abs(r.position(u * 2.0)[:, 0] - minimum_jerk(u)).max() < 1e-4
    assert np.all(dmp.fit_report.per_demonstration < 1e-4)


def test_per_demonstration_residual_singles_out_the_odd_one():
    rng = np.random.default_rng(2)
    demos = []
    for k in range(5):
        t = np.sort(rng.uniform(0, 1, 200))
        t[0], t[-1] = 0, 1
        y = minimum_jerk(t) + (0.2 * np.sin(2 * np.pi * t) if k == 3 else 0.0)
        demos.append((t, y[:, None]))
    rep = DMP.discrete(1).fit_many(demos).fit_report
    assert int(np.argmax(rep.per_demonstration[:, 0])) == 3


def test_dtw_alignment_recovers_the_shape_of_demonstrations_with_different_timing():
    rng = np.random.default_rng(4)
    t = np.linspace(0, 1, 300)
    shape = lambda s: np.column_stack([np.sin(np.pi * s) ** 2, minimum_jerk(s)])  # noqa: E731
    demos = []
    for p in (0.6, 0.8, 1.0, 1.25, 1.6):           # the same path, warped timing
        s = minimum_jerk(t ** p) if p != 1.0 else minimum_jerk(t)
        demos.append((t, shape(s) + 1e-4 * rng.standard_normal((t.size, 2))))
    plain = DMP.discrete(2, n_basis=30).fit_many(demos)
    aligned = DMP.discrete(2, n_basis=30).fit_many(demos, align="dtw")
    # the reference (median path length ~ p = 1) is reproduced far better once aligned
    truth = shape(minimum_jerk(t))
    e_plain = np.abs(plain.rollout(t, tau=1.0).position(t) - truth).max()
    e_aligned = np.abs(aligned.rollout(t, tau=1.0).position(t) - truth).max()
    assert e_aligned < 0.3 * e_plain
    assert aligned.fit_report.per_demonstration.max() < plain.fit_report.per_demonstration.max()


def test_dtw_path_of_a_shifted_copy_matches_the_closed_form():
    a = np.arange(10.0)[:, None]
    b = np.concatenate([[0.0, 0.0, 0.0], np.arange(10.0)])[:, None]
    i, j = dtw_path(a, b)
    assert np.all(a[i] == b[j])                   # a perfect matching exists: cost 0
    assert (i[0], j[0], i[-1], j[-1]) == (0, 0, 9, 12)


def test_fit_many_rejects_bad_demonstrations_by_index():
    t = np.linspace(0, 1, 50)
    with pytest.raises(ShapeError, match=r"demos\[1\]"):
        DMP.discrete(2).fit_many([(t, np.zeros((50, 2))), (t, np.zeros((50, 3)))])
    with pytest.raises(InvalidParameterError, match="align"):
        DMP.discrete(1).fit_many([(t, t)], align="soft")
    with pytest.raises(InvalidParameterError, match="rhythmic"):
        DMP.rhythmic(1).fit_many([(t, t)])

