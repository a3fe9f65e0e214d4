"""Executors: where rollouts run. One interface, three implementations.

Every executor maps a function over items and returns one :class:`Outcome` per item, **in
submission order**; an item whose call raises gets an outcome with the error, and the others go
on. Items are sent in batches (several per worker call: a call of a few milliseconds would cost
more to ship than to run), which workers take as they become free. By default the batches
shrink as the map goes on (guided scheduling): each takes ``1 / (BATCH_SHARE * workers)`` of the
items not yet sent, at least one. The first batches are large, so few calls are shipped; the
last hold one item each, so the workers finish together instead of one waiting for the other's
last batch (``benchmarks/bench_learn.py`` measures it on the docs' 1.5 s episodes: two workers
sat idle, shipping included, for 1.4 % to 10 % of a map with equal batches of a quarter of
each worker's share, 1.2 % to 4.1 % with these, over every full run of two days). On a shared
machine, a worker that is descheduled for a while takes fewer batches.

The function and its items travel by value (cloudpickle), so a lambda or a function defined in
a notebook works; a :class:`~primitives.learn.Task` sends a loaded robot by its name and an
arm of one's own whole. The pickled function is keyed by a hash of its bytes: each worker
unpickles it once and keeps it across batches and maps until the function changes; the process
pool sends it with about one batch per worker, and not again while its workers hold it (Ray
keeps its object reference, so an unchanged function is not even sent again). Nothing a
worker does depends on which worker it is, so every executor returns the numbers the
sequential one returns, bit for bit.

* :class:`SequentialExecutor`: in this process, one after another.
* :class:`ProcessExecutor`: local processes (:mod:`concurrent.futures`; forked on Linux, so
  they start with everything imported; spawned elsewhere, where a script needs the
  ``if __name__ == "__main__":`` guard). A worker that dies is replaced and the batches under
  way are retried; a batch that kills its worker again is reported, the others are not.
* :class:`RayExecutor`: Ray tasks (``pip install primitives[ray]``). Call ``ray.init`` yourself
  (``ray.init(address="auto")`` on a cluster), or set ``RAY_ADDRESS``; otherwise a local Ray is
  started. Ray retries a task whose worker died once (``max_retries=1``).
"""

from __future__ import annotations

import abc
import hashlib
import os
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import InvalidParameterError, UnknownNameError

__all__ = ["Outcome", "Executor", "SequentialExecutor", "ProcessExecutor", "RayExecutor",
           "as_executor", "BATCH_SHARE", "batch_sizes"]

#: A default batch takes ``1 / (BATCH_SHARE * workers)`` of the items not yet sent (at least one).
BATCH_SHARE = 2
#: Unpickled functions a worker keeps (the least recently used goes first).
_CACHE_SIZE = 4


@dataclass(frozen=True)
class Outcome:
    """The result of one item: ``value``, or ``error`` (a message) when the call raised."""

    value: Any = None
    error: str | None = None


def _dumps(obj: Any) -> tuple[str, bytes]:
    """The function pickled by value, and a digest of those bytes (its key in the workers)."""
    try:
        import cloudpickle
    except ImportError:  # pragma: no cover - ray and most scientific stacks bring it
        import pickle

        payload = pickle.dumps(obj)
    else:
        payload = cloudpickle.dumps(obj)
    return hashlib.blake2b(payload, digest_size=16).hexdigest(), payload


# In each worker process: digest -> unpickled function, most recently used last.
_FUNCTIONS: OrderedDict[str, Callable[[Any], Any]] = OrderedDict()


def _function(digest: str, payload: bytes) -> Callable[[Any], Any]:
    """The function of ``payload``, unpickled once per worker process and kept."""
    import pickle

    function = _FUNCTIONS.get(digest)
    if function is None:
        function = pickle.loads(payload)  # noqa: S301 - our own payload, sent by this library
        _FUNCTIONS[digest] = function
        while len(_FUNCTIONS) > _CACHE_SIZE:
            _FUNCTIONS.popitem(last=False)
    else:
        _FUNCTIONS.move_to_end(digest)
    return function


#: What a worker returns for a batch sent without the function it does not hold.
_MISSING = "the worker does not hold this function"


def _run_batch(digest: str, payload: bytes | None, items: Sequence[Any]
               ) -> list[Outcome] | str:
    """Run in a worker: call the function on each item, catching each item's error.

    ``payload`` None: the function of ``digest`` is already held here; :data:`_MISSING` is
    returned when it is not (a worker that replaced one that died, or one that never took a
    batch of this function), and the batch is sent again with the payload.
    """
    if payload is None and digest not in _FUNCTIONS:
        return _MISSING
    return _call_each(_function(digest, payload), items)  # type: ignore[arg-type]


def _call_each(function: Callable[[Any], Any], items: Sequence[Any]) -> list[Outcome]:
    out = []
    for item in items:
        try:
            out.append(Outcome(function(item)))
        except Exception as exc:  # noqa: BLE001 - reported per item, the batch goes on
            out.append(Outcome(None, f"{type(exc).__name__}: {exc}"))
    return out


def _check_batch(batch: int | None) -> None:
    if batch is not None and (isinstance(batch, bool) or not isinstance(batch, int)
                              or batch < 1):
        raise InvalidParameterError(f"batch must be a positive integer; got {batch!r}")


def batch_sizes(n: int, workers: int, batch: int | None = None) -> list[int]:
    """How ``n`` items are split into worker calls, in the order they are sent.

    Parameters
    ----------
    n : int
        Number of items.
    workers : int
        Number of workers taking batches.
    batch : int, optional
        Items per call; the last call takes what remains. By default the batches shrink
        (guided scheduling): each takes ``ceil(r / (BATCH_SHARE * workers))`` of the ``r`` items
        not yet sent, so 24 items on 2 workers go as 6, 5, 4, 3, 2, 1, 1, 1, 1.

    Returns
    -------
    list of int
        The batch sizes; they sum to ``n``.
    """
    _check_batch(batch)
    if batch is not None:
        return [min(batch, n - i) for i in range(0, n, batch)]
    share = BATCH_SHARE * max(int(workers), 1)
    sizes: list[int] = []
    left = n
    while left > 0:
        sizes.append(max(1, -(-left // share)))  # ceil in integers: exact for any n
        left -= sizes[-1]
    return sizes


def _batches(n: int, workers: int, batch: int | None) -> list[slice]:
    out, start = [], 0
    for size in batch_sizes(n, workers, batch):
        out.append(slice(start, start + size))
        start += size
    return out


class Executor(abc.ABC):
    """Runs ``function(item)`` for many items; results in submission order.

    Use as a context manager (or call :meth:`close`) to release workers.
    """

    name: str = "executor"
    workers: int = 1

    @abc.abstractmethod
    def map(self, function: Callable[[Any], Any], items: Sequence[Any], *,
            batch: int | None = None) -> list[Outcome]:
        """One outcome per item, in order; ``batch`` items per worker call.

        By default the batches shrink as the map goes on (guided scheduling: see
        ``primitives.learn.executors.batch_sizes``).
        """

    def close(self) -> None:  # noqa: B027 - an optional hook, not abstract
        """Release the workers (nothing to do by default)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"{type(self).__name__}(workers={self.workers})"


class SequentialExecutor(Executor):
    """Everything in this process, one item after another."""

    name = "sequential"

    def map(self, function: Callable[[Any], Any], items: Sequence[Any], *,
            batch: int | None = None) -> list[Outcome]:
        """Call the function on each item in turn."""
        _check_batch(batch)
        return _call_each(function, list(items))


class ProcessExecutor(Executor):
    """Local worker processes through ``concurrent.futures.ProcessPoolExecutor``.

    Parameters
    ----------
    workers : int, optional
        Number of processes; the number of CPUs available to this process by default.
    """

    name = "processes"

    def __init__(self, workers: int | None = None) -> None:
        n = workers if workers is not None else len(os.sched_getaffinity(0)) \
            if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InvalidParameterError(f"workers must be a positive integer; got {workers!r}")
        self.workers = n
        self._pool: Any = None
        self._held: set[str] = set()  # digests of functions every worker has been sent

    def _new_pool(self) -> Any:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # fork where there is one (Linux): workers start at once with everything imported, and
        # a script need not guard its body with ``if __name__ == "__main__"`` (spawn and the
        # fork server run the main module again in every worker). Elsewhere: spawn.
        method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
        return ProcessPoolExecutor(max_workers=self.workers,
                                   mp_context=multiprocessing.get_context(method))

    def map(self, function: Callable[[Any], Any], items: Sequence[Any], *,
            batch: int | None = None) -> list[Outcome]:
        """Send batches to the pool; the batches of a pool whose worker died are retried.

        A worker that dies breaks the whole pool, so every batch still under way is sent again
        to a new one. If the pool breaks a second time, the remaining batches run one at a
        time, and a batch that kills its worker alone is reported as "the worker process died
        twice" (the other batches' items are not: they were only under way when it died).

        The pickled function goes with the first batch each worker takes (the others are sent
        once the first result is in, without it); a function this pool's workers have held
        since an earlier map goes with none. A worker that turns out not to hold it gets it
        then. So an arm of one's own (megabytes of compiled models and meshes) is shipped
        about once per worker, not once per batch.
        """
        items = list(items)
        digest, payload = _dumps(function)
        slices = _batches(len(items), self.workers, batch)
        results: dict[int, list[Outcome]] = {}
        breaks = 0
        while len(results) < len(slices):
            todo = [i for i in range(len(slices)) if i not in results]
            if breaks >= 2:  # find the batch that kills its worker: one at a time
                for i in todo:
                    out = self._round(digest, payload, items, slices, [i], alone=True)
                    results[i] = out.get(i) or [Outcome(None, "the worker process died twice")] \
                        * (slices[i].stop - slices[i].start)
                break
            done = self._round(digest, payload, items, slices, todo)
            results.update(done)
            if len(done) < len(todo):
                breaks += 1
        if self._pool is not None:
            if len(self._held) >= 4 * _CACHE_SIZE:
                self._held.clear()
            self._held.add(digest)
        return [o for i in range(len(slices)) for o in results[i]]

    def _round(self, digest: str, payload: bytes, items: list[Any], slices: list[slice],
               todo: list[int], alone: bool = False) -> dict[int, list[Outcome]]:
        """Run the batches ``todo`` on the pool (a new one if none); those that finished.

        A batch missing from the result was under way when a worker died: the pool is then
        shut down, to be replaced by the next round.
        """
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool

        if self._pool is None:
            self._pool = self._new_pool()
            self._held = set()
        pool = self._pool
        held = digest in self._held and not alone
        first, rest = (todo, []) if held else (todo[:self.workers], todo[self.workers:])
        done: dict[int, list[Outcome]] = {}
        pending: dict[Any, int] = {}
        broken = False

        def send(batches: list[int], with_payload: bool) -> None:
            nonlocal broken
            for i in batches:
                if broken:
                    return
                try:
                    fut = pool.submit(_run_batch, digest, payload if with_payload else None,
                                      items[slices[i]])
                except (BrokenProcessPool, RuntimeError):  # died since: the pool refuses
                    broken = True
                    return
                pending[fut] = i

        send(first, not held)
        while pending:
            ready, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in ready:
                i = pending.pop(fut)
                try:
                    out = fut.result()
                except BrokenProcessPool:
                    broken = True
                    continue
                if isinstance(out, str):  # _MISSING: this worker needs the function
                    send([i], True)
                    continue
                done[i] = out
            if rest:  # every worker holds the function or is taking it
                send(rest, False)
                rest = []
        if broken:
            pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None
        return done

    def close(self) -> None:
        """Shut the pool down."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise ImportError("the Ray executor needs Ray: pip install 'primitives[ray]'") from exc
    return ray


class RayExecutor(Executor):
    """Ray tasks, on the Ray the user started (``ray.init``) or on ``RAY_ADDRESS``.

    If Ray is not initialised, ``ray.init()`` is called (which joins ``RAY_ADDRESS`` when set,
    and otherwise starts a local Ray); the executor then leaves it running.
    """

    name = "ray"

    def __init__(self) -> None:
        ray = _import_ray()
        if not ray.is_initialized():
            ray.init(address=os.environ.get("RAY_ADDRESS"), include_dashboard=False)
        self._ray = ray
        self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._remote = ray.remote(max_retries=1)(_run_batch)
        self._sent: tuple[str, Any] | None = None  # the last function's key and object ref

    def map(self, function: Callable[[Any], Any], items: Sequence[Any], *,
            batch: int | None = None) -> list[Outcome]:
        """Submit one Ray task per batch; gather in order."""
        ray = self._ray
        items = list(items)
        digest, payload = _dumps(function)
        # an unchanged function stays put, within one Ray session (a new ray.init, a new job)
        key = f"{digest}/{ray.get_runtime_context().get_job_id()}"
        if self._sent is None or self._sent[0] != key:
            self._sent = (key, ray.put(payload))
        ref = self._sent[1]
        slices = _batches(len(items), self.workers, batch)
        refs = [self._remote.remote(digest, ref, items[s]) for s in slices]
        out: list[Outcome] = []
        for s, r in zip(slices, refs):
            try:
                out.extend(ray.get(r))
            except ray.exceptions.RayError as exc:
                out.extend([Outcome(None, f"Ray task failed: {type(exc).__name__}: {exc}")]
                           * (s.stop - s.start))
        return out

    def close(self) -> None:
        """Forget the function held in Ray's object store (Ray itself keeps running)."""
        self._sent = None


_NAMES = {"sequential": SequentialExecutor, "processes": ProcessExecutor, "ray": RayExecutor}


def as_executor(executor: str | Executor) -> tuple[Executor, bool]:
    """An executor from a name (``"sequential"``, ``"processes"``, ``"ray"``) or an instance.

    Returns the executor and whether the caller owns it (made here, to be closed there).
    """
    if isinstance(executor, Executor):
        return executor, False
    if isinstance(executor, str) and executor in _NAMES:
        return _NAMES[executor](), True
    if isinstance(executor, str):
        raise UnknownNameError("executor", executor, _NAMES)
    raise InvalidParameterError(
        f"executor must be one of {sorted(_NAMES)} or an Executor; got {executor!r}")
