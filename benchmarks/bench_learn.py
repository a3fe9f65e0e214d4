"""Learning by trial: dmpbbo's two demos with their defaults, our updaters side by side, and
the throughput of the executors on the docs' 1.5 s planar-arm episode.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_learn.py [--quick] [--dmpbbo PATH]

dmpbbo is not on PyPI. Its demos' *task definitions* are re-implemented here on our DMP (not its
code), with dmpbbo 2.1's defaults: the via-point demo (``demo_bbo_of_dmps.py``, its 1-D case:
tau = 0.5 s, y 1.8 -> 4.0, 10 basis functions, via-point 3.0 at 0.3 s with radius 0.1,
acceleration weight 5e-5, rollouts on 76 ticks over 0.75 s, initial covariance 1000 I on zero
weights, 10 samples x 40 updates) and the gain-schedule demo
(``with_schedules/demo_bbo_of_dmps_with_gains.py``, constant field: 1-D, 0 -> 1 in 1 s, 7
weights fitted to minimum jerk and 5 gain weights from 10 within [10, 1000], a point mass
tracking with gains (K, sqrt K) under a Gaussian force field of -20 at 0.5 s, 24 ticks over
1.2 s, cost ``3 |y(0.5) - 0.5| + (sum K - 10) / (n 1000)``, sigmas 10 and 50, decay 0.98,
10 x 50). The costs are dmpbbo's formulas; what differs is the DMP they score: dmpbbo's default
is Kulvicius et al. 2012 (spring-damper alpha = 20, a delayed goal, a sigmoid gate,
unnormalised radial basis functions), ours the paper's (alpha_z = 10, an exponential phase,
normalised Gaussians), so equal weights give other trajectories and the exploration of a weight
means another thing; the gain schedules are dmpbbo's unnormalised RBFN against our convex
:class:`~primitives.eda.Schedule`. dmpbbo's via-point demo updates by covariance
adaptation (learning rate 0.5; its ``min_level=1.0`` is not an option of that updater and is
ignored); our PI^BB decays the exploration instead (0.9 a step, dmpbbo's ``covar_update =
"decay"`` alternative).

With ``--dmpbbo PATH`` (or ``DMPBBO_PATH``), a checkout of https://github.com/stulp/dmpbbo (it
needs pandas and jsonpickle), dmpbbo's own demo functions run as written, seeded, with its
optimiser on its task classes, and their learning curves are printed next to ours. Two
adaptations to today's libraries, neither changing a number: ``np.ComplexWarning`` is named
where numpy 2 moved it, and ``DmpWithSchedules`` gets arrays that store a size-1 array's item
as numpy < 2.4 did (checked against dmpbbo on numpy 2.3: the same curve to the last digit); the
demos' plots, which fail on matplotlib 3.11, are skipped.

Printed: the cost of the mean at a few updates, and the first update whose mean is within 10 %
of the worst final cost of all methods (a cost every curve reaches) and of the best one. Then
episodes per second, sequential against two worker processes (with no Ray running) and then
against a local Ray with two CPUs (interleaved, medians), next to a pure-CPU control job of the
same length on the same executors: what the cores give right now on a shared machine.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from typing import Any

import numpy as np

import primitives as pm
from primitives.learn.updaters import make_updater


# --- dmpbbo's via-point demo ----------------------------------------------------------------
def _minjerk(t: np.ndarray, y0: float, y1: float) -> np.ndarray:
    s = np.clip(t / t[-1], 0, 1)
    return y0 + (y1 - y0) * (10 * s**3 - 15 * s**4 + 6 * s**5)


class ViaPoint:
    """Pass 3.0 at t = 0.3 s (radius 0.1) with little acceleration; search from zero weights."""

    def __init__(self) -> None:
        self.dmp = pm.dmp.DMP.discrete(1, n_basis=10)
        self.ts = np.linspace(0.0, 0.75, int(np.floor(0.75 / 0.01)) + 1)  # as dmpbbo's
        self.mean = np.zeros(10)
        self.sigma = np.full(10, np.sqrt(1000.0))

    def steps(self, theta: np.ndarray) -> np.ndarray:
        d = pm.dmp.DMP(self.dmp.canonical, self.dmp.forcing_term, self.dmp.transformation,
                       theta[None, :], 0.5, [1.8], [4.0])
        r = d.rollout(self.ts)
        c = 5e-5 * r.accelerations[:, 0] ** 2 / len(self.ts)
        k = int(np.argmax(self.ts >= 0.3))
        c[k] += max(0.0, abs(r.positions[k, 0] - 3.0) - 0.1)
        return c


class GainSchedule:
    """dmpbbo's DMP-with-gains demo: precision at 0.5 s against the price of the gains."""

    def __init__(self) -> None:
        t = np.linspace(0, 1, 51)
        self.dmp = pm.dmp.DMP.discrete(1, n_basis=7).fit(t, _minjerk(t, 0.0, 1.0)[:, None])
        self.ts = np.linspace(0.0, 1.2, int(np.floor(1.2 / 0.05)) + 1)  # 24, as dmpbbo's
        self.sched = pm.eda.Schedule(5, 10.0, (10.0, 1000.0), duration=1.0)
        self.mean = np.concatenate([self.dmp.weights[0], self.sched.weights])
        self.sigma = np.concatenate([np.full(7, 10.0), np.full(5, 50.0)])

    def steps(self, theta: np.ndarray) -> np.ndarray:
        d = pm.dmp.DMP(self.dmp.canonical, self.dmp.forcing_term, self.dmp.transformation,
                       theta[None, :7], 1.0, [0.0], [1.0])
        ref = d.rollout(self.ts)
        K = self.sched.with_weights(theta[7:])(self.ts)
        y, v, dt = 0.0, 0.0, self.ts[1]
        ys = np.zeros(len(self.ts))
        w = np.sqrt(0.05 * 0.5)
        for i in range(1, len(self.ts)):
            e, ed = y - ref.positions[i, 0], v - ref.velocities[i, 0]
            a = ref.accelerations[i, 0] - K[i] * e - np.sqrt(K[i]) * ed
            a += -20.0 * np.exp(-0.5 * (self.ts[i] - 0.5) ** 2 / w**2)
            v += dt * a
            y += dt * v
            ys[i] = y
        c = (K - 10.0 / len(self.ts)) / (len(self.ts) * 1000.0)
        k = int(np.argmax(self.ts >= 0.5))
        c[k] += 3.0 * abs(ys[k] - 0.5)
        return c


def learn(problem: object, method: str, updates: int, samples: int, seed: int,
          decay: float) -> np.ndarray:
    p = problem
    lo, hi = np.full(len(p.mean), -np.inf), np.full(len(p.mean), np.inf)  # type: ignore[attr-defined]
    opts: dict[str, object] = {} if method == "cma" else {"decay": decay}
    if method == "pi2":
        opts["activations"] = np.ones((len(p.ts), len(p.mean)))  # type: ignore[attr-defined]
    u = make_updater(method, p.mean, p.sigma, lo, hi, samples, seed, opts)  # type: ignore[attr-defined]
    curve = [p.steps(u.mean).sum()]  # type: ignore[attr-defined]
    for _ in range(updates):
        X = u.ask()
        S = np.array([p.steps(x) for x in X])  # type: ignore[attr-defined]
        u.tell(X, S.sum(axis=1), S)
        curve.append(p.steps(u.mean).sum())  # type: ignore[attr-defined]
    return np.array(curve)


class _Captured(Exception):  # noqa: N818 - a signal, not an error
    """Raised after dmpbbo's optimisation, before its demo plots (which fail on matplotlib 3.11)."""


def _dmpbbo_import(path: str) -> tuple[Any, Any, str]:
    """dmpbbo's two demo modules, imported from the checkout at ``path``, and its version."""
    import subprocess
    import sys

    root = os.path.abspath(path)
    if not os.path.isdir(os.path.join(root, "dmpbbo")):
        raise SystemExit(f"--dmpbbo {path}: no dmpbbo/ package there (a checkout of "
                         "https://github.com/stulp/dmpbbo)")
    for p in (root, os.path.join(root, "demos", "python", "bbo_of_dmps")):
        if p not in sys.path:
            sys.path.insert(0, p)
    if not hasattr(np, "ComplexWarning"):  # dmpbbo 2.1 names it where numpy < 2 had it
        np.ComplexWarning = np.exceptions.ComplexWarning  # type: ignore[attr-defined]
    import demo_bbo_of_dmps as via  # its via-point demo (imports its TaskViapoint)
    from demos.python.bbo_of_dmps.with_schedules import demo_bbo_of_dmps_with_gains as gains

    _lenient_schedules()
    try:
        rev = subprocess.run(["git", "-C", root, "describe", "--tags", "--always", "--long"],
                             capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        rev = "unknown commit"
    return via, gains, rev


def _lenient_schedules() -> None:
    """numpy >= 2.4 refuses ``a[i] = array of size 1``; dmpbbo's DmpWithSchedules does that.

    Its module gets a numpy whose ``ndarray(shape)`` makes arrays that store such an array's
    single item, as numpy < 2.4 did: the same numbers, dmpbbo's code untouched.
    """
    import types

    from dmpbbo.dmps import DmpWithSchedules as mod

    class Lenient(np.ndarray):
        def __setitem__(self, key: Any, value: Any) -> None:
            v = np.asarray(value)
            super().__setitem__(key, v.item() if v.size == 1 and v.ndim > 0
                                and np.ndim(self[key]) == 0 else value)

    shim = types.ModuleType("numpy_lenient")
    shim.__dict__.update(np.__dict__)
    shim.ndarray = lambda shape: np.empty(shape).view(Lenient)  # type: ignore[attr-defined]
    mod.np = shim  # type: ignore[attr-defined]


def _dmpbbo_curve(module: Any, run: Any, seed: int) -> np.ndarray:
    """Run one dmpbbo demo function as written, keep its session; the mean's cost per update."""
    import random

    seen: dict[str, Any] = {}
    original = module.run_optimization_task

    def capture(task: Any, solver: Any, dist: Any, updater: Any, n_updates: int,
                n_samples: int, directory: Any = None) -> Any:
        import contextlib
        import io

        with contextlib.redirect_stdout(io.StringIO()):  # it prints every update
            session = original(task, solver, dist, updater, n_updates, n_samples, directory)
        seen.update(session=session, task=task, solver=solver, n=n_updates)
        raise _Captured

    np.random.seed(seed)  # dmpbbo samples from numpy's global generator  # noqa: NPY002
    random.seed(seed)  # and the stochastic force field from random's
    module.run_optimization_task = capture
    try:
        run()
    except _Captured:
        pass
    finally:
        module.run_optimization_task = original
    session, task, solver, n = seen["session"], seen["task"], seen["solver"], seen["n"]
    curve = [float(np.atleast_1d(session.get_eval_costs(u)[0])[0]) for u in range(n)]
    mean = session.ask("distribution_new", n - 1).mean  # after the last update
    curve.append(float(task.evaluate_rollout(solver.perform_rollout(mean), mean)[0]))
    return np.array(curve)


def _dmpbbo_demos(path: str, seeds: int) -> tuple[dict[str, np.ndarray], str]:
    via, gains, rev = _dmpbbo_import(path)
    from dmpbbo.dmps.Trajectory import Trajectory

    def via_1d() -> None:  # its main()'s first case: n_dims = 1, tau = 0.5, dt = 0.005
        ts = np.linspace(0.0, 0.5, int(0.5 / 0.005) + 1)
        via.run_demo(None, Trajectory.from_min_jerk(ts, np.array([1.8]), np.array([4.0])))

    curves = {
        "via": np.median([_dmpbbo_curve(via, via_1d, s) for s in range(seeds)], axis=0),
        "gains": np.median([_dmpbbo_curve(gains, lambda: gains.run_optimization(False), s)
                            for s in range(seeds)], axis=0)}
    return curves, rev


def demos(quick: bool, dmpbbo: str | None = None) -> None:
    """Our three updaters on the two demos; dmpbbo's own run next to them when given."""
    seeds = 1 if quick else 5
    theirs: dict[str, np.ndarray] = {}
    if dmpbbo:
        theirs, rev = _dmpbbo_demos(dmpbbo, seeds)
        print(f"\ndmpbbo {rev} from {os.path.abspath(dmpbbo)}: its demo functions run as "
              f"written (run_demo, run_optimization(stochastic_field=False)), seeded "
              f"np.random/random 0..{seeds - 1}")
    else:
        print("\ndmpbbo: not run (it is not on PyPI). To run its own demos next to ours: "
              "git clone https://github.com/stulp/dmpbbo, pip install pandas jsonpickle, then "
              "python benchmarks/bench_learn.py --dmpbbo PATH (or DMPBBO_PATH=PATH)")
    for key, name, problem, updates, decay, label in (
            ("via", "via-point (dmpbbo: 10 x 40)", ViaPoint(), 40, 0.9,
             "dmpbbo (covariance adaptation)"),
            ("gains", "gain schedule (dmpbbo: 10 x 50)", GainSchedule(), 50, 0.98,
             "dmpbbo (PI-BB, decay 0.98)")):
        n = 8 if quick else updates
        curves = {m: np.median([learn(problem, m, n, 10, s, decay) for s in range(seeds)],
                               axis=0) for m in ("pibb", "pi2", "cma")}
        if key in theirs:
            curves[label] = theirs[key][:n + 1]
        finals = [c[-1] for c in curves.values()]
        every, best = 1.1 * max(finals), 1.1 * min(finals)  # reached by all / by the best
        marks = sorted({0, 1, n // 4, n // 2, n})
        print(f"\n{name}: cost of the mean (median over {seeds} seeds) at updates {marks}; "
              f"the update that first reaches {every:.4g} (1.1 x the worst final cost: every "
              f"curve gets there) and {best:.4g} (1.1 x the best final cost)")
        width = max(len(m) for m in curves)
        for m, c in curves.items():
            first = [int(np.argmax(c <= t)) if np.any(c <= t) else "-" for t in (every, best)]
            print(f"  {m:{width}s} " + "  ".join(f"{c[i]:9.4g}" for i in marks)
                  + f"   to {every:.4g}: {first[0]!s:>3s}   to {best:.4g}: {first[1]!s:>3s}")


# --- throughput -------------------------------------------------------------------------------
def snippet_task() -> pm.learn.Task:
    from primitives.learn.library import reach

    return reach().task


def _episodes(task: pm.learn.Task, n: int, seed: int) -> list[tuple[np.ndarray, list[int]]]:
    rng = np.random.default_rng(seed)
    th = task.policy.parameters
    return [(th + 0.05 * rng.standard_normal(th.shape), []) for _ in range(n)]


def spin(n: int) -> float:
    """The control job: pure-Python arithmetic, no memory traffic, nothing to ship back."""
    s = 0.0
    for i in range(n):
        s += i * 0.5
    return s


def _cpu_ticks() -> tuple[int, int]:
    """(CPU ticks of this process and all its descendants, busy ticks of the whole machine)."""
    ours = 0
    try:
        parent: dict[int, int] = {}
        ticks: dict[int, int] = {}
        for d in os.listdir("/proc"):
            if d.isdigit():
                try:
                    with open(f"/proc/{d}/stat") as f:
                        fields = f.read().rsplit(")", 1)[1].split()
                except OSError:
                    continue
                parent[int(d)] = int(fields[1])
                ticks[int(d)] = int(fields[11]) + int(fields[12])
        me = os.getpid()
        for pid, t in ticks.items():
            p = pid
            while p > 1 and p != me:
                p = parent.get(p, 0)
            ours += t if p == me else 0
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:8]]
        return ours, sum(v) - v[3] - v[4]  # all but idle and iowait
    except OSError:  # not Linux: no accounting
        return 0, 0


GOALS = {"processes": 1.8, "ray": 0.8}  # 2 processes / sequential; Ray / the process pool


def _rounds(executors: dict[str, tuple[Any, int | None]], fn: Any, task: pm.learn.Task,
            n: int, loops: int, repeats: int, hz: int) -> tuple[dict, dict, list[float]]:
    """Every executor in turn, each round; the order reversed every other round.

    Returns the episodes (and control jobs) per second of every map, the CPU seconds per item
    of this process and its children, and how busy the machine's other processes kept it.
    """
    for ex, _ in executors.values():  # warm up: workers started, robot loaded
        ex.map(fn, _episodes(task, 4, 0))
        ex.map(spin, [loops // 10] * 4)
    rate: dict[tuple[str, str], list[float]] = {}
    cpu: dict[tuple[str, str], list[float]] = {}
    others: list[float] = []
    names = list(executors)
    for r in range(repeats):
        for k in names if r % 2 == 0 else names[::-1]:  # a drift within a round cancels
            ex, batch = executors[k]
            for job, f, items in (("episodes", fn, _episodes(task, n, r)),
                                  ("control", spin, [loops] * n)):
                ours0, busy0 = _cpu_ticks()
                t0 = time.perf_counter()
                out = ex.map(f, items, batch=batch)
                wall = time.perf_counter() - t0
                failed = [o.error for o in out if o.error is not None]
                if failed:
                    raise RuntimeError(f"{k}, {job}: {len(failed)} items failed: {failed[0]}")
                ours1, busy1 = _cpu_ticks()
                rate.setdefault((k, job), []).append(n / wall)
                cpu.setdefault((k, job), []).append((ours1 - ours0) / hz / n)
                if busy1 > busy0:
                    others.append(max(0.0, (busy1 - busy0) - (ours1 - ours0)) / hz / wall)
    for ex, _ in executors.values():
        ex.close()
    return rate, cpu, others


class _Timed:
    """The episode function, returning when it ran (for the workers' idle time)."""

    def __init__(self, fn: Any) -> None:
        self.fn = fn

    def __call__(self, job: Any) -> tuple[float, float]:
        t0 = time.perf_counter()
        self.fn(job)
        return t0, time.perf_counter()


def _idle(fn: Any, task: pm.learn.Task, n: int, equal: int, repeats: int
          ) -> dict[str, list[float]]:
    """The share of a map's wall time that 2 worker processes sat idle, by batching."""
    from primitives.learn.executors import ProcessExecutor

    timed = _Timed(fn)
    out: dict[str, list[float]] = {"guided": [], "equal": []}
    with ProcessExecutor(2) as ex:
        ex.map(timed, _episodes(task, 4, 0))
        for r in range(repeats):
            kinds = [("guided", None), ("equal", equal)]
            for name, batch in kinds if r % 2 == 0 else kinds[::-1]:
                t0 = time.perf_counter()
                res = ex.map(timed, _episodes(task, n, r), batch=batch)
                wall = time.perf_counter() - t0
                failed = [o.error for o in res if o.error is not None]
                if failed:
                    raise RuntimeError(f"idle time, {name}: {len(failed)} items failed: "
                                       f"{failed[0]}")
                busy = sum(o.value[1] - o.value[0] for o in res)
                out[name].append(1.0 - busy / (ex.workers * wall))
    return out


def throughput(quick: bool) -> None:
    """Episodes per second on each executor, next to a pure-CPU job of the same length.

    Two parts, each interleaved: the process pools against sequential with no Ray running (as
    a user of the pool has it), then Ray against sequential and against the pool, which now
    runs beside Ray's idle daemons: Ray's goal is that paired ratio.
    """
    import math

    import ray

    from primitives.learn.executors import ProcessExecutor, RayExecutor, SequentialExecutor
    from primitives.learn.optimize import _Evaluate

    task = snippet_task()
    fn = _Evaluate(task, None)
    n, repeats = (8, 2) if quick else (24, 10)  # an even number: each order as often
    # the control job: as many loop iterations as take one episode's CPU time here
    warm = _episodes(task, 4, 99)
    for job in warm[:2]:  # the first episodes of a process are slower
        fn(job)
    c0 = time.process_time()
    for job in warm:
        fn(job)
    episode_cpu = (time.process_time() - c0) / len(warm)
    c0 = time.process_time()
    spin(300_000)
    loops = int(300_000 * episode_cpu / (time.process_time() - c0))
    hz = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
    equal = math.ceil(n / (2 * 4))  # equal batches, a quarter of each worker's share
    pools = {"sequential": (SequentialExecutor(), None),
             "2 processes": (ProcessExecutor(2), None),
             "2 processes, equal batches": (ProcessExecutor(2), equal)}
    rate, cpu, others = _rounds(pools, fn, task, n, loops, repeats, hz)
    idle = _idle(fn, task, n, equal, repeats)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    rays = {"sequential": (SequentialExecutor(), None),
            "ray, 2 CPUs": (RayExecutor(), None),
            "2 processes": (ProcessExecutor(2), None)}
    rate2, cpu2, others2 = _rounds(rays, fn, task, n, loops, repeats, hz)
    ours0, _ = _cpu_ticks()  # Ray's daemons and idle workers, with nothing to do
    t0 = time.perf_counter()
    time.sleep(1.0 if quick else 3.0)
    daemons = (_cpu_ticks()[0] - ours0) / hz / (time.perf_counter() - t0)
    ray.shutdown()

    def ratio(r: dict, a: str, b: str, job: str) -> float:  # median of the rounds' ratios
        return statistics.median(x / y for x, y in zip(r[a, job], r[b, job]))

    print(f"\nthroughput, the docs' 1.5 s planar2 episode ({episode_cpu * 1e3:.0f} ms CPU here), "
          f"{n} per map, median of {repeats} interleaved rounds; the control job is a Python "
          f"loop of the same CPU time on the same executor (what the cores give right now):")
    print(f"  {'':34s} {'episodes/s':>10s} {'x seq':>6s} {'CPU ms/ep':>9s}   "
          f"{'control/s':>9s} {'x seq':>6s}   {'x ideal':>7s}")
    xseq: dict[str, float] = {}
    for part, (r, c, names) in (("no Ray running", (rate, cpu, pools)),
                                ("Ray started", (rate2, cpu2, rays))):
        print(f"  {part}:")
        for k in names:
            xe, xc = ratio(r, k, "sequential", "episodes"), ratio(r, k, "sequential", "control")
            xseq[f"{k} ({part})"] = xe
            print(f"    {k:32s} {statistics.median(r[k, 'episodes']):10.2f} {xe:6.2f} "
                  f"{statistics.median(c[k, 'episodes']) * 1e3:9.0f}   "
                  f"{statistics.median(r[k, 'control']):9.2f} {xc:6.2f}   {xe / xc:7.2f}")
    procs = xseq["2 processes (no Ray running)"]
    beside = ratio(rate2, "ray, 2 CPUs", "2 processes", "episodes")
    print(f"  ray / processes (median of the rounds' ratios): episodes {beside:.2f}, control "
          f"{ratio(rate2, 'ray, 2 CPUs', '2 processes', 'control'):.2f}; Ray's daemons and "
          f"idle workers took {daemons:.3f} of a core with nothing to do (their x seq over "
          f"the pool's with no Ray running: "
          f"{xseq['ray, 2 CPUs (Ray started)'] / procs:.2f})")
    print(f"  2 workers idle during a map (median of {repeats}): "
          f"{statistics.median(idle['guided']):.1%} with the default batches, which shrink as "
          f"the map goes on, {statistics.median(idle['equal']):.1%} with equal batches of "
          f"{equal} (a quarter of each worker's share)")
    busy = others + others2
    if busy:
        print(f"  other processes on this machine kept {statistics.median(busy):.2f} of "
              f"{os.cpu_count()} cores busy during the maps (median; min "
              f"{min(busy):.2f}, max {max(busy):.2f})")
    met = {k: "met" if v >= GOALS[k] else "NOT met"
           for k, v in (("processes", procs), ("ray", beside))}
    control = ratio(rate, "2 processes", "sequential", "control")
    if procs < GOALS["processes"] and control < GOALS["processes"]:
        met["processes"] += (f": the control job got {control:.2f}x on the same 2 processes, "
                             f"so the cores gave less than {GOALS['processes']}x")
    print(f"  goal: 2 processes >= {GOALS['processes']}x sequential: {procs:.2f}x "
          f"({met['processes']}); Ray within 20 % of the process pool: {beside:.2f} "
          f"({met['ray']})")
    print("  (x seq: episodes/s over sequential, the median of each round's ratio (every "
          "executor runs once in each round, in reverse order every other round, so the "
          "machine's drift cancels); x ideal: that over the control job's x seq; CPU ms/ep: "
          "this process and its children, Ray's own daemons included)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="few updates and episodes (CI)")
    ap.add_argument("--only", choices=("demos", "throughput"), help="run one part only")
    ap.add_argument("--dmpbbo", metavar="PATH", default=os.environ.get("DMPBBO_PATH"),
                    help="a checkout of github.com/stulp/dmpbbo: run its demos next to ours "
                         "(default: $DMPBBO_PATH)")
    args = ap.parse_args()
    import cma
    import ray

    print(f"{platform.node()} {platform.machine()} {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, numpy {np.__version__}, cma {cma.__version__}, "
          f"ray {ray.__version__}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}")
    if args.only in (None, "demos"):
        demos(args.quick, args.dmpbbo)
    if args.only in (None, "throughput"):
        throughput(args.quick)


if __name__ == "__main__":
    main()
