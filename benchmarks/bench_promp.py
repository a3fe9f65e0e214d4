"""Same-run speed and memory of primitives.promp against movement_primitives' ProMP.

Run on demand (not a test):  python benchmarks/bench_promp.py [--quick]

BLAS is pinned to one thread before numpy is imported. Rows (times are medians of interleaved
repeats; ratios are peer / ours):

1. a ProMP from 100 demonstrations of a 7-DOF movement (100 steps each, 20 basis functions per
   dimension): ours by ridge regression (the default) and by EM, against
   ``movement_primitives.promp.ProMP.imitate`` (EM over a dense (DOF x steps)^2 matrix per
   demonstration);
2. conditioning on one 7-DOF via-point (ours must take under 1 ms);
3. 10 demonstrations of 7 DOF x 1000 steps: our fit's time and tracemalloc peak (must be under
   1 s and 100 MB); movement_primitives would allocate a dense 7000 x 7000 matrix (392 MB) per
   demonstration, 3.9 GB for ten, so it is measured on one such demonstration only.

``--quick`` (for CI) uses 20 demonstrations, fewer repeats, and skips the peer's 7000 x 7000 run.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402

from primitives import __version__  # noqa: E402
from primitives.promp import ProMP  # noqa: E402

try:
    import movement_primitives
    from movement_primitives.promp import ProMP as MPProMP
except Exception as exc:  # noqa: BLE001 - any import failure means "peer not available"
    MPProMP = None
    print(f"movement_primitives not available ({exc}); skipping it")

warnings.filterwarnings("ignore")
N_BASIS, DOF = 20, 7


def demos(n, steps, rng):
    """n 7-DOF reaches with varied amplitudes and a via-point bump, on [0, 1] s."""
    t = np.linspace(0.0, 1.0, steps)
    s = 10 * t**3 - 15 * t**4 + 6 * t**5
    out = []
    for _ in range(n):
        goal = 1.0 + 0.1 * rng.standard_normal(DOF)
        bump = 0.2 * rng.standard_normal(DOF)
        y = s[:, None] * goal + np.sin(np.pi * t)[:, None] ** 2 * bump
        out.append((t, y + 1e-3 * rng.standard_normal(y.shape)))
    return out


def interleaved(fns, repeat):
    """Median seconds of each function, the functions called in turn ``repeat`` times."""
    times = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(v) for name, v in times.items()}


def peak_mb(fn):
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="short mode for CI")
    args = ap.parse_args(argv)
    quick = args.quick
    rng = np.random.default_rng(0)
    print(f"python {platform.python_version()}, numpy {np.__version__}, primitives "
          f"{__version__}, movement_primitives "
          f"{getattr(movement_primitives, '__version__', '?') if MPProMP else 'absent'}")
    print(f"machine: {platform.machine()} {platform.processor() or ''} {os.cpu_count()} cpus, "
          f"{platform.system()} {platform.release()}; BLAS threads pinned to 1")
    failures = []

    # --- 1. many demonstrations --------------------------------------------------------------
    n = 20 if quick else 100
    ds = demos(n, 100, rng)
    ours = ProMP(DOF, N_BASIS)
    fns = {"ours ridge": lambda: ours.fit(ds), "ours EM": lambda: ours.fit(ds, method="em")}
    if MPProMP is not None:
        Ts = np.array([t for t, _ in ds])
        Ys = np.array([y for _, y in ds])
        fns["movement_primitives"] = lambda: MPProMP(DOF, N_BASIS).imitate(Ts, Ys)
    med = interleaved(fns, 3 if quick else 5)
    print(f"\n1. ProMP from {n} demonstrations, {DOF} DOF x 100 steps, {N_BASIS} basis/dim")
    for name, sec in med.items():
        ratio = (f"  peer/ours = {med['movement_primitives'] / sec:7.1f}x"
                 if "movement_primitives" in med and name != "movement_primitives" else "")
        print(f"   {name:22s} {1e3 * sec:10.2f} ms{ratio}")
    if "movement_primitives" in med and med["movement_primitives"] / med["ours ridge"] < 10:
        failures.append("fit from many demonstrations is not 10x faster than the peer")

    # --- 2. conditioning ---------------------------------------------------------------------
    fitted = ours.fit(ds)
    via = fitted.mean(0.6) + 0.05
    fns = {"ours": lambda: fitted.condition(0.6, position=via, std=1e-3)}
    if MPProMP is not None:
        mp = MPProMP(DOF, N_BASIS)
        mp.from_weight_distribution(fitted.weight_mean, fitted.weight_covariance)
        fns["movement_primitives"] = lambda: mp.condition_position(
            via, 1e-6 * np.eye(DOF), t=0.6, t_max=1.0)
    reps = 50 if quick else 200
    med = interleaved(fns, reps)
    print(f"\n2. conditioning on one {DOF}-DOF via-point ({DOF * N_BASIS} weights)")
    for name, sec in med.items():
        ratio = (f"  peer/ours = {med['movement_primitives'] / sec:7.1f}x"
                 if "movement_primitives" in med and name == "ours" else "")
        print(f"   {name:22s} {1e3 * sec:10.3f} ms{ratio}")
    if med["ours"] > 1e-3:
        failures.append(f"conditioning took {1e3 * med['ours']:.2f} ms (> 1 ms)")

    # --- 3. long demonstrations: time and memory ---------------------------------------------
    big = demos(10, 1000, rng)
    sec = interleaved({"fit": lambda: ours.fit(big)}, 3 if quick else 5)["fit"]
    mb = peak_mb(lambda: ours.fit(big))
    print(f"\n3. 10 demonstrations of {DOF} DOF x 1000 steps")
    print(f"   ours ridge             {1e3 * sec:10.1f} ms, peak {mb:6.1f} MB (tracemalloc)")
    sec_em = interleaved({"fit": lambda: ours.fit(big, method="em")}, 3)["fit"]
    mb_em = peak_mb(lambda: ours.fit(big, method="em"))
    print(f"   ours EM                {1e3 * sec_em:10.1f} ms, peak {mb_em:6.1f} MB")
    if sec > 1.0 or mb > 100.0:
        failures.append(f"10 x 7 x 1000 fit: {sec:.2f} s, {mb:.0f} MB (limits 1 s, 100 MB)")
    if MPProMP is not None and not quick:
        one = big[:1]
        Ts = np.array([t for t, _ in one])
        Ys = np.array([y for _, y in one])
        t0 = time.perf_counter()
        mb_mp = peak_mb(lambda: MPProMP(DOF, N_BASIS).imitate(Ts, Ys, n_iter=1))
        sec_mp = time.perf_counter() - t0
        print(f"   movement_primitives, ONE demonstration, one EM iteration: {sec_mp:.1f} s, "
              f"peak {mb_mp:.0f} MB (ten would hold {10 * 7000**2 * 8 / 2**20:.0f} MB of "
              "dense matrices at once: not run)")
    elif MPProMP is not None:
        print("   movement_primitives: skipped in --quick (392 MB per demonstration)")

    print("\nall targets met" if not failures else "\nMISSED: " + "; ".join(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
