"""
Learning a variable impedance by trial
======================================

The "best of both" of the paper, improved by trial as Buchli et al. (2011) did: a DMP generates
the virtual trajectory of a task-space impedance whose stiffness follows a schedule ``K(t)``,
and PI^BB improves both from the costs of simulated runs of the planar 2-link arm.

The arm starts at ``p_i`` and should reach ``p_i + (0, 1.2)`` while passing a via-point
``p_i + (0.4, 0.6)`` that the straight reach misses by 0.4 m. Each run costs

.. math::

   c = 10^4 \\min_t \\lVert p(t) - p_{via} \\rVert^2 + 10^{-3}\\, \\overline{K(t)},

the squared miss plus the mean stiffness: a stiff arm is penalised, so the learner has to bend
the virtual trajectory rather than stiffen the spring. The rollouts of an update run on two
local processes; their results are identical to running them one after another.
"""

# %%
# The policy: a DMP for the virtual trajectory, a schedule for the stiffness
# -----------------------------------------------------------------------------
# A fresh DMP (zero weights) is a straight reach; the schedule starts at 200 N/m and is kept
# within [20, 1000] N/m. The parameter vector holds the DMP's 3 x 8 weights (in metres) and the
# logarithms of the 8 schedule weights.
import os

import matplotlib.pyplot as plt
import numpy as np

import primitives as pm

FAST = os.environ.get("PRIMITIVES_DOCS_FAST") == "1"  # shortened runs when the docs build asks

arm = pm.robots.load("planar2")
q_init = [np.pi / 12, 5 * np.pi / 6]
p_i = arm.forward_kinematics(q_init, frame="ee")
via, goal = p_i + [0.4, 0.6, 0], p_i + [0, 1.2, 0]

policy = pm.learn.ImpedancePolicy(
    virtual=pm.dmp.DMP.discrete(n_dims=3, n_basis=8), start=p_i, goal=goal, duration=1.0,
    t0=0.2, stiffness=pm.learn.Schedule(n_basis=8, value=200.0, bounds=(20.0, 1000.0)))
print(policy, "with", policy.n_parameters, "parameters")


def cost(run):
    miss = np.linalg.norm(run.p - via, axis=1).min()
    return 1e4 * miss**2 + 1e-3 * run.signals["stiffness"].mean()


task = pm.learn.Task(arm, policy, cost, duration=1.5, q=q_init)

# %%
# Policy improvement
# ------------------
# Sixteen updates of eight rollouts each (the docs' snippet uses 40 x 12); the exploration
# decays by 5 % per update.
result = pm.learn.optimize(task, method="pibb", updates=6 if FAST else 16, samples=8, seed=0,
                           executor="processes")
print(result)

# %%
# The learning curve and what was learned
# ---------------------------------------
# Left: the cost of the distribution's mean after each update (grey: the rollouts). Middle:
# the hand's path before and after learning. Right: the learned stiffness schedule.
before = task.rollout(result.parameters[0])
after = task.rollout(result.parameters[-1])
t = np.linspace(0, 1.5, 301)

fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.8))
result.plot(ax=a)
b.plot(before.p[:, 0], before.p[:, 1], ":", label="before")
b.plot(after.p[:, 0], after.p[:, 1], label="after")
b.plot(*via[:2], "ko", label="via-point")
b.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")
b.legend(fontsize="small")
c.plot(t, result.policy.stiffness(t))
c.set(xlabel="t [s]", ylabel="K [N/m]", ylim=(0, 1050), title="learned K(t)")
fig.tight_layout()
plt.show()

# %%
# Under disturbances the stiffness matters
# ----------------------------------------
# Without disturbances the learner can bend the virtual trajectory to pass the via-point with
# any stiffness. ``primitives learn via-point`` runs the task of Buchli et al. with random
# pushes on the hand (``pm.learn.Disturbance``): there the learned ``K(t)`` rises before the
# via-point, where precision pays, and falls after it.
