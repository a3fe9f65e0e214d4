"""
A sequence of discrete movements
================================

The seventh comparison reproduces a classic experiment of human motor control: the hand sets off
toward a target, and shortly after the start the target jumps somewhere else. A DMP handles the
new target by moving its goal; so that the goal does not jump, it is filtered by a first-order
system, and the movement toward the new target is then the response of the DMP's
transformation system to that filtered goal, slow to converge. An EDA adds a second
submovement, from zero to the displacement between the two targets, to the one under way,
without changing it: the second movement can have any duration and shape, here 1 s of minimum
jerk, so the hand reaches the new target sooner.

Setup: start at ``p_i`` (the second example's start); first target ``g_old = p_i + (-0.7, 0.7)``;
new target ``g_new = g_old + (1.5, 0.5)``. EDA (5 s): ``sub(0.3 s, 1 s, p_i -> g_old) +
sub(0.8 s, 1 s, 0 -> g_new - g_old)`` with ``Kp = 90``, ``Bp = 60``. DMP (5 s, as long as the
EDA; the authors ran 4 s): weights learned for
``p_i -> g_old``, movement from 0.5 s, the goal switched at 1.0 s and filtered,
``g(t) = g_new + (g_old - g_new) exp(-(t - 1))`` (``alpha_g = 1``, ``tau = 1``). For both the
target jumps 0.5 s after the movement starts, the caption's ``t_g``.
"""

# sphinx_gallery_thumbnail_number = 2

# %%
# The runs
# --------
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm
from primitives import paper
from primitives.plotting import COLORS

runs = {v: paper.run("sequencing", v) for v in ("dmp", "eda")}

# %%
# Both sequences, written with the public API
# -------------------------------------------
# The EDA's virtual trajectory is a sum of two submovements; the DMP's goal is a
# :class:`~primitives.dmp.GoalSchedule` of steps passed through
# :class:`~primitives.dmp.FirstOrderGoal`, and the rollout follows it.
arm = pm.robots.load("planar2")
p_i = arm.forward_kinematics([np.pi / 12, 5 * np.pi / 6], frame="ee")
g_old = p_i + [-0.7, 0.7, 0.0]
g_new = g_old + [1.5, 0.5, 0.0]

p0 = (pm.eda.Submovement(start=p_i, goal=g_old, duration=1.0, t0=0.3)
      + pm.eda.Submovement(start=0.0, goal=g_new - g_old, duration=1.0, t0=0.8))
goal = pm.dmp.FirstOrderGoal(alpha_g=1.0).filtered(
    pm.dmp.GoalSchedule.steps(g_old[:2], (1.0, g_new[:2])), tau=1.0)
t_demo = np.linspace(0.0, 1.0, 100)
demo = pm.eda.Submovement(start=p_i[:2], goal=g_old[:2], duration=1.0)
dmp = pm.dmp.DMP.discrete(n_dims=2).fit(t_demo, demo.position(t_demo), demo.velocity(t_demo),
                                       demo.acceleration(t_demo))
times = np.arange(0.0, 5.0, 1e-3)
p_des = dmp.rollout(times, start=p_i[:2], goal=goal, tau=1.0, t0=0.5)
# (the paper run writes its goal as a sum, integrated with a first-order hold; this filter is
# integrated exactly: the two agree to 1e-7 m)
assert np.allclose(p_des.position(times), runs["dmp"].reference[:, :2], atol=1e-6)
assert np.allclose(p0.position(runs["eda"].record.t), runs["eda"].reference)

# %%
# The paper's figure
# ------------------
paper.example_figure(paper.example("sequencing"), list(runs.values()))

# %%
# What the figure is about: the goal g(t) against the virtual trajectory
# ----------------------------------------------------------------------
# X and Y of the hand over time. Blue dotted is the DMP's filtered goal ``g(t)``, which the
# transformation system chases: even the goal is still 3 cm short of ``g_new`` at 5 s. Orange
# dotted is the EDA's virtual trajectory, which arrives at ``g_new`` at 1.8 s, 1.5 s after the
# start; the hand follows it through the impedance. Grey and black lines: ``g_old`` and
# ``g_new``.
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
d_runs = runs["dmp"], runs["eda"]
for j, ax in enumerate(axes[:2]):
    dmp_run, eda_run = d_runs
    ax.plot(dmp_run.record.t, dmp_run.record.p[:, j], color=COLORS["dmp"], label="DMP p")
    ax.plot(dmp_run.record.t, dmp_run.extra["g"][:, j], ":", color=COLORS["dmp"], lw=2,
            label="DMP goal g(t)")
    ax.plot(eda_run.record.t, eda_run.record.p[:, j], color=COLORS["eda"], label="EDA p")
    ax.plot(eda_run.record.t, eda_run.reference[:, j], ":", color=COLORS["eda"], lw=2,
            label="EDA virtual p0(t)")
    ax.axhline(g_old[j], color="grey", lw=0.8)
    ax.axhline(g_new[j], color="k", lw=0.8)
    ax.set(xlabel="t [s]", ylabel=f"{'xy'[j]} [m]")
axes[0].legend(fontsize="x-small")
for run in d_runs:
    dist = np.linalg.norm(run.record.p - g_new, axis=1)
    axes[2].semilogy(run.record.t, dist, color=COLORS[run.approach], label=run.variant.upper())
axes[2].axhline(0.01, color="grey", lw=0.8, ls="--", label="1 cm")
axes[2].set(xlabel="t [s]", ylabel="|p - g_new| [m]", title="distance to the new target")
axes[2].legend(fontsize="x-small")
fig.tight_layout()

# %%
# The numbers
# -----------
m = {v: r.metrics() for v, r in runs.items()}
print(f"EDA within 1 cm of g_new at t = {m['eda']['time_to_goal']:.2f} s "
      f"({m['eda']['time_to_goal'] - 0.3:.2f} s after its start)  -> the paper: EDA converges "
      "faster")
d_end = np.linalg.norm(runs["dmp"].record.p[-1] - g_new)
print(f"DMP never within 1 cm in its 5 s run: {d_end * 100:.1f} cm away at the end  "
      "-> a third-order response (first-order goal filter into the second-order DMP)")
g_off = np.linalg.norm(runs["dmp"].extra["g"][-1] - g_new)
t_g = 1.0 + np.log(np.linalg.norm(g_new - g_old) / 0.01)
print(f"the DMP's goal itself is {g_off * 100:.1f} cm short at 5 s and within 1 cm only at "
      f"t = {t_g:.1f} s  -> the filter, not the tracking, sets the pace")
print(f"max tracking error: DMP {m['dmp']['max_tracking_error']:.1e} m, EDA "
      f"{m['eda']['max_tracking_error']:.3f} m  -> as ever, the DMP tracks exactly")

# %%
# Notes on the setup
# ------------------
# * The EDA uses ``Kp = 90``, ``Bp = 60``; the caption says the parameters of the second example
#   (60 and 20).
# * Start times (EDA 0.3 s, DMP 0.5 s) and run lengths are not in the paper; the target jumps
#   0.5 s after the start of each movement.
# * Before 0.5 s the DMP rests at ``p_i``; its forcing term uses the weights learned for
#   ``p_i -> g_old``, unchanged, after the goal has moved.
