"""The sweep helper and the ``primitives learn`` command."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from learn_support import small_task

import primitives as pm
from primitives.errors import InvalidParameterError


def test_grid_sweep_of_the_stiffness_finds_the_best_gain_on_the_real_arm() -> None:
    task = small_task()
    theta = task.policy.parameters
    n_w = task.policy.virtual.weights.size

    def score(k: float) -> float:
        th = theta.copy()
        th[n_w:] = np.log(k)
        return task.evaluate(th).cost

    grid = [30.0, 300.0, 900.0]
    r = pm.learn.sweep(score, {"k": grid}, executor="processes")
    assert [p["k"] for p in r.points] == grid
    assert list(r.values) == [score(k) for k in grid]  # processes == here, in order
    assert r.best == {"k": grid[int(np.argmin(r.values))]}


def test_random_sweep_is_seeded_and_reports_errors() -> None:
    def f(a: float, b: str) -> float:
        if b == "bad":
            raise ValueError("no")
        return a

    r1 = pm.learn.sweep(f, space={"a": (0.0, 1.0), "b": ["ok", "bad"]}, samples=12, seed=3)
    r2 = pm.learn.sweep(f, space={"a": (0.0, 1.0), "b": ["ok", "bad"]}, samples=12, seed=3)
    assert r1.points == r2.points
    assert all((e is None) == (p["b"] == "ok") for p, e in zip(r1.points, r1.errors))
    assert all(0.0 <= p["a"] <= 1.0 for p in r1.points)
    with pytest.raises(InvalidParameterError, match="either grid"):
        pm.learn.sweep(f)


def test_learn_command_writes_the_result_and_the_figure(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "primitives", "learn", "reach", "--updates",
                           "1", "--samples", "2", "--executor", "sequential", "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "reach: cost" in done.stdout
    r = pm.learn.LearningResult.load(tmp_path / "reach.learn.npz")
    assert r.updates == 1 and r.complete
    assert (tmp_path / "reach.png").stat().st_size > 10_000


def test_learn_command_on_the_native_engine_learns_what_the_python_engine_learns(
        tmp_path: Path) -> None:
    pytest.importorskip("numba", reason="the native engine needs numba (the dev extra has it)")
    costs = {}
    for engine in ("python", "native"):
        out = tmp_path / engine
        done = subprocess.run([sys.executable, "-m", "primitives", "learn", "reach", "--updates",
                               "2", "--samples", "3", "--executor", "sequential", "--engine",
                               engine, "--no-figures", "--out", str(out)],
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        costs[engine] = pm.learn.LearningResult.load(out / "reach.learn.npz").rollout_costs
    np.testing.assert_allclose(costs["native"], costs["python"], rtol=1e-9)
