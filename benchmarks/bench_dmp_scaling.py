"""How a DMP's fit and rollout cost grow with the basis count and the number of demonstrations.

    python benchmarks/bench_dmp_scaling.py [--quick]

Two tables, process CPU time (``time.process_time``), medians of interleaved rounds, BLAS pinned
to one thread, movement_primitives (if installed) raced in the same rounds:

1. Against the basis count N (10 to 500), one 7-DOF demonstration of 1000 samples over 10 s (the
   7-DOF case of ``bench_dmp.py``), fitted from positions and rolled out for 3000 steps at 1 ms:
   the first fit with a basis never seen in the process (it builds the regression operator), a
   new DMP fitted with the operator kept, and, of that, the two matrix products of the solve
   (weights and residual, timed alone on arrays of the same shapes); the first rollout on a new
   time grid (it builds the rollout plan) and a rollout with the plan kept, with the minor page
   faults of each such rollout (memory the kernel maps afresh: on this machine a process can
   fault in each rollout's arrays again for long stretches, about 1 ms a rollout).
2. Against the number of demonstrations B (1, 10, 100, 1000), 2-DOF, N = 50, 100 samples each
   (the paper's case): ``fit_batch`` (B DMPs in one call), ``fit_many`` (one DMP from all B, each
   demonstration 5 % longer or shorter than the last so that their grids differ), B separate
   calls of ``fit``, and movement_primitives' B imitations; per demonstration.

The last lines say which part dominates where, from the figures above them.
"""

from __future__ import annotations

import resource
import statistics
import time
import warnings
from collections.abc import Callable

import _bench  # before numpy: pins BLAS to one thread
import numpy as np

from primitives.dmp import DMP, position_regression
from primitives.dmp.position_regression import DEFAULT_RIDGE, shared_position_operator
from primitives.dmp.rollout_plan import clear_plans

try:
    from movement_primitives.dmp import DMP as MPDMP
except Exception:  # noqa: BLE001 - any import failure means "peer not available"
    MPDMP = None

warnings.filterwarnings("ignore")  # fit warnings (few samples per basis at N = 500) are not timed

CPU = time.process_time


def per_call(fn: Callable[[], object], number: int, faults: list[float] | None = None
             ) -> Callable[[], float]:
    """A case: CPU seconds per call of ``fn``, over ``number`` calls.

    ``faults``, if given, receives the minor page faults per call of every round: memory the
    kernel maps afresh, whose cost (system time) the CPU time includes.
    """
    def case() -> float:
        f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        t0 = CPU()
        for _ in range(number):
            fn()
        dt = (CPU() - t0) / number
        if faults is not None:
            faults.append((resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0) / number)
        return dt
    return case


def demo(n: int, p: int, duration: float, rng: np.random.Generator
         ) -> tuple[np.ndarray, np.ndarray]:
    """A minimum-jerk reach with a small wave on top, ``p`` samples of ``n`` dimensions."""
    t = np.linspace(0.0, duration, p)
    u = (t / duration)[:, None]
    a, b = rng.normal(size=n), rng.normal(size=n) + 1.0
    y = a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)
    return t, y + 0.05 * np.sin(3 * t)[:, None] * np.arange(1, n + 1)


def products(dmp: DMP, t: np.ndarray, n: int, b: int = 1) -> Callable[[], object]:
    """The solve's two products (weights, residual) on arrays of a fit's shapes."""
    op, resp = shared_position_operator(dmp.forcing_term, dmp.transformation, dmp.alpha_s,
                                        t - t[0], DEFAULT_RIDGE)[:2]
    rhs = np.random.default_rng(1).standard_normal((t.size, b * n))

    def run() -> object:
        w = op @ rhs
        return resp @ w - rhs
    return run


def basis_table(counts: list[int], repeats: int, scale: int) -> tuple[list[str], dict]:
    rng = np.random.default_rng(0)
    t, y = demo(7, 1000, 10.0, rng)
    times = np.arange(0.0, 3.0, 1e-3)
    shift = iter(range(1, 10**9))
    lines = [f"1. against the basis count N: 7-DOF, P = 1000 samples over 10 s, rollout "
             f"3000 steps at 1 ms; CPU time, median of {repeats} interleaved rounds",
             f"{'N':>5s} {'first fit':>10s} {'new DMP':>10s} {'products':>10s} "
             f"{'mp fit':>10s} {'mp/ours':>8s} | {'1st rollout':>11s} {'rollout':>10s} "
             f"{'per step':>9s} {'faults':>6s} {'mp/step':>9s} {'mp/ours':>8s}"]
    out = {}
    for nb in counts:
        fitted = DMP.discrete(7, n_basis=nb).fit(t, y)  # the operator, kept
        cases: dict[str, Callable[[], float]] = {}

        def cold_fit(nb: int = nb) -> None:
            position_regression._SHARED.clear()
            DMP.discrete(7, n_basis=nb).fit(t, y)

        def cold_rollout(f: DMP = fitted) -> None:
            clear_plans()  # a grid never seen: its plan is built
            f.rollout(times + 1e-9 * next(shift))

        cases["first fit"] = per_call(cold_fit, max(1, scale // 4))
        cases["new DMP"] = per_call(lambda nb=nb: DMP.discrete(7, n_basis=nb).fit(t, y), scale)
        cases["products"] = per_call(products(fitted, t, 7), scale)
        cases["first rollout"] = per_call(cold_rollout, max(1, scale // 4))
        faults: list[float] = []
        cases["rollout"] = per_call(lambda f=fitted: f.rollout(times), scale, faults)
        if MPDMP is not None:
            m = MPDMP(n_dims=7, execution_time=10.0, dt=0.01, n_weights_per_dim=nb)
            r = MPDMP(n_dims=7, execution_time=3.0, dt=0.001, n_weights_per_dim=nb)
            r.imitate(t * 0.3, y)
            r.configure(start_y=y[0], goal_y=y[-1])
            cases["mp fit"] = per_call(lambda m=m: m.imitate(t, y), 1)
            cases["mp rollout"] = per_call(lambda r=r: r.open_loop(step_function="euler-cython"),
                                           1)
        raw = _bench.rounds(cases, repeats)
        res = {k: statistics.median(v) for k, v in raw.items()}
        res["faults"] = statistics.median(faults)
        if MPDMP is not None:
            res["fit ratio"] = _bench.round_ratio(raw, "mp fit", "new DMP")
            res["rollout ratio"] = _bench.round_ratio(raw, "mp rollout", "rollout")
        out[nb] = res
        nan = float("nan")
        lines.append(
            f"{nb:5d} {_t(res['first fit'])} {_t(res['new DMP'])} {_t(res['products'])} "
            f"{_t(res.get('mp fit', nan))} {res.get('fit ratio', nan):7.1f}x | "
            f"{_t(res['first rollout']):>11s} {_t(res['rollout'])} "
            f"{_t(res['rollout'] / times.size):>9s} {res['faults']:6.0f} "
            f"{_t(res.get('mp rollout', nan) / times.size):>9s} "
            f"{res.get('rollout ratio', nan):7.1f}x")
    return lines, out


def demo_cases(ours: DMP, t: np.ndarray, ys: np.ndarray, demos: list
               ) -> dict[str, Callable[[], float]]:
    """The cases of one row of the demonstrations table (``len(ys)`` demonstrations)."""
    b = len(ys)
    number = max(1, 200 // b)
    cases = {"fit_batch": per_call(lambda: ours.fit_batch(t, ys), number),
             "fit_many": per_call(lambda: ours.fit_many(demos), number),
             "B x fit": per_call(lambda: [ours.fit(t, yk) for yk in ys], number),
             "products": per_call(products(ours, t, 2, b), number)}
    if MPDMP is not None:
        m = MPDMP(n_dims=2, execution_time=1.0, dt=0.01, n_weights_per_dim=50)
        cases["mp"] = per_call(lambda: [m.imitate(t, yk) for yk in ys], 1)
    return cases


def demo_table(counts: list[int], repeats: int) -> tuple[list[str], dict]:
    rng = np.random.default_rng(2)
    t = np.linspace(0.0, 1.0, 100)
    lines = [f"2. against the number of demonstrations B: 2-DOF, N = 50, P = 100 samples each; "
             f"per demonstration, CPU time, median of {repeats} interleaved rounds",
             f"{'B':>5s} {'fit_batch':>10s} {'fit_many':>10s} {'B x fit':>10s} {'products':>10s} "
             f"{'mp':>10s} {'mp/batch':>9s}"]
    out = {}
    for b in counts:
        ys = np.stack([demo(2, 100, 1.0, rng)[1] for _ in range(b)])
        demos = [(t * 1.05 ** (k % 7 - 3), ys[k]) for k in range(b)]
        ours = DMP.discrete(2, n_basis=50)
        ours.fit(t, ys[0])
        ours.fit_many(demos)  # every grid's operator kept
        raw = _bench.rounds(demo_cases(ours, t, ys, demos), repeats)
        res = {k: statistics.median(v) / b for k, v in raw.items()}
        if MPDMP is not None:
            res["ratio"] = _bench.round_ratio(raw, "mp", "fit_batch")
        out[b] = res
        nan = float("nan")
        lines.append(f"{b:5d} {_t(res['fit_batch'])} {_t(res['fit_many'])} {_t(res['B x fit'])} "
                     f"{_t(res['products'])} {_t(res.get('mp', nan))} "
                     f"{res.get('ratio', nan):8.1f}x")
    return lines, out


def _t(s: float) -> str:
    """A time in the unit that reads best, 10 characters."""
    if s != s:
        return f"{'-':>10s}"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return f"{s / f:7.3g} {unit:2s}"
    return f"{s / 1e-9:7.3g} ns"


def summary(basis: dict, demos: dict) -> list[str]:
    lo, hi = min(basis), max(basis)
    a, z = basis[lo], basis[hi]
    fixed = a["new DMP"] - a["products"]
    lines = [
        f"where the time goes: a new DMP's fit at N = {lo} is {fixed / a['new DMP']:.0%} fixed "
        f"per call (checks, the targets, the residual's norms, the DMP object and its report) and "
        f"{a['products'] / a['new DMP']:.0%} the solve's products; at N = {hi} the products are "
        f"{z['products'] / z['new DMP']:.0%}.",
        f"  a first fit builds the operator: {a['first fit'] / a['new DMP']:.1f}x a kept one's "
        f"fit at N = {lo}, {z['first fit'] / z['new DMP']:.1f}x at N = {hi} (its Gram matrix "
        f"and solves grow as N^2 P); it is kept for the process, by basis, gains and grid.",
        f"  a rollout with its plan kept costs {_t(a['rollout']).strip()} at N = {lo} and "
        f"{_t(z['rollout']).strip()} at N = {hi} ({a['faults']:.0f} and {z['faults']:.0f} page "
        f"faults); a first rollout on a new grid builds the plan "
        f"({a['first rollout'] / a['rollout']:.1f}x at N = {lo}, "
        f"{z['first rollout'] / z['rollout']:.1f}x at N = {hi}).",
    ]
    cold = [nb for nb, r in basis.items() if r["faults"] >= 1]
    if cold:
        warm = [r["rollout"] for nb, r in basis.items() if r["faults"] < 1]
        lines.append(
            f"  the rollouts at N = {', '.join(map(str, cold))} each faulted in "
            f"{max(basis[nb]['faults'] for nb in cold):.0f} pages or fewer (the 'faults' "
            f"column: memory the kernel maps afresh, whose system time the CPU time counts)"
            + (f"; the rows without faults cost {_t(min(warm)).strip()} to "
               f"{_t(max(warm)).strip()} a rollout" if warm else "")
            + ". Which state a process is in follows its earlier allocations, not the DMP.")
    b0, b1 = min(demos), max(demos)
    d0, d1 = demos[b0], demos[b1]
    lines.append(
        f"  per demonstration, fit_batch costs {d1['fit_batch'] * 1e6:.1f} us at B = {b1} "
        f"against {d0['fit_batch'] * 1e6:.1f} us at B = {b0}: the call's fixed cost spreads "
        f"over the batch and what stays is each DMP object and its report "
        f"({d1['products'] / d1['fit_batch']:.0%} products); fit_many builds one DMP, "
        f"{d1['fit_many'] * 1e6:.1f} us per demonstration at B = {b1} (time-normalising "
        f"each one onto the common grid); B separate fits cost "
        f"{d1['B x fit'] * 1e6:.1f} us each.")
    if "ratio" in d1 and "fit ratio" in z:
        lines.append(
            f"  against movement_primitives the fit's lead goes from {a['fit ratio']:.1f}x "
            f"(N = {lo}) to {z['fit ratio']:.1f}x (N = {hi}) and the rollout's from "
            f"{a['rollout ratio']:.0f}x to {z['rollout ratio']:.0f}x; fit_batch leads "
            f"{d0['ratio']:.1f}x at B = {b0} and {d1['ratio']:.1f}x at B = {b1}.")
    return lines


def main() -> None:
    args = _bench.arguments(__doc__.splitlines()[0])
    print(_bench.machine())
    if MPDMP is None:
        print("movement_primitives not installed: its columns are '-' "
              "(pip install movement_primitives pytransform3d)")
    counts, repeats, scale = ([10, 50], 2, 2) if args.quick else ([10, 25, 50, 100, 200, 500],
                                                                   9, 20)
    lines, basis = basis_table(counts, repeats, scale)
    print("\n".join(lines), flush=True)
    lines, demos = demo_table([1, 10] if args.quick else [1, 10, 100, 1000],
                              2 if args.quick else 9)
    print("\n".join(lines), flush=True)
    print("\n".join(summary(basis, demos)))


if __name__ == "__main__":
    main()
