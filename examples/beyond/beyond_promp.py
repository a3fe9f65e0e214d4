"""
A skill learned from seven demonstrations, held stiffly only where it matters
=============================================================================

A person drew the same shape seven times on a tablet (the ``Angle`` shape of the public LASA
handwriting data set, Khansari-Zadeh and Billard 2011). No two drawings are alike: each has its
own pace, and the strokes spread apart in some places and meet in others. A Probabilistic
Movement Primitive (ProMP, Paraschos et al. 2013) learns that spread as a Gaussian distribution
over trajectories: a mean, and a covariance at every instant (:doc:`/concepts/promp`).

Three things follow from the distribution and from nothing else:

- a **new via-point** is a Gaussian conditioning of the weights: the movement passes through it
  and stays as close to the demonstrations as it can elsewhere;
- a **stiffness that follows the variability**: stiff where the demonstrations agree (the
  demonstrator cared), compliant where they vary (the minimal intervention principle),

  .. math::

     k_i(t) = k_{min} + \\frac{k_{max} - k_{min}}{1 + \\sigma_i^2(t) / \\sigma_{ref}^2},

  along the principal axes of the positional covariance, so that ``K(t)`` is symmetric positive
  definite and bounded;
- the **Franka Emika Panda** follows the conditioned mean with that stiffness (plus joint
  damping and gravity compensation), and a push of the same force deflects its hand much
  less where the demonstrations agree than where they vary.
"""

# sphinx_gallery_thumbnail_number = 4

# %%
# Seven demonstrations, placed in front of the robot
# --------------------------------------------------
# :func:`~primitives.demonstrations.lasa` reads the recordings (positions in metres, time
# stamps in seconds, each its own duration). The tablet's 5 cm are scaled 4x and drawn in the
# vertical plane through the Panda's hand at its home posture: the tablet's horizontal axis
# becomes the world's :math:`y`, its vertical axis the world's :math:`z`, and the mean starting
# point of the drawings is the hand's home position, so the robot starts on the movement.
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm

panda = pm.robots.load("panda")
p_home = panda.forward_kinematics(panda.home, frame="ee")
drawings = pm.demonstrations.lasa("Angle")
SCALE = 4.0
origin = np.mean([d.start for d in drawings], axis=0)  # mean start on the tablet [m]


def to_world(xy: np.ndarray) -> np.ndarray:
    """Tablet coordinates [m], shape (m, 2), to world positions [m], shape (m, 3)."""
    yz = SCALE * (np.asarray(xy) - origin)
    return p_home + np.column_stack([np.zeros(len(yz)), yz])


demos = [pm.demonstrations.Demonstration(d.times, to_world(d.positions), name=d.name)
         for d in drawings]
print(*demos[:3], "...", sep="\n")
print("durations [s]:", np.round([d.duration for d in demos], 2))

# %%
# The ProMP: mean and 2-sigma band
# --------------------------------
# One ProMP of the three coordinates, 25 basis functions per coordinate. Each demonstration is
# put on its own phase (its duration normalised), so the distribution also holds the
# differences in timing; the ProMP plays out in the drawings' mean duration.
promp = pm.promp.ProMP(n_dims=3, n_basis=25).fit(demos)
T = promp.duration
t = np.linspace(0.0, T, 300)
mu, sd = promp.mean(t), promp.std(t)
spread = 1e3 * sd[:, 1:].max(axis=1)  # the larger of the two in-plane standard deviations
print(promp, f"std from {spread.min():.1f} to {spread.max():.1f} mm")

colors = plt.cm.Greys(np.linspace(0.35, 0.75, len(demos)))
fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), layout="constrained")
ax = axes[0]
for d, c in zip(demos, colors):
    ax.plot(d.positions[:, 1], d.positions[:, 2], color=c, lw=0.8)
ax.plot([], [], color=colors[3], lw=0.8, label="demonstrations (7)")
ax.plot(mu[:, 1], mu[:, 2], "C0", lw=2, label="ProMP mean")
for k in range(0, len(t), 30):  # 2-sigma ellipses of the positional covariance (y, z)
    lam, V = np.linalg.eigh(promp.covariance(t[k])[1:, 1:])
    a = np.linspace(0, 2 * np.pi, 60)
    e = mu[k, 1:, None] + V @ (2 * np.sqrt(np.maximum(lam, 0))[:, None] * [np.cos(a), np.sin(a)])
    ax.plot(e[0], e[1], "C0", lw=0.6, alpha=0.7)
ax.plot([], [], "C0", lw=0.6, label=r"$2\sigma$ ellipses")
ax.plot(*p_home[1:], "ko", ms=5, label="hand at home (start)")
ax.set(xlabel="$y$ [m]", ylabel="$z$ [m]", aspect="equal",
       title=rf"the plane $x = {p_home[0]:.2f}$ m, in front of the robot")
ax.legend(loc="lower center", fontsize="small")
for ax, j, name in ((axes[1], 1, "y"), (axes[2], 2, "z")):
    for d, c in zip(demos, colors):
        ax.plot(d.phase * T, d.positions[:, j], color=c, lw=0.8)
    ax.fill_between(t, mu[:, j] - 2 * sd[:, j], mu[:, j] + 2 * sd[:, j], color="C0",
                    alpha=0.25, label=r"mean $\pm 2\sigma$")
    ax.plot(t, mu[:, j], "C0", lw=2, label="ProMP mean")
    ax.plot([], [], color=colors[3], lw=0.8, label="demonstrations")
    ax.set(xlabel="$t$, each demonstration on its phase [s]",
           ylabel=f"${name}$ [m]", xlim=(0, T), title=f"the ${name}$ coordinate")
    ax.legend(loc="best", fontsize="small")

# %%
# Conditioning on a new via-point
# -------------------------------
# Asked to pass 4 cm higher than the demonstrations did, at 60 % of the movement, and tightly
# (``std`` of 1 mm), the ProMP conditions its weights in closed form. It is conditioned on the
# start too, the hand's home position where the robot will be (several via-points at once).
# The posterior mean goes through both and returns to the demonstrated shape away from them;
# its band narrows where it is now known and stays wide where the demonstrations still vary.
t_via = 0.6 * T
via = promp.mean(t_via) + [0.0, 0.0, 0.04]
new = promp.condition(t=[0.0, t_via], position=[p_home, via], std=1e-3)
mu_new, sd_new = new.mean(t), new.std(t)
samples = new.sample(5, times=t, seed=0)
print(f"posterior mean at the via-point: {1e3 * np.linalg.norm(new.mean(t_via) - via):.2f} mm off")

fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), layout="constrained")
ax = axes[0]
ax.plot(mu[:, 1], mu[:, 2], "C0", lw=1.5, label="ProMP mean (demonstrations)")
for s in samples:
    ax.plot(s[:, 1], s[:, 2], "C1", lw=0.6, alpha=0.6)
ax.plot([], [], "C1", lw=0.6, label="samples of the conditioned ProMP")
ax.plot(mu_new[:, 1], mu_new[:, 2], "C1", lw=2.2, label="conditioned mean")
ax.plot(via[1], via[2], "r*", ms=12, label=f"new via-point at $t$ = {t_via:.2f} s")
ax.plot(*p_home[1:], "ko", ms=5, label="start held at the hand's home")
ax.set(xlabel="$y$ [m]", ylabel="$z$ [m]", aspect="equal", title="the path in the plane")
ax.legend(loc="lower center", fontsize="small")
ax = axes[1]
ax.fill_between(t, mu[:, 2] - 2 * sd[:, 2], mu[:, 2] + 2 * sd[:, 2], color="C0", alpha=0.2,
                label=r"demonstrations' mean $\pm 2\sigma$")
ax.fill_between(t, mu_new[:, 2] - 2 * sd_new[:, 2], mu_new[:, 2] + 2 * sd_new[:, 2],
                color="C1", alpha=0.35, label=r"conditioned mean $\pm 2\sigma$")
ax.plot(t, mu[:, 2], "C0", lw=1.5)
ax.plot(t, mu_new[:, 2], "C1", lw=2.2)
ax.plot(t_via, via[2], "r*", ms=12, label="new via-point")
ax.plot(0.0, p_home[2], "ko", ms=5, clip_on=False, label="start")
ax.set(xlabel="$t$ [s]", ylabel="$z$ [m]", xlim=(0, T), title="the $z$ coordinate over time")
ax.legend(loc="best", fontsize="small")

# %%
# Stiffness from variability
# --------------------------
# :class:`~primitives.promp.VariabilityImpedance` turns the conditioned ProMP into a
# task-space impedance with ``K(t)`` between 200 and 2000 N/m, half-way at the median standard
# deviation. Across the drawing plane (along :math:`x`) the demonstrations never vary, so that
# direction is stiff throughout; in the plane the stiffness drops where the strokes spread.
# The robot starts the movement after 0.5 s at rest (``t0``). We push it twice with the same
# force: early, where the drawings disagree most, and late, where they meet.
t0 = 0.5
Z_promp = pm.promp.VariabilityImpedance(new, stiffness=(200.0, 2000.0), t0=t0, frame="ee")
s_vary = t[np.argmax(sd_new[: len(t) // 2, 1:].max(1))]  # largest spread, first half
s_agree = 0.9 * T
K = Z_promp.stiffness(t0 + t)
print(f"eigenvalues of K(t) in [{np.linalg.eigvalsh(K).min():.0f}, "
      f"{np.linalg.eigvalsh(K).max():.0f}] N/m")

fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), layout="constrained", sharex=True)
ax = axes[0]
for j, name in ((1, "y"), (2, "z")):
    ax.plot(t, 1e3 * sd_new[:, j], label=rf"$\sigma_{name}$ (conditioned)")
ax.axhline(1e3 * Z_promp.reference_std, color="k", ls=":", lw=1,
           label=r"$\sigma_{ref}$ (median)")
ax.set(xlabel="time of the movement [s]", ylabel=r"$\sigma$ [mm]", xlim=(0, T),
       title="the spread of the demonstrations")
ax = axes[1]
ax.plot(t, K[:, 1, 1], "C0", label="$K_{yy}$")
ax.plot(t, K[:, 2, 2], "C1", label="$K_{zz}$ (along the push)")
ax.plot(t, K[:, 0, 0], color="0.5", label="$K_{xx}$ (across the plane)")
ax.set(xlabel="time of the movement [s]", ylabel=r"$k$ [N/m]", ylim=(0, 2100),
       title="the stiffness that follows it")
for ax in axes:
    for s, c, name in ((s_vary, "C3", "push where they vary"),
                       (s_agree, "C2", "push where they agree")):
        ax.axvspan(s, s + 0.2, color=c, alpha=0.25, label=name)
    ax.legend(loc="best", fontsize="small")

# %%
# The Panda follows the conditioned mean and is pushed twice
# ----------------------------------------------------------
# Two pushes of 10 N down (along :math:`-z`, in the drawing plane), each for 0.2 s, through
# :meth:`~primitives.Simulation.push`; the controller is not told about them. The same run
# without the pushes is the baseline: where the stiffness is low the hand also lags behind the
# mean a little, so the deflection a push causes is the difference between the two runs. A
# spring of stiffness ``k`` would give way by ``F / k``; the hand gives way much more early,
# where the demonstrations vary, than late, where they agree.
F = np.array([0.0, 0.0, -10.0])
Z = Z_promp + pm.eda.JointDamping(2.0) + pm.eda.GravityCompensation()
duration = t0 + T + 0.8
free = panda.simulation().run(Z, duration=duration, q=panda.home)
sim = panda.simulation()
for s in (s_vary, s_agree):
    sim.push("ee", force=F, t0=t0 + s, t1=t0 + s + 0.2)
run = sim.run(Z, duration=duration, q=panda.home)
mean_run = new.mean(np.clip(run.t - t0, 0.0, T))
push = run.p - free.p  # what the pushes did [m]
print(f"tracking error without pushes: {1e3 * np.abs(free.p - mean_run).max():.1f} mm; "
      f"after the movement: {1e3 * np.linalg.norm(run.p[-1] - mean_run[-1]):.2f} mm")
for s, name in ((s_vary, "vary"), (s_agree, "agree")):
    inside = (run.t >= t0 + s) & (run.t < t0 + s + 0.5)
    kz = Z_promp.stiffness(t0 + s + 0.1)[2, 2]
    print(f"push where the demonstrations {name:5s}: largest deflection down "
          f"{1e3 * -push[inside, 2].min():5.1f} mm (F / K_zz = {1e3 * 10 / kz:4.1f} mm)")

fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), layout="constrained")
ax = axes[0]
ax.plot(mean_run[:, 1], mean_run[:, 2], "C1", lw=2, label="conditioned ProMP mean")
ax.plot(run.p[:, 1], run.p[:, 2], "k", lw=1, label="Panda's hand (pushed)")
for s, c, name in ((s_vary, "C3", "vary"), (s_agree, "C2", "agree")):
    on = (run.t >= t0 + s) & (run.t < t0 + s + 0.2)
    ax.plot(run.p[on, 1], run.p[on, 2], color=c, lw=3, label=f"pushed where demos {name}")
ax.plot(via[1], via[2], "r*", ms=12, label="via-point")
ax.set(xlabel="$y$ [m]", ylabel="$z$ [m]", aspect="equal", title="the hand's path")
ax.legend(loc="center", fontsize="small")
ax = axes[1]
ax.plot(run.t, 1e3 * push[:, 2], "k", lw=1.5, label="deflection by the pushes, $z$")
ax.plot(run.t, 1e3 * (free.p - mean_run)[:, 2], color="0.55", lw=1,
        label=r"tracking error without pushes, $z - \mu_z$")
for s, c, name in ((s_vary, "C3", "vary"), (s_agree, "C2", "agree")):
    ax.axvspan(t0 + s, t0 + s + 0.2, color=c, alpha=0.25,
               label=f"10 N push where demos {name}")
ax.set(xlabel="$t$ [s]", ylabel="[mm]", xlim=(0, run.t[-1]),
       title="the same push, two stiffnesses")
ax.legend(loc="lower right", fontsize="small")
plt.show()
