"""
A discrete movement in joint space
==================================

The paper's first comparison is the simplest movement there is: both joints of a 2-link planar
arm go from 0 to 1 rad along a minimum-jerk trajectory of 1 s. A DMP learns that trajectory
by imitation and an inverse dynamics model turns its rollout into torques, with no feedback; an
EDA uses the same trajectory as the virtual trajectory of a joint impedance
(``Kq = 150 N m/rad``, ``Bq = 50 N m s/rad``), with no model at all. The DMP tracks perfectly;
the EDA lags behind and still reaches the goal.

Setup (as the authors ran it): unit links of 1 kg with rotational inertia 1 kg m^2 about the
centre of mass (the paper says "uniform slender bar", 1/12 kg m^2), 1 ms steps, gravity off;
start at rest at ``q = (0, 0)``; both movements start at ``t0 = 0.3 s``, a time the paper does
not give.
"""

# sphinx_gallery_thumbnail_number = 2

# %%
# The two runs, as the paper made them
# ------------------------------------
# :func:`primitives.paper.run` runs one variant of one example and returns a
# :class:`~primitives.paper.PaperRun`: the simulation record, the trajectory the controller
# followed (``reference``: the DMP's rollout, or the EDA's virtual trajectory) and the goal.
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm
from primitives import paper
from primitives.plotting import COLORS

dmp_run = paper.run("joint-discrete", "dmp")
eda_run = paper.run("joint-discrete", "eda")

# %%
# The same runs, written with the public API
# ------------------------------------------
# The package's runs are a few lines each; here they are spelled out so that you can write your
# own. The **EDA** is a submovement (the virtual trajectory ``q0(t)``) and a joint impedance
# that pulls the arm toward it: ``tau = Kq (q0 - q) + Bq (dq0 - dq)``.
arm = pm.robots.load("planar2")
start, goal, t0, D = np.zeros(2), np.ones(2), 0.3, 1.0

q0 = pm.eda.Submovement(start=start, goal=goal, duration=D, t0=t0)
Z = pm.eda.JointImpedance(stiffness=150, damping=50, virtual=q0)
eda_record = arm.simulation().run(Z, duration=3.0, q=start)

# %%
# The **DMP** imitates 100 samples of the same minimum-jerk trajectory (50 Gaussian basis
# functions, least squares), is rolled out on the simulation's 1 ms grid toward the goal, and
# :class:`~primitives.control.InverseDynamics` computes
# ``tau = M(q_des) ddq_des + C(q_des, dq_des) dq_des`` from the rollout. ``reference="euler"``
# discretises the reference the way MuJoCo's semi-implicit Euler step does, which is what makes
# the tracking exact to round-off, as in the authors' figures.
t_demo = np.linspace(0.0, D, 100)
demo = pm.eda.Submovement(start=start, goal=goal, duration=D)
dmp = pm.dmp.DMP.discrete(n_dims=2, n_basis=50, alpha_z=10.0, beta_z=2.5, alpha_s=1.0).fit(
    t_demo, demo.position(t_demo), demo.velocity(t_demo), demo.acceleration(t_demo))
times = np.arange(0.0, 3.0, 1e-3)
q_des = dmp.rollout(times, start=start, goal=goal, tau=D, t0=t0)
dmp_record = arm.simulation().run(pm.control.InverseDynamics(q_des, reference="euler"),
                                  duration=3.0, q=start)

assert np.allclose(eda_record.q, eda_run.record.q) and np.allclose(dmp_record.q, dmp_run.record.q)
print(Z)
print(dmp)

# %%
# The paper's figure
# ------------------
# The arm drawn at six instants for each approach, then each joint against the minimum-jerk
# plan (dotted). The DMP's curves lie on the plan; the EDA's trail it and overshoot.
paper.example_figure(paper.example("joint-discrete"), [dmp_run, eda_run])

# %%
# What the figure is about: the tracking error
# --------------------------------------------
# The Euclidean norm ``|q_ref - q|`` over time, on a log scale so that both fit: the DMP's error
# is at the level of floating-point round-off, the EDA's is a tenth of a radian at its largest,
# in the middle of the movement, where the virtual trajectory is fastest.
fig, ax = plt.subplots(figsize=(7, 3.4))
for run in (dmp_run, eda_run):
    err = np.linalg.norm(run.reference - run.record.q, axis=1)
    ax.semilogy(run.record.t, np.maximum(err, 1e-17), color=COLORS[run.approach],
                label=run.variant.upper())
ax.axvspan(t0, t0 + D, color="grey", alpha=0.1, label="movement [t0, t0 + T]")
ax.set(xlabel="t [s]", ylabel="|q_ref - q| [rad]", ylim=(1e-17, 1))
ax.legend(fontsize="small")
fig.tight_layout()

# %%
# The paper's companion figure: stiffness and damping
# ---------------------------------------------------
# The EDA's tracking error is set by its impedance, not by a model: a stiffer spring follows the
# virtual trajectory more closely, more damping makes the arm lag more. Each run takes a few
# hundredths of a second, so the sweep is cheap.
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
for ax, sweep, label in ((ax1, [(30, 50), (150, 50), (1200, 50)], "Kq"),
                         (ax2, [(150, 10), (150, 50), (150, 150)], "Bq")):
    for i, (K, B) in enumerate(sweep):
        rec = arm.simulation().run(pm.eda.JointImpedance(K, B, virtual=q0), duration=3.0, q=start)
        ax.plot(rec.t, rec.q[:, 0], color=plt.cm.Oranges(0.45 + 0.25 * i),
                label=f"Kq = {K}, Bq = {B}")
    ax.plot(rec.t, q0.position(rec.t)[:, 0], "k:", lw=1, label="q0")
    ax.set(xlabel="t [s]", title=f"varying {label}")
    ax.legend(fontsize="small")
ax1.set_ylabel("shoulder q1 [rad]")
fig.tight_layout()

# %%
# The numbers
# -----------
m_dmp, m_eda = dmp_run.metrics(), eda_run.metrics()
err_eda = np.linalg.norm(eda_run.reference - eda_run.record.q, axis=1)
k_max = int(np.argmax(err_eda))
k_1s = int(np.searchsorted(eda_run.record.t, 1.0))
print(f"DMP max tracking error: {m_dmp['max_tracking_error']:.1e} rad  "
      "-> perfect tracking: the model is exact and the reference is what the simulator does")
print(f"EDA max tracking error: {m_eda['max_tracking_error']:.3f} rad at t = "
      f"{eda_run.record.t[k_max]:.2f} s  -> the authors' data: 0.152 rad at 0.78 s")
print(f"EDA q(1.0 s) = {np.round(eda_run.record.q[k_1s], 3)} rad  "
      "-> the authors' data: (0.783, 0.804)")
print(f"time to within 0.01 rad of the goal: DMP {m_dmp['time_to_goal']:.2f} s, "
      f"EDA {m_eda['time_to_goal']:.2f} s  -> the EDA gets there later, with no model at all")
print(f"final error: DMP {m_dmp['final_error']:.1e} rad, EDA {m_eda['final_error']:.1e} rad  "
      "-> both converge to the goal")

# %%
# Notes on the setup
# ------------------
# * The link inertia is 1 kg m^2 about the centre of mass, not the slender bar's 1/12: the
#   authors' figures were made with it, so the mass matrix is
#   ``M = [[3.5 + cos q2, 1.25 + 0.5 cos q2], [1.25 + 0.5 cos q2, 1.25]]``.
# * The start time ``t0 = 0.3 s`` is not in the paper.
# * With the continuous reference (``reference="continuous"``, the default) the DMP still
#   tracks to about 4e-3 rad: the remaining error is the integrator's, not the method's.
