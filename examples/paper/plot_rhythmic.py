"""
Rhythmic movements
==================

The fifth comparison replaces the reach by a movement that repeats: a sinusoid of both joints,
and a circle drawn by the hand. A DMP switches to its rhythmic form (a phase that grows
linearly, von Mises basis functions that repeat every period) and learns one period; as before
its rollout is executed by inverse dynamics, after inverse kinematics in task space. An EDA
needs no new machinery: the virtual trajectory is an oscillation instead of a submovement, with
the same joint or task impedance. Both are easy; the DMP tracks exactly, the EDA follows with a
larger amplitude and a phase lag, both set by its impedance and the arm's inertia.

Setup: joint space ``q_i + q_A sin(pi t)`` with ``q_i = (0.5, 0.5)``, ``q_A = (0.1, 0.3)`` rad,
starting on the trajectory (``q = q_i``, ``dq = pi q_A``); task space the circle
``(0, sqrt 2) + 0.5 (-sin pi t, cos pi t)`` m, from its top, counter-clockwise, starting on it
(``q = (1.2768, 0.5879)`` rad, moving at the circle's speed). EDA: ``Kq = 150``, ``Bq = 50``
in joint space, ``Kp = 90``, ``Bp = 60`` in task space; 10 s. DMP: 50 von Mises bases with
``h_i = 125``, ``r = 1``, ``tau = period / (2 pi) = 1/pi s``, 100 samples of one period; 12 s.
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
runs = {v: paper.run("rhythmic", v) for v in variants}

# %%
# The joint-space pieces, written with the public API
# ---------------------------------------------------
# The EDA's virtual trajectory is an :class:`~primitives.eda.Oscillation`; the DMP learns one
# 2 s period of it with :meth:`~primitives.dmp.DMP.rhythmic` and ``fit(..., period=2)``, and
# its rollout, started on the trajectory, is what the inverse dynamics tracks.
q_i, q_A = np.array([0.5, 0.5]), np.array([0.1, 0.3])
q0 = pm.eda.Oscillation(amplitude=q_A, frequency=np.pi, offset=q_i)
Z = pm.eda.JointImpedance(150, 50, virtual=q0)

t_demo = np.linspace(0.0, 2.0, 100)
dmp = pm.dmp.DMP.rhythmic(n_dims=2, n_basis=50, alpha_z=10.0, beta_z=2.5, widths=125.0,
                          amplitude=1.0).fit(t_demo, q0.position(t_demo), q0.velocity(t_demo),
                                             q0.acceleration(t_demo), period=2.0)
times = np.arange(0.0, 12.0, 1e-3)
q_des = dmp.rollout(times, start=q_i, start_velocity=np.pi * q_A)
assert np.allclose(q_des.position(times), runs["dmp-joint"].reference)
print(Z)
print(dmp)
# (running them: ``pm.robots.load("planar2").simulation().run(Z, duration=10, q=q_i,
# dq=np.pi * q_A)``, and the same with ``pm.control.InverseDynamics(q_des)``)

# %%
# The paper's figure
# ------------------
paper.example_figure(paper.example("rhythmic"), list(runs.values()))

# %%
# What the figure is about: who follows the rhythm, and how
# ---------------------------------------------------------
# The tracking error over time. The DMP's stays at round-off (joint space) or at a few
# micrometres (task space: the rhythmic fit of the circle is not exact). The EDA's settles into a
# steady oscillation of its own: the impedance is a filter between the virtual trajectory and
# the arm, and a filter changes amplitude and phase.
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
for ax, pair, unit in ((ax1, ("dmp-joint", "eda-joint"), "rad"),
                       (ax2, ("dmp-task", "eda-task"), "m")):
    for v in pair:
        run = runs[v]
        err = np.linalg.norm(run.reference - run.actual, axis=1)
        ax.semilogy(run.record.t, np.maximum(err, 1e-16), color=COLORS[run.approach], label=v)
    ax.set(xlabel="t [s]", ylabel=f"|ref - actual| [{unit}]", ylim=(1e-16, 1))
    ax.legend(fontsize="small")
fig.tight_layout()

# %%
# The EDA's amplitude and phase in steady state
# ---------------------------------------------
# Over the last 4 s of the joint-space run, each joint is fitted by
# ``q_i + a sin(pi t) + b cos(pi t)``; the amplitude is ``hypot(a, b)`` and the lag is
# ``-atan2(b, a)``. The arm overshoots the virtual amplitude: the spring and the damper both
# drive it, so for one joint of inertia ``M`` the ratio is
# ``|K + i B w| / |K - M w^2 + i B w|``, above 1 at ``w = pi`` rad/s. The shoulder, which also
# carries the elbow's reaction, overshoots more.
def steady_fit(run: paper.PaperRun, offset: np.ndarray, t_from: float = 6.0):
    t = run.record.t
    sel = t >= t_from
    A = np.column_stack([np.sin(np.pi * t[sel]), np.cos(np.pi * t[sel])])
    (a, b), *_ = np.linalg.lstsq(A, run.actual[sel] - offset, rcond=None)
    return np.hypot(a, b), -np.arctan2(b, a)


amp, lag = steady_fit(runs["eda-joint"], q_i)
amp_d, lag_d = steady_fit(runs["dmp-joint"], q_i)

fig, ax = plt.subplots(figsize=(7, 3.4))
t = runs["eda-joint"].record.t
sel = t >= 6.0
for j, ls in ((0, "-"), (1, "--")):
    ax.plot(t[sel], runs["eda-joint"].record.q[sel, j], ls, color=COLORS["eda"],
            label=f"EDA q{j + 1}")
    ax.plot(t[sel], q0.position(t[sel])[:, j], ls, color="k", lw=0.8, label=f"q0,{j + 1}")
ax.set(xlabel="t [s]", ylabel="q [rad]", title="joint space, steady state")
ax.legend(fontsize="x-small", ncol=2)
fig.tight_layout()

# %%
# The numbers
# -----------
m = {v: r.metrics() for v, r in runs.items()}
for v in variants:
    unit = "rad" if v.endswith("joint") else "m"
    print(f"{v:10s} max tracking error {m[v]['max_tracking_error']:.2e} {unit}")
print("-> the DMPs track their rollouts; the EDAs follow their virtual trajectories at a distance")
print(f"EDA joint amplitudes {np.round(amp, 3)} rad for q_A = {q_A}  "
      f"-> ratio {np.round(amp / q_A, 2)}: larger, not smaller")
print(f"EDA joint phase lag {np.round(np.degrees(lag), 1)} deg  "
      "-> and later; a stiffer impedance would do both less")
print(f"DMP joint amplitudes {np.round(amp_d, 3)} rad, lag {np.round(np.degrees(lag_d), 2)} deg"
      "  -> exact")
r_eda = np.linalg.norm(runs["eda-task"].record.p[8000:, :2] - [0.0, np.sqrt(2.0)], axis=1)
print(f"EDA circle radius in steady state {r_eda.mean():.3f} m (virtual 0.5 m)  "
      "-> the hand runs a little outside the virtual circle")

# %%
# Notes on the setup
# ------------------
# * The rhythmic DMP's parameters are those of the authors' scripts: ``N = 50`` von Mises bases
#   with ``h_i = 125`` and ``tau = 1/pi`` s. The caption says ``N = 40``, ``h_i = N`` and
#   ``tau = 1``.
# * The EDA runs last 10 s and the DMP runs 12 s, as in the figure.
# * The goal of the rhythmic DMP is the centre of the oscillation; least squares without
#   normalisation.
