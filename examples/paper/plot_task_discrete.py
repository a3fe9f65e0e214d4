"""
A discrete movement in task space, and the singularity
======================================================

The second comparison moves the hand of the 2-link arm 1.2 m straight out along +Y in 1 s (a
reaching experiment of the human motor-control literature), then once more all the way to the
fully stretched arm, a kinematic singularity. The DMP plans in task space, so it needs inverse
kinematics and the inverse of the Jacobian before inverse dynamics can give torques; at the
stretch that inverse does not exist and the controller has to stop. The EDA is a task-space
spring and damper on the hand, ``tau = J^T (Kp (p0 - p) + Bp (dp0 - dp))``, which needs only
the transpose of the Jacobian: it reaches the stretch, and even passes through it.

Setup: start at rest at ``q_init = (pi/12, 5 pi/6)`` (hand at ``p_i = (0, 0.518)`` m); goal
``p_i + (0, 1.2)``, or ``(0, 2)`` for the stretch; both movements start at ``t0 = 0`` and last
1 s; ``Kp = 60 N/m``, ``Bp = 20 N s/m``. The arm is the one of the first example (link inertia
1 kg m^2, not the slender bar of the paper's text).
"""

# sphinx_gallery_thumbnail_number = 2

# %%
# The runs
# --------
# Five variants: both approaches to the reachable goal and to the stretch, and the DMP with the
# remedy the paper describes, a damped least-squares inverse plus joint PD. The exact DMP toward
# the stretch stops by design; its record up to that point is kept, with the reason.
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm
from primitives import paper
from primitives.plotting import COLORS

variants = ["dmp", "eda", "dmp-singular", "eda-singular", "dmp-damped"]
runs = {v: paper.run("task-discrete", v) for v in variants}
print(runs["dmp-singular"].record.stopped)

# %%
# The same runs, written with the public API
# ------------------------------------------
# The **EDA**: a minimum-jerk submovement of the hand and a task impedance on the frame ``"ee"``.
arm = pm.robots.load("planar2")
q_init = np.array([np.pi / 12, 5 * np.pi / 6])
p_i = arm.forward_kinematics(q_init, frame="ee")
goal = p_i + [0.0, 1.2, 0.0]

p0 = pm.eda.Submovement(start=p_i, goal=goal, duration=1.0)
eda_record = arm.simulation().run(pm.eda.TaskImpedance(60, 20, virtual=p0, frame="ee"),
                                  duration=3.0, q=q_init)

# %%
# The **DMP**: learned in the plane from the minimum-jerk demonstration, rolled out, and tracked
# by :class:`~primitives.control.TaskSpaceInverseDynamics`, which runs the analytic 2-link
# inverse kinematics (``ik="planar2"``, the elbow branch ``q2 >= 0``), ``dq = J^-1 dp`` and
# ``ddq = J^-1 (ddp - dJ dq)``, then inverse dynamics. Toward the stretch it raises
# :class:`~primitives.SingularityError` when ``sigma_min / sigma_max`` of ``J`` drops below
# 1e-3; the error carries the record of the run so far.
t_demo = np.linspace(0.0, 1.0, 100)


def task_dmp_run(goal_xy: np.ndarray) -> pm.Record:
    demo = pm.eda.Submovement(start=p_i[:2], goal=goal_xy, duration=1.0)
    dmp = pm.dmp.DMP.discrete(n_dims=2, n_basis=50).fit(
        t_demo, demo.position(t_demo), demo.velocity(t_demo), demo.acceleration(t_demo))
    p_des = dmp.rollout(np.arange(0.0, 3.0, 1e-3), start=p_i[:2], goal=goal_xy, tau=1.0)
    ctrl = pm.control.TaskSpaceInverseDynamics(p_des, ik="planar2", reference="euler")
    try:
        return arm.simulation().run(ctrl, duration=3.0, q=q_init)
    except pm.SingularityError as exc:
        return exc.record


dmp_record = task_dmp_run(goal[:2])
stretch_record = task_dmp_run(np.array([0.0, 2.0]))
assert np.allclose(eda_record.q, runs["eda"].record.q)
assert np.allclose(dmp_record.q, runs["dmp"].record.q)
assert len(stretch_record) == len(runs["dmp-singular"].record)

# %%
# The paper's figure
# ------------------
# (A-D) the arm at six instants against the minimum-jerk plan; the hand height of both
# approaches; (E) the ratio of the Jacobian's singular values, 0 at the singularity, for the
# runs toward the stretch. To the reachable goal both arrive: the DMP exactly on the plan, the
# EDA behind it and overshooting. Toward the stretch the exact DMP stops at 0.994 s (the red
# cross), the damped one (dashed) gets close, and the EDA swings through the stretched
# configuration into the other elbow posture and back (the grey circles).
paper.example_figure(paper.example("task-discrete"), list(runs.values()))

# %%
# What the figure is about: passing through the singularity
# ---------------------------------------------------------
# ``sigma_min / sigma_max`` of ``J`` along the two runs toward the stretch. The exact DMP stops
# the moment it falls below the threshold (cross). The EDA's ratio touches 0 and rises again:
# each touch is a pass-through, where the elbow angle ``q2`` changes sign (grey circles). With
# the task impedance alone there is no damping along the arm at the stretch, so the arm swings
# back and forth between its two elbow postures; joint damping added to the sum would settle it.
eda_s, dmp_s = runs["eda-singular"], runs["dmp-singular"]
t = eda_s.record.t
q2 = eda_s.record.q[:, 1]
crossings = t[1:][np.sign(q2[1:]) != np.sign(q2[:-1])]

fig, ax = plt.subplots(figsize=(7, 3.4))
ax.plot(t, eda_s.extra["sigma_ratio"], color=COLORS["eda"], label="EDA")
ax.plot(dmp_s.record.t, dmp_s.extra["sigma_ratio"], color=COLORS["dmp"], label="DMP (exact)")
ax.plot(dmp_s.record.t[-1], dmp_s.extra["sigma_ratio"][-1], "x", color=COLORS["dmp"], ms=10,
        mew=2, label="DMP stopped")
ax.plot(crossings, np.zeros_like(crossings), "o", color="grey", ms=8, label="pass-through")
ax.set(xlabel="t [s]", ylabel="sigma_min / sigma_max")
ax.legend(fontsize="small")
fig.tight_layout()

# %%
# And the tracking error to the reachable goal
# --------------------------------------------
fig, ax = plt.subplots(figsize=(7, 3.4))
for v in ("dmp", "eda", "dmp-damped"):
    run = runs[v]
    err = np.linalg.norm(run.reference - run.record.p, axis=1)
    ax.semilogy(run.record.t, np.maximum(err, 1e-17), color=COLORS[run.approach],
                ls="--" if v == "dmp-damped" else "-", label=v)
ax.set(xlabel="t [s]", ylabel="|p_ref - p| [m]", ylim=(1e-17, 1))
ax.legend(fontsize="small")
fig.tight_layout()

# %%
# The numbers
# -----------
m = {v: r.metrics() for v, r in runs.items()}
err_eda = np.linalg.norm(runs["eda"].reference - runs["eda"].record.p, axis=1)
k_1s = int(np.searchsorted(runs["eda"].record.t, 1.0))
print(f"DMP max tracking error: {m['dmp']['max_tracking_error']:.1e} m  "
      "-> perfect tracking, as in the paper")
print(f"EDA max tracking error: {err_eda.max():.3f} m at t = "
      f"{runs['eda'].record.t[err_eda.argmax()]:.2f} s  -> the authors' data: 0.126 m at 1.17 s")
print(f"EDA hand at 1.0 s: {np.round(runs['eda'].record.p[k_1s, :2], 3)} m  "
      "-> past the goal in y, as in the authors' data (-0.004, 1.815)")
print(f"exact DMP to the stretch stopped at t = {dmp_s.record.t[-1] + 1e-3:.3f} s  "
      "-> the paper: 'halted near 0.99 s'")
print(f"EDA pass-throughs at t = {np.round(crossings, 2)} s  "
      "-> the paper marks t = 1.0 s and 2.4 s")
print(f"damped DMP: max tracking error {m['dmp-damped']['max_tracking_error'] * 1000:.1f} mm, "
      f"final error {m['dmp-damped']['final_error'] * 1000:.1f} mm  "
      "-> it reaches the stretch, approximately, with PD feedback to correct the inverse")

# %%
# Notes on the setup
# ------------------
# * Both approaches start at ``t0 = 0`` (not in the paper).
# * The exact DMP uses the simulator-consistent reference (``reference="euler"``), with which its
#   tracking is exact to round-off as in the authors' figures. The damped variant keeps the
#   continuous reference: its error comes from ``J#``, not from the integrator.
# * The damped least-squares inverse is ``J# = (J^T J + 0.1^2 I)^-1 J^T``, with joint PD gains
#   50 and 30.
