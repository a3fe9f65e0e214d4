"""
Writing your own impedance: a joint-limit repeller
==================================================

The impedances of :mod:`primitives.eda` are ordinary Python classes, and a term of your own
adds up with them as they do with each other. An impedance is an :class:`~primitives.Action`:
a value with one method, ``torque(robot, t)``, that reads the robot's current state (joint
positions, velocities, frame poses, Jacobians, ``M``, ``G``, all computed once per control
tick) and returns joint torques.

This example writes a **joint-limit repeller**, a one-sided spring-damper that acts only within
a margin of a joint's limit, and adds it to the joint impedance of the paper's first example.
"""

# %%
# The term
# --------
# Inside the margin ``[upper - margin, upper]`` the repeller is a spring that pushes back with
# ``K_l`` times the depth of penetration, plus damping of the velocity towards the limit; outside
# it exerts nothing. With ``d = max(0, q - (upper - margin))`` (and the mirror image at the
# lower limit):
#
# .. math::
#
#    \tau_l = -K_l\, d - B_l\, \dot q \,[d > 0,\ \dot q > 0]
#
# The spring is the gradient of the potential ``K_l d^2 / 2`` and the damper only dissipates, so
# the term is passive: adding it to a sum of passive impedances keeps the sum passive.
#
# Following the house style, the term is a frozen dataclass (an immutable value), validates its
# arguments once in ``__post_init__`` and has a readable ``repr``.
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

import primitives as pm


@dataclass(frozen=True, eq=False)
class JointLimitRepeller(pm.Action):
    """Push joints back from their limits: a one-sided spring-damper within ``margin``.

    Parameters
    ----------
    stiffness : float
        ``K_l`` [N m/rad] of the spring within the margin.
    damping : float
        ``B_l`` [N m s/rad] on the velocity towards the limit, within the margin.
    margin : float
        Width [rad] of the band inside each limit where the term acts.
    lower, upper : array_like, shape (n,), optional
        Limits [rad]; the robot's own ``joint_limits`` by default (infinite ones never act).
    """

    stiffness: float
    damping: float = 0.0
    margin: float = 0.2
    lower: np.ndarray | None = None
    upper: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.stiffness < 0 or self.damping < 0 or self.margin <= 0:
            raise pm.InvalidParameterError(
                "stiffness and damping must be >= 0 and margin > 0; got "
                f"{self.stiffness}, {self.damping}, {self.margin}")

    def torque(self, robot: pm.robots.Robot, t: float) -> np.ndarray:
        """Joint torques [N m], shape (n,): zero outside the margins."""
        lo, hi = robot.joint_limits
        lo = lo if self.lower is None else np.asarray(self.lower, dtype=float)
        hi = hi if self.upper is None else np.asarray(self.upper, dtype=float)
        q, dq = robot.q, robot.dq
        above = np.maximum(0.0, q - (hi - self.margin))  # depth into the upper band
        below = np.maximum(0.0, (lo + self.margin) - q)  # depth into the lower band
        tau = self.stiffness * (below - above)
        towards = ((above > 0) & (dq > 0)) | ((below > 0) & (dq < 0))
        return tau - self.damping * np.where(towards, dq, 0.0)

    def __repr__(self) -> str:
        return (f"JointLimitRepeller(stiffness={self.stiffness:g}, damping={self.damping:g}, "
                f"margin={self.margin:g})")


# %%
# Adding it to a sum
# ------------------
# The paper's first example moves both joints of the 2-link arm from 0 to 1 rad. Suppose the
# elbow may not pass 0.8 rad (the bundled planar arm has no limits, so we give the repeller its
# own). The new term is added to the joint impedance, and the sum is an action like any other.
arm = pm.robots.load("planar2")
q0 = pm.eda.Submovement(start=[0, 0], goal=[1, 1], duration=1.0, t0=0.3)
Z_reach = pm.eda.JointImpedance(stiffness=150, damping=50, virtual=q0)
Z_limit = JointLimitRepeller(stiffness=2000, damping=20, margin=0.2,
                             upper=[np.inf, 0.8], lower=[-np.inf, -np.inf])
Z = Z_reach + Z_limit
print(Z)

plain = arm.simulation().run(Z_reach, duration=3.0, q=[0, 0])
limited = arm.simulation().run(Z, duration=3.0, q=[0, 0])

# %%
# Where two springs disagree
# --------------------------
# The reach pulls the elbow towards 1 rad, the repeller pushes it back below 0.6 rad; the elbow
# settles where the two torques balance, ``150 (1 - q2) = 2000 (q2 - 0.6)``, at
# ``q2 = (150 + 1200) / 2150 = 0.628`` rad. A stiffer repeller holds the limit more tightly.
# The shoulder is not affected: each term acts only on what it is about.
q2_eq = (150 + 2000 * 0.6) / (150 + 2000)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
ax1.plot(plain.t, plain.q[:, 1], label="reach only")
ax1.plot(limited.t, limited.q[:, 1], label="reach + limit repeller")
ax1.plot(plain.t, q0.position(plain.t)[:, 1], "k:", lw=1, label="virtual q0")
ax1.axhspan(0.6, 0.8, color="C3", alpha=0.15, label="margin")
ax1.axhline(q2_eq, color="k", lw=0.5)
ax1.set(xlabel="t [s]", ylabel="elbow q2 [rad]")
ax1.legend(fontsize="small")
ax2.plot(limited.t, limited.q[:, 0], label="shoulder, with repeller")
ax2.plot(plain.t, plain.q[:, 0], "--", label="shoulder, reach only")
ax2.set(xlabel="t [s]", ylabel="shoulder q1 [rad]")
ax2.legend(fontsize="small")
fig.tight_layout()
print(f"elbow at the end: {limited.q[-1, 1]:.3f} rad (balance of the springs: {q2_eq:.3f})")

# %%
# Each term can be inspected on its own
# -------------------------------------
# A sum can be indexed, and any action can be evaluated on a recorded state: update a robot
# model with the state of row ``k`` and ask the term for its torque. The two terms add up to the
# torque that was applied.
robot = arm.model
parts = np.empty((len(limited), 2, arm.dof))
for k in range(len(limited)):
    robot.update(limited.q[k], limited.dq[k])
    parts[k] = [term.torque(robot, limited.t[k]) for term in Z]
assert np.allclose(parts.sum(axis=1), limited.tau)

fig, ax = plt.subplots(figsize=(7, 3.4))
ax.plot(limited.t, parts[:, 0, 1], label="reach (joint impedance)")
ax.plot(limited.t, parts[:, 1, 1], label="joint-limit repeller")
ax.plot(limited.t, limited.tau[:, 1], "k:", label="sum, as applied")
ax.set(xlabel="t [s]", ylabel="elbow torque [N m]")
ax.legend(fontsize="small")
fig.tight_layout()

# %%
# Going further
# -------------
# * The default :meth:`~primitives.Action.bind` calls ``torque`` every tick, which is all a new
#   term needs. A term that evaluates trajectories can override ``bind`` to sample them once on
#   the run's tick grid, as the built-in impedances do.
# * A term that acts on a frame in task space subclasses
#   :class:`~primitives.actions.TaskSpaceAction` and returns a force and moment, shape (6,),
#   from ``force(robot, t)``; a sum adds the forces on each frame before one ``J^T`` product.
# * Weights work as for the built-in terms: ``Z_reach + 0.5 * Z_limit`` halves the repeller.
