"""
Your own arm, from its URDF
===========================

The paper's examples run on the arms :func:`primitives.robots.load` names. A robot of your own
usually comes as a URDF, and :func:`primitives.robots.from_urdf` turns one into the same kind of
:class:`~primitives.robots.RobotArm`: MuJoCo and Pinocchio each read the file, so the simulation
and the controllers' model come from one description, and the two readings are checked against
each other before the arm is handed back.

Here the arm is the UFactory xArm 7 of ``example-robot-data``, which ``load`` does not name: 7
joints, STL meshes, and ``<dynamics damping friction>`` on every joint (simulated by MuJoCo,
and, as any friction, unknown to the controller). It reaches with a learned DMP as the virtual
trajectory of an impedance, the paper's "best of both", and the torque limits of its motors are
those its URDF gives.
"""

# %%
# The arm
# -------
# ``ee`` names the link the end effector is fixed in, ``ee_offset`` where it sits in that link's
# frame (10 cm out of the flange, a tool's tip), and ``home`` where simulations start.
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm

urdf = pm.robots.example_robot_data_path() / "xarm_description/urdf/xarm7.urdf"
arm = pm.robots.from_urdf(urdf, ee="link7", ee_offset=[0.0, 0.0, 0.1],
                          home=[0.0, -0.5, 0.0, 0.8, 0.0, 1.3, 0.0])
print(arm)
print("torque limits [N m]:", arm.model.torque_limits)
lo, hi = arm.model.joint_limits
print("joint ranges [rad]:", np.round(np.c_[lo, hi], 2).tolist())

# %%
# One arm, two readings
# ---------------------
# ``from_urdf`` has already compared the two models at two configurations. Here the same
# comparison at a hundred random configurations inside the joint ranges: the mass matrix, the
# gravity torque and the Jacobian of the end effector, each from Pinocchio (``arm.model``, what
# the controllers read by default) and from MuJoCo (``arm.mujoco_model()``, what is simulated).
rng = np.random.default_rng(0)
pin, mj = arm.model.fresh(), arm.mujoco_model()
gaps = {"M": 0.0, "G": 0.0, "J": 0.0}
for _ in range(100):
    q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
    pin.update(q, np.zeros(7))
    mj.update(q, np.zeros(7))
    for key, a, b in (("M", pin.mass_matrix(), mj.mass_matrix()),
                      ("G", pin.gravity(), mj.gravity()),
                      ("J", pin.jacobian("ee"), mj.jacobian("ee"))):
        gaps[key] = max(gaps[key], float(np.abs(a - b).max() / np.abs(b).max()))
print("largest relative gap between the two models:",
      {k: f"{v:.1e}" for k, v in gaps.items()})

# %%
# A learned reach
# ---------------
# A demonstration of the hand's path (a reach of 25 cm that rises over an imaginary obstacle)
# teaches a DMP its shape; its rollout toward a new goal is the virtual trajectory of a task
# impedance, with joint damping for the redundant joints and gravity compensation, inside a
# :class:`~primitives.eda.TorqueLimit` at the motors' limits.
p_home = arm.forward_kinematics(arm.home)
D = 1.5  # duration of the demonstration [s]
demo = (pm.eda.Submovement(start=p_home, goal=p_home + [0.15, 0.2, -0.05], duration=D)
        + pm.eda.Submovement(start=0, goal=[0, 0, 0.1], duration=D / 2)
        + pm.eda.Submovement(start=0, goal=[0, 0, -0.1], duration=D / 2, t0=D / 2))
t_demo = np.linspace(0, D, 150)
dmp = pm.dmp.DMP.discrete(n_dims=3, n_basis=25).fit(t_demo, demo.position(t_demo))

duration = 3.0
times = np.arange(0, duration, arm.mj_model.opt.timestep)
goal = p_home + [0.2, 0.15, -0.08]
p0 = dmp.rollout(times, start=p_home, goal=goal, tau=D, t0=0.3)
Z = pm.eda.TorqueLimit(pm.eda.TaskImpedance(1500.0, 80.0, virtual=p0)
                       + pm.eda.JointDamping(2.0) + pm.eda.GravityCompensation())
run = arm.simulation().run(Z, duration)
gap = np.linalg.norm(run.frames["ee"] - p0.position(run.t), axis=1)
print(f"largest distance to the virtual trajectory: {gap.max() * 100:.1f} cm; "
      f"at the end: {gap[-1] * 1000:.1f} mm")

# %%
# What the arm did
# ----------------
# The rollout keeps the demonstration's shape and scales it, coordinate by coordinate, to the
# new displacement: the goal is 8 cm lower instead of 5, so the arc rises 1.6 times as high.
# The hand follows it a few centimetres behind: the impedance is a spring, so the lag is the
# force the movement needs divided by the stiffness, and the joints' friction and damping, which
# the controller does not know, add to it; it closes once the rollout rests. The torques stay
# well within the motors' limits (dotted), which the TorqueLimit would otherwise enforce.
fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(13, 3.8))
ax1.plot(demo.position(t_demo)[:, 1], demo.position(t_demo)[:, 2], "k", lw=3, alpha=0.25,
         label="demonstration")
ax1.plot(p0.position(times)[:, 1], p0.position(times)[:, 2], "C0--", label="DMP rollout (p0)")
ax1.plot(run.frames["ee"][:, 1], run.frames["ee"][:, 2], "C1", label="hand")
ax1.plot(goal[1], goal[2], "kx", label="new goal")
ax1.set(xlabel="y [m]", ylabel="z [m]", title="side view", aspect="equal")
ax1.legend(fontsize="x-small")
ax2.plot(run.t, 100 * gap)
ax2.set(xlabel="t [s]", ylabel="|p - p0| [cm]", title="distance to the virtual trajectory")
limits = arm.model.torque_limits
for j in range(7):
    ax3.plot(run.t, run.tau[:, j] / limits[j], lw=1, label=f"joint {j + 1}")
ax3.axhline(1.0, color="k", ls=":", lw=1)
ax3.axhline(-1.0, color="k", ls=":", lw=1)
ax3.set(xlabel="t [s]", ylabel="tau / limit", title="joint torques, scaled by their limits")
ax3.legend(fontsize="xx-small", ncol=2)
fig.tight_layout()

# %%
# The same arm elsewhere
# ----------------------
# The arm pickles whole (its compiled models, not a name a worker would look up), so process
# pools and Ray workers simulate this arm; with numba installed the native engine compiles its
# impedance into MuJoCo's step and records the same run.
import pickle

from primitives import native

copy = pickle.loads(pickle.dumps(arm))
print("the copy's hand at home:", np.round(copy.forward_kinematics(copy.home), 4))
if native.available():
    fast = arm.simulation().run(Z, duration, engine="native")
    print(f"native engine: the hand {np.abs(fast.frames['ee'] - run.frames['ee']).max():.1e} m "
          f"from the Python path's")
