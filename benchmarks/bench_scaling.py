"""How the per-step cost of a whole run grows with the arm's DOF and the number of terms.

    python benchmarks/bench_scaling.py [--quick]

For planar2 (2 DOF), planar5 (5), UR5 (6) and the Panda (7), and for 1 to 6 impedance terms on
planar2 and the Panda: a bare ``mj_step`` loop from the home posture without torques, a replay (the
native run's torques through ``mujoco.rollout`` with MuJoCo's profiling timer replaced by one
reading no clock: the stepping native runs do, see ``native/_runner.py``),
``primitives.native.run`` and ``Simulation.run`` with either control model, in microseconds per
step (medians of interleaved repeats, BLAS pinned to one thread); native.run's figure includes its
fixed cost per run (the virtual trajectories sampled on the grid, the record: a few tenths of a
millisecond), spread over the run's steps. The last lines fit a straight line through the per-term
costs over each loop's own baseline (native over the replay, Python over the bare ``mj_step`` loop,
which keeps the timers as ``Simulation.run`` does) and say which part dominates where.
"""

from __future__ import annotations

from collections.abc import Callable

import _bench  # before numpy: pins BLAS to one thread
import mujoco
import numpy as np
from mujoco import rollout

import primitives as pm
from primitives import native
from primitives.eda import (
    GravityCompensation,
    JointDamping,
    JointImpedance,
    Repeller,
    Submovement,
    TaskImpedance,
)

SECOND_FRAME = {"planar2": "link2", "planar5": "link3", "ur5": "forearm_link",
                "panda": "panda_link4"}
LOOPS = ("bare mj_step", "replay, no timers", "native", "Python, mujoco", "Python, pinocchio")
BASE = {"native": "replay, no timers", "Python, mujoco": "bare mj_step",
        "Python, pinocchio": "bare mj_step"}  # the stepping each loop does, without control


def terms(arm: pm.robots.RobotArm, count: int) -> pm.Action:
    """The first ``count`` of six terms, all of them acting (no zero gains)."""
    q0 = np.asarray(arm.home, dtype=float) + 0.05
    p0 = arm.forward_kinematics(q0)
    sub = Submovement(start=p0, goal=p0 + [0.1, 0.05, 0.0], duration=0.5)
    p2 = arm.forward_kinematics(q0, SECOND_FRAME[arm.name])
    six = [TaskImpedance(300, 20, sub), JointDamping(1.0), Repeller(p0 + 0.3, k=1e-5, n=6),
           JointImpedance(20, 2, q0), GravityCompensation(),
           TaskImpedance(100, 10, p2, frame=SECOND_FRAME[arm.name])]
    return sum(six[:count])  # type: ignore[return-value]


def bare(arm: pm.robots.RobotArm, steps: int) -> None:
    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = arm.home
    for _ in range(steps):
        mujoco.mj_step(m, d)


def replay(arm: pm.robots.RobotArm, tau: np.ndarray, q0: np.ndarray) -> Callable[[], None]:
    """The stepping of a native run without its callback: its torques fed to mujoco.rollout,
    MuJoCo's profiling timer replaced by the no-clock one, as native runs step.

    The same states as the native run (the Panda does not fall onto its joint limits as the
    bare ``mj_step`` loop's does), so native over this is what the callback costs.
    """
    from primitives.native._kernel import no_clock
    from primitives.robots.mujoco_model import torque_motors

    m = arm.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = q0
    mujoco.mj_forward(m, d)
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty((1, mujoco.mj_stateSize(m, full)))
    mujoco.mj_getState(m, d, state[0], full)
    control = np.ascontiguousarray(tau[:, torque_motors(m)[0]])[None]
    clock = no_clock()

    def run() -> None:
        mujoco.set_mjcb_time(clock.ctypes)
        try:
            rollout.rollout(m, d, state, control)
        finally:
            mujoco.set_mjcb_time(None)
    return run


def row(arm: pm.robots.RobotArm, action: pm.Action, steps: int, repeats: int
        ) -> dict[str, float]:
    dt = arm.mj_model.opt.timestep
    q0 = np.asarray(arm.home, dtype=float) + 0.05
    rec = native.run(arm, action, steps * dt, q=q0)  # compiled outside the timing
    sim_mj, sim_pin = pm.Simulation(arm, control_model="mujoco"), pm.Simulation(arm)
    cases = dict(zip(LOOPS, (
        _bench.timed(lambda: bare(arm, steps), steps / 1e6, _bench.CPU),
        _bench.timed(replay(arm, rec.tau, q0), steps / 1e6, _bench.CPU),
        _bench.timed(lambda: native.run(arm, action, steps * dt, q=q0), steps / 1e6, _bench.CPU),
        _bench.timed(lambda: sim_mj.run(action, steps * dt, q=q0), steps / 1e6, _bench.CPU),
        _bench.timed(lambda: sim_pin.run(action, steps * dt, q=q0), steps / 1e6, _bench.CPU),
    )))
    return _bench.interleaved(cases, repeats)


def _line(label: str, res: dict[str, float]) -> str:
    b = res["bare mj_step"]
    cells = " ".join(f"{res[k]:8.2f} {res[k] / b:5.2f}x" for k in LOOPS)
    return f"{label:22s} {cells}"


def main() -> None:
    args = _bench.arguments(__doc__.splitlines()[0])
    steps, repeats = (300, 3) if args.quick else (2000, 7)
    print(_bench.machine())
    head = " ".join(f"{k:>15s}" for k in LOOPS)
    print(f"per-step CPU time of this process (other jobs' time not counted), {steps} steps")
    print(f"us/step and x bare    {head}")
    arms = {n: pm.robots.load(n) for n in ("planar2", "planar5", "ur5", "panda")}
    print("-- DOF (TaskImpedance + JointDamping + Repeller)")
    by_dof = {}
    for name, arm in arms.items():
        by_dof[name] = row(arm, terms(arm, 3), steps, repeats)
        print(_line(f"{name} ({arm.dof} DOF)", by_dof[name]), flush=True)
    slopes: dict[str, dict[str, float]] = {}
    for name in ("planar2", "panda"):
        arm = arms[name]
        print(f"-- number of terms, {name}")
        res = {}
        for count in range(1, 7):
            res[count] = row(arm, terms(arm, count), steps, repeats)
            print(_line(f"{name}, {count} term{'s' if count > 1 else ''}", res[count]),
                  flush=True)
        x = np.arange(1, 7)
        # each loop over its own baseline measured in the same round: the slope of the
        # difference, and the difference itself
        over = {k: [res[c][k] - res[c][base] for c in x] for k, base in BASE.items()}
        slopes[name] = {k: float(np.polyfit(x, v, 1)[0]) for k, v in over.items()}
        b = float(np.median([res[c]["bare mj_step"] for c in x]))
        b0 = float(np.median([res[c]["replay, no timers"] for c in x]))
        nat, py = float(np.median(over["native"])), float(np.median(over["Python, mujoco"]))
        print(f"   {name}: each term adds {slopes[name]['native']:.2f} us natively, "
              f"{slopes[name]['Python, mujoco']:.2f} us (mujoco model) and "
              f"{slopes[name]['Python, pinocchio']:.2f} us (pinocchio model) in Python; the "
              f"bare step is {b:.2f} us, the native run's own stepping (the replay) {b0:.2f} us.")
        print(f"   {name}: natively the MuJoCo step dominates (the callback adds {nat:.2f} us, "
              f"{nat / b0:.0%} of its step); in Python the control loop does "
              f"({py:.2f} us over the step, {py / b:.1f} steps' worth).")
    growth = {k: by_dof["panda"][k] / by_dof["planar2"][k] for k in LOOPS}
    print("-- from 2 to 7 DOF the cost grows "
          + ", ".join(f"{growth[k]:.2f}x ({k})" for k in LOOPS)
          + ": the step's own cost grows with the model (meshes, more bodies), the Python "
          "loop's overhead is per call and grows little.")


if __name__ == "__main__":
    main()
