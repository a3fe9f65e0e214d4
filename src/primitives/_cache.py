"""`BoundedCache`: the process-wide caches of values that depend on a grid or a model.

Rollouts, gain schedules and native runs keep what a time grid (or a model) alone decides, so
a learning loop that evaluates new weights on the same grid skips that work. Each cache is
bounded in entries and bytes, drops the least recently used first, and is safe to use from
several threads.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Hashable
from typing import Generic, TypeVar

V = TypeVar("V")

__all__ = ["BoundedCache"]


class BoundedCache(Generic[V]):
    """At most ``entries`` values and ``nbytes`` bytes, the least recently used dropped first.

    Parameters
    ----------
    entries : int
        Values kept at most.
    nbytes : int
        Bytes kept at most (as the sizes given to :meth:`put` count them); a value of more than
        half of it is not kept.
    """

    def __init__(self, entries: int, nbytes: int) -> None:
        self.entries, self.nbytes = entries, nbytes
        self._values: OrderedDict[Hashable, tuple[V, int]] = OrderedDict()
        self._size = 0
        self._lock = threading.Lock()

    def get(self, key: Hashable) -> V | None:
        """The value kept under ``key`` (now the most recently used), or None."""
        with self._lock:
            hit = self._values.get(key)
            if hit is None:
                return None
            self._values.move_to_end(key)
            return hit[0]

    def put(self, key: Hashable, value: V, size: int) -> None:
        """Keep ``value`` (of ``size`` bytes) under ``key``, unless it is too large."""
        if size > self.nbytes // 2:
            return
        with self._lock:
            old = self._values.pop(key, None)
            if old is not None:
                self._size -= old[1]
            self._values[key] = (value, size)
            self._size += size
            while len(self._values) > self.entries or self._size > self.nbytes:
                _, (_, dropped) = self._values.popitem(last=False)
                self._size -= dropped

    def clear(self) -> None:
        """Forget every value."""
        with self._lock:
            self._values.clear()
            self._size = 0

    def __len__(self) -> int:
        return len(self._values)
