"""Shared parts of the native and scaling benchmarks: pinned BLAS, the machine, interleaving.

Import this module first (before numpy): it pins BLAS to one thread.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import importlib.metadata  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402


def arguments(description: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true",
                        help="a short run that only checks the benchmark works (CI)")
    return parser.parse_args()


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "-"


def machine() -> str:
    """CPU, cores, load and the versions that matter, one block of text."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    versions = ", ".join(f"{d} {_version(d)}" for d in ("numpy", "mujoco", "pin", "numba"))
    return (f"machine: {cpu}, {os.cpu_count()} cores, load {load:.2f}; "
            f"Python {platform.python_version()}, {versions}; BLAS threads pinned to 1")


def rounds(cases: dict[str, Callable[[], float]], repeats: int) -> dict[str, list[float]]:
    """``repeats`` values of every case, the cases taken in turn in every round."""
    values: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for name, case in cases.items():
            values[name].append(case())
    return values


def interleaved(cases: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    """Median of ``repeats`` calls of every case, the cases taken in turn in every round."""
    return {k: statistics.median(v) for k, v in rounds(cases, repeats).items()}


def round_ratio(values: dict[str, list[float]], a: str, b: str) -> float:
    """Median over the rounds of ``a / b``: cases run side by side in each round, so the ratio
    does not carry the drift of a shared machine's speed between rounds."""
    return statistics.median(x / y for x, y in zip(values[a], values[b]))


def timed(fn: Callable[[], object], per: float = 1.0,
          clock: Callable[[], float] = time.perf_counter) -> Callable[[], float]:
    """A case: seconds of one call of ``fn`` on ``clock``, divided by ``per``.

    ``time.process_time`` (CPU time of this process) is the clock for single-threaded loops on a
    shared machine: time taken by other processes is not counted. Wall time (the default) is the
    clock whenever threads are meant to overlap.
    """
    def case() -> float:
        t0 = clock()
        fn()
        return (clock() - t0) / per
    return case


CPU = time.process_time


def cold(code: str, repeats: int) -> tuple[float, float]:
    """Wall and CPU time [s] of ``python -c code`` in a fresh interpreter over a bare one's.

    See :func:`cold_rounds`, of which this is the one-case form.
    """
    return cold_rounds([code], repeats)[0]


def cold_rounds(codes: list[str], repeats: int) -> list[tuple[float, float]]:
    """Wall and CPU time [s] of each ``python -c code`` in a fresh interpreter over a bare one's.

    The median of ``repeats`` paired differences per code: every round starts, for each code
    in turn (in reverse order every other round), a bare interpreter and then one running the
    code, so that a slow spell of the machine falls on both sides of a pair and on every code
    alike (CPU time counts the child and what it waits for; it is less sensitive than wall time
    to other work on a shared machine).
    """
    import resource

    def once(src: str) -> tuple[float, float]:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", src], check=True, env=os.environ.copy())
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return wall, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime

    walls: list[list[float]] = [[] for _ in codes]
    cpus: list[list[float]] = [[] for _ in codes]
    order = list(range(len(codes)))
    for r in range(repeats):
        for i in order if r % 2 == 0 else order[::-1]:
            bare_wall, bare_cpu = once("pass")
            wall, cpu = once(codes[i])
            walls[i].append(wall - bare_wall)
            cpus[i].append(cpu - bare_cpu)
    med = statistics.median
    return [(med(w), med(c)) for w, c in zip(walls, cpus)]
