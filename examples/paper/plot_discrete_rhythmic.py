"""
Discrete and rhythmic movements together
========================================

The sixth comparison shifts the centre of the fifth example's oscillation while it runs: by
``+1`` rad on both joints at 3.5 s and back at 8.5 s (joint space), by ``+1`` m in X and back
(task space). For a DMP a discrete and a rhythmic movement have different canonical systems, so
they cannot simply be added: the rhythmic DMP's goal (the centre of its oscillation) is made
the output of a second, discrete transformation system without forcing term, driven by a step
goal, and that goal therefore moves as a critically damped second-order response. For an EDA
the two are added where they live, in the virtual trajectory: two submovements plus an
oscillation, under one impedance; each part can have any shape.

Setup: joint space as in the fifth example, with
``q0 = sub(3.5 s, 1 s, q_i -> q_i + 1) + sub(8.5 s, 1 s, 0 -> -1) + q_A sin(pi t)``,
``Kq = 150``, ``Bq = 50``, 10 s. Task space: a circle of radius 0.3 m whose centre starts at
``(-0.47, 0.90)`` and moves by ``+1`` m in X over [3.5, 4.5] s and back over [8.5, 9.5] s;
the EDA (``Kp = 60``, ``Bp = 20``, 12 s) starts at rest at ``q_init``, off its virtual
trajectory. DMP (12 s): the rhythmic DMP of the fifth example, its goal filtered by
``alpha_z = 10``, ``beta_z = 2.5``, ``tau = 1/pi``; the task DMP starts on the circle's top.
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

variants = ["dmp-joint", "eda-joint", "dmp-task", "eda-task"]
runs = {v: paper.run("discrete-rhythmic", v) for v in variants}

# %%
# Superposition at the kinematic level, with the public API
# ---------------------------------------------------------
# The EDA's virtual trajectory is a plain sum of trajectories; its discrete part alone (the
# centre of the oscillation) is the sum of the two submovements. The DMP's goal is a step
# schedule filtered by :class:`~primitives.dmp.SecondOrderGoal`.
q_i, q_A = np.array([0.5, 0.5]), np.array([0.1, 0.3])
centre = (pm.eda.Submovement(start=q_i, goal=q_i + 1.0, duration=1.0, t0=3.5)
          + pm.eda.Submovement(start=0.0, goal=[-1.0, -1.0], duration=1.0, t0=8.5))
q0 = centre + pm.eda.Oscillation(amplitude=q_A, frequency=np.pi)
print(q0)
steps = pm.dmp.GoalSchedule.steps(q_i, (3.5, q_i + 1.0), (8.5, q_i))
goal_filter = pm.dmp.SecondOrderGoal(alpha_z=10.0, beta_z=2.5)
t = runs["eda-joint"].record.t
assert np.allclose(q0.position(t), runs["eda-joint"].reference)

# %%
# The paper's figure
# ------------------
paper.example_figure(paper.example("discrete-rhythmic"), list(runs.values()))

# %%
# What the figure is about: how the centre moves
# ----------------------------------------------
# The shoulder angle (left) and the hand's X (right). Black solid: the DMP's step goal ``g0``;
# blue dotted: the filtered goal ``g(t)`` the rhythmic DMP oscillates about; orange dotted: the
# EDA's discrete part, two minimum-jerk submovements. The DMP's centre can only move as the
# response of its goal system (here a fast one, settling in about 0.4 s), the EDA's moves as
# the submovement chosen for it, here over exactly 1 s.
c_task = (pm.eda.Submovement(start=[-0.47, 0.90], goal=[0.53, 0.90], duration=1.0, t0=3.5)
          + pm.eda.Submovement(start=0.0, goal=[-1.0, 0.0], duration=1.0, t0=8.5))
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
for ax, (d, e), j, c, unit in ((ax1, ("dmp-joint", "eda-joint"), 0, centre, "q1 [rad]"),
                               (ax2, ("dmp-task", "eda-task"), 0, c_task, "x [m]")):
    dmp_run, eda_run = runs[d], runs[e]
    td, te = dmp_run.record.t, eda_run.record.t
    ax.plot(td, dmp_run.actual[:, j], color=COLORS["dmp"], lw=1, alpha=0.7, label="DMP")
    ax.plot(te, eda_run.actual[:, j], color=COLORS["eda"], lw=1, alpha=0.7, label="EDA")
    g0 = np.where(td < 3.5, 0.0, np.where(td < 8.5, 1.0, 0.0)) + dmp_run.extra["g"][0, j]
    ax.plot(td, g0, "k", lw=1.2, label="g0 (DMP step)")
    ax.plot(td, dmp_run.extra["g"][:, j], ":", color=COLORS["dmp"], lw=2.5, label="g(t) (DMP)")
    ax.plot(te, c.position(te)[:, j], ":", color=COLORS["eda"], lw=2.5,
            label="discrete part of the virtual trajectory (EDA)")
    ax.set(xlabel="t [s]", ylabel=unit)
fig.legend(*ax1.get_legend_handles_labels(), loc="lower center", ncol=5, fontsize="x-small")
fig.tight_layout(rect=(0, 0.07, 1, 1))

# %%
# The numbers
# -----------
def settle_time(t, y, t_step, target, tol):
    """First time after ``t_step`` from which ``y`` stays within ``tol`` of ``target``."""
    after = t >= t_step
    bad = np.flatnonzero(after & (np.abs(y - target) > tol))
    return float(t[bad[-1] + 1] - t_step) if len(bad) else 0.0


g = runs["dmp-joint"].extra["g"][:, 0]
tg = runs["dmp-joint"].record.t
t_dmp = settle_time(tg[tg < 8.5], g[tg < 8.5], 3.5, 1.5, 0.01)
t_eda = settle_time(t[t < 8.5], centre.position(t[t < 8.5])[:, 0], 3.5, 1.5, 0.01)
print(f"centre within 0.01 rad of the new value after the switch: DMP g(t) {t_dmp:.2f} s, "
      f"EDA {t_eda:.2f} s  -> the DMP's is fixed by its goal system, the EDA's is chosen")
m = {v: r.metrics() for v, r in runs.items()}
for v in variants:
    print(f"{v:10s} max tracking error {m[v]['max_tracking_error']:.2e}")
print("-> the DMPs track their rollouts exactly; the EDAs lag (the task EDA most at its start,"
      " off the virtual trajectory)")
for v in ("eda-joint", "eda-task"):
    run = runs[v]
    tv, e = run.record.t, np.linalg.norm(run.reference - run.actual, axis=1)
    steady = e[(tv >= 5.5) & (tv < 8.5)].max()
    shifting = e[(tv >= 3.5) & (tv < 5.5)].max()
    print(f"{v}: largest error between the shifts {steady:.3f}, during the first shift "
          f"{shifting:.3f}  -> the shift adds a lag of its own to the oscillation's")

# %%
# Notes on the setup
# ------------------
# * The task EDA uses ``Kp = 60``, ``Bp = 20`` and starts at rest at ``q_init``; the caption
#   says "the parameters of the fifth example" (90 and 60).
# * Start times (3.5 s, 8.5 s), the run lengths and the task DMP's start state
#   (``q = IK(-0.47, 1.20)``, moving at the circle's speed) are not in the paper.
