"""Per-tick cost of EDA controllers against a bare ``mj_step`` of the same model, in one run.

Cases (issue 4):

- ``panda``: ``TaskImpedance + JointDamping`` on the Panda;
- ``panda-energy``: ``EnergyLimited(TaskImpedance) + JointDamping`` on the Panda;
- ``planar2-ex4``: example 4's ``TaskImpedance + Repeller`` on the 2-link arm.

Every tick of one simulated run measures, with ``time.perf_counter``:

- ``mj_step``: a bare physics step of the same model (a second ``MjData`` fed the same torque);
- ``update``: the state update of the control model, as :class:`~primitives.Simulation` does it;
- ``library``: ``bound.torque(k, t)`` right after the update, so it pays for the kinematics it
  reads (Pinocchio computes them lazily on first access);
- ``library-warm``: the same call again, caches warm: the library's own overhead;
- ``numpy``: a hand-written numpy controller of the same law after a fresh update (it also pays
  for the kinematics), with the minimum-jerk virtual trajectory evaluated inline.

Run: ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_eda.py [--steps N] [--control-model M]``.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import primitives as pm  # noqa: E402
from primitives.eda import (  # noqa: E402
    EnergyLimited,
    JointDamping,
    Repeller,
    Submovement,
    TaskImpedance,
)


def _case(name: str):
    """Return (arm, q_init, action, hand-written controller factory)."""
    if name.startswith("panda"):
        arm = pm.robots.load("panda")
        q = arm.home
        p_i = arm.forward_kinematics(q)
        g = p_i + [0.2, -0.3, -0.1]
        K, B, Bq = 800.0, 80.0, 5.0
        task = TaskImpedance(K, B, virtual=Submovement(start=p_i, goal=g, duration=1.0, t0=0.1))
        energy = name.endswith("energy")
        action = (EnergyLimited(task, max_energy=2.0) if energy else task) + JointDamping(Bq)
        Kd, Bd, Bqd = K * np.eye(3), B * np.eye(3), Bq * np.eye(arm.dof)

        def hand(robot, t):
            J = robot.jacobian("ee")[:3]
            p = robot.frame_position("ee")
            dq = robot.dq
            u = min(max((t - 0.1) / 1.0, 0.0), 1.0)
            p0 = p_i + (g - p_i) * (10 * u**3 - 15 * u**4 + 6 * u**5)
            dp0 = (g - p_i) * (30 * u**2 * (1 - u) ** 2)
            e = p0 - p
            f = Kd @ e + Bd @ (dp0 - J @ dq)
            if energy:
                T = 0.5 * dq @ robot.mass_matrix() @ dq
                U = 0.5 * e @ Kd @ e
                lam = 1.0 if T + U <= 2.0 else max(0.0, (2.0 - T) / U)
                f = lam * f
            return J.T @ f - Bqd @ dq

        return arm, q, action, hand

    arm = pm.robots.load("planar2")
    q = np.array([np.pi / 12, 5 * np.pi / 6])
    p_i = arm.forward_kinematics(q)
    g = p_i + [0, 1.2, 0]
    o = np.array([-0.001, 1.1176381, 0.0])
    action = (TaskImpedance(60, 20, virtual=Submovement(start=p_i, goal=g, duration=1.0, t0=0.3))
              + Repeller(o, k=0.1, n=6))
    Kd, Bd = 60.0 * np.eye(3), 20.0 * np.eye(3)

    def hand(robot, t):
        J = robot.jacobian("ee")[:3]
        p = robot.frame_position("ee")
        u = min(max((t - 0.3) / 1.0, 0.0), 1.0)
        p0 = p_i + (g - p_i) * (10 * u**3 - 15 * u**4 + 6 * u**5)
        dp0 = (g - p_i) * (30 * u**2 * (1 - u) ** 2)
        d = p - o
        # the regularised repeller of the library (epsilon = 1 mm): the same law
        f = Kd @ (p0 - p) + Bd @ (dp0 - J @ robot.dq) + 0.1 * d * (d @ d + 1e-6) ** -3
        return J.T @ f

    return arm, q, action, hand


def bench(name: str, steps: int, control_model: str) -> dict[str, float]:
    """Median per-tick costs [us] of one run of ``steps`` ticks."""
    arm, q, action, hand = _case(name)
    sim = arm.simulation(control_model=control_model)
    m, d = sim.mj_model, sim.mj_data
    bare = mujoco.MjData(m)
    for data in (d, bare):
        mujoco.mj_resetData(m, data)
        data.qpos[:] = q
        mujoco.mj_forward(m, data)
    robot = sim.robot
    # the control model's public per-tick update (Simulation.run's loop feeds its record rows
    # to the same model; this measures the protocol's update, a little dearer)
    def update() -> None:
        robot.update(d.qpos.copy(), d.qvel.copy())
    dt = m.opt.timestep
    times = np.arange(steps) * dt
    bound = action.bind(robot, times)
    pc = time.perf_counter
    cost = {k: np.empty(steps) for k in ("mj_step", "update", "library", "library-warm", "numpy")}
    worst = 0.0
    for k in range(steps):
        t = times[k]
        mujoco.mj_step1(m, d)  # as Simulation.run: kinematics of this state, then the controller
        a = pc()
        update()
        b = pc()
        tau = bound.torque(k, t)
        c = pc()
        bound.torque(k, t)
        e = pc()
        update()
        f = pc()
        tau_hand = hand(robot, t)
        h = pc()
        bare.ctrl[:] = tau
        i = pc()
        mujoco.mj_step(m, bare)
        j = pc()
        d.ctrl[:] = tau
        mujoco.mj_step2(m, d)
        bare.qpos[:], bare.qvel[:] = d.qpos, d.qvel  # the bare step sees the same states
        # relative: the library's repeller is regularised (epsilon = 1 mm), the hand loop's not
        worst = max(worst, float(np.abs(tau - tau_hand).max() / (1.0 + np.abs(tau).max())))
        cost["update"][k], cost["library"][k], cost["library-warm"][k] = b - a, c - b, e - c
        cost["numpy"][k], cost["mj_step"][k] = h - f, j - i
    if not name.endswith("energy"):  # the energy-limited hand loop is the same law
        assert worst < 1e-6, f"{name}: library and hand-written torques differ by {worst}"
    return {k: 1e6 * float(np.median(v)) for k, v in cost.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--control-model", default="pinocchio", choices=["pinocchio", "mujoco"])
    parser.add_argument("--quick", action="store_true", help="300 ticks: checks it runs (CI)")
    args = parser.parse_args()
    if args.quick:
        args.steps = 300
    print(f"median per tick [us], {args.steps} ticks, control model {args.control_model!r}")
    head = (f"{'case':<14}{'mj_step':>9}{'update':>8}{'library':>9}{'warm':>7}{'numpy':>8}"
            f"{'lib/step':>10}{'upd+lib/step':>14}{'numpy/step':>12}")
    print(head)
    for name in ("panda", "panda-energy", "planar2-ex4"):
        r = bench(name, args.steps, args.control_model)
        s = r["mj_step"]
        print(f"{name:<14}{s:9.2f}{r['update']:8.2f}{r['library']:9.2f}{r['library-warm']:7.2f}"
              f"{r['numpy']:8.2f}{r['library'] / s:10.2f}{(r['update'] + r['library']) / s:14.2f}"
              f"{r['numpy'] / s:12.2f}")


if __name__ == "__main__":
    main()
