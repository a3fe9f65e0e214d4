"""Actions map the robot's state and the time to joint torques, and add up: ``Z1 + Z2``.

An :class:`Action` is anything that produces a torque command: an impedance, an inverse-dynamics
controller, a PD loop. Actions are closed under ``+`` (superposition at the torque level) and
multiplication by a scalar (a weight); ``-Z`` is ``-1.0 * Z``.

For a simulation run an action is *bound* to a robot and the run's tick grid
(:meth:`Action.bind`). The bound object holds what the run needs (virtual trajectories sampled
once on the tick grid, pre-allocated buffers), so the primitive itself stays an immutable value.
A sum binds its terms and adds all task-space forces that act on the same frame before one
``J^T`` product.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from ._algebra import Superposable, flatten, sum_repr, sum_terms
from ._validation import as_real_array
from .errors import ControllerError, FileFormatError, InvalidParameterError, UnknownNameError
from .robots.protocol import Robot

__all__ = [
    "Action",
    "TaskSpaceAction",
    "BoundAction",
    "BoundTaskAction",
    "Superposition",
    "FunctionAction",
    "as_action",
]


class BoundAction(abc.ABC):
    """An action prepared for one run: ``torque(k, t)`` at tick ``k`` of the run's grid.

    ``signals`` maps names to this tick's values of whatever the action reports (an energy, a
    modulation factor, a desired trajectory); the simulation records them every tick. A bound
    action creates all its keys when it is bound (with placeholder values) and updates the
    values in place every tick.
    """

    signals: dict[str, float | np.ndarray]

    @abc.abstractmethod
    def torque(self, k: int, t: float) -> np.ndarray:
        """Joint torques at tick ``k`` (time ``t`` [s]), shape (n,); the robot is updated."""


class BoundTaskAction(BoundAction):
    """A bound task-space action: a force on one frame, mapped by ``J^T`` (possibly shared)."""

    frame: str
    robot: Robot

    @abc.abstractmethod
    def force(self, k: int, t: float) -> np.ndarray:
        """Generalized force on ``frame``, shape (6,): force [N], then moment [N m], world axes."""

    def torque(self, k: int, t: float) -> np.ndarray:
        """``J^T force``."""
        return self.robot.jacobian(self.frame).T @ self.force(k, t)


class Action(Superposable, abc.ABC):
    """Maps a robot state (and time) to joint torques; closed under ``+`` and scalar ``*``."""

    @abc.abstractmethod
    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Joint torques, shape (n,) [N m], for the robot's current (updated) state at ``t`` [s]."""

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Prepare for a run on the tick grid ``times``; the default calls :meth:`torque`."""
        return _EachTick(self, robot)

    def __call__(self, robot: Robot, t: float) -> np.ndarray:
        """Same as :meth:`torque`: an action is a controller ``tau = Z(robot, t)``."""
        return self.torque(robot, t)


class TaskSpaceAction(Action):
    """An action defined by a generalized force on one frame: ``tau = J(q)^T F``.

    Subclasses implement :meth:`force`; the attribute ``frame`` names the frame.
    """

    frame: str

    @abc.abstractmethod
    def force(self, robot: Robot, t: float) -> np.ndarray:
        """Generalized force on ``frame``, shape (6,): force [N] then moment [N m], world axes."""

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """``J^T F``."""
        return robot.jacobian(self.frame).T @ self.force(robot, t)

    def bind(self, robot: Robot, times: np.ndarray) -> BoundTaskAction:
        """Default binding: call :meth:`force` each tick."""
        return _EachTickTask(self, robot)


class _EachTick(BoundAction):
    def __init__(self, action: Action, robot: Robot) -> None:
        self.action, self.robot, self.signals = action, robot, {}

    def torque(self, k: int, t: float) -> np.ndarray:
        return self.action.torque(self.robot, t)


class _EachTickTask(BoundTaskAction):
    def __init__(self, action: TaskSpaceAction, robot: Robot) -> None:
        self.action, self.robot, self.frame, self.signals = action, robot, action.frame, {}

    def force(self, k: int, t: float) -> np.ndarray:
        return self.action.force(self.robot, t)


@dataclass(frozen=True, eq=False)
class Superposition(Action):
    """A weighted sum of actions: ``tau = sum_i w_i tau_i`` (the paper's Z = sum Z_i).

    Build it with ``+``, ``*`` or ``sum([...])``; nested sums are flattened. It can be iterated
    and indexed. The empty sum is the zero action.

    Parameters
    ----------
    terms : tuple of Action
        The summands.
    weights : tuple of float, optional
        One weight per term; ones by default.
    """

    terms: tuple[Action, ...] = ()
    weights: tuple[float, ...] = field(default=())

    def __post_init__(self) -> None:
        terms, weights = sum_terms(self.terms, self.weights, Action)
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "weights", weights)

    @classmethod
    def of(cls, *items: Action) -> Superposition:
        """Sum of the items, flattening nested sums."""
        return cls(*flatten(cls, [(1.0, item) for item in items]))

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Sum of the weighted torques of the terms."""
        tau = np.zeros(robot.dof)
        for w, term in zip(self.weights, self.terms):
            tau += w * term.torque(robot, t)
        return tau

    def bind(self, robot: Robot, times: np.ndarray) -> BoundAction:
        """Bind every term; task-space terms on one frame share one ``J^T`` product."""
        return _BoundSum([t.bind(robot, times) for t in self.terms], self.weights, robot)

    def __iter__(self) -> Iterator[Action]:
        return iter(self.terms)

    def __len__(self) -> int:
        return len(self.terms)

    def __getitem__(self, i: int) -> Action:
        return self.terms[i]

    def __repr__(self) -> str:
        return sum_repr(self.terms, self.weights) if self.terms else "Superposition()"


class _BoundSum(BoundAction):
    def __init__(self, bound: list[BoundAction], weights: tuple[float, ...], robot: Robot) -> None:
        self.robot = robot
        self.joint = [(w, b) for w, b in zip(weights, bound) if not isinstance(b, BoundTaskAction)]
        groups: dict[str, list[tuple[float, BoundTaskAction]]] = {}
        for w, b in zip(weights, bound):
            if isinstance(b, BoundTaskAction):
                groups.setdefault(b.frame, []).append((w, b))
        self.groups = list(groups.items())
        self.bound = bound
        self.signals = {}
        self._merge_signals()

    def _merge_signals(self) -> None:
        # Terms own their signal dicts and update them in place; the sum shows their union,
        # suffixing a repeated name with the term's index.
        self._sources: list[tuple[str, Mapping[str, float | np.ndarray], str]] = []
        seen: set[str] = set()
        for i, b in enumerate(self.bound):
            for name in b.signals:
                key = name if name not in seen else f"{name}_{i}"
                seen.add(key)
                self._sources.append((key, b.signals, name))

    def torque(self, k: int, t: float) -> np.ndarray:
        # Small-vector arithmetic dominates a tick (each numpy call costs about as much as the
        # product itself): skip unit weights, start from the first result instead of zeros, and
        # use ndarray.dot, a fraction of the cost of the @ operator on small arrays. Terms may
        # return their own buffers, so those are never modified here.
        tau = None
        for frame, members in self.groups:
            f = None
            for w, b in members:
                x = b.force(k, t)
                if w != 1.0:
                    x = w * x
                f = x if f is None else f + x
            assert f is not None  # every group has at least one member
            x = f.dot(self.robot.jacobian(frame))  # J^T f, a new array
            tau = x if tau is None else tau + x
        for w, bj in self.joint:
            x = bj.torque(k, t)
            if tau is None:
                tau = w * x  # a new array, even for w = 1
            else:
                tau += x if w == 1.0 else w * x
        for key, src, name in self._sources:
            self.signals[key] = src[name]
        return np.zeros(self.robot.dof) if tau is None else tau


@dataclass(frozen=True, eq=False)
class FunctionAction(Action):
    """Wrap a function ``f(robot, t) -> tau`` as an action (so it adds up with others)."""

    function: Callable[[Robot, float], np.ndarray]

    def torque(self, robot: Robot, t: float) -> np.ndarray:
        """Call the function (the simulation checks the shape and finiteness of the output).

        Any real array-like is accepted; a complex, text or ragged result is refused with
        :class:`~primitives.errors.ControllerError` rather than cast (a complex torque would
        lose its imaginary part). An error of ours raised inside the function (say, a bad
        argument to a primitive it builds) is a :class:`~primitives.errors.ControllerError`
        too, with the original as its ``__cause__``: a simulation then stops with the record.
        """
        try:
            out = self.function(robot, t)
            if type(out) is np.ndarray and out.dtype == np.float64:
                return out
            return as_real_array(out, f"the torque returned by {self!r}", finite=False)
        except (InvalidParameterError, UnknownNameError, FileFormatError) as exc:
            raise ControllerError(f"the controller {self!r} failed at t = {float(t):.4f} s: "
                                  f"{type(exc).__name__}: {exc}", time=t) from exc

    def __repr__(self) -> str:
        return f"FunctionAction({getattr(self.function, '__name__', repr(self.function))})"


def as_action(controller: object) -> Action:
    """Accept an :class:`Action` or a plain callable ``f(robot, t) -> tau``."""
    if isinstance(controller, Action):
        return controller
    if callable(controller):
        return FunctionAction(controller)
    raise InvalidParameterError(
        "controller must be an Action or a callable f(robot, t) -> tau; "
        f"got {type(controller).__name__}"
    )


Action._KIND = Action
Action._SUM = Superposition
