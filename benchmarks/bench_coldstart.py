"""Time to first result: fresh interpreters, timed from outside (wall and CPU time).

    python benchmarks/bench_coldstart.py [--quick]

Rows: ``import primitives``; the floor of any robot load (``import numpy, mujoco``, not
ours); loading planar2 and the Panda; importing, constructing, fitting and rolling out a first
DMP; a first native run. Each is the median, over 9 pairs of fresh processes started one after
the other, of the time over a bare interpreter's start; every round runs a pair of each row, in
reverse order every other round, so that the machine's drift falls on every row alike. The
processes run as after ``pip install`` (which compiles every module to bytecode): our modules'
bytecode is cached in a temporary folder, also when ``PYTHONDONTWRITEBYTECODE`` is set; the
last column is the CPU time with it unset (every module of ours compiled from source in every
process, as in an editable install that writes no bytecode). Then the modules that dominate a
cold ``robots.load("planar2")``, from ``python -X importtime`` (self time, one run), and
whether it imported Pinocchio, SciPy, matplotlib, cffi or ran pyGLFW.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import tempfile
from collections.abc import Iterator

import _bench  # before numpy: pins BLAS to one thread

CASES = {
    "import primitives": ("import primitives", 0.1),
    # what any robot load pays before a line of ours: the two imports MuJoCo needs
    "floor: import numpy, mujoco (not ours)": ("import numpy, mujoco", None),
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


@contextlib.contextmanager
def bytecode(cached: bool, folder: str) -> Iterator[None]:
    """Child processes cache bytecode in ``folder`` (``cached``) or write none at all."""
    saved = {k: os.environ.get(k) for k in ("PYTHONDONTWRITEBYTECODE", "PYTHONPYCACHEPREFIX")}
    if cached:
        os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
        os.environ["PYTHONPYCACHEPREFIX"] = folder
    else:
        os.environ["PYTHONDONTWRITEBYTECODE"] = "1"
        os.environ.pop("PYTHONPYCACHEPREFIX", None)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


CHECK = ("import sys; from primitives import _startup; print(sorted(m for m in ('pinocchio', "
         "'scipy', 'matplotlib', 'cffi', 'pycparser') if m in sys.modules) + (['glfw'] if "
         "'glfw' in sys.modules and not _startup.is_deferred('glfw') else []))")


def main() -> None:
    args = _bench.arguments(__doc__.splitlines()[0])
    repeats = 1 if args.quick else 9
    print(_bench.machine())
    print(f"{'cold start':46s} {'wall [s]':>9s} {'CPU [s]':>8s} {'goal [s]':>9s} "
          f"{'':7s} {'CPU, no bytecode [s]':>20s}")
    codes = [code for code, _ in CASES.values()]
    with tempfile.TemporaryDirectory() as folder:
        with bytecode(True, folder):
            _bench.cold_rounds(codes, 1)  # writes the bytecode
            cached = _bench.cold_rounds(codes, repeats)
        with bytecode(False, folder):
            compiling = _bench.cold_rounds(codes, repeats)
        for (label, (_, goal)), (wall, cpu), (_w, cpu_compiling) in zip(
                CASES.items(), cached, compiling):
            met = "" if goal is None else "met" if wall <= goal else "NOT met"
            verdict = "" if goal is None else f"{goal:9.2f} {met:7s}"
            print(f"{label:46s} {wall:9.3f} {cpu:8.3f} {verdict:17s} {cpu_compiling:20.3f}",
                  flush=True)
        with bytecode(True, folder):
            print("what a cold robots.load('planar2') imports, by top-level package (self time):")
            for line in importtime(CASES["load planar2"][0], 8):
                print(line)
            out = subprocess.run([sys.executable, "-c", CASES["load planar2"][0] + "; " + CHECK],
                                 check=True, capture_output=True, text=True).stdout.strip()
    print(f"of Pinocchio, SciPy, matplotlib, cffi, pycparser, pyGLFW it ran: {out}")


if __name__ == "__main__":
    main()
