"""Results: saved atomically without pickle, and a killed run resumes to the same numbers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from learn_support import small_task

import primitives as pm
from primitives.errors import FileFormatError, InvalidParameterError


class _Killed(BaseException):
    """Stands for SIGKILL / Ctrl-C: not an Exception, so nothing in the library catches it."""


@pytest.mark.parametrize("method", ["pibb", "pi2", "cma"])
def test_resume_after_a_kill_equals_the_uninterrupted_run(tmp_path: Path, method: str) -> None:
    base = small_task()
    steps = method == "pi2"

    def cost(run):
        c = np.sum((run.p - base.policy.goal) ** 2, axis=1) * 1e-3
        return c if steps else c.sum()

    task = pm.learn.Task(base.robot, base.policy, cost, base.duration, q=base.q)
    full = pm.learn.optimize(task, method, updates=4, samples=4, seed=2)
    calls = {"n": 0}

    def dying(run):
        calls["n"] += 1
        if calls["n"] > 12:  # inside update 2 (5 episodes per update)
            raise _Killed
        return cost(run)

    killed = pm.learn.Task(base.robot, base.policy, dying, base.duration, q=base.q)
    path = tmp_path / "run.learn.npz"
    with pytest.raises(_Killed):
        pm.learn.optimize(killed, method, updates=4, samples=4, seed=2, resume=path)
    partial = pm.learn.LearningResult.load(path)
    assert partial.updates == 2 and not partial.complete
    resumed = pm.learn.optimize(task, method, updates=4, samples=4, seed=2, resume=path)
    assert np.array_equal(resumed.costs, full.costs)
    assert np.array_equal(resumed.parameters, full.parameters)
    assert np.array_equal(resumed.rollout_costs, full.rollout_costs)
    again = pm.learn.LearningResult.load(path, policy=task.policy)
    assert again.complete and np.array_equal(again.costs, full.costs)
    assert np.array_equal(again.policy.parameters, task.policy.with_parameters(
        full.parameters[-1]).parameters)


def test_resume_refuses_a_checkpoint_of_another_run(tmp_path: Path) -> None:
    task = small_task()
    path = tmp_path / "a.npz"
    pm.learn.optimize(task, "pibb", updates=1, samples=3, seed=0, resume=path)
    with pytest.raises(InvalidParameterError, match="seed"):
        pm.learn.optimize(task, "pibb", updates=2, samples=3, seed=1, resume=path)


def test_a_result_file_is_plain_npz_and_other_files_are_refused(tmp_path: Path) -> None:
    r = pm.learn.optimize(small_task(), "pibb", updates=1, samples=3, seed=0)
    path = r.save(tmp_path / "r.npz")
    with np.load(path, allow_pickle=False) as f:  # nothing pickled
        assert f["costs"].shape == (2,)
    other = tmp_path / "x.npz"
    np.savez(other, a=np.ones(2))
    with pytest.raises(FileFormatError):
        pm.learn.LearningResult.load(other)
    assert r.plot() is not None


def test_resuming_onto_another_task_is_refused(tmp_path: Path) -> None:
    base = small_task()
    path = tmp_path / "run.learn.npz"
    pm.learn.optimize(base, "pibb", updates=2, samples=4, seed=3, resume=path)
    other = pm.learn.Task(base.robot, base.policy, lambda run: 2.0 * base.cost(run),
                          base.duration, q=base.q)  # another cost, same policy and samples
    with pytest.raises(pm.errors.InvalidParameterError, match="resume: the initial mean costs"):
        pm.learn.optimize(other, "pibb", updates=4, samples=4, seed=3, resume=path)
    native = pm.learn.Task(base.robot, base.policy, base.cost, base.duration, q=base.q,
                           engine="native")  # the same task on the other engine: accepted
    done = pm.learn.optimize(native, "pibb", updates=3, samples=4, seed=3, resume=path)
    assert done.updates == 3
