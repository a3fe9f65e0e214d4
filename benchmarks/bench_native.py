"""The native closed loop against the Python path and bare MuJoCo, measured in one run.

    python benchmarks/bench_native.py [--quick]

Rows: per-step cost of a whole recorded run (planar2: TaskImpedance + Repeller on a minimum-jerk
virtual trajectory; Panda: TaskImpedance + JointDamping + GravityCompensation), against a bare
``mj_step`` loop written in Python and a bare ``mujoco.rollout`` (the same loop in C); a batch of
episodes on 2 threads against 1 (and the same batch through mujoco.rollout without a callback,
pure C, in the same run: on a shared machine it shows what the other core allows); learning
episodes per second (the library task "reach": a 1.5 s planar2 episode, a variable impedance on
a DMP rollout whose weights change every episode) through Task.episode on the Python path and
with engine="native", and what remains of a native episode; the one-off cost of the first
native run in a fresh process (numba's import and the compilation). Medians of interleaved
repeats; the goals' ratios (2 threads / 1, Python / native) are medians of each round's ratio
between calls run side by side; BLAS pinned to one thread.
"""

from __future__ import annotations

import statistics
import time

import _bench  # before numpy: pins BLAS to one thread
import mujoco
import numpy as np
from mujoco import rollout

import primitives as pm
from primitives import native
from primitives.eda import GravityCompensation, JointDamping, Repeller, Submovement, TaskImpedance

GOALS = {"per step": 1.3, "batch": 1.7, "learning": 10.0}


def bare_loop(arm: pm.robots.RobotArm, steps: int) -> float:
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = arm.home
    t0 = _bench.CPU()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return (_bench.CPU() - t0) / steps


def bare_rollout(arm: pm.robots.RobotArm, steps: int, timers: bool = True) -> float:
    # timers=False: MuJoCo's profiling timer replaced by one reading no clock, as native runs do
    if not timers:
        from primitives.native._kernel import no_clock

        mujoco.set_mjcb_time(no_clock().ctypes)
        try:
            return bare_rollout(arm, steps)
        finally:
            mujoco.set_mjcb_time(None)
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = arm.home
    mujoco.mj_forward(m, d)
    state = np.empty((1, mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)))
    mujoco.mj_getState(m, d, state[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
    control = np.zeros((1, steps, m.nu))
    t0 = _bench.CPU()
    rollout.rollout(m, d, state, control)
    return (_bench.CPU() - t0) / steps


def actions(arm: pm.robots.RobotArm) -> pm.Action:
    q0 = np.asarray(arm.home, dtype=float) + (0.3 if arm.dof == 2 else 0.05)
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.2, 0.1, 0.0 if arm.dof == 2 else -0.05],
                      duration=1.0, t0=0.1)
    if arm.name == "planar2":
        return TaskImpedance(800, 40, sub) + Repeller(p0 + [0.3, 0.3, 0.0], k=1e-4, n=6)
    return TaskImpedance(500, 30, sub) + JointDamping(2.0) + GravityCompensation()


def per_step(quick: bool) -> list[str]:
    steps, repeats = (500, 3) if quick else (3000, 9)
    lines = ["per-step CPU time of this process (other jobs' time not counted), "
             f"runs of {steps} steps",
             f"{'robot':8s} {'loop (whole run, recording t q dq tau ee)':44s} "
             f"{'us/step':>8s} {'x bare':>7s} {'x rollout':>9s}"]
    for name in ("planar2", "panda"):
        lines += _per_step_robot(pm.robots.load(name), steps, repeats)
    return lines


def _per_step_robot(arm: pm.robots.RobotArm, steps: int, repeats: int) -> list[str]:
    name, lines = arm.name, []
    Z = actions(arm)
    dt = arm.mj_model.opt.timestep
    q0 = np.asarray(arm.home, dtype=float) + (0.3 if arm.dof == 2 else 0.05)
    native.run(arm, Z, 2 * dt, q=q0)  # compile outside the timing
    sim_mj = pm.Simulation(arm, control_model="mujoco")
    sim_pin = pm.Simulation(arm)
    cases = {
        "bare mj_step (Python loop)": lambda: bare_loop(arm, steps),
        "bare mujoco.rollout (C loop)": lambda: bare_rollout(arm, steps),
        "bare mujoco.rollout, no timers (as native)": lambda: bare_rollout(arm, steps, False),
        "native.run": _bench.timed(
            lambda: native.run(arm, Z, steps * dt, q=q0), steps, _bench.CPU),
        "Simulation.run, mujoco model": _bench.timed(
            lambda: sim_mj.run(Z, steps * dt, q=q0), steps, _bench.CPU),
        "Simulation.run, pinocchio model": _bench.timed(
            lambda: sim_pin.run(Z, steps * dt, q=q0), steps, _bench.CPU),
    }
    res = _bench.interleaved(cases, repeats)
    base, roll = res["bare mj_step (Python loop)"], res["bare mujoco.rollout (C loop)"]
    for k, v in res.items():
        lines.append(f"{name:8s} {k:44s} {v * 1e6:8.2f} {v / base:7.2f} {v / roll:9.2f}")
    ratio = res["native.run"] / base
    lines.append(f"{name:8s} goal: native.run <= {GOALS['per step']} x bare mj_step: "
                 f"{ratio:.2f}x ({'met' if ratio <= GOALS['per step'] else 'NOT met'}); "
                 f"over the same stepping without timers: "
                 f"{res['native.run'] / res['bare mujoco.rollout, no timers (as native)']:.2f}x")
    return lines


def _task_episodes(arm: pm.robots.RobotArm, count: int) -> list[pm.Action]:
    q0 = np.array([0.3, 1.2])
    p0 = arm.forward_kinematics(q0)
    return [TaskImpedance(800, 40, Submovement(
        start=p0, goal=p0 + [0.3 * np.cos(a), 0.3 * np.sin(a), 0.0], duration=1.0, t0=0.1))
        for a in np.linspace(0.0, 2 * np.pi, count, endpoint=False)]


def _bare_batch(arm: pm.robots.RobotArm, count: int, steps: int, threads: int,
                timers: bool = True) -> None:
    # the same batch shape through mujoco.rollout with no callback: pure C, zero torque;
    # timers=False: with the no-clock timer native runs step with
    if not timers:
        from primitives.native._kernel import no_clock

        mujoco.set_mjcb_time(no_clock().ctypes)
        try:
            return _bare_batch(arm, count, steps, threads)
        finally:
            mujoco.set_mjcb_time(None)
    m = arm.mj_model
    datas = [mujoco.MjData(m) for _ in range(threads)]
    datas[0].qpos[:] = [0.3, 1.2]
    mujoco.mj_forward(m, datas[0])
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty((count, mujoco.mj_stateSize(m, full)))
    for e in range(count):
        mujoco.mj_getState(m, datas[0], state[e], full)
    with rollout.Rollout(nthread=threads if threads > 1 else 0) as pool:
        pool.rollout(m, datas, state, np.zeros((count, steps, m.nu)))


def batch(quick: bool) -> list[str]:
    count, repeats = (8, 2) if quick else (32, 24)
    arm = pm.robots.load("planar2")
    acts = _task_episodes(arm, count)
    q0 = [0.3, 1.2]
    steps = count * 1500
    kinds = {
        "native": lambda th: native.run_batch(arm, acts, 1.5, q=q0, threads=th),
        "bare": lambda th: _bare_batch(arm, count, 1500, th),
        "no timers": lambda th: _bare_batch(arm, count, 1500, th, False),
    }
    native.run_batch(arm, acts[:2], 0.01, q=q0, threads=2)  # compiled outside the timing
    # every round runs each kind on 1 and on 2 threads back to back (the order alternating),
    # so a ratio is taken between calls a fraction of a second apart: on a shared machine the
    # speed of the cores drifts over seconds, which a ratio of separate medians would carry
    wall: dict[tuple[str, int], list[float]] = {(k, th): [] for k in kinds for th in (1, 2)}
    cpu: dict[tuple[str, int], list[float]] = {(k, th): [] for k in kinds for th in (1, 2)}
    for r in range(repeats):
        for kind, fn in kinds.items():
            for th in ((1, 2) if r % 2 == 0 else (2, 1)):
                w0, c0 = time.perf_counter(), _bench.CPU()
                fn(th)
                cpu[kind, th].append(_bench.CPU() - c0)
                wall[kind, th].append(time.perf_counter() - w0)
    med = statistics.median
    ratio = {k: med(a / b for a, b in zip(wall[k, 1], wall[k, 2])) for k in kinds}
    lines = [f"batch of {count} planar2 episodes (1.5 s, TaskImpedance), wall and process CPU "
             "time (medians); the same batch through mujoco.rollout without a callback (pure C) "
             "beside it, with MuJoCo's timers and without (the stepping native runs do); "
             f"{repeats} rounds, each running 1 and 2 threads back to back:"]
    label = {"native": "native.run_batch", "bare": "bare rollout", "no timers": "  no timers"}
    for kind in kinds:
        for th in (1, 2):
            w, c = med(wall[kind, th]), med(cpu[kind, th])
            lines.append(f"  {label[kind]:18s} "
                         f"{th} thread{'s' if th > 1 else ' '} wall {w * 1e3:7.1f} ms "
                         f"({w / steps * 1e6:.2f} us/step)  CPU {c * 1e3:7.1f} ms")
    speed, bare, quiet = ratio["native"], ratio["bare"], ratio["no timers"]
    spread = sorted(a / b for a, b in zip(wall["native", 1], wall["native", 2]))
    cpu_ratio = {k: med(a / b for a, b in zip(cpu[k, 2], cpu[k, 1])) for k in kinds}
    lines.append(f"  2 threads / 1 thread (wall, median of the rounds' ratios): native "
                 f"{speed:.2f}x (rounds {spread[0]:.2f}-{spread[-1]:.2f}), pure C {bare:.2f}x, "
                 f"pure C without timers {quiet:.2f}x (native / pure C: {speed / bare:.2f}; CPU "
                 f"2 vs 1 thread: native {cpu_ratio['native']:.2f}, pure C "
                 f"{cpu_ratio['bare']:.2f})")
    lines.append(f"  goal: native 2 threads >= {GOALS['batch']}x one thread: {speed:.2f}x "
                 f"({'met' if speed >= GOALS['batch'] else 'NOT met'}"
                 + ("" if speed >= GOALS["batch"] else
                    f"; in the same run pure C reaches {bare:.2f}x, {quiet:.2f}x without "
                    "timers as native steps")
                 + ")")
    return lines


def learning(quick: bool) -> list[str]:
    from primitives.learn.library import make_task
    from primitives.native._program import translate
    from primitives.robots.mujoco_model import actuator_limits

    count, repeats = (3, 3) if quick else (12, 9)
    python = make_task("reach").task  # VariableTaskImpedance on a DMP, planar2, 1.5 s
    fast = make_task("reach").task
    fast.engine = "native"
    rng = np.random.default_rng(0)
    theta0 = python.policy.parameters
    thetas = [theta0 + 0.1 * np.abs(theta0).clip(1.0, None) * rng.standard_normal(theta0.shape)
              for _ in range(count)]
    fast.episode(theta0)  # compile outside the timing
    arm, times = python.robot, python.times
    limits = actuator_limits(arm.mj_model)  # as the native engine reads them
    acts = [python.policy.with_parameters(th).action(times) for th in thetas]
    cpu, per = _bench.CPU, float(count)
    cases = {
        "Task.episode, Python path": _bench.timed(
            lambda: [python.episode(th) for th in thetas], per, cpu),
        "Task.episode, engine='native'": _bench.timed(
            lambda: [fast.episode(th) for th in thetas], per, cpu),
        "  of which the policy (DMP rollout)": _bench.timed(
            lambda: [python.policy.with_parameters(th).action(times) for th in thetas], per, cpu),
        "  of which the program": _bench.timed(
            lambda: [translate(a, arm.mj_model, times, limits) for a in acts], per, cpu),
        "  bare mujoco.rollout, 1500 steps": _bench.timed(
            lambda: [bare_rollout(arm, 1500) for _ in thetas], per, cpu),
        "  the same without MuJoCo's timers": _bench.timed(
            lambda: [bare_rollout(arm, 1500, False) for _ in thetas], per, cpu),
    }
    raw = _bench.rounds(cases, repeats)
    res = {k: statistics.median(v) for k, v in raw.items()}
    base = res["Task.episode, Python path"]
    lines = [f"learning episodes: library task 'reach' (planar2, 1.5 s, VariableTaskImpedance "
             f"on a DMP rollout whose weights change every episode), {count} per round, CPU time:"]
    for k, v in res.items():
        lines.append(f"  {k:36s} {v * 1e3:8.2f} ms/episode {1 / v:8.1f} episodes/s "
                     f"{base / v:6.1f}x")
    best = _bench.round_ratio(raw, "Task.episode, Python path", "Task.episode, engine='native'")
    lines.append(f"  goal: >= {GOALS['learning']}x the Python path (median of the rounds' "
                 f"ratios): {best:.1f}x ({'met' if best >= GOALS['learning'] else 'NOT met'})")
    return lines


def first_use(quick: bool) -> list[str]:
    repeats = 1 if quick else 3
    setup = ("import primitives as pm, numpy as np; arm = pm.robots.load('planar2'); "
             "Z = pm.eda.JointDamping(1.0)")
    base = _bench.cold(setup, repeats)[0]
    numba = _bench.cold(setup + "; import numba", repeats)[0] - base
    first = _bench.cold(setup + "; from primitives import native; native.run(arm, Z, 0.01)",
                        repeats)[0] - base
    return [f"first native run in a fresh process: {first:.2f} s "
            f"(of which importing numba {numba:.2f} s; the rest is numba's start-up, loading its "
            f"cached interpreter and compiling the small per-process callback)"]


def main() -> None:
    args = _bench.arguments(__doc__.splitlines()[0])
    print(_bench.machine())
    for section in (per_step, batch, learning, first_use):
        for line in section(args.quick):
            print(line, flush=True)


if __name__ == "__main__":
    main()
