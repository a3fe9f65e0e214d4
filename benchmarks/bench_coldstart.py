"""Time to first result: fresh interpreters, timed from outside (wall and CPU time).

    python benchmarks/bench_coldstart.py [--quick]

Rows: ``import primitives``; loading planar2 and the Panda; importing, constructing, fitting and
rolling out a first DMP; a first native run. Each is the median over fresh processes minus a
bare interpreter's start. Then the modules that dominate a cold ``robots.load("planar2")``,
from ``python -X importtime`` (self time, one run).
"""

from __future__ import annotations

import os
import subprocess
import sys

import _bench  # before numpy: pins BLAS to one thread

CASES = {
    "import primitives": ("import primitives", 0.1),
    "load planar2": ("import primitives as pm; pm.robots.load('planar2')", 0.3),
    "load panda": ("import primitives as pm; pm.robots.load('panda')", 0.3),
    "first DMP (import, construct, fit, roll out)": (
        "import numpy as np, primitives as pm; t = np.linspace(0, 1, 100); "
        "y = np.c_[t**2, np.sin(t)]; d = pm.dmp.DMP.discrete(n_dims=2, n_basis=50).fit(t, y); "
        "d.rollout(np.arange(0, 1, 1e-3))", 0.3),
    "first native run (planar2, 10 ms)": (
        "import primitives as pm; from primitives import native; "
        "native.run(pm.robots.load('planar2'), pm.eda.JointDamping(1.0), 0.01)", None),
}


def importtime(code: str, top: int) -> list[str]:
    err = subprocess.run([sys.executable, "-X", "importtime", "-c", code], check=True,
                         capture_output=True, text=True, env=os.environ.copy()).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        _, self_us, cum, name = (x.strip() for x in line.replace("import time:", "|").split("|"))
        rows.append((int(self_us), int(cum), name.strip()))
    roots: dict[str, int] = {}
    for self_us, _, name in rows:
        root = name.split(".")[0]
        roots[root] = roots.get(root, 0) + self_us
    total = sum(roots.values())
    best = sorted(roots.items(), key=lambda kv: -kv[1])[:top]
    return [f"  {name:28s} {us / 1e3:7.1f} ms ({us / total:4.0%})" for name, us in best]


def main() -> None:
    args = _bench.arguments(__doc__.splitlines()[0])
    repeats = 1 if args.quick else 5
    print(_bench.machine())
    print(f"{'cold start':46s} {'wall [s]':>9s} {'CPU [s]':>8s} {'goal [s]':>9s}")
    for label, (code, goal) in CASES.items():
        wall, cpu = _bench.cold(code, repeats)
        verdict = "" if goal is None else f"{goal:9.2f} {'met' if wall <= goal else 'NOT met'}"
        print(f"{label:46s} {wall:9.3f} {cpu:8.3f} {verdict}", flush=True)
    print("what a cold robots.load('planar2') imports, by top-level package (self time):")
    for line in importtime(CASES["load planar2"][0], 8):
        print(line)


if __name__ == "__main__":
    main()
