"""
Obstacle avoidance
==================

The fourth comparison puts an obstacle point on the straight path of the second example's
reach. Both families handle it by adding a module and keeping the rest: the DMP adds a coupling
term to its transformation system, an acceleration that turns the planned velocity away from
the obstacle (computed online, from the measured hand state); the EDA adds a second impedance,
a repeller with potential-field force ``k (p - o) / |p - o|^(n)``, to the task impedance it
already had. Neither plans a path.

Setup: start and goal as in the second example (1.2 m along +Y); no physical obstacle. The
obstacle point is ``o = (-0.001, 1.1176)`` m: the paper's caption says ``(0, 1.14)`` with a 2 cm
offset in +X, but the figure was made with a 1 mm offset to -X, so the hand passes on the +X
side. DMP (``t0 = 0``): coupling ``C = 300 R dp exp(-3 theta)`` with the fixed -90 degree
rotation ``R = [[0, 1], [-1, 0]]`` and without the paper's ``theta`` factor. EDA
(``t0 = 0.3 s``): ``Kp = 60``, ``Bp = 20`` plus the repeller with ``k = 0.1``, ``n = 6``.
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

runs = {v: paper.run("obstacle-avoidance", v) for v in ("dmp", "eda")}

# %%
# The EDA, written with the public API
# ------------------------------------
# Superposition at the torque level: the sum of two task-space impedances on the same frame is
# one action, and the simulation adds their forces before one ``J^T`` product.
arm = pm.robots.load("planar2")
q_init = np.array([np.pi / 12, 5 * np.pi / 6])
p_i = arm.forward_kinematics(q_init, frame="ee")
goal = p_i + [0.0, 1.2, 0.0]
o = np.array([-0.001, 1.1176381, 0.0])

p0 = pm.eda.Submovement(start=p_i, goal=goal, duration=1.0, t0=0.3)
Z = (pm.eda.TaskImpedance(60, 20, virtual=p0, frame="ee")
     + pm.eda.Repeller(o, k=0.1, n=6, frame="ee"))
record = arm.simulation().run(Z, duration=3.0, q=q_init)
assert np.allclose(record.q, runs["eda"].record.q)
print(Z)

# %%
# The DMP, written with the public API
# ------------------------------------
# The coupling term is :class:`~primitives.dmp.ObstacleCoupling`; the figures' variant is
# ``theta_factor=False`` with the fixed rotation, the paper's formula is the default
# (``theta_factor=True``, rotation about ``(o - p) x dp``). Because it is computed from the
# *measured* hand state, the DMP is integrated during the run, one step per control tick:
# :class:`~primitives.control.OnlineTaskInverseDynamics` steps it with the coupling of that
# tick, then maps its desired state through the 2-link inverse kinematics and inverse dynamics.
t_demo = np.linspace(0.0, 1.0, 100)
demo = pm.eda.Submovement(start=p_i[:2], goal=goal[:2], duration=1.0)
dmp = pm.dmp.DMP.discrete(n_dims=2, n_basis=50).fit(
    t_demo, demo.position(t_demo), demo.velocity(t_demo), demo.acceleration(t_demo))
coupling = pm.dmp.ObstacleCoupling(o[:2], gamma=300.0, beta=3.0, theta_factor=False,
                                   rotation=[[0.0, 1.0], [-1.0, 0.0]])
controller = pm.control.OnlineTaskInverseDynamics(
    dmp, coupling=coupling, ik="planar2",
    start={"start": p_i[:2], "goal": goal[:2], "tau": 1.0})
dmp_record = arm.simulation().run(controller, duration=3.0, q=q_init)
assert np.allclose(dmp_record.q, runs["dmp"].record.q)
print(coupling)

# %%
# The paper's figure
# ------------------
paper.example_figure(paper.example("obstacle-avoidance"), list(runs.values()))

# %%
# What the figure is about: two ways around the obstacle
# ------------------------------------------------------
# The hand's paths near the obstacle, with the straight minimum-jerk path (dotted) that goes
# through it. The DMP's coupling bends the plan early, in one smooth arc. The repeller's force
# grows as ``1/d^5``, so the EDA's hand goes straight until it is close, is turned sharply, and
# swings out on the way round. The circles have the radius of each path's closest approach.
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
ax1.plot([p_i[0], goal[0]], [p_i[1], goal[1]], "k:", lw=1, label="straight path")
ax1.plot(o[0], o[1], "kx", ms=9, mew=2, label="obstacle o")
dist = {}
for v, run in runs.items():
    p = run.record.p
    d = np.linalg.norm(p[:, :2] - o[:2], axis=1)
    dist[v] = d
    c = COLORS[run.approach]
    ax1.plot(p[:, 0], p[:, 1], color=c, label=v.upper())
    ax1.add_patch(plt.Circle(o[:2], d.min(), color=c, fill=False, ls="--", lw=0.8))
    ax2.plot(run.record.t, d, color=c, label=v.upper())
ax1.plot(*p_i[:2], "ko", ms=4)
ax1.plot(*goal[:2], "ks", ms=5)
ax1.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", xlim=(-0.5, 0.5), ylim=(0.45, 1.8))
ax1.legend(fontsize="small", loc="upper left")
ax2.set(xlabel="t [s]", ylabel="|p - o| [m]", title="distance to the obstacle")
ax2.legend(fontsize="small")
fig.tight_layout()

# %%
# The numbers
# -----------
# The repeller does not switch off at the goal: the hand comes to rest where the spring balances
# it, ``Kp d = k / (0.6 + d)^5`` with the goal 0.6 m beyond the obstacle, so about 2 cm past the
# goal. Solved by a few fixed-point steps:
d = 0.0
for _ in range(20):
    d = 0.1 / (np.linalg.norm(goal - o) + d) ** 5 / 60.0
m = {v: r.metrics() for v, r in runs.items()}
for v in runs:
    k = int(dist[v].argmin())
    print(f"{v.upper()}: closest approach {dist[v][k]:.3f} m at t = {runs[v].record.t[k]:.2f} s"
          f", final error {m[v]['final_error'] * 1000:.1f} mm")
print("-> both avoid the point; the DMP turns earlier and keeps a wider berth than the EDA")
print(f"EDA equilibrium offset predicted {d * 1000:.1f} mm, {m['eda']['final_error'] * 1000:.1f}"
      " mm at 3 s  -> the repeller's pull at the goal; the arm is still settling toward it")
print(f"DMP within 1 cm of the goal at {m['dmp']['time_to_goal']:.2f} s  "
      "-> the coupling fades as the hand moves away from the obstacle")

# %%
# Notes on the setup
# ------------------
# * The obstacle is 1 mm to -X of the straight path, not 2 cm to +X as the paper's caption
#   says: with the repeller symmetric about the path, this small offset decides on which side
#   the hand goes.
# * The coupling term is the authors' variant (fixed rotation, no ``theta`` factor, ``C = 0`` at
#   rest); the library also offers the paper's form.
# * The EDA starts at 0.3 s and the DMP at 0.
