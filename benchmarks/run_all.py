"""Run every benchmark (``benchmarks/bench_*.py``) one after the other, each in its own process.

    python benchmarks/run_all.py --quick     # what CI runs: every benchmark must run, in short
    python benchmarks/run_all.py             # the full tables, for a quiet machine
    python benchmarks/run_all.py --write-docs native scaling coldstart   # and docs/speed.rst's

With ``--quick`` a benchmark must accept ``--quick`` (a short mode); one that does not is run
without it only when it declares no ``argparse`` options at all, and is otherwise reported as
failing. Exits 1 if any benchmark fails; timings are printed, never judged (a shared machine's
timings are not tests).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def benchmarks(only: list[str]) -> list[Path]:
    found = sorted(HERE.glob("bench_*.py"))
    if only:
        found = [p for p in found if any(o in p.stem for o in only)]
    return found


def command(path: Path, quick: bool) -> list[str]:
    args = [sys.executable, str(path)]
    text = path.read_text()
    if quick and ("--quick" in text or "argparse" in text):
        args.append("--quick")  # a script with options but no --quick fails loudly here
    return args


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="every benchmark in its short mode")
    parser.add_argument("--write-docs", action="store_true",
                        help="also save each output as docs/_speed_<name>.txt (docs/speed.rst "
                        "includes those of native, scaling and coldstart)")
    parser.add_argument("only", nargs="*", help="run only benchmarks whose name contains these")
    args = parser.parse_args()
    env = os.environ.copy()
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = "1"
    env.setdefault("MPLBACKEND", "Agg")
    failed = []
    for path in benchmarks(args.only):
        cmd = command(path, args.quick)
        print(f"=== {path.name} {' '.join(cmd[2:])}", flush=True)
        t0 = time.perf_counter()
        if args.write_docs:
            done = subprocess.run(cmd, env=env, cwd=HERE.parent, stdout=subprocess.PIPE,
                                  text=True)
            print(done.stdout, end="")
            if done.returncode == 0:
                name = path.stem.removeprefix("bench_")
                (HERE.parent / "docs" / f"_speed_{name}.txt").write_text(done.stdout)
        else:
            done = subprocess.run(cmd, env=env, cwd=HERE.parent)
        print(f"=== {path.name}: {'ok' if done.returncode == 0 else 'FAILED'} "
              f"in {time.perf_counter() - t0:.1f} s", flush=True)
        if done.returncode != 0:
            failed.append(path.name)
    if failed:
        print(f"failed: {', '.join(failed)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
