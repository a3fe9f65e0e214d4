"""
One skill from several recorded demonstrations
==============================================

A person drew the same letter seven times on a tablet (the LASA handwriting data set,
``pip install primitives[data]``): seven recordings, each at its own pace, with the small
irregularities of a human hand. This example learns **one** DMP from all of them with
:meth:`~primitives.dmp.DMP.fit_many`, drops samples to mimic an irregular tracker, and
generalises the learned shape to a new start.
"""

# %%
# The recordings
# --------------
# Each demonstration is a ``(t, y)`` pair: time stamps [s] and positions [m]; the seven
# differ in duration.
import matplotlib.pyplot as plt
import numpy as np

import primitives as pm
from primitives.demonstrations import lasa

demos = lasa("GShape")
print([f"{d.duration:.2f} s" for d in demos])

# %%
# One DMP from all seven
# ----------------------
# ``fit_many`` normalises each recording's time, fits all of them from their positions in
# one least-squares problem (nothing is differentiated, so the hand's jitter is not
# amplified) and reports each demonstration's reproduction error. ``align="dtw"`` first
# re-times every recording onto a reference's timing profile by dynamic time warping.
model = pm.dmp.DMP.discrete(n_dims=2, n_basis=30)
plain = model.fit_many(demos)
aligned = model.fit_many(demos, align="dtw")
for name, dmp in (("time-normalised", plain), ("aligned by DTW", aligned)):
    per = np.linalg.norm(dmp.fit_report.per_demonstration, axis=1)
    print(f"{name:16s} RMS error per demonstration [mm]: {np.round(1e3 * per, 1)}")

# %%
# Irregular sampling
# ------------------
# A tracker that drops 5 % of its samples at random gives irregular time stamps; the fit
# does not need a uniform grid.
rng = np.random.default_rng(0)
sparse = []
for d in demos:
    keep = rng.random(d.n_samples) > 0.05
    keep[0] = keep[-1] = True
    sparse.append((d.times[keep], d.positions[keep]))
dropped = model.fit_many(sparse)

# %%
# The learned skill, and a new start
# ----------------------------------
# The rollout from the mean start reproduces the drawn letter; started elsewhere, the same
# DMP draws the letter scaled to the new start-goal vector.
times = np.linspace(0, plain.tau, 500)
fig, ax = plt.subplots(figsize=(5, 5))
for d in demos:
    ax.plot(*d.positions.T, color="0.75", lw=1)
for dmp, style, label in ((plain, "-", "fit_many"), (aligned, "--", "fit_many, DTW"),
                          (dropped, ":", "5 % of samples dropped")):
    ax.plot(*dmp.rollout(times).position(times).T, style, lw=2, label=label)
new = plain.rollout(times, start=plain.demo_start + [0.03, -0.02])
ax.plot(*new.position(times).T, "-.", lw=2, label="new start")
ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", title="GShape: 7 recordings, one DMP")
ax.legend(loc="best", fontsize=8)
plt.show()
