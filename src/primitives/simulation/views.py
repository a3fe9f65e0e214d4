"""The robot a controller reads during a run: MuJoCo's own computation of the step.

After ``mj_step1`` MuJoCo has computed every body and site pose, the mass matrix and the bias
forces of the current state, so reading them costs nothing but a copy; a second kinematics pass
in Pinocchio would compute the same numbers again. :class:`SimulatedRobot` is the
:class:`~primitives.robots.MujocoModel` of the simulation's data with:

- the state taken from the run's record rows (read-only, never changed afterwards), and the
  recorded frames' positions too, without a copy;
- the table pre-filled each tick with the entries the controller read at the previous tick,
  computed directly (a controller reads the same quantities every tick);
- ``q`` and ``dq`` plain attributes, read at C speed;
- with ``pinocchio`` given (``control_model="auto"``): gravity and the Coriolis matrix from
  Pinocchio (one call, where MuJoCo needs a second RNE pass or finite differences), and the
  frames MuJoCo does not have (joint frames of a URDF) from Pinocchio, so every frame of the
  arm is accepted.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Hashable
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
import numpy.typing as npt

from ..robots._frames import Values
from ..robots.mujoco_model import MujocoModel

if TYPE_CHECKING:  # pragma: no cover - a mujoco-only simulation never imports Pinocchio
    from ..robots.pinocchio_model import PinocchioModel


class SimulatedRobot(MujocoModel):
    """The Robot protocol read from a running simulation's MuJoCo data (see the module)."""

    q: np.ndarray = None  # type: ignore[assignment]  # plain attributes (shadow the properties)
    dq: np.ndarray = None  # type: ignore[assignment]

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData,
                 pinocchio: PinocchioModel | None = None) -> None:
        super().__init__(model, data)
        self._pin = pinocchio
        self._pin_frames: dict[str, int] = {}
        if pinocchio is not None:
            self._pin_frames = {f: i for f, i in pinocchio._frames.items()
                                if f not in self._frames}
            self._frames = {**self._frames, **{f: 0 for f in self._pin_frames}}
        self._pin_stale = True
        self._warm: tuple[tuple[Hashable, Callable[[], Any]], ...] = ()
        self.rows: tuple[tuple[str, np.ndarray], ...] = ()  # (frame, recorded positions)
        self.q, self.dq = self._state.q, self._state.dq
        # Positions and Jacobians, the quantities read most, in tables of their own whose
        # bound look-up is the method itself: a hit is one C call, no Python frame.
        self._positions = Values(lambda f: self._compute(("p", f)))
        self._jacobians = Values(lambda f: self._compute(("J", f)))
        self._warm_jacobians: tuple[tuple[str, Callable[[], Any]], ...] = ()
        self._warm_positions: tuple[tuple[str, Callable[[], Any]], ...] = ()
        self.frame_position = self._positions.__getitem__  # type: ignore[method-assign,assignment]
        self.jacobian = self._jacobians.__getitem__  # type: ignore[method-assign,assignment]
        # whole-state quantities: a partial of the look-up is a C call too
        get = self._values.__getitem__
        self.mass_matrix = functools.partial(get, "M")  # type: ignore[method-assign]
        self.bias_forces = functools.partial(get, "b")  # type: ignore[method-assign]
        self.gravity = functools.partial(get, "G")  # type: ignore[method-assign]
        self.coriolis_matrix = functools.partial(get, "C")  # type: ignore[method-assign]

    def update(self, q: npt.ArrayLike, dq: npt.ArrayLike) -> None:
        """Set the state (as :meth:`MujocoModel.update`), forgetting everything pre-filled."""
        super().update(q, dq)
        self.q, self.dq = self._state.q, self._state.dq
        self.forget()
        self._pin_stale = True

    # --- per tick -----------------------------------------------------------------------------
    def tick(self, k: int, q: np.ndarray, dq: np.ndarray) -> None:
        """The state of tick ``k`` (read-only arrays); entries read last tick are computed now.

        ``rows`` holds, per recorded frame, the read-only positions of the run's record: row
        ``k`` is the frame's position at this tick, shared with the record (no copy).
        """
        s = self._state
        s.q = self.q = q
        s.dq = self.dq = dq
        values, jacobians, positions = self._values, self._jacobians, self._positions
        # Every table holds exactly the entries pre-filled below unless the controller read
        # something new last tick: then learn it and start the tables afresh. Otherwise the
        # entries are overwritten in place (no clearing).
        if (len(values) != len(self._warm) or len(jacobians) != len(self._warm_jacobians)
                or len(positions) != len(self.rows) + len(self._warm_positions)):
            self._learn()
            values.clear()
            jacobians.clear()
            positions.clear()
        for name, rows in self.rows:
            positions[name] = rows[k]
        for name, compute in self._warm_positions:
            positions[name] = compute()
        for name, compute in self._warm_jacobians:
            jacobians[name] = compute()
        for key, compute in self._warm:
            values[key] = compute()
        self._pin_stale = True

    def sync(self, q: np.ndarray, dq: np.ndarray) -> None:
        """The state of a tick (read-only arrays), nothing pre-filled: what a fused run sets.

        A run whose controller is fused (:mod:`.fused`) reads MuJoCo's data, not the robot, and
        gives the robot its state only when something may look (an event, the end of the run).
        """
        s = self._state
        s.q = self.q = q
        s.dq = self.dq = dq
        self.forget()
        self._pin_stale = True

    def gravity_call(self) -> tuple[Callable[..., np.ndarray], tuple[Any, ...]]:
        """``(function, arguments)``: ``function(*arguments)`` is ``G`` at the data's ``qpos``.

        A new array per call, from the cheaper backend: the numbers of :meth:`gravity` at the
        same state (the same backend and call).
        """
        if self._pin is not None:
            import pinocchio as pin

            return pin.computeGeneralizedGravity, (self._pin._model, self._pin._data,
                                                   self._d.qpos)
        zeros = np.zeros(self._n)
        zeros.flags.writeable = False
        return self._rne, (self._d.qpos, zeros, None)

    def forget(self) -> None:
        """Stop pre-filling: the next tick is computed lazily and teaches the tables afresh.

        The loop calls this every few hundred ticks, so a quantity read once (at the first
        tick, say) is not computed for the rest of the run.
        """
        self._warm = self._warm_jacobians = self._warm_positions = ()
        self._values.clear()
        self._jacobians.clear()
        self._positions.clear()

    def _learn(self) -> None:
        # the keys the controller read: computed directly at the next ticks
        self._warm = tuple((key, self._direct(key)) for key in self._values)
        self._warm_jacobians = tuple((f, self._direct(("J", f))) for f in self._jacobians)
        recorded = {name for name, _ in self.rows}
        self._warm_positions = tuple((f, self._direct(("p", f))) for f in self._positions
                                     if f not in recorded)

    def _direct(self, key: Hashable) -> Callable[[], Any]:
        m, d, n = self._m, self._d, self._n
        if isinstance(key, tuple) and key[0] == "J" and key[1] in self._sites:
            i = self._sites[key[1]]
            jac_site, empty = mujoco.mj_jacSite, np.empty

            def jacobian() -> np.ndarray:
                J = empty((6, n))
                jac_site(m, d, J[:3], J[3:], i)
                J.flags.writeable = False
                return J
            return jacobian
        if key == "G" and self._pin is not None:
            import pinocchio as pin

            model, data = self._pin._model, self._pin._data
            gravity = pin.computeGeneralizedGravity

            def generalized_gravity() -> np.ndarray:
                G = gravity(model, data, self.q).copy()
                G.flags.writeable = False
                return G
            return generalized_gravity
        return lambda: self._compute(key)

    # --- entries Pinocchio computes more cheaply, or that MuJoCo does not have ----------------
    def _pinocchio(self) -> PinocchioModel:
        p = self._pin
        assert p is not None
        if self._pin_stale:
            p._state.adopt(self.q, self.dq)
            self._pin_stale = False
        return p

    def _compute(self, key: Hashable) -> Any:
        if self._pin is not None:
            if isinstance(key, tuple):
                if key[1] in self._pin_frames:
                    return self._pinocchio()._values[key]
            elif key in ("G", "C"):
                return self._pinocchio()._values[key]
        return super()._compute(key)

