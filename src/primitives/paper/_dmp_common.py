"""The DMP side of the examples: imitation of the demonstrations and the controllers' set-up.

Parameters as in the setups page: discrete DMPs with alpha_z = 10, beta_z = 2.5, alpha_s = 1, N = 50
Gaussian bases, P = 100 samples of a minimum-jerk demonstration of duration D from 0 and
tau = D; rhythmic DMPs with N = 50 von Mises bases, h_i = 125, r = 1, tau = period / (2 pi)
and 100 samples over one period, both ends included.
"""

from __future__ import annotations

import numpy as np

from .. import control, dmp, eda
from ..trajectory import Trajectory
from ._common import DT, Q_INIT, joint_run, p_i, planar2, task_run, world
from ._registry import PaperRun

PERIOD = 2.0


def imitate_minimum_jerk(
    start: np.ndarray, goal: np.ndarray, duration: float, method: str = "lstsq"
) -> dmp.DMP:
    """Learn the paper's minimum-jerk demonstration (P = 100 samples, N = 50 bases)."""
    t = np.linspace(0.0, duration, 100)
    demo = eda.Submovement(start=start, goal=goal, duration=duration)
    model = dmp.DMP.discrete(n_dims=len(start), n_basis=50, alpha_z=10.0, beta_z=2.5, alpha_s=1.0)
    return model.fit(t, demo.position(t), demo.velocity(t), demo.acceleration(t), method=method)  # type: ignore[arg-type]


def imitate_rhythmic(shape: Trajectory) -> dmp.DMP:
    """Learn one 2 s period of a rhythmic movement (N = 50, h_i = 125, r = 1)."""
    t = np.linspace(0.0, PERIOD, 100)
    model = dmp.DMP.rhythmic(
        n_dims=shape.n_dims, n_basis=50, alpha_z=10.0, beta_z=2.5, widths=125.0, amplitude=1.0
    )
    return model.fit(t, shape.position(t), shape.velocity(t), shape.acceleration(t), period=PERIOD)


def _task_controller(ref: Trajectory, **kw: object) -> control.TaskSpaceInverseDynamics:
    return control.TaskSpaceInverseDynamics(ref, ik="planar2", reference="euler", **kw)  # type: ignore[arg-type]


# --- example 4: online coupling from the measured state ------------------------------------
def online_obstacle_dmp(
    obstacle: np.ndarray, goal: np.ndarray, duration: float, run_time: float
) -> PaperRun:
    """Example 4, DMP: the figures' coupling variant, online from the measured state."""
    start = p_i()
    model = imitate_minimum_jerk(start[:2], goal[:2], duration)
    coupling = dmp.ObstacleCoupling(
        obstacle[:2], gamma=300.0, beta=3.0, theta_factor=False, rotation=[[0.0, 1.0], [-1.0, 0.0]]
    )
    action = control.OnlineTaskInverseDynamics(
        model, coupling=coupling, ik="planar2", start={"start": start[:2], "goal": goal[:2],
                                                       "tau": duration, "t0": 0.0})
    record = planar2().simulation().run(action, duration=run_time, q=Q_INIT)
    ref = np.array(record.signals["p_ref"])
    return task_run("obstacle-avoidance", "dmp", record, ref, goal)


# --- examples 5 and 6: rhythmic ---------------------------------------------------------
def rhythmic_joint(
    example: str, variant: str, shape: Trajectory, q: np.ndarray, dq: np.ndarray, run_time: float
) -> PaperRun:
    """A rhythmic joint DMP executed by inverse dynamics."""
    times = np.arange(0.0, run_time, DT)
    model = imitate_rhythmic(shape)
    ref = model.rollout(times, start=q, start_velocity=dq)
    record = (
        planar2()
        .simulation()
        .run(control.InverseDynamics(ref, reference="euler"), duration=run_time, q=q, dq=dq)
    )
    return joint_run(example, variant, record, ref)


def rhythmic_task(
    example: str, variant: str, shape: Trajectory, q: np.ndarray, dq: np.ndarray, run_time: float
) -> PaperRun:
    """A rhythmic task DMP (x, y) executed by 2-link IK and inverse dynamics."""
    times = np.arange(0.0, run_time, DT)
    planar = _xy_shape(shape)
    model = imitate_rhythmic(planar)
    ref = model.rollout(times, start=planar.position(0.0), start_velocity=planar.velocity(0.0))
    record = planar2().simulation().run(_task_controller(ref), duration=run_time, q=q, dq=dq)
    return task_run(example, variant, record, ref.position(record.t))


class _XY(Trajectory):
    def __init__(self, inner: Trajectory) -> None:
        self.inner = inner

    @property
    def n_dims(self) -> int:
        return 2

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        return self.inner._evaluate(t, order)[:, :2]


def _xy_shape(shape: Trajectory) -> Trajectory:
    return shape if shape.n_dims == 2 else _XY(shape)


def rhythmic_with_moving_goal(variant: str, space: str) -> PaperRun:
    """Example 6, DMP: the rhythmic DMP's goal driven by a critically damped goal system."""
    run_time = 12.0
    times = np.arange(0.0, run_time, DT)
    arm = planar2()
    goal_filter = dmp.SecondOrderGoal(alpha_z=10.0, beta_z=2.5)
    if space == "joint":
        q_i, q_a = np.array([0.5, 0.5]), np.array([0.1, 0.3])
        shape = eda.Oscillation(amplitude=q_a, frequency=np.pi, offset=q_i)
        model = imitate_rhythmic(shape)
        goals = dmp.GoalSchedule.steps(q_i, (3.5, q_i + 1.0), (8.5, q_i))
        dq = np.pi * q_a
        ref = model.rollout(
            times, start=q_i, start_velocity=dq, goal=goals, goal_filter=goal_filter
        )
        record = arm.simulation().run(
            control.InverseDynamics(ref, reference="euler"), duration=run_time, q=q_i, dq=dq
        )
        assert ref.goals is not None  # a DMP rollout records its goals
        return joint_run(
            "discrete-rhythmic", variant, record, ref, goal=None, g=ref.goals[: len(record.t)]
        )
    centre = np.array([-0.47, 0.90])
    shape = eda.Oscillation.circle(centre, 0.3, np.pi, phase=np.pi / 2)  # from the top, CCW
    model = imitate_rhythmic(shape)
    goals = dmp.GoalSchedule.steps(centre, (3.5, centre + [1.0, 0.0]), (8.5, centre))
    p0, v0 = shape.position(0.0), shape.velocity(0.0)
    ref = model.rollout(times, start=p0, start_velocity=v0, goal=goals, goal_filter=goal_filter)
    q0 = control.planar2_ik(p0)
    arm.model.update(q0, np.zeros(2))
    dq0 = np.linalg.solve(arm.model.jacobian("ee")[:2], v0)
    record = arm.simulation().run(_task_controller(ref), duration=run_time, q=q0, dq=dq0)
    assert ref.goals is not None  # a DMP rollout records its goals
    return task_run(
        "discrete-rhythmic",
        variant,
        record,
        ref.position(record.t),
        g=world(ref.goals[: len(record.t)]),
    )


# --- examples 7 and 8: goal changes ----------------------------------------------------
def switching_goal(start: np.ndarray, t0: float, g_old: np.ndarray, t_switch: float,
                   g_new: np.ndarray, alpha_g: float, tau: float) -> Trajectory:
    """Return the goal of the sequence runs (setups page) as a trajectory.

    ``start`` until ``t0``, ``g_old`` until ``t_switch``, then
    ``g_new + (g_old - g_new) exp(-alpha_g (t - t_switch) / tau)``: a step to ``g_old`` at
    ``t0`` plus the first-order filtered step of the change.
    """
    first = dmp.GoalSchedule.steps(start, (t0, g_old))
    change = dmp.FirstOrderGoal(alpha_g=alpha_g).filtered(
        dmp.GoalSchedule.steps(np.zeros_like(g_old), (t_switch, g_new - g_old)), tau=tau
    )
    return first + change


def sequencing_dmp(start: np.ndarray, g_old: np.ndarray, g_new: np.ndarray) -> PaperRun:
    """Example 7, DMP: weights from p_i -> g_old; the goal then filtered toward g_new."""
    run_time, t0, t_switch = 5.0, 0.5, 1.0
    times = np.arange(0.0, run_time, DT)
    model = imitate_minimum_jerk(start[:2], g_old[:2], 1.0)
    goal = switching_goal(start[:2], t0, g_old[:2], t_switch, g_new[:2], alpha_g=1.0, tau=1.0)
    ref = model.rollout(times, start=start[:2], goal=goal, tau=1.0, t0=t0)
    record = planar2().simulation().run(_task_controller(ref), duration=run_time, q=Q_INIT)
    return task_run(
        "sequencing",
        "dmp",
        record,
        ref.position(record.t),
        g_new,
        g=world(goal.position(record.t)),
    )
