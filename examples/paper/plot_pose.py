"""
Position and orientation on a 7-DOF arm
=======================================

Beyond the paper's eight planar comparisons, a ninth on a real arm: the hand of a Franka Emika
Panda moves to a mirrored position and turns by 90 degrees at the same time, so both its
position and its orientation are controlled. The EDA adds a rotational impedance on SO(3), a
torsional spring and damper on the orientation error, to the translational one of the earlier
examples, plus joint damping for the arm's redundant seventh joint and gravity compensation;
still no inverse kinematics. The DMP side learns the same movement as a position DMP and a
quaternion DMP that share one canonical system (one phase, one time constant), turns the rolled
out pose into joint positions by closed-loop resolved-rate inverse kinematics, and tracks them
by inverse dynamics.

Setup: the Panda from example-robot-data, gravity on, 1 ms steps (the authors used a KUKA iiwa14,
which example-robot-data does not ship). Start at rest at the "ready" posture turned by 45
degrees about the base. Goal position: the start mirrored through the XZ plane (``y`` negated);
goal orientation: the start's turned by 90 degrees about its own ``x`` axis. The movement starts
at 2 s and lasts 2 s; 8 s in all. EDA: translational ``Kp = 1600 N/m``, ``Bp = 800 N s/m``;
rotational stiffness 80 N m/rad on the SO(3) error and damping 8 N m s/rad on the angular
velocity; joint damping 20 N m s/rad (2 on the last joint); gravity compensation.
"""

# sphinx_gallery_thumbnail_number = 2

# %%
# The run
# -------
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm
from primitives import paper
from primitives.plotting import COLORS

eda_run = paper.run("pose", "eda")
dmp_run = paper.run("pose", "dmp")

# %%
# The same run, written with the public API
# -----------------------------------------
# Position and orientation each get a virtual trajectory: a :class:`~primitives.eda.Submovement`
# of the hand's position and an :class:`~primitives.eda.OrientationSubmovement`, a minimum-jerk
# rotation about a fixed axis from the start to the goal orientation. The four impedances add up.
panda = pm.robots.load("panda")
q_start = np.array([np.pi / 4, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
p_s, R_s = panda.model.frame_pose(q_start, "ee")
R_x90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
p_g, R_g = p_s * [1.0, -1.0, 1.0], R_s @ R_x90

p0 = pm.eda.Submovement(start=p_s, goal=p_g, duration=2.0, t0=2.0)
R0 = pm.eda.OrientationSubmovement(R_s, R_g, duration=2.0, t0=2.0)
Z = (pm.eda.TaskImpedance(1600, 800, virtual=p0, frame="ee")
     + pm.eda.RotationalImpedance(80, 8, virtual=R0, frame="ee")
     + pm.eda.JointDamping([20, 20, 20, 20, 20, 20, 2])
     + pm.eda.GravityCompensation())
record = panda.simulation().run(Z, duration=8.0, q=q_start)
assert np.allclose(record.q, eda_run.record.q)
print(Z)

# %%
# The DMP side, with the public API
# ---------------------------------
# :class:`~primitives.dmp.PoseDMP` fits a position DMP and a quaternion DMP with one ``tau``
# on one canonical system, so both halves of the movement share a time base: their phases are
# the same array, and scaling ``tau`` stretches both together.
from primitives.paper import pose as pose_example  # noqa: E402

pose_dmp = pose_example.learn_pose_dmp()
times = np.arange(0.0, 8.0, 1e-3)
rollout = pose_dmp.rollout(times, t0=2.0)
assert np.array_equal(rollout.position.phases, rollout.orientation.phases)
slow = pose_dmp.rollout(times, t0=2.0, tau=4.0)   # twice as slow, both halves at once
print(pose_dmp)

# %%
# The standard figure
# -------------------
# The hand's position against the desired (DMP) and virtual (EDA) trajectories, and its path
# seen from above.
paper.example_figure(paper.example("pose"), [dmp_run, eda_run])

# %%
# What the figure is about: position and orientation errors
# ---------------------------------------------------------
# Left: the position error ``|p0 - p|`` and the orientation error, the angle of
# ``R0^T R``. Right: the hand's rotation from its start orientation, as a rotation vector in the
# start frame; the virtual one (dotted) turns about ``x`` only. Both lag their virtual
# trajectories by similar fractions of the movement: the orientation by up to about 20 degrees
# of the 90, the position by about 5 cm of the 43; the heavily damped translational impedance
# (damping ratio far above 1) then creeps onto the goal.
t, R = eda_run.record.t, eda_run.record.R
R_ref = eda_run.extra["R_ref"]
pos_err = np.linalg.norm(eda_run.reference - eda_run.record.p, axis=1)
rot_err = np.array([np.linalg.norm(pm.eda.rotvec_from_rotation(a.T @ b))
                    for a, b in zip(R_ref, R)])
rv = np.array([pm.eda.rotvec_from_rotation(R_s.T @ b) for b in R])
rv_ref = np.array([pm.eda.rotvec_from_rotation(R_s.T @ a) for a in R_ref])

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
ax1.plot(t, pos_err * 1000, color=COLORS["eda"], label="position error [mm]")
ax1b = ax1.twinx()
ax1b.plot(t, np.degrees(rot_err), "--", color="k", lw=1, label="orientation error [deg]")
ax1.set(xlabel="t [s]", ylabel="|p0 - p| [mm]")
ax1b.set_ylabel("angle of R0^T R [deg]")
ax1.legend(loc="upper left", fontsize="x-small")
ax1b.legend(loc="upper right", fontsize="x-small")
for j, ls in enumerate(["-", "--", "-."]):
    ax2.plot(t, np.degrees(rv[:, j]), ls, color=COLORS["eda"], label=f"{'xyz'[j]}")
    ax2.plot(t, np.degrees(rv_ref[:, j]), ":", color="k", lw=1)
ax2.set(xlabel="t [s]", ylabel="rotation from start [deg]", title="in the start frame")
ax2.legend(fontsize="x-small")
fig.tight_layout()

# %%
# The numbers
# -----------
m = eda_run.metrics()
k = int(pos_err.argmax())
print(f"max position error {pos_err.max() * 1000:.0f} mm at t = {t[k]:.2f} s  "
      "-> the translational impedance lags its virtual trajectory, as in the planar examples")
print(f"max orientation error {np.degrees(rot_err.max()):.1f} deg, final "
      f"{np.degrees(rot_err[-1]):.2f} deg  -> the rotational spring brings the hand round")
print(f"within 1 cm of the goal at t = {m['time_to_goal']:.2f} s, final error "
      f"{m['final_error'] * 1000:.1f} mm  -> reached without inverse kinematics, 7 joints for 6 "
      "task coordinates")
G = np.empty_like(eda_run.record.tau)
for k, q in enumerate(eda_run.record.q):
    panda.model.update(q, np.zeros(7))
    G[k] = panda.model.gravity()
dmp_m = dmp_run.metrics()
print(f"DMP: max tracking error {dmp_m['max_tracking_error'] * 1000:.3f} mm, final error "
      f"{dmp_m['final_error'] * 1000:.4f} mm  -> an exact model tracks the desired pose")
print(f"largest joint torque {np.abs(eda_run.record.tau).max():.1f} N m, of which all but "
      f"{np.abs(eda_run.record.tau - G).max():.1f} N m is gravity compensation  "
      "-> the movement itself needs little torque")

# %%
# Notes on the setup
# ------------------
# * The authors used a KUKA iiwa14; we use the Panda, which example-robot-data ships.
# * The joint damping is 2, not 20, on the last joint: the damping is explicit in the torque
#   command, so a 1 ms step is stable only while ``B < 2 M_jj / dt``, about 13 N m s/rad for the
#   Panda's light last link, of which the rotational damping already takes a share.
# * Inverse dynamics alone is open-loop unstable on the Panda under gravity (round-off grows
#   from 1e-15 to metres within 4 s), so the DMP variant adds a joint PD (400, 5) on the same
#   reference; while tracking is exact it adds almost nothing.
