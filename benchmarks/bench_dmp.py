"""Same-run speed comparison of primitives.dmp against movement_primitives and pydmps.

Run on demand (not a test):  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_dmp.py [--quick]
(``--quick``: fewer repeats, for CI, which checks that it runs, not its timings).

The peers are optional and are not project dependencies: a missing one is skipped with a
message (``pip install movement_primitives pytransform3d pydmps`` to include them).
Rows: the paper's 2-DOF case (N=50, P=100; rollout of 3000 steps at 1 ms), a 7-DOF case
(N=100, P=1000 over 10 s; rollouts of 3000 steps and of 10 s at 1 ms), 1000 demonstrations
fitted in one call, and one online step of a 7-DOF DMP. Fits are from positions only, as the
peers do: "refit" fits one DMP object again, "new DMP" constructs and fits a new one each time
(what a new skill costs; ours reuses the process-wide operator of a DMP built alike), "first in
process" is the cold cost of a basis and grid never seen before. Times are medians of the
process CPU time (``time.process_time``), ours and the peers' raced in turn in every round
(15 rounds); ratios are peer / ours, the median of the rounds' ratios.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time
import warnings

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before NumPy loads BLAS

import numpy as np

from primitives.dmp import DMP

try:
    from movement_primitives.dmp import DMP as MPDMP
except Exception as exc:  # noqa: BLE001 - any import failure means "peer not available"
    MPDMP = None
    print(f"movement_primitives not available ({exc}); skipping it")
try:
    from pydmps.dmp_discrete import DMPs_discrete
except Exception as exc:  # noqa: BLE001
    DMPs_discrete = None
    print(f"pydmps not available ({exc}); skipping it")

warnings.filterwarnings("ignore")


QUICK = "--quick" in sys.argv


ROUNDS = 15  # each row: an odd number of interleaved rounds, ours and the peers in each


def median_time(fn, repeat=ROUNDS, number=1):
    """Median process CPU time [s] of one call of ``fn`` (``repeat`` rounds of ``number``)."""
    return statistics.median(race({"x": (fn, number)}, repeat)["x"])


def race(cases, repeat=ROUNDS):
    """CPU time [s] of one call of each case ``name: (fn, number)`` in every round.

    Every round times each case in turn (``number`` calls on ``time.process_time``, the CPU
    time of this process: what other processes on a shared machine take is not counted), so
    a change of machine load hits ours and the peers alike; a ratio is the median of the
    rounds' ratios.
    """
    if QUICK:
        repeat = min(repeat, 2)
    out = {k: [] for k in cases}
    for _ in range(repeat):
        for name, (fn, number) in cases.items():
            number = 1 if QUICK else number
            t0 = time.process_time()
            for _ in range(number):
                fn()
            out[name].append((time.process_time() - t0) / number)
    return out


def row(name, ours, mp=None, pydmps=None, repeat=ROUNDS, per=1):
    """A table row: ours and the peers that are installed, raced (see :func:`race`).

    Each time is a median per call; each peer's ``x`` the median of the rounds' ratios.
    """
    cases = {"ours": ours}
    if mp is not None and MPDMP is not None:
        cases["mp"] = mp
    if pydmps is not None and DMPs_discrete is not None:
        cases["pydmps"] = pydmps
    res = race(cases, repeat)
    out = {"name": name, **{k: statistics.median(v) / per for k, v in res.items()}}
    for k in ("mp", "pydmps"):
        if k in res:
            out[f"{k}/ours"] = statistics.median(p / o for p, o in zip(res[k], res["ours"]))
    return out


def min_jerk(t, a, b, duration):
    u = np.clip(t / duration, 0, 1)[:, None]
    return a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)


def demo(n_dims, n_samples, duration, rng):
    t = np.linspace(0, duration, n_samples)
    a, b = rng.normal(size=n_dims), rng.normal(size=n_dims) + 1.0
    y = min_jerk(t, a, b, duration) + 0.05 * np.sin(3 * t)[:, None] * np.arange(1, n_dims + 1)
    return t, y


def fresh_fit_row(t, y, n_basis, number):
    """A DMP constructed and fitted from positions each time: what a new skill costs.

    Ours reuses the process-wide operator of a previous DMP built alike (same basis, gains
    and normalised grid); the first fit of such a DMP in a process is the "cold" row.
    """
    n = y.shape[1]
    dt = float(t[1] - t[0])
    return row(f"fit {n}-DOF (N={n_basis}, P={t.size}), new DMP",
               (lambda: DMP.discrete(n, n_basis=n_basis).fit(t, y), number[0]),
               (lambda: MPDMP(n_dims=n, execution_time=float(t[-1]), dt=dt,
                              n_weights_per_dim=n_basis).imitate(t, y), number[1]),
               (lambda: DMPs_discrete(n_dmps=n, n_bfs=n_basis, dt=dt).imitate_path(y.T),
                number[2]))


def cold_fit_row(t, y, n_basis):
    """The first fit of a DMP with a basis and grid never seen in this process."""
    from primitives.dmp import position_regression

    n = y.shape[1]

    def cold():
        position_regression._SHARED.clear()
        DMP.discrete(n, n_basis=n_basis).fit(t, y)

    return row(f"fit {n}-DOF (N={n_basis}, P={t.size}), first in process", (cold, 5))


def many_row(rng, count=100):
    """One 7-DOF DMP from 100 demonstrations of different durations (1000 samples each).

    movement_primitives has no multi-demonstration DMP fit: the same is one imitation per
    demonstration (each its own duration) and the mean of the weights.
    """
    demos = []
    for _ in range(count):
        duration = 10.0 * (1.0 + 0.1 * rng.standard_normal())
        tk, yk = demo(7, 1000, duration, rng)
        demos.append((tk, yk))

    def mp_many():
        ws = []
        for tk, yk in demos:
            m = MPDMP(n_dims=7, execution_time=float(tk[-1]), dt=float(tk[1] - tk[0]),
                      n_weights_per_dim=100)
            m.imitate(tk, yk)
            ws.append(m.get_weights())
        return np.mean(ws, axis=0)

    return row(f"one 7-DOF DMP from {count} demos (N=100, P=1000)",
               (lambda: DMP.discrete(7, n_basis=100).fit_many(demos), 1), (mp_many, 1),
               repeat=3)


def peer(make, *steps):
    """A configured peer object (None when the peer is not installed)."""
    if make is None:
        return None
    obj = make()
    for step in steps:
        step(obj)
    return obj


def rows():
    rng = np.random.default_rng(0)
    results = []
    mp = lambda **kw: (lambda: MPDMP(**kw)) if MPDMP is not None else None  # noqa: E731
    pd = lambda **kw: (lambda: DMPs_discrete(**kw)) if DMPs_discrete is not None else None  # noqa: E731,E501

    # --- 2-DOF paper case -------------------------------------------------------------
    t, y = demo(2, 100, 1.0, rng)
    ours = DMP.discrete(2, n_basis=50)
    m2 = peer(mp(n_dims=2, execution_time=1.0, dt=0.01, n_weights_per_dim=50))
    p2 = peer(pd(n_dmps=2, n_bfs=50, dt=0.01))
    results.append(row("fit 2-DOF (N=50, P=100), refit", (lambda: ours.fit(t, y), 200),
                       (lambda: m2.imitate(t, y), 50), (lambda: p2.imitate_path(y.T), 20)))
    results.append(fresh_fit_row(t, y, 50, number=(200, 50, 20)))

    fitted = ours.fit(t, y)
    times = np.arange(0, 3, 1e-3)
    m2r = peer(mp(n_dims=2, execution_time=1.0, dt=0.001, n_weights_per_dim=50),
               lambda m: m.imitate(t, y), lambda m: m.configure(start_y=y[0], goal_y=y[-1]))
    p2r = peer(pd(n_dmps=2, n_bfs=50, dt=0.001), lambda p: p.imitate_path(y.T))
    results.append(row("rollout 2-DOF, 3000 steps (per step)", (lambda: fitted.rollout(times), 20),
                       (lambda: m2r.open_loop(run_t=3.0, step_function="euler-cython"), 1),
                       (lambda: p2r.rollout(timesteps=3000), 1), per=3000))

    # --- 7-DOF ------------------------------------------------------------------------
    t7, y7 = demo(7, 1000, 10.0, rng)
    ours7 = DMP.discrete(7, n_basis=100)
    m7 = peer(mp(n_dims=7, execution_time=10.0, dt=0.01, n_weights_per_dim=100))
    p7 = peer(pd(n_dmps=7, n_bfs=100, dt=0.01))
    results.append(row("fit 7-DOF (N=100, P=1000), refit", (lambda: ours7.fit(t7, y7), 20),
                       (lambda: m7.imitate(t7, y7), 2), (lambda: p7.imitate_path(y7.T), 1)))
    results.append(fresh_fit_row(t7, y7, 100, number=(20, 2, 1)))
    results.append(many_row(rng))

    f7 = ours7.fit(t7, y7)
    times3 = np.arange(0, 3, 1e-3)
    m3 = peer(mp(n_dims=7, execution_time=3.0, dt=0.001, n_weights_per_dim=100),
              lambda m: m.imitate(t7 * 0.3, y7),
              lambda m: m.configure(start_y=y7[0], goal_y=y7[-1]))
    p3 = peer(pd(n_dmps=7, n_bfs=100, dt=0.001), lambda p: p.imitate_path(y7.T))
    results.append(row("rollout 7-DOF (N=100), 3000 steps (per step)",
                       (lambda: f7.rollout(times3, tau=3.0), 10),
                       (lambda: m3.open_loop(step_function="euler-cython"), 1),
                       (lambda: p3.rollout(timesteps=3000), 1), per=3000))

    times7 = np.arange(0, 10, 1e-3)
    m7r = peer(mp(n_dims=7, execution_time=10.0, dt=0.001, n_weights_per_dim=100),
               lambda m: m.imitate(t7, y7), lambda m: m.configure(start_y=y7[0], goal_y=y7[-1]))
    p7r = peer(pd(n_dmps=7, n_bfs=100, dt=0.001), lambda p: p.imitate_path(y7.T))
    results.append(row("rollout 7-DOF, 10 s at 1 ms (per step)", (lambda: f7.rollout(times7), 5),
                       (lambda: m7r.open_loop(step_function="euler-cython"), 1),
                       (lambda: p7r.rollout(timesteps=10000), 1), repeat=5, per=10000))

    results.append(cold_fit_row(t, y, 50))
    results.append(cold_fit_row(t7, y7, 100))

    # --- batch of 1000 ----------------------------------------------------------------
    tb = np.linspace(0, 1, 100)
    yb = np.stack([demo(2, 100, 1.0, rng)[1] for _ in range(1000)])
    mb = peer(mp(n_dims=2, execution_time=1.0, dt=0.01, n_weights_per_dim=50))
    pb = peer(pd(n_dmps=2, n_bfs=50, dt=0.01))
    results.append(row("fit 1000 demos 2-DOF (one call vs 1000)",
                       (lambda: ours.fit_batch(tb, yb), 1),
                       (lambda: [mb.imitate(tb, yk) for yk in yb], 1),
                       (lambda: [pb.imitate_path(yk.T) for yk in yb], 1), repeat=3))

    # --- online step, 7-DOF -----------------------------------------------------------
    def ours_steps():
        step = f7.start().step
        for _ in range(5000):
            step(1e-3)

    mo = peer(mp(n_dims=7, execution_time=10.0, dt=0.001, n_weights_per_dim=100),
              lambda m: m.imitate(t7, y7), lambda m: m.configure(start_y=y7[0], goal_y=y7[-1]))
    po = peer(pd(n_dmps=7, n_bfs=100, dt=0.001), lambda p: p.imitate_path(y7.T))

    def mp_steps():
        mo.reset()
        yy, yd = y7[0].copy(), np.zeros(7)
        for _ in range(5000):
            yy, yd = mo.step(yy, yd, step_function="euler-cython")

    def pd_steps():
        po.reset_state()
        for _ in range(5000):
            po.step()

    results.append(row("online step 7-DOF (N=100)", (ours_steps, 1), (mp_steps, 1),
                       (pd_steps, 1), per=5000))
    return results


def fmt(x):
    if x is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if x >= scale:
            return f"{x / scale:.3g} {unit}"
    return f"{x / 1e-9:.3g} ns"


def main():
    import numpy
    import scipy

    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, NumPy {numpy.__version__}, SciPy "
          f"{scipy.__version__}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}"
          f"{' (quick)' if QUICK else ''}")
    res = rows()
    head = f"| {'case':42s} | {'primitives':>11s} | {'movement_primitives':>19s} | " \
           f"{'pydmps':>10s} | {'mp / ours':>9s} | {'pydmps / ours':>13s} |"
    print(head)
    print("|" + "|".join("-" * (len(c)) for c in head.split("|")[1:-1]) + "|")
    for r in res:
        mp, pd = r.get("mp"), r.get("pydmps")
        rm = f"{r['mp/ours']:.1f}x" if mp else "-"
        rp = f"{r['pydmps/ours']:.1f}x" if pd else "-"
        print(f"| {r['name']:42s} | {fmt(r['ours']):>11s} | {fmt(mp):>19s} | {fmt(pd):>10s} "
              f"| {rm:>9s} | {rp:>13s} |")


if __name__ == "__main__":
    main()
