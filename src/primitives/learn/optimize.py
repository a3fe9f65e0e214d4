"""`optimize`: policy improvement by trial, with rollouts on any executor, resumable.

One update: the updater proposes ``samples`` parameter vectors; they, and the current mean, are
evaluated in one batch on the executor; the updater weighs the samples by their costs. All
samples of update ``u`` meet the same disturbance draws (common random numbers), keyed by
``(seed, u, repeat)``; the mean always meets the same evaluation draws, so the learning curve
compares like with like. After every update the result is saved (with ``resume=``), and a
resumed run replays the saved costs through a fresh updater before it goes on.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidParameterError
from .executors import Executor, as_executor
from .result import Failure, LearningResult
from .task import Episode, Task
from .updaters import make_updater

__all__ = ["optimize"]

#: PI^2 sums the per-tick costs over blocks of this many ticks (its time steps).
PI2_STRIDE = 10


def _key(seed: int, stream: int, u: int, r: int) -> int:
    return int(np.random.SeedSequence([seed, stream, u, r]).generate_state(1)[0])


class _Evaluate:
    """What a worker runs: ``(theta, keys) -> Episode`` on the task."""

    def __init__(self, task: Task, stride: int | None) -> None:
        self.task, self.stride = task, stride

    def __call__(self, job: tuple[np.ndarray, Sequence[int]]) -> Episode:
        ep = self.task.evaluate(job[0], job[1])
        if self.stride is None or ep.steps is None:
            return Episode(ep.cost, None, ep.error)
        n = ep.steps.shape[0] // self.stride * self.stride
        blocks = ep.steps[:n].reshape(-1, self.stride).sum(axis=1)
        blocks[-1] += ep.steps[n:].sum()
        return Episode(ep.cost, blocks, ep.error)


def optimize(task: Task, method: str = "pibb", *, updates: int = 40, samples: int = 10,
             seed: int = 0, executor: str | Executor = "sequential",
             resume: str | os.PathLike[str] | None = None, exploration: float = 1.0,
             progress: bool | None = None, **options: Any) -> LearningResult:
    """Improve ``task.policy`` by trial.

    Parameters
    ----------
    task : Task
        Robot, policy, cost, duration, disturbances.
    method : {"pibb", "pi2", "cma"}
        The updater (see :class:`~primitives.learn.PIBB`, :class:`~primitives.learn.PI2`,
        :class:`~primitives.learn.CMAES` and their base :class:`~primitives.learn.Updater`).
    updates : int
        Number of updates ``U``.
    samples : int
        Rollouts per update ``K`` (each averaged over ``task.repeats`` draws).
    seed : int
        Seed of the samples and the disturbance draws; the same seed gives the same result on
        every executor.
    executor : {"sequential", "processes", "ray"} or Executor
        Where rollouts run (a name: made and closed here).
    resume : path-like, optional
        A checkpoint file, written after every update. If it exists the run continues from
        it (and must have been made with the same method, samples, seed and options).
    exploration : float
        Multiplies the policy's initial exploration.
    progress : bool, optional
        A progress bar with the current cost; by default only on a terminal.
    **options
        The updater's options: ``h``, ``decay`` (PI^BB, PI^2), ``cma_options`` (CMA-ES).
        Unknown ones raise.

    Returns
    -------
    LearningResult
    """
    if isinstance(updates, bool) or not isinstance(updates, int) or updates < 1:
        raise InvalidParameterError(f"updates must be a positive integer; got {updates!r}")
    if not isinstance(task, Task):
        raise InvalidParameterError(f"task must be a primitives.learn.Task; got {task!r}")
    policy = task.policy
    lower, upper = policy.bounds
    stride = PI2_STRIDE if method == "pi2" else None
    opts = dict(options)
    if method == "pi2":
        step_times = task.times[::PI2_STRIDE][:len(task.times) // PI2_STRIDE]
        opts["activations"] = policy.activations(step_times)
    sigma = policy.exploration * float(exploration)
    updater = make_updater(method, policy.parameters, sigma, lower, upper, samples, seed, opts)
    settings = {"samples": samples, "exploration": float(exploration), "repeats": task.repeats,
                **{k: v for k, v in options.items() if k != "cma_options"}}
    if "cma_options" in options:
        settings["cma_options"] = repr(options["cma_options"])
    state = _State(method, seed, settings)
    state.params.append(updater.mean.copy())
    state.sigmas.append(updater.sigma.copy())
    path = None if resume is None else Path(resume)
    evaluate = _Evaluate(task, stride)
    keys_eval = [_key(seed, 2, 0, r) for r in range(task.repeats)]
    if path is not None and path.exists():
        _replay(state, updater, LearningResult.load(path), updates)
        if state.costs:  # the same samples; the same task? its first cost, once more
            _same_task(evaluate((state.params[0], keys_eval)).cost, state.costs[0])
    runner, owned = as_executor(executor)
    bar = _bar(progress, updates, state.u)
    try:
        while state.u < updates:
            u = state.u
            X = updater.ask()
            keys = [_key(seed, 1, u, r) for r in range(task.repeats)]
            jobs = [(updater.mean.copy(), keys_eval)] + [(x, keys) for x in X]
            eps = _run(runner, evaluate, jobs, u, state)
            state.costs.append(eps[0].cost)
            c = np.array([e.cost for e in eps[1:]])
            steps = None
            if stride is not None and all(e.steps is not None for e in eps[1:]):
                steps = np.array([e.steps for e in eps[1:]])
            updater.tell(X, c, steps)
            state.add(X, c, steps, updater)
            if path is not None:
                state.result(policy, complete=False).save(path)
            if bar is not None:
                bar.update(1)
                bar.set_postfix(cost=f"{eps[0].cost:.4g}")
        if len(state.costs) == updates:
            final = _run(runner, evaluate, [(updater.mean.copy(), keys_eval)], updates, state)
            state.costs.append(final[0].cost)
    finally:
        if bar is not None:
            bar.close()
        if owned:
            runner.close()
    result = state.result(policy, complete=True)
    if path is not None:
        result.save(path)
    return result


class _State:
    def __init__(self, method: str, seed: int, settings: dict[str, Any]) -> None:
        self.method, self.seed, self.settings = method, seed, settings
        self.costs: list[float] = []
        self.params: list[np.ndarray] = []
        self.sigmas: list[np.ndarray] = []
        self.samples: list[np.ndarray] = []
        self.rollout_costs: list[np.ndarray] = []
        self.steps: list[np.ndarray] = []
        self.failures: list[Failure] = []
        self.u = 0

    def add(self, X: np.ndarray, c: np.ndarray, steps: np.ndarray | None, updater: Any) -> None:
        self.samples.append(np.array(X))
        self.rollout_costs.append(np.array(c))
        if steps is not None:
            self.steps.append(steps)
        self.params.append(updater.mean.copy())
        self.sigmas.append(updater.sigma.copy())
        self.u += 1

    def result(self, policy: Any, complete: bool) -> LearningResult:
        d = self.params[0].shape[0]
        steps = np.array(self.steps) if self.steps and len(self.steps) == len(self.samples) \
            else np.zeros((len(self.samples), 0, 0))
        return LearningResult(
            self.method, self.seed, np.array(self.costs), np.array(self.params).reshape(-1, d),
            np.array(self.sigmas).reshape(-1, d),
            np.array(self.samples).reshape(len(self.samples), -1, d),
            np.array(self.rollout_costs).reshape(len(self.samples), -1), steps,
            tuple(self.failures), dict(self.settings),
            policy.with_parameters(self.params[-1]), complete)


def _run(runner: Executor, evaluate: _Evaluate, jobs: list[Any], u: int, state: _State
         ) -> list[Episode]:
    outs = runner.map(evaluate, jobs)
    eps = []
    for i, (job, out) in enumerate(zip(jobs, outs)):
        ep = out.value if out.error is None else Episode(math.inf, None, out.error)
        if ep.error is not None or not math.isfinite(ep.cost):
            state.failures.append(Failure(u, i - 1, np.array(job[0]), ep.error or "inf cost"))
            ep = Episode(math.inf, None, ep.error)
        eps.append(ep)
    return eps


def _replay(state: _State, updater: Any, saved: LearningResult, updates: int) -> None:
    mismatch = [k for k, v in state.settings.items() if saved.options.get(k) != v]
    if saved.method != state.method or saved.seed != state.seed or mismatch:
        raise InvalidParameterError(
            f"resume: the checkpoint was made by {saved.method!r} with seed {saved.seed} and "
            f"settings {saved.options}; this run is {state.method!r}, seed {state.seed}, "
            f"settings {state.settings}")
    if saved.updates > updates:
        raise InvalidParameterError(
            f"resume: the checkpoint has {saved.updates} updates, more than updates={updates}")
    for u in range(saved.updates):
        X = updater.ask()
        if not np.array_equal(X, saved.samples[u]):
            raise InvalidParameterError(
                f"resume: update {u} draws other samples than the checkpoint holds (another "
                "task or policy?)")
        steps = saved.step_costs[u] if saved.step_costs.size else None
        updater.tell(X, saved.rollout_costs[u], steps)
        state.add(X, saved.rollout_costs[u], steps, updater)
    state.costs = [float(c) for c in saved.costs[:saved.updates]]
    state.failures = list(saved.failures)
    state.failures = [f for f in state.failures if f.update < saved.updates]


def _same_task(now: float, saved: float) -> None:
    """Refuse to resume a run whose task costs another than the checkpoint's.

    The cost of the initial mean, evaluated again, must be the saved one (to rounding: the
    engines agree to about 1e-12); another cost function, disturbance or arm would continue a
    curve that is not this task's.
    """
    same = (now == saved) or (math.isfinite(now) and math.isfinite(saved)
                              and math.isclose(now, saved, rel_tol=1e-6, abs_tol=1e-12))
    if not same:
        raise InvalidParameterError(
            f"resume: the initial mean costs {now:.6g} on this task, {saved:.6g} in the "
            "checkpoint: another cost, disturbance or arm (resume only the task that made it)")


def _bar(progress: bool | None, total: int, done: int) -> Any:
    show = progress
    if show is None:
        show = sys.stderr.isatty() and "PYTEST_CURRENT_TEST" not in os.environ
    if not show:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=done, unit="update", desc="learning")

