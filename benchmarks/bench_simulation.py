"""Per-step cost of the simulation loop against a bare mj_step loop, measured in one run.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_simulation.py

Prints medians over repeats of a run of 3000 steps, in microseconds per step, and the ratio to
the bare loop of the same model.
"""

from __future__ import annotations

import statistics
import time

import mujoco
import numpy as np

import primitives as pm

STEPS, REPEATS = 3000, 7


def bare(arm: pm.robots.RobotArm) -> float:
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = arm.home
    t0 = time.perf_counter()
    for _ in range(STEPS):
        d.ctrl[:] = 0.0
        mujoco.mj_step(m, d)
    return (time.perf_counter() - t0) / STEPS * 1e6


def library(arm: pm.robots.RobotArm, control_model: str, controller: object) -> float:
    sim = arm.simulation(control_model=control_model)
    dt = arm.mj_model.opt.timestep
    t0 = time.perf_counter()
    sim.run(controller, duration=STEPS * dt, q=arm.home)
    return (time.perf_counter() - t0) / STEPS * 1e6


def main() -> None:
    print(f"{'robot':8s} {'loop':44s} {'us/step':>8s} {'x bare':>7s}")
    for name in ("planar2", "panda"):
        arm = pm.robots.load(name)
        zero = np.zeros(arm.dof)
        def plain(robot: object, t: float, zero: np.ndarray = zero) -> np.ndarray:
            return zero

        cases = {
            "bare mj_step": (bare, (arm,)),
            "Simulation.run, zero Action, pinocchio model": (
                library, (arm, "pinocchio", pm.Superposition())),
            "Simulation.run, zero Action, mujoco model": (
                library, (arm, "mujoco", pm.Superposition())),
            "Simulation.run, plain function, pinocchio": (library, (arm, "pinocchio", plain)),
        }
        results = {k: statistics.median(f(*a) for _ in range(REPEATS))
                   for k, (f, a) in cases.items()}
        base = results["bare mj_step"]
        for k, v in results.items():
            print(f"{name:8s} {k:44s} {v:8.2f} {v / base:7.2f}")


if __name__ == "__main__":
    main()
