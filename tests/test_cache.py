"""The bounded caches: least recently used dropped first, within entries and bytes, locked."""

from __future__ import annotations

import threading

from primitives._cache import BoundedCache


def test_the_least_recently_used_value_goes_first_within_the_entries() -> None:
    c: BoundedCache[str] = BoundedCache(2, 100)
    c.put("a", "A", 1)
    c.put("b", "B", 1)
    assert c.get("a") == "A"  # now "b" is the least recently used
    c.put("c", "C", 1)
    assert (c.get("a"), c.get("b"), c.get("c")) == ("A", None, "C")
    assert len(c) == 2


def test_the_bytes_are_bounded_and_a_value_over_half_of_them_is_not_kept() -> None:
    c: BoundedCache[int] = BoundedCache(10, 100)
    c.put("big", 1, 51)
    assert c.get("big") is None and len(c) == 0
    for i in range(4):
        c.put(i, i, 30)  # 4 x 30 > 100: the oldest go until 90 remain
    assert [c.get(i) for i in range(4)] == [None, 1, 2, 3]
    c.put(1, 10, 5)  # replacing a value counts its new size only: 65 kept, nothing dropped
    c.put("x", 0, 35)
    assert [c.get(i) for i in (1, 2, 3)] == [10, 2, 3] and c.get("x") == 0
    c.clear()
    assert len(c) == 0 and c.get(3) is None


def test_threads_putting_and_getting_at_once_keep_the_bounds() -> None:
    c: BoundedCache[int] = BoundedCache(8, 80)
    errors: list[BaseException] = []

    def work(seed: int) -> None:
        try:
            for i in range(3000):
                key = (seed * 7 + i) % 23
                c.put(key, key, 1 + key % 9)
                got = c.get((key + 5) % 23)
                assert got is None or got == (key + 5) % 23
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(s,)) for s in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert len(c) <= 8
    assert sum(1 + k % 9 for k in range(23) if c.get(k) is not None) <= 80
