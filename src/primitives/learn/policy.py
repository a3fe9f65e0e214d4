r"""Policies: one flat parameter vector <-> the primitives of a controller.

An :class:`ImpedancePolicy` is the paper's "best of both": a DMP generates the virtual
trajectory of a task-space impedance whose stiffness follows a :class:`Schedule`. Its parameter
vector ``theta`` is, in this order,

* the DMP's forcing weights, one row per dimension, in metres: ``w = alpha_z beta_z theta``,
  so a constant ``theta`` displaces the steady state of the transformation system by about
  ``theta`` [m] (times the phase) and one exploration scale suits every robot size;
* the natural logarithms of the stiffness schedule's weights ``log(k_i / (N/m))``, so that
  exploration is relative (a step of 0.1 is 10 %) and a gain can never turn negative;
* optionally the goal [m].

**Bounds.** The stiffness bounds become bounds on the log-weights (``lower``, ``upper``); the
updaters clip their samples to them (CMA-ES: through its own bound handling), and
:meth:`ImpedancePolicy.with_parameters` clips again, so every schedule stays within bounds.

**Initialisation.** A fresh DMP (zero weights) gives a reach along the straight line from
``start`` to ``goal``; a DMP fitted to a demonstration (imitation) gives the demonstrated
shape, spatially scaled to ``start`` and ``goal`` as a rollout would. Either way the policy
stores the DMP in absolute units (``scaled`` all false: its forcing term no longer scales with
``goal - start``), so a learned goal moves the attractor without distorting the learned shape.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import _check_finite, as_vector, positive, readonly, unchecked
from ..actions import Action, as_action
from ..dmp import DMP
from ..eda.variable import Schedule, VariableTaskImpedance
from ..errors import InvalidParameterError, ShapeError

__all__ = ["ImpedancePolicy"]


@dataclass(frozen=True, eq=False, init=False)
class ImpedancePolicy:
    """A DMP-driven variable task-space impedance, learnable as one parameter vector.

    Parameters
    ----------
    virtual : DMP
        A discrete DMP with 3 dimensions (fresh: a straight reach; fitted: imitation).
    start, goal : array_like, shape (3,), [m]
        Start and goal of the virtual trajectory, world coordinates.
    duration : float, [s]
        Duration ``tau`` of the movement.
    t0 : float, [s]
        Start time of the movement (the virtual point rests at ``start`` until then).
    stiffness : Schedule or float
        ``K(t)`` [N/m]: a schedule (learned, over the movement's span ``[t0, t0 + duration]``)
        or a constant (not learned).
    damping_ratio : float
        ``zeta`` of the damping (see :class:`~primitives.eda.VariableTaskImpedance`).
    mass : float, optional
        ``m`` [kg] for ``B = 2 zeta sqrt(m K)``; the task-space inertia when omitted.
    frame : str
        The frame the impedance acts on.
    learn_goal : bool
        Append the goal to the parameters.
    exploration : (float, float), optional
        Initial exploration (standard deviations) of the DMP parameters as a fraction of the
        reach ``|goal - start|`` (at least 0.1 m), and of the log-stiffness; ``(0.1, 0.3)``.
    extra : Action, optional
        Fixed terms added to the learned impedance in every episode, not learned. The task
        impedance holds the hand only: on an arm with gravity add
        :class:`~primitives.eda.GravityCompensation`, on a redundant arm
        :class:`~primitives.eda.JointDamping` (``GravityCompensation() + JointDamping(2.0)``,
        say); the planar arms of the paper need neither.
    """

    virtual: DMP
    start: np.ndarray
    goal: np.ndarray
    duration: float
    t0: float
    stiffness: Schedule | float
    damping_ratio: float
    mass: float | None
    frame: str
    learn_goal: bool
    exploration_scales: tuple[float, float]
    extra: Action | None

    def __init__(self, virtual: DMP, start: npt.ArrayLike, goal: npt.ArrayLike,
                 duration: float = 1.0, *, t0: float = 0.0,
                 stiffness: Schedule | float = 200.0, damping_ratio: float = 1.0,
                 mass: float | None = None, frame: str = "ee", learn_goal: bool = False,
                 exploration: tuple[float, float] = (0.1, 0.3),
                 extra: Action | None = None) -> None:
        if not isinstance(virtual, DMP) or virtual.kind != "discrete" or virtual.n_dims != 3:
            raise InvalidParameterError(
                f"virtual must be a discrete DMP with 3 dimensions; got {virtual!r}")
        st, gl = as_vector(start, "start", 3), as_vector(goal, "goal", 3)
        dur = positive(duration, "duration")
        scale = np.where(virtual.scaled, gl - st, 1.0)
        dmp = DMP(virtual.canonical, virtual.forcing_term, virtual.transformation,
                  virtual.weights * scale[:, None], dur, st, gl, scaled=np.zeros(3, bool))
        if isinstance(stiffness, Schedule):
            k: Schedule | float = stiffness.spanning(float(t0), dur)
        else:
            k = positive(stiffness, "stiffness")
        ex = tuple(positive(e, "exploration") for e in exploration)
        if len(ex) != 2:
            raise InvalidParameterError(f"exploration must be a pair; got {exploration!r}")
        for name, v in (("virtual", dmp), ("start", readonly(st)), ("goal", readonly(gl)),
                        ("duration", dur), ("t0", float(t0)), ("stiffness", k),
                        ("damping_ratio", positive(damping_ratio, "damping_ratio",
                                                   allow_zero=True)),
                        ("mass", None if mass is None else positive(mass, "mass")),
                        ("frame", _frame_name(frame)), ("learn_goal", bool(learn_goal)),
                        ("exploration_scales", ex),
                        ("extra", None if extra is None else as_action(extra))):
            object.__setattr__(self, name, v)

    # --- the parameter vector -------------------------------------------------------------
    @property
    def _w_scale(self) -> float:
        return float(self.virtual.transformation.stiffness)

    @property
    def n_parameters(self) -> int:
        """Length of the parameter vector."""
        n_k = self.stiffness.n_basis if isinstance(self.stiffness, Schedule) else 0
        return self.virtual.weights.size + n_k + (3 if self.learn_goal else 0)

    @property
    def parameters(self) -> np.ndarray:
        """The parameter vector ``theta`` of this policy, shape (n_parameters,)."""
        parts = [self.virtual.weights.ravel() / self._w_scale]
        if isinstance(self.stiffness, Schedule):
            parts.append(np.log(self.stiffness.weights))
        if self.learn_goal:
            parts.append(self.goal)
        return np.concatenate(parts)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of ``theta`` (``-inf``/``inf`` where there are none)."""
        n_w = self.virtual.weights.size
        lo, hi = np.full(self.n_parameters, -np.inf), np.full(self.n_parameters, np.inf)
        if isinstance(self.stiffness, Schedule):
            n_k = self.stiffness.n_basis
            lo[n_w:n_w + n_k], hi[n_w:n_w + n_k] = _log_bounds(self.stiffness)
        return lo, hi

    @property
    def exploration(self) -> np.ndarray:
        """Initial exploration standard deviation of every parameter, shape (n_parameters,)."""
        reach = max(float(np.linalg.norm(self.goal - self.start)), 0.1)
        n_w = self.virtual.weights.size
        sigma = np.full(self.n_parameters, self.exploration_scales[0] * reach)
        if isinstance(self.stiffness, Schedule):
            sigma[n_w:n_w + self.stiffness.n_basis] = self.exploration_scales[1]
        return sigma

    def with_parameters(self, theta: npt.ArrayLike) -> ImpedancePolicy:
        """The policy at ``theta`` (log-stiffness clipped to the bounds)."""
        th = as_vector(theta, "theta", self.n_parameters)
        d = self.virtual
        n_w = d.weights.size
        w = th[:n_w].reshape(d.weights.shape) * self._w_scale
        k: Schedule | float = self.stiffness
        i = n_w
        if isinstance(k, Schedule):
            n_k = k.n_basis
            lo, hi = _log_bounds(k)
            k = k.with_weights(np.exp(np.clip(th[i:i + n_k], lo, hi)))
            i += n_k
        goal = readonly(th[i:i + 3].copy()) if self.learn_goal else self.goal
        _check_finite(w, "weights")  # overflowing weights, refused as the DMP's constructor does
        # every other part was validated when this policy was made: a copy with the new
        # weights, goal and stiffness is what the constructors would make (tested)
        dmp = d._copy_with(weights=w, demo_goal=goal)
        return self._copy_with(virtual=dmp, goal=goal, stiffness=k)

    def _copy_with(self, **fields: object) -> ImpedancePolicy:
        """A copy with fields replaced by already validated values (no checks)."""
        return unchecked(type(self), {name: fields.get(name, getattr(self, name))
                                      for name in _FIELDS})

    # --- the primitives -------------------------------------------------------------------
    def virtual_trajectory(self, times: npt.ArrayLike):  # noqa: ANN201 - a DMPRollout
        """The DMP's rollout on ``times`` [s] (resting at ``start`` until ``t0``)."""
        return self.virtual.rollout(times, t0=self.t0)

    def gain(self, t: npt.ArrayLike) -> np.ndarray:
        """The stiffness ``K(t)`` [N/m] at the times ``t`` [s], shape like ``t``."""
        if isinstance(self.stiffness, Schedule):
            return self.stiffness(t)
        return np.full(np.shape(t), float(self.stiffness))

    def action(self, times: npt.ArrayLike) -> Action:
        """The impedance this policy commands, plus ``extra``, sampled on ``times`` [s]."""
        imp = VariableTaskImpedance(self.stiffness, self.virtual_trajectory(times),
                                    damping_ratio=self.damping_ratio, mass=self.mass,
                                    frame=self.frame)
        return imp if self.extra is None else imp + self.extra

    def activations(self, times: npt.ArrayLike) -> np.ndarray:
        """How much each parameter acts at each time, shape (m, n_parameters), in [0, 1].

        The DMP parameters: their normalised basis functions of the phase times the phase,
        zero outside the movement; the stiffness: the schedule's normalised basis; the goal:
        one. PI^2 weights its per-time-step updates by these.
        """
        ts = np.atleast_1d(np.asarray(times, dtype=float))
        d = self.virtual
        s = d.canonical.phase(ts, self.duration, self.t0)
        g = d.forcing_term.design_matrix(s)
        g[(ts < self.t0) | (ts > self.t0 + self.duration)] = 0.0
        parts = [np.tile(g, (1, 3))]
        if isinstance(self.stiffness, Schedule):
            parts.append(self.stiffness.activations(ts))
        if self.learn_goal:
            parts.append(np.ones((ts.shape[0], 3)))
        out = np.concatenate(parts, axis=1)
        if out.shape[1] != self.n_parameters:  # pragma: no cover - internal invariant
            raise ShapeError("activations do not match the parameters")
        return out

    def __repr__(self) -> str:
        return (f"ImpedancePolicy(n_parameters={self.n_parameters}, duration={self.duration:g}, "
                f"t0={self.t0:g}, stiffness={self.stiffness!r}, frame={self.frame!r})")


#: The fields of a policy, in order (what :meth:`ImpedancePolicy._copy_with` copies).
_FIELDS = tuple(f.name for f in dataclasses.fields(ImpedancePolicy))


def _frame_name(frame: object) -> str:
    if not isinstance(frame, str) or not frame:
        raise InvalidParameterError(f"frame must be a frame's name; got {frame!r}")
    return frame


def _log_bounds(schedule: Schedule) -> tuple[float, float]:
    """The bounds of a schedule's log-weights (``-inf``/``inf`` where it has none)."""
    a, b = schedule.bounds
    return (math.log(a) if a > 0 else -math.inf), (math.log(b) if math.isfinite(b) else math.inf)
