"""Per-step cost of `Simulation.run` against the loop a user would write by hand, in one run.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_simulation.py [--quick]

Two cases, each the same law computed two ways, interleaved over the repeats, medians:

- planar2, ``TaskImpedance + Repeller`` on a minimum-jerk virtual trajectory (example 4's law);
- the Panda, ``TaskImpedance + JointDamping + GravityCompensation`` on a minimum-jerk reach.

The hand-written loop is MuJoCo + NumPy: ``mj_step1``, the site position MuJoCo computed,
``mj_jacSite``, the virtual trajectory as arrays on the tick grid, the law in NumPy, ``ctrl``,
``mj_step2``, and it records t, q, dq, tau and the end-effector position every step (gravity for
the Panda from Pinocchio's ``computeGeneralizedGravity``, the cheapest G at hand). It checks
nothing. The library run records the same arrays (and the end-effector rotation) and checks
every MuJoCo warning, the torques, the joint speeds. Both results are compared, so the two loops
are known to compute the same run. Printed: microseconds of this process's CPU time per step
(``time.process_time``: on a shared machine wall time mostly measures the neighbours) and the
ratio library / hand.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Callable

import mujoco
import numpy as np
import pinocchio as pin

import primitives as pm

Q_PLANAR = np.array([np.pi / 12, 5 * np.pi / 6])
OBSTACLE = np.array([-0.001, 1.1176381, 0.0])


def _virtual(start: np.ndarray, goal: np.ndarray) -> pm.eda.Submovement:
    return pm.eda.Submovement(start=start, goal=goal, duration=1.0, t0=0.3)


def planar_case() -> tuple[pm.robots.RobotArm, pm.Action, dict[str, object]]:
    arm = pm.robots.load("planar2")
    p_i = arm.forward_kinematics(Q_PLANAR)
    virtual = _virtual(p_i, p_i + [0.0, 1.2, 0.0])
    Z = (pm.eda.TaskImpedance(60, 20, virtual=virtual, frame="ee")
         + pm.eda.Repeller(OBSTACLE, k=0.1, n=6, frame="ee"))
    law = {"K": 60 * np.eye(3), "B": 20 * np.eye(3), "virtual": virtual, "q": Q_PLANAR,
           "repeller": (OBSTACLE, 0.1, 6.0, 1e-3), "damping": None, "gravity": False}
    return arm, Z, law


def panda_case() -> tuple[pm.robots.RobotArm, pm.Action, dict[str, object]]:
    arm = pm.robots.load("panda")
    p_home = arm.forward_kinematics(arm.home)
    virtual = _virtual(p_home, p_home + [0.1, 0.1, -0.1])
    Z = (pm.eda.TaskImpedance(800, 80, virtual=virtual, frame="ee")
         + pm.eda.JointDamping(5.0) + pm.eda.GravityCompensation())
    law = {"K": 800 * np.eye(3), "B": 80 * np.eye(3), "virtual": virtual, "q": arm.home,
           "repeller": None, "damping": 5.0 * np.eye(arm.dof), "gravity": True}
    return arm, Z, law


def hand_written(arm: pm.robots.RobotArm, law: dict, steps: int) -> tuple[float, np.ndarray]:
    """The loop a user writes with MuJoCo and NumPy; returns (us per step, positions)."""
    m = arm.mj_model
    d = mujoco.MjData(m)
    n = m.nv
    dt = m.opt.timestep
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "ee")
    times = np.arange(steps) * dt
    s = law["virtual"].sample(times)
    P0, V0 = s.positions, s.velocities
    K, B, D = law["K"], law["B"], law["damping"]
    rep, gravity = law["repeller"], law["gravity"]
    if rep is not None:
        o, gain, expo, eps = rep
    pmodel = arm.model.pinocchio_model
    pdata = pmodel.createData()
    T, Q, DQ = np.empty(steps), np.empty((steps, n)), np.empty((steps, n))
    TAU, P = np.empty((steps, n)), np.empty((steps, 3))
    jacp = np.zeros((3, n))
    d.qpos[:] = law["q"]
    mujoco.mj_forward(m, d)
    t0 = time.process_time()
    for k in range(steps):
        mujoco.mj_step1(m, d)
        p = d.site_xpos[site]
        mujoco.mj_jacSite(m, d, jacp, None, site)
        dq = d.qvel
        F = K @ (P0[k] - p) + B @ (V0[k] - jacp @ dq)
        if rep is not None:
            x = p - o
            F += gain * (x @ x + eps * eps) ** (-0.5 * expo) * x
        tau = jacp.T @ F
        if D is not None:
            tau -= D @ dq
        if gravity:
            tau += pin.computeGeneralizedGravity(pmodel, pdata, d.qpos)
        d.ctrl[:] = tau
        T[k], Q[k], DQ[k], TAU[k], P[k] = d.time, d.qpos, dq, tau, p
        mujoco.mj_step2(m, d)
    return (time.process_time() - t0) / steps * 1e6, P


def bare(arm: pm.robots.RobotArm, law: dict, steps: int) -> tuple[float, np.ndarray]:
    """mj_step1 + mj_step2 with zero control and nothing else: the floor (not the same run)."""
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = law["q"]
    t0 = time.process_time()
    for _ in range(steps):
        mujoco.mj_step1(m, d)
        mujoco.mj_step2(m, d)
    return (time.process_time() - t0) / steps * 1e6, np.empty(0)


def library(arm: pm.robots.RobotArm, Z: pm.Action, law: dict, steps: int,
            control_model: str) -> tuple[float, np.ndarray]:
    sim = arm.simulation(control_model=control_model)
    dt = arm.mj_model.opt.timestep
    t0 = time.process_time()
    run = sim.run(Z, duration=steps * dt, q=law["q"])
    return (time.process_time() - t0) / steps * 1e6, run.p


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short run for CI")
    args = parser.parse_args()
    steps, repeats = (300, 3) if args.quick else (3000, 15)
    print(f"python {platform.python_version()}, mujoco {mujoco.__version__}, pinocchio "
          f"{pin.__version__}, numpy {np.__version__}, {platform.machine()} "
          f"{platform.processor() or platform.system()}; {steps} steps, median of {repeats}")
    print(f"{'case':8s} {'loop':34s} {'us/step':>8s} {'x hand':>7s}")
    for name, case in (("planar2", planar_case), ("panda", panda_case)):
        arm, Z, law = case()
        loops: dict[str, tuple[Callable[..., tuple[float, np.ndarray]], tuple]] = {
            "hand-written MuJoCo + NumPy": (hand_written, (arm, law, steps)),
            "Simulation.run (auto, default)": (library, (arm, Z, law, steps, "auto")),
            "Simulation.run (pinocchio)": (library, (arm, Z, law, steps, "pinocchio")),
            "Simulation.run (mujoco)": (library, (arm, Z, law, steps, "mujoco")),
            "bare mj_step1 + mj_step2 (floor)": (bare, (arm, law, steps)),
        }
        times: dict[str, list[float]] = {k: [] for k in loops}
        paths: dict[str, np.ndarray] = {}
        for _ in range(repeats):  # interleaved: every repeat runs every loop once
            for key, (f, f_args) in loops.items():
                us, p = f(*f_args)
                times[key].append(us)
                paths[key] = p
        ref = paths["hand-written MuJoCo + NumPy"]
        for key, p in paths.items():  # the same run, or the comparison means nothing
            if not p.size:
                continue
            err = np.abs(p - ref).max()
            if err > 1e-9:
                raise SystemExit(f"{name}: {key} differs from the hand-written loop by {err:g} m")
        base = statistics.median(times["hand-written MuJoCo + NumPy"])
        for key, v in times.items():
            med = statistics.median(v)
            print(f"{name:8s} {key:34s} {med:8.2f} {med / base:7.2f}")


if __name__ == "__main__":
    main()
