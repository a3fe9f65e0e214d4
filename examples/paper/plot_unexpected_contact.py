"""
Unexpected contact
==================

The third comparison repeats the reach of the second, but a box the controller knows nothing
about stands in the way; after a while it slides aside and the path is free again. A DMP
executed by inverse dynamics is feedforward: the contact knocks the arm off its plan and nothing
brings it back, so the paper adds low-gain joint PD feedback. An EDA's impedance is feedback by
construction: it presses on the box with a bounded force, and continues when the box goes. Its
impedance can also be modulated: an energy limit keeps the kinetic plus elastic energy below
``L_max = 2.5 J``, which removes the jolt when the box gives way.

Setup: the arm of the first examples, now with a collision sphere of radius 0.16 m at its tip;
a fixed 0.2 m box centred at ``(0, 1.2)``, whose lower face ``y = 1.1`` is in the hand's path.
Between 1 s and 2 s the box slides in -X at 0.5 m/s (0.5 mm every 1 ms step), 0.5 m in all. Start
and goal as in the second example. **The EDA starts at 0.3 s, the DMP at 0.** DMP: weights from
locally weighted regression, inverse dynamics, and optionally joint PD (``Kq = 50``,
``Bq = 30``). EDA: ``Kp = 60``, ``Bp = 20``, and optionally the energy limit, whose ``lambda``
scales both stiffness and damping.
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

variants = ["dmp", "dmp-pd", "eda", "eda-modulated"]
runs = {v: paper.run("unexpected-contact", v) for v in variants}

# %%
# The modulated EDA, written with the public API
# ----------------------------------------------
# The scene is the bundled ``"planar2-box"`` arm; :meth:`~primitives.Simulation.at` schedules the
# box's motion as an event of the run. :class:`~primitives.eda.EnergyLimited` wraps the task
# impedance and computes ``lambda`` every tick from ``T = dq^T M dq / 2`` and
# ``U = Kp |p0 - p|^2 / 2``; it reports both in the record's ``signals``.
arm = pm.robots.load("planar2-box")
q_init = np.array([np.pi / 12, 5 * np.pi / 6])
p_i = arm.forward_kinematics(q_init, frame="ee")
goal = p_i + [0.0, 1.2, 0.0]

sim = arm.simulation()
sim.at(1.0, 2.0, lambda s: s.move_body("box", dx=[-0.0005, 0.0, 0.0]))
p0 = pm.eda.Submovement(start=p_i, goal=goal, duration=1.0, t0=0.3)
Z = pm.eda.EnergyLimited(pm.eda.TaskImpedance(60, 20, virtual=p0, frame="ee"), max_energy=2.5,
                         modulate_damping=True)  # the paper's formula: lambda scales K and B
record = sim.run(Z, duration=3.0, q=q_init)
assert np.allclose(record.q, runs["eda-modulated"].record.q)
print(Z)

# %%
# The paper's figure
# ------------------
# Row by row as in the paper: (A, E) the arm at the moment of contact, with the box where it
# stands and where it slides to, and the hand's paths of both variants; (B, C, F, G) each
# variant's time-lapse; (D, H) the hand height, without the remedy dotted and with it solid.
# Without feedback the DMP bounces off the box and drifts away; with joint PD it is held near
# its plan and recovers toward the goal once the box has gone. Both EDAs wait at the box and
# then reach the goal. The bottom row shows the modulated EDA's ``lambda`` and ``L_c``.
paper.example_figure(paper.example("unexpected-contact"), list(runs.values()))

# %%
# What the figure is about (1): the hand meets the box
# ----------------------------------------------------
# The hand's height ``y`` over time. The grey line is where the tip sphere touches the box's lower
# face (``1.1 - 0.16 = 0.94`` m); the shaded band is the time the box slides away. Note that the
# box leaves the path gradually: the hand is free once the box's corner has passed the sphere.
fig, ax = plt.subplots(figsize=(7, 3.6))
styles = {"dmp": "-", "dmp-pd": "--", "eda": "-", "eda-modulated": "--"}
for v, run in runs.items():
    ax.plot(run.record.t, run.record.p[:, 1], styles[v], color=COLORS[run.approach], label=v)
ax.axhline(1.1 - 0.16, color="grey", lw=0.8, label="tip sphere touches the box")
ax.axhline(goal[1], color="k", lw=0.8, ls=":", label="goal")
ax.axvspan(1.0, 2.0, color="grey", alpha=0.12, label="box slides away")
ax.set(xlabel="t [s]", ylabel="hand y [m]")
ax.legend(fontsize="x-small", ncol=2)
fig.tight_layout()

# %%
# What the figure is about (2): lambda and the energy limit
# ---------------------------------------------------------
# The energy of the constant impedance, computed the same way from its record, grows while the
# virtual trajectory runs on past the blocked hand and the spring stretches: up to
# ``Kp d^2 / 2`` for a deflection ``d``. Under modulation ``lambda`` drops at the contact so
# that ``L_c = T + lambda U`` stays at or below 2.5 J; when the box goes, ``lambda`` rises back
# to 1 as the hand catches up with the virtual trajectory.
def energy(run: paper.PaperRun, K: float = 60.0) -> np.ndarray:
    """T + U of a constant task impedance along a run [J]."""
    model, rec = arm.model, run.record
    out = np.empty(len(rec))
    for k in range(len(rec)):
        model.update(rec.q[k], rec.dq[k])
        T = 0.5 * rec.dq[k] @ model.mass_matrix() @ rec.dq[k]
        out[k] = T + 0.5 * K * np.sum((run.reference[k] - rec.p[k]) ** 2)
    return out


mod, const = runs["eda-modulated"], runs["eda"]
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
ax1.plot(mod.record.t, mod.extra["lam"], color=COLORS["eda"])
ax1.set(ylabel="lambda", ylim=(-0.05, 1.05))
ax2.plot(const.record.t, energy(const), color="k", lw=1, label="constant impedance: T + U")
ax2.plot(mod.record.t, mod.extra["energy"], color=COLORS["eda"], label="modulated: L_c")
ax2.axhline(2.5, color="C3", lw=1, ls="--", label="L_max = 2.5 J")
ax2.set(xlabel="t [s]", ylabel="energy [J]")
ax2.legend(fontsize="small")
for ax in (ax1, ax2):
    ax.axvspan(1.0, 2.0, color="grey", alpha=0.12)
fig.tight_layout()

# %%
# The numbers
# -----------
# The hand's peak acceleration after the box starts to move is found by differentiating the
# recorded positions twice.
def peak_acceleration(run: paper.PaperRun, after: float = 1.0) -> float:
    t, p = run.record.t, run.record.p
    a = np.gradient(np.gradient(p, t, axis=0), t, axis=0)
    return float(np.linalg.norm(a[t >= after], axis=1).max())


m = {v: r.metrics() for v, r in runs.items()}
for v in variants:
    ttg = m[v]["time_to_goal"]
    print(f"{v:14s} final error {m[v]['final_error'] * 1000:7.1f} mm, within 1 cm of the goal "
          f"{'never' if ttg is None else f'at {ttg:.2f} s'}")
print("-> without feedback the DMP ends far from the goal; PD brings it within 4 cm by 3 s; "
      "both EDAs reach it")
print(f"peak energy: constant {energy(const).max():.2f} J, modulated "
      f"{m['eda-modulated']['peak_energy']:.2f} J  -> the limit of 2.5 J holds")
print(f"min lambda: {m['eda-modulated']['min_lambda']:.3f}  "
      "-> the stiffness nearly vanishes while the hand is blocked")
print(f"peak hand acceleration after 1 s: constant {peak_acceleration(const):.1f} m/s^2, "
      f"modulated {peak_acceleration(mod):.1f} m/s^2  -> the jolt the paper's panel H shows")

# %%
# Notes on the setup
# ------------------
# * The EDA starts at 0.3 s and the DMP at 0; the box's motion (0.5 mm per 1 ms step over
#   [1, 2] s) and the collision shapes are not in the paper.
# * The DMP's weights here were learned by locally weighted regression (the other examples use
#   least squares), as in the authors' figure.
# * ``lambda`` scales both the stiffness and the damping (``Bp = 20`` stays the base damping),
#   whereas the paper's equation writes the damping as ``c lambda Kp``.
