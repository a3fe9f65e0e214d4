"""The native closed loop against the Python path and bare MuJoCo, measured in one run.

    python benchmarks/bench_native.py [--quick]

Rows: per-step cost of a whole recorded run (planar2: TaskImpedance + Repeller on a minimum-jerk
virtual trajectory; Panda: TaskImpedance + JointDamping + GravityCompensation), against a bare
``mj_step`` loop written in Python and a bare ``mujoco.rollout`` (the same loop in C); a batch of
episodes on 2 threads against 1; learning episodes (a 1.5 s planar2 episode, a task impedance on
a DMP rollout whose weights change every episode) per second; the one-off cost of the first
native run in a fresh process (numba's import and the compilation). Medians of interleaved
repeats; BLAS pinned to one thread.
"""

from __future__ import annotations

import dataclasses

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


def bare_rollout(arm: pm.robots.RobotArm, steps: int) -> float:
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
                 f"{ratio:.2f}x ({'met' if ratio <= GOALS['per step'] else 'NOT met'})")
    return lines


def _task_episodes(arm: pm.robots.RobotArm, count: int) -> list[pm.Action]:
    q0 = np.array([0.3, 1.2])
    p0 = arm.forward_kinematics(q0)
    return [TaskImpedance(800, 40, Submovement(
        start=p0, goal=p0 + [0.3 * np.cos(a), 0.3 * np.sin(a), 0.0], duration=1.0, t0=0.1))
        for a in np.linspace(0.0, 2 * np.pi, count, endpoint=False)]


def batch(quick: bool) -> list[str]:
    count, repeats = (8, 3) if quick else (32, 7)
    arm = pm.robots.load("planar2")
    acts = _task_episodes(arm, count)
    q0 = [0.3, 1.2]
    res = _bench.interleaved({
        "1 thread": _bench.timed(lambda: native.run_batch(arm, acts, 1.5, q=q0, threads=1)),
        "2 threads": _bench.timed(lambda: native.run_batch(arm, acts, 1.5, q=q0, threads=2)),
    }, repeats)
    speedup = res["1 thread"] / res["2 threads"]
    steps = count * 1500
    return [f"batch of {count} planar2 episodes (1.5 s, TaskImpedance): "
            f"1 thread {res['1 thread'] * 1e3:.1f} ms "
            f"({res['1 thread'] / steps * 1e6:.2f} us/step), "
            f"2 threads {res['2 threads'] * 1e3:.1f} ms: {speedup:.2f}x "
            f"(goal >= {GOALS['batch']}: {'met' if speedup >= GOALS['batch'] else 'NOT met'})"]


def learning(quick: bool) -> list[str]:
    count, repeats = (4, 3) if quick else (16, 5)
    arm = pm.robots.load("planar2")
    q0 = np.array([0.3, 1.2])
    p0 = arm.forward_kinematics(q0)
    t = np.linspace(0.0, 1.0, 200)
    demo = Submovement(start=p0, goal=p0 + [0.3, 0.2, 0.0], duration=1.0)
    dmp = pm.dmp.DMP.discrete(n_dims=3, n_basis=20).fit(t, demo.position(t))
    rng = np.random.default_rng(0)
    noise = [50.0 * rng.standard_normal(dmp.weights.shape) for _ in range(count)]
    grid = np.arange(1500) * arm.mj_model.opt.timestep

    def policy(e: int) -> pm.Action:  # what a learning episode builds: new weights, a rollout
        d = dataclasses.replace(dmp, weights=dmp.weights + noise[e])
        virtual = d.rollout(grid, start=p0, goal=p0 + [0.3, 0.2, 0.0], tau=1.0)
        return TaskImpedance(800, 40, virtual)

    def cost(rec: pm.Record) -> float:
        return float(np.sum((rec.p[-1] - p0 - [0.3, 0.2, 0.0]) ** 2) + 1e-4 * np.sum(rec.tau**2))

    sim_pin, sim_mj = pm.Simulation(arm), pm.Simulation(arm, control_model="mujoco")
    native.run(arm, policy(0), 0.01, q=q0)  # compile outside the timing
    per = float(count)
    cpu = _bench.CPU
    cases = {
        "Python path (pinocchio model)": _bench.timed(
            lambda: [cost(sim_pin.run(policy(e), 1.5, q=q0)) for e in range(count)], per, cpu),
        "Python path (mujoco model)": _bench.timed(
            lambda: [cost(sim_mj.run(policy(e), 1.5, q=q0)) for e in range(count)], per, cpu),
        "native.run, one at a time": _bench.timed(
            lambda: [cost(native.run(arm, policy(e), 1.5, q=q0)) for e in range(count)], per,
            cpu),
        "native.run_batch, 2 threads (wall)": _bench.timed(
            lambda: [cost(r) for r in native.run_batch(
                arm, [policy(e) for e in range(count)], 1.5, q=q0, threads=2)], per),
        "  of which the DMP rollouts": _bench.timed(
            lambda: [policy(e) for e in range(count)], per, cpu),
    }
    res = _bench.interleaved(cases, repeats)
    base = res["Python path (pinocchio model)"]
    lines = [f"learning episodes, planar2 1.5 s, TaskImpedance on a DMP rollout "
             f"(3-D, 20 basis), {count} per round (CPU time, but the 2-thread row):"]
    for k, v in res.items():
        lines.append(f"  {k:34s} {v * 1e3:8.2f} ms/episode {1 / v:8.1f} episodes/s "
                     f"{base / v:6.1f}x")
    best = base / min(res["native.run, one at a time"],
                      res["native.run_batch, 2 threads (wall)"])
    lines.append(f"  goal: >= {GOALS['learning']}x the Python path: {best:.1f}x "
                 f"({'met' if best >= GOALS['learning'] else 'NOT met'})")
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
