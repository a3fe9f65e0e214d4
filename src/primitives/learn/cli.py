"""``primitives learn NAME``: run a named learning task, with a progress bar and figures.

Writes ``OUT/NAME.learn.npz`` (the resumable result, after every update), ``OUT/NAME.png``
(the learning curve and the learned ``K(t)`` with the via-point's time) and prints a summary:
on fresh disturbance draws, the learned schedule against fixed stiffnesses with the same
virtual trajectory.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["add_parser", "run"]

FIXED = (200.0, 1000.0)


def add_parser(sub: Any) -> None:
    """Add the ``learn`` subcommand to the CLI's subparsers."""
    from .library import TASKS

    p = sub.add_parser("learn", help="improve a variable-impedance policy by trial")
    p.add_argument("name", metavar="NAME", choices=sorted(TASKS),
                   help="; ".join(f"{k}: {v[1]}" for k, v in TASKS.items()))
    p.add_argument("--executor", default="processes", choices=["sequential", "processes", "ray"])
    p.add_argument("--engine", default="python", choices=["python", "native"],
                   help="native: episodes compiled into MuJoCo's step (needs numba, the "
                   "native extra; the same costs to rounding)")
    p.add_argument("--method", default=None, choices=["pibb", "pi2", "cma"])
    p.add_argument("--updates", type=int, default=None)
    p.add_argument("--samples", type=int, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="results", type=Path, help="output folder")
    p.add_argument("--resume", action="store_true",
                   help="continue from OUT/NAME.learn.npz if it exists")
    p.add_argument("--no-figures", action="store_true")


def compare(task: Any, theta: np.ndarray, draws: int = 24, seed: int = 10_000
            ) -> dict[str, float]:
    """Mean cost on fresh draws: the learned schedule and fixed K, same virtual trajectory."""
    from ..eda.variable import Schedule
    from .task import Task

    keys = [seed + i for i in range(draws)]
    learned = task.policy.with_parameters(theta)
    out = {"learned": task.evaluate(theta, keys).cost}
    for k in FIXED:
        pol = learned
        if isinstance(learned.stiffness, Schedule):
            fixed = learned.stiffness.with_weights(np.full(learned.stiffness.n_basis, k))
            pol = learned.with_parameters(np.concatenate([
                theta[:learned.virtual.weights.size], np.log(fixed.weights),
                theta[learned.virtual.weights.size + fixed.n_basis:]]))
        t2 = Task(task.robot, pol, task.cost, task.duration, q=task.q, dq=task.dq,
                  disturbance=task.disturbance, repeats=task.repeats, engine=task.engine)
        out[f"K={k:g}"] = t2.evaluate(pol.parameters, keys).cost
    return out


def figure(result: Any, via_time: float | None, duration: float) -> Any:
    """Learning curve (left) and learned K(t) with the via-point's time (right)."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    result.plot(ax=a)
    t = np.linspace(0.0, duration, 301)
    b.plot(t, result.policy.gain(t), label="learned K(t)")
    b.plot(t, result.policy.with_parameters(result.parameters[0]).gain(t), ":",
           label="initial")
    if via_time is not None:
        b.axvline(via_time, color="k", ls="--", lw=1, label="via-point time")
    b.set(xlabel="t [s]", ylabel="K [N/m]", title="stiffness schedule")
    b.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig


def run(args: argparse.Namespace) -> int:
    """Run the subcommand; returns the exit code."""
    from .library import make_task
    from .optimize import optimize

    lib = make_task(args.name, engine=args.engine)
    d = lib.defaults
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"{args.name}.learn.npz"
    if path.exists() and not args.resume:
        path.unlink()  # a fresh run; --resume continues instead
    result = optimize(lib.task, args.method or d["method"], updates=args.updates or d["updates"],
                      samples=args.samples or d["samples"], seed=args.seed,
                      executor=args.executor, resume=path, progress=True)
    print(f"{args.name}: cost {result.costs[0]:.4g} -> {result.costs[-1]:.4g} in "
          f"{result.updates} updates ({len(result.failures)} failed rollouts); {path}")
    policy = result.policy
    if lib.via_time is not None:
        k_via = float(policy.gain(lib.via_time - 0.05))
        k_end = float(policy.gain(lib.task.duration))
        print(f"K just before the via-point {k_via:.0f} N/m, at the end {k_end:.0f} N/m "
              f"(ratio {k_via / k_end:.2f})")
    if lib.task.disturbance is not None:
        scores = compare(lib.task, result.parameters[-1])
        print("fresh disturbances, mean cost: " + ", ".join(
            f"{k} {v:.4g}" for k, v in scores.items()))
    if not args.no_figures:
        fig = figure(result, lib.via_time, lib.task.duration)
        fig.savefig(args.out / f"{args.name}.png", dpi=120)
        print(f"figure: {args.out / f'{args.name}.png'}")
    return 0
