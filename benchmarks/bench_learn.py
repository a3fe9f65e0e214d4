"""Learning by trial: dmpbbo's two demos with their defaults, our updaters side by side, and
the throughput of the executors on the docs' 1.5 s planar-arm episode.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_learn.py [--quick]

dmpbbo is not on PyPI, so its demos' *task definitions* are re-implemented here on our DMP
(not its code): the via-point demo (1-D, tau = 0.5 s, y 1.8 -> 4.0 by minimum jerk, 10 basis
functions, via-point 3.0 at 0.3 s with radius 0.1, acceleration weight 5e-5, initial covariance
1000 I on zero weights, 10 samples x 40 updates) and the gain-schedule demo (1-D, 0 -> 1 in
1 s, 7 weights fitted to minimum jerk and 5 gain weights from 10 within [10, 1000], a point mass
tracking with gains (K, sqrt K) in a Gaussian force field of -20 at 0.5 s, cost
``3 |y(0.5) - 0.5| + (sum K - 10) / (n 1000)``, sigmas 10 and 50, decay 0.98, 10 x 50).
Printed: the cost of the mean at a few updates, and the first update whose mean is within 10 %
of the best final cost of the three methods. Then episodes per second, sequential against two
worker processes and a local Ray with two CPUs (interleaved, medians).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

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
        self.ts = np.arange(0.0, 0.5 * 1.5 + 1e-9, 0.01)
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
        self.ts = np.arange(0.0, 1.2 + 1e-9, 0.05)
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


def demos(quick: bool) -> None:
    for name, problem, updates, decay in (("via-point (dmpbbo: 10 x 40)", ViaPoint(), 40, 0.9),
                                         ("gain schedule (dmpbbo: 10 x 50)", GainSchedule(), 50,
                                          0.98)):
        n = 8 if quick else updates
        curves = {m: np.median([learn(problem, m, n, 10, s, decay) for s in range(
            1 if quick else 5)], axis=0) for m in ("pibb", "pi2", "cma")}
        target = 1.1 * min(c[-1] for c in curves.values())
        marks = sorted({0, 1, n // 4, n // 2, n})
        print(f"\n{name}: cost of the mean (median over seeds) at updates {marks}")
        for m, c in curves.items():
            reach = int(np.argmax(c <= target)) if np.any(c <= target) else None
            print(f"  {m:5s} " + "  ".join(f"{c[i]:9.4g}" for i in marks)
                  + f"   reaches {target:.4g} at update {reach}")


# --- throughput -------------------------------------------------------------------------------
def snippet_task() -> pm.learn.Task:
    from primitives.learn.library import reach

    return reach().task


def _episodes(task: pm.learn.Task, n: int, seed: int) -> list[tuple[np.ndarray, list[int]]]:
    rng = np.random.default_rng(seed)
    th = task.policy.parameters
    return [(th + 0.05 * rng.standard_normal(th.shape), []) for _ in range(n)]


def throughput(quick: bool) -> None:
    import ray

    from primitives.learn.executors import ProcessExecutor, RayExecutor, SequentialExecutor
    from primitives.learn.optimize import _Evaluate

    task = snippet_task()
    fn = _Evaluate(task, None)
    n, repeats = (8, 2) if quick else (24, 5)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    executors = {"sequential": SequentialExecutor(), "2 processes": ProcessExecutor(2),
                 "ray, 2 CPUs": RayExecutor()}
    for ex in executors.values():  # warm up: workers started, robot loaded
        ex.map(fn, _episodes(task, 4, 0))
    rates: dict[str, list[float]] = {k: [] for k in executors}
    for r in range(repeats):
        for k, ex in executors.items():
            jobs = _episodes(task, n, r)
            t0 = time.perf_counter()
            ex.map(fn, jobs)
            rates[k].append(n / (time.perf_counter() - t0))
    for ex in executors.values():
        ex.close()
    ray.shutdown()
    med = {k: statistics.median(v) for k, v in rates.items()}
    print(f"\nthroughput, the docs' 1.5 s planar2 episode ({n} episodes per batch, "
          f"median of {repeats}):")
    for k, v in med.items():
        print(f"  {k:12s} {v:6.2f} episodes/s   x{v / med['sequential']:.2f} sequential")
    print(f"  ray / processes: {med['ray, 2 CPUs'] / med['2 processes']:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="few updates and episodes (CI)")
    args = ap.parse_args()
    import cma
    import ray

    print(f"{platform.node()} {platform.machine()} {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, numpy {np.__version__}, cma {cma.__version__}, "
          f"ray {ray.__version__}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}")
    demos(args.quick)
    throughput(args.quick)


if __name__ == "__main__":
    main()
