"""
The best of both: a learned DMP drives an impedance
===================================================

The paper ends by suggesting that the two families be combined: a Dynamic Movement Primitive
learns a movement of arbitrary shape from a demonstration, and an Elementary Dynamic Action
executes it, by using the DMP's rollout as the *virtual trajectory* of a mechanical impedance.
The DMP contributes imitation learning and generalisation to new goals; the impedance contributes
robustness to contact, without inverse kinematics or an inverse dynamics model.

Here the Franka Emika Panda (gravity on) reaches over an imaginary obstacle, and halfway through
someone pushes its hand back. The controller is a sum of three impedances:

.. math::

   \\tau = J^{\\mathsf T} \\left[ K_p (p_0 - p) + B_p (\\dot p_0 - \\dot p) \\right]
           - B_q \\dot q + G(q), \\qquad p_0(t) = \\text{the DMP rollout}.
"""

# %%
# A demonstration and a DMP learned from it
# -----------------------------------------
# The demonstration is a reach of 0.3 m forward-left and 10 cm down that rises 12 cm in the
# middle, as if over an obstacle: a minimum-jerk reach plus an up-and-down pair of
# submovements. Any recorded trajectory would do; the DMP only sees 200 samples of it.
import matplotlib.pyplot as plt
import mujoco
import numpy as np

import primitives as pm

panda = pm.robots.load("panda")
q_home = [0, -np.pi / 4, 0, -3 * np.pi / 4, 0, np.pi / 2, np.pi / 4]
p_home = panda.forward_kinematics(q_home, frame="ee")

D = 2.0  # duration of the demonstration [s]
demo = (pm.eda.Submovement(start=p_home, goal=p_home + [0.1, 0.3, -0.1], duration=D)
        + pm.eda.Submovement(start=0, goal=[0, 0, 0.12], duration=D / 2)
        + pm.eda.Submovement(start=0, goal=[0, 0, -0.12], duration=D / 2, t0=D / 2))
t_demo = np.linspace(0, D, 200)
dmp = pm.dmp.DMP.discrete(n_dims=3, n_basis=30).fit(
    t_demo, demo.position(t_demo), demo.velocity(t_demo), demo.acceleration(t_demo))
print(dmp)

# %%
# Generalising to a new goal
# --------------------------
# The learned weights reproduce the demonstration, and the same weights give a movement of the
# same shape to another goal: the arc over the obstacle scales with the new displacement. The
# rollout starts at 0.5 s, so the arm first rests at its home posture.
duration = 5.0
dt = panda.mj_model.opt.timestep
times = np.arange(0, duration, dt)
t0 = 0.5
goal = p_home + [0.15, 0.35, -0.05]
p0 = dmp.rollout(times, start=p_home, goal=goal, tau=D, t0=t0)
again = dmp.rollout(times, start=p_home, goal=p_home + [0.1, 0.3, -0.1], tau=D, t0=t0)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
ax1.plot(demo.position(t_demo)[:, 1], demo.position(t_demo)[:, 2], "k", lw=3, alpha=0.3,
         label="demonstration")
ax1.plot(again.position(times)[:, 1], again.position(times)[:, 2], "k:", label="DMP, same goal")
ax1.plot(p0.position(times)[:, 1], p0.position(times)[:, 2], "C0", label="DMP, new goal")
ax1.set(xlabel="y [m]", ylabel="z [m]", title="side view", aspect="equal")
ax1.legend(fontsize="small")
ax2.plot(times, p0.position(times) - p_home)
ax2.set(xlabel="t [s]", ylabel="p0 - p_home [m]", title="the virtual trajectory")
ax2.legend(["x", "y", "z"], fontsize="small")
fig.tight_layout()

# %%
# The impedance that executes it
# ------------------------------
# A translational spring-damper on the end effector pulls the hand along the rollout; joint
# damping settles the redundant arm (the Panda has 7 joints for 3 task coordinates, and the
# orientation of the hand is left free); gravity compensation holds the arm up. Each term is an
# :class:`~primitives.Action` and the controller is their sum.
K, B = 800.0, 80.0  # [N/m], [N s/m]
Z = (pm.eda.TaskImpedance(K, B, virtual=p0, frame="ee")
     + pm.eda.JointDamping(5.0)
     + pm.eda.GravityCompensation())
print(Z)

free = panda.simulation().run(Z, duration=duration, q=q_home)

# %%
# An unexpected push
# ------------------
# During the movement a 30 N force pushes the hand back along the direction of the reach for
# 0.8 s, then lets go. It is applied through MuJoCo's ``xfrc_applied`` (a force on a body, world
# axes) by a scripted event: the controller knows nothing about it.
push_start, push_end, push = 1.2, 2.0, 30.0  # [s], [s], [N]
direction = (goal - p_home) / np.linalg.norm(goal - p_home)
sim = panda.simulation()
hand = mujoco.mj_name2id(sim.mj_model, mujoco.mjtObj.mjOBJ_BODY, "panda_hand")


def pushing(s: pm.Simulation) -> None:
    """Apply the push while ``push_start <= t < push_end``, nothing otherwise."""
    on = push_start <= s.time < push_end
    s.mj_data.xfrc_applied[hand, :3] = -push * direction if on else 0.0


sim.at(0.0, duration, pushing)
pushed = sim.run(Z, duration=duration, q=q_home)

# %%
# The arm yields and comes back
# -----------------------------
# Pushed, the hand gives way by about ``F / K = 30 / 800`` m, a few centimetres, instead of
# fighting the push with whatever torque it takes: the force the robot exerts on whoever pushes
# it is the spring's, bounded by the stiffness times the deflection. When the push ends the
# spring pulls the hand back onto the DMP's path, and the movement ends on the goal as if nothing
# had happened. No inverse kinematics was solved and no inverse dynamics model was used (gravity
# compensation is the only model term, and only because gravity is on).
target = p0.position(free.t)
dev_free = np.linalg.norm(free.p - target, axis=1)
dev_pushed = np.linalg.norm(pushed.p - target, axis=1)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
ax1.plot(free.t, 100 * dev_free, label="no push")
ax1.plot(pushed.t, 100 * dev_pushed, label="pushed")
ax1.axvspan(push_start, push_end, color="0.9", label="push")
ax1.axhline(100 * push / K, color="k", ls=":", lw=1, label="F / K")
ax1.set(xlabel="t [s]", ylabel="|p - p0| [cm]", title="distance to the virtual trajectory")
ax1.legend(fontsize="small")
ax2.plot(target[:, 1], target[:, 2], "k:", label="p0 (DMP)")
ax2.plot(free.p[:, 1], free.p[:, 2], label="no push")
ax2.plot(pushed.p[:, 1], pushed.p[:, 2], label="pushed")
ax2.set(xlabel="y [m]", ylabel="z [m]", title="side view", aspect="equal")
ax2.legend(fontsize="small")
fig.tight_layout()

print(f"largest deviation: {dev_free.max() * 100:.1f} cm free, "
      f"{dev_pushed.max() * 100:.1f} cm pushed")
print(f"distance to the goal at the end: {np.linalg.norm(pushed.p[-1] - goal) * 1000:.2f} mm")

# %%
# What each approach brought
# --------------------------
# * From the DMP: the shape of the movement, learned in one shot from samples, and its
#   generalisation to a goal it was never shown.
# * From the EDA: a controller that needs neither inverse kinematics (the Panda is redundant)
#   nor an accurate dynamic model, and whose behaviour in contact is set by its stiffness.
#
# The same rollout could instead be tracked exactly by inverse dynamics, which is the DMP's own
# way and accurate in free space; but then the push would be resisted only by whatever feedback
# gains are added, and the paper's unexpected-contact example shows what happens without them
# (:example:`plot_unexpected_contact`).
