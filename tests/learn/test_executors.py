"""Executors: order, failures reported per rollout, dead workers, identical results."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from learn_support import small_task

import primitives as pm
from primitives.errors import UnknownNameError
from primitives.learn.executors import (
    BATCH_SHARE,
    ProcessExecutor,
    SequentialExecutor,
    as_executor,
    batch_sizes,
)


def _square_or_fail(x: int) -> int:
    if x % 3 == 2:
        raise ValueError(f"bad item {x}")
    return x * x


@pytest.mark.parametrize("make", [SequentialExecutor, lambda: ProcessExecutor(2)])
def test_results_come_in_order_and_a_failure_stops_no_other(make) -> None:
    with make() as ex:
        out = ex.map(_square_or_fail, list(range(9)), batch=2)
    assert [o.value for o in out] == [x * x if x % 3 != 2 else None for x in range(9)]
    assert [o.error for o in out if o.error] == [f"ValueError: bad item {x}" for x in (2, 5, 8)]


def test_a_lambda_travels_to_worker_processes() -> None:
    offset = 10
    with ProcessExecutor(2) as ex:
        assert [o.value for o in ex.map(lambda x: x + offset, [1, 2, 3])] == [11, 12, 13]


class _Logged:
    """Adds ``offset``; every unpickling appends a line to ``log`` (a file)."""

    def __init__(self, log: str, offset: int) -> None:
        self.log, self.offset = log, offset

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        with open(self.log, "a") as f:
            f.write(f"{os.getpid()}\n")

    def __call__(self, x: int) -> int:
        return x + self.offset


def test_workers_unpickle_an_unchanged_function_once_and_a_changed_one_again(tmp_path) -> None:
    log = tmp_path / "loads"
    with ProcessExecutor(2) as ex:
        fn = _Logged(str(log), 10)
        for _ in range(3):
            assert [o.value for o in ex.map(fn, list(range(8)), batch=1)] == list(range(10, 18))
        loads = log.read_text().split()
        assert 1 <= len(loads) <= 2 and len(set(loads)) == len(loads)  # once per worker
        fn.offset = 20  # the same object, changed: sent and unpickled again, never stale
        assert [o.value for o in ex.map(fn, list(range(8)), batch=1)] == list(range(20, 28))
    assert len(log.read_text().split()) > len(loads)


@pytest.mark.parametrize("make", [SequentialExecutor, lambda: ProcessExecutor(1)])
def test_batch_must_be_a_positive_integer(make) -> None:
    with make() as ex:
        for bad in (0, 1.5, True):
            with pytest.raises(pm.errors.InvalidParameterError, match="batch"):
                ex.map(abs, [1], batch=bad)


@pytest.mark.parametrize("n", [0, 1, 2, 7, 24, 100, 1001, 10**18 + 3])
@pytest.mark.parametrize("workers", [1, 2, 3, 8])
def test_default_batches_shrink_to_single_items_and_cover_every_item(n, workers) -> None:
    sizes = batch_sizes(n, workers)
    assert sum(sizes) == n and all(s >= 1 for s in sizes)
    assert sizes == sorted(sizes, reverse=True)  # large first, few calls shipped
    if n >= BATCH_SHARE * workers:  # the workers finish on single items, not on a big batch
        assert sizes[-workers:] == [1] * workers
    # what is left shrinks by a factor (1 - 1/share) a batch until below share, then one a
    # batch: few calls for many items, not one per item
    share = BATCH_SHARE * workers
    assert len(sizes) <= share * np.log(max(n / share, 1.0)) + share + 1


def test_default_batches_of_small_maps_worked_by_hand() -> None:
    # each batch a quarter (2 workers), a half (1) or a sixth (3) of what is left, rounded up
    assert BATCH_SHARE == 2
    assert batch_sizes(24, 2) == [6, 5, 4, 3, 2, 1, 1, 1, 1]
    assert batch_sizes(7, 1) == [4, 2, 1]
    assert batch_sizes(10, 3) == [2, 2, 1, 1, 1, 1, 1, 1]
    assert batch_sizes(0, 2) == [] and batch_sizes(1, 8) == [1]


def test_a_given_batch_size_splits_evenly_with_the_rest_last() -> None:
    assert batch_sizes(9, 2, 2) == [2, 2, 2, 2, 1]
    assert batch_sizes(4, 8, 10) == [4]
    with pytest.raises(pm.errors.InvalidParameterError, match="batch"):
        batch_sizes(4, 2, 0)


def test_default_batches_keep_the_order_of_many_items_on_processes() -> None:
    with ProcessExecutor(2) as ex:
        out = ex.map(_square_or_fail, list(range(50)))
    assert [o.value for o in out] == [x * x if x % 3 != 2 else None for x in range(50)]


def _die_once(arg: tuple[str, int]) -> int:
    marker, x = arg
    if x == 3 and not Path(marker).exists():
        Path(marker).touch()
        os._exit(1)  # the worker process dies
    return x


def _die_always(x: int) -> int:
    if x == 1:
        os._exit(1)
    return x


def test_a_dead_worker_is_retried_once(tmp_path: Path) -> None:
    marker = str(tmp_path / "died")
    with ProcessExecutor(2) as ex:
        out = ex.map(_die_once, [(marker, x) for x in range(6)], batch=2)
        assert [o.value for o in out] == list(range(6))
        again = ex.map(_die_always, [0, 1, 2, 3], batch=2)
    assert again[1].error == "the worker process died twice"
    assert again[2].value == 2 and again[3].value == 3


def test_executor_names() -> None:
    assert isinstance(as_executor("sequential")[0], SequentialExecutor)
    with pytest.raises(UnknownNameError, match="processes"):
        as_executor("threads")


def test_processes_give_bit_identical_costs_to_sequential_under_disturbances() -> None:
    task = small_task(disturbed=True)
    a = pm.learn.optimize(task, "pibb", updates=2, samples=4, seed=5, executor="sequential")
    b = pm.learn.optimize(task, "pibb", updates=2, samples=4, seed=5,
                          executor=ProcessExecutor(2))
    assert np.array_equal(a.rollout_costs, b.rollout_costs)
    assert np.array_equal(a.costs, b.costs)
    assert np.array_equal(a.parameters, b.parameters)
    # common random numbers: the samples of one update met the same disturbances, and the
    # disturbances matter (another seed, other draws, other costs)
    c = pm.learn.optimize(task, "pibb", updates=1, samples=4, seed=6)
    assert not np.array_equal(a.costs[:1], c.costs[:1])


def test_a_diverging_rollout_costs_inf_and_is_reported_with_its_parameters() -> None:
    task = small_task(cost=lambda run: 1.0 / 0.0 if run.p[-1, 0] > -10 else 0.0)
    r = pm.learn.optimize(task, "pibb", updates=1, samples=3, seed=0,
                          executor=ProcessExecutor(2))
    assert np.all(np.isinf(r.rollout_costs))
    assert len(r.failures) == 3 + 2  # every sample, and the mean before and after
    f = r.failures[1]
    assert f.update == 0 and f.sample == 0
    assert np.array_equal(f.parameters, r.samples[0, 0])
    assert "ZeroDivisionError" in f.message


class _Heavy:
    """A function carrying 4 MB, as a task on an arm of one's own carries its models."""

    def __init__(self) -> None:
        self.data = np.arange(500_000, dtype=float)

    def __call__(self, x: int) -> float:
        return float(self.data[x])


def test_a_heavy_function_is_shipped_about_once_per_worker_not_per_batch(tmp_path) -> None:
    fn = _Heavy()
    with ProcessExecutor(2) as ex:
        ex._pool = ex._new_pool()
        sent = []
        submit = ex._pool.submit

        def spy(f, digest, payload, items):  # what goes down the pipes, per batch
            sent.append(payload is not None)
            return submit(f, digest, payload, items)

        ex._pool.submit = spy
        out = ex.map(fn, list(range(40)), batch=2)  # 20 batches
        assert [o.value for o in out] == [float(x) for x in range(40)]
        first = sum(sent)
        assert len(sent) >= 20 and first <= 4  # the first batch of each worker, and a resend
        sent.clear()
        out = ex.map(fn, list(range(40, 60)), batch=2)  # held by both workers now: never sent
        assert [o.value for o in out] == [float(x) for x in range(40, 60)]
        assert sum(sent) == 0
        # a worker replaced after a death gets the function when it asks (the map completes)
        marker = str(tmp_path / "died")
        ex.map(_die_once, [(marker, x) for x in range(6)], batch=2)
        assert [o.value for o in ex.map(fn, [7, 8, 9], batch=1)] == [7.0, 8.0, 9.0]
        # a function the workers evicted (they keep the last few) is sent again when asked for
        others = [_Heavy() for _ in range(5)]
        for k, g in enumerate(others):
            g.data = g.data + k + 1  # five other functions, each its own bytes
            ex.map(g, [0, 1], batch=1)
        assert [o.value for o in ex.map(fn, [3, 4], batch=1)] == [3.0, 4.0]


def _die_on_one(x: int) -> int:
    if x == 1:
        os._exit(1)
    return x


def test_a_worker_death_is_reported_on_its_own_batch_only_and_the_pool_recovers() -> None:
    with ProcessExecutor(2) as ex:
        for _ in range(5):  # a death while other batches are under way, or being sent
            out = ex.map(_die_on_one, list(range(8)), batch=1)
            assert [i for i, o in enumerate(out) if o.error] == [1]
            assert out[1].error == "the worker process died twice"
            assert [o.value for i, o in enumerate(out) if i != 1] == [0, 2, 3, 4, 5, 6, 7]
        assert [o.value for o in ex.map(abs, [-1, -2])] == [1, 2]  # the executor still works
