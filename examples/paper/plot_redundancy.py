"""
Kinematic redundancy
====================

The eighth comparison moves the hand of a 5-link planar arm: five joints for two task
coordinates, so infinitely many postures put the hand in the same place and the Jacobian has no
inverse. The DMP's rollout is tracked by sliding-mode control, a feedback law built on the
Jacobian's pseudo-inverse. The EDA reuses the task impedance of the second example unchanged
and adds a joint damper to it, ``tau = J^T (Kp (p0 - p) + Bp (dp0 - dp)) - Bq dq``: the damper
takes the energy out of the motions the task impedance does not see (the self-motion of the
arm), so no inverse kinematics and no null-space projection are needed. Both do a single reach
and the sequence of the seventh example.

Setup: five unit links of 1 kg (rotational inertia 1 kg m^2), gravity off. EDA: ``Kp = 300``,
``Bp = 100``, ``Bq = 30``, 6 s. Single movement from ``q = (0, pi/2, 0, 0, pi/2)`` (hand at
``(0, 3)`` m) by ``(3, 0)`` m, ``sub(0.3 s, 2 s)``. Sequence from ``q = 0.9 (1, 1, 1, 1, 1)``:
``g_old = p_i + (-2, 1)``, ``g_new = g_old + (6, 1.5)``,
``p0 = sub(0.3 s, 2 s, p_i -> g_old) + sub(1.3 s, 3 s, 0 -> g_new - g_old)``. DMP:
``Lambda_1 = 80``, ``Lambda_2 = 100``, ``tau = 2`` s, movement from 0.5 s; single 3 s; sequence
7 s (the authors ran 4 s, when it was still 0.46 m short of ``g_new``), goal
``g_new + (g_old - g_new) exp(-2 (t - 1.5))`` after 1.5 s.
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

variants = ["dmp", "eda", "dmp-sequence", "eda-sequence"]
runs = {v: paper.run("redundancy", v) for v in variants}

# %%
# The EDA on the redundant arm, with the public API
# -------------------------------------------------
# The same two terms as anywhere else: nothing in the controller knows that the arm is
# redundant.
arm = pm.robots.load("planar5")
q_single = np.array([0.0, np.pi / 2, 0.0, 0.0, np.pi / 2])
p_i = arm.forward_kinematics(q_single, frame="ee")
goal = p_i + [3.0, 0.0, 0.0]
p0 = pm.eda.Submovement(start=p_i, goal=goal, duration=2.0, t0=0.3)
Z_task = pm.eda.TaskImpedance(300, 100, virtual=p0, frame="ee")
Z = Z_task + pm.eda.JointDamping(30)
record = arm.simulation().run(Z, duration=6.0, q=q_single)
assert np.allclose(record.q, runs["eda"].record.q)
print(Z)

# %%
# The DMP side is :class:`~primitives.control.SlidingMode` on the rollout:
# ``pm.control.SlidingMode(p_des, lambda1=80, lambda2=100)``.
#
# The paper's figure
# ------------------
# Single movement (top row) and sequence (bottom row): the arm for each approach, and the hand's
# coordinates over time on one time axis, with ``g_old``, ``g_new`` and ``t_g`` marked. The
# arm's posture along the way differs between the two approaches: each resolves the redundancy
# its own way.
paper.example_figure(paper.example("redundancy"), list(runs.values()))

# %%
# What the figure is about: reaching the goals, and what the joint damper does
# ----------------------------------------------------------------------------
# Left: the distance to the final goal for the four runs. Right: the same single reach by the
# EDA without the joint damper. The hand still gets close to the goal (the task impedance is
# unchanged), but the self-motion of the arm is undamped: the joints keep moving after the hand
# has arrived, and that motion disturbs the hand.
bare = arm.simulation().run(Z_task, duration=6.0, q=q_single)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
for v, run in runs.items():
    dist = np.linalg.norm(run.record.p - run.goal, axis=1)
    ax1.semilogy(run.record.t, dist, color=COLORS[run.approach],
                 ls="--" if v.endswith("sequence") else "-", label=v)
ax1.axhline(0.01, color="grey", lw=0.8, ls=":", label="1 cm")
ax1.set(xlabel="t [s]", ylabel="|p - goal| [m]", title="distance to the final goal")
ax1.legend(fontsize="x-small")
for rec, label, ls in ((record, "task impedance + joint damping 30", "-"),
                       (bare, "task impedance alone", "--")):
    ax2.plot(rec.t, np.linalg.norm(rec.dq, axis=1), ls, color=COLORS["eda"], label=label)
ax2.set(xlabel="t [s]", ylabel="|dq| [rad/s]", title="EDA, single reach: joint speed")
ax2.legend(fontsize="x-small")
fig.tight_layout()

# %%
# The numbers
# -----------
m = {v: r.metrics() for v, r in runs.items()}
for v in variants:
    ttg = m[v]["time_to_goal"]
    print(f"{v:13s} final error {m[v]['final_error'] * 1000:8.3f} mm at {m[v]['duration']:.0f} s,"
          f" within 1 cm {'never' if ttg is None else f'at {ttg:.2f} s'}, max tracking error "
          f"{m[v]['max_tracking_error'] * 1000:.1f} mm")
print("-> both reach the single goal; sliding mode tracks to about a millimetre")
print("-> both sequences reach g_new; the DMP's third-order response (goal filter into the "
      "transformation system) takes 6.2 s, the EDA's second submovement 4.4 s")
print(f"EDA without joint damping: {np.linalg.norm(bare.p[-1] - goal) * 1000:.1f} mm from the "
      f"goal and |dq| = {np.linalg.norm(bare.dq[-1]):.2f} rad/s at 6 s (with it: "
      f"{m['eda']['final_error'] * 1000:.3f} mm, {np.linalg.norm(record.dq[-1]):.0e} rad/s)  "
      "-> the damper is what settles the redundant joints")

# %%
# Notes on the setup
# ------------------
# * The link inertia is 1 kg m^2 about the centre of mass, as for the 2-link arm; the paper's
#   text says "uniform slender bar".
# * The EDA runs 6 s, the DMP runs 3 s (single) and 7 s (sequence; the authors stopped it at
#   4 s, 0.46 m short of g_new); start times and the initial postures are not in the paper.
# * The DMP's sequence uses ``alpha_g = 4`` with ``tau = 2`` s, i.e. the goal converges as
#   ``exp(-2 (t - 1.5))``.
