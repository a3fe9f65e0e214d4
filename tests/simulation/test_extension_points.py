"""User-written actions: array-likes are accepted; anything else stops with the record so far."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import primitives as pm
from primitives.errors import ControllerError


class _ListAction(pm.Action):
    """A joint spring written by a user, returning a Python list."""

    def torque(self, robot: Any, t: float) -> Any:
        return [float(-5.0 * robot.q[0]), float(-5.0 * robot.q[1] - robot.dq[1])]


def _array_law(robot: Any, t: float) -> np.ndarray:
    return np.array([-5.0 * robot.q[0], -5.0 * robot.q[1] - robot.dq[1]])


def test_an_action_returning_a_list_runs_as_the_same_law_with_an_array() -> None:
    arm = pm.robots.load("planar2")
    a = arm.simulation().run(_ListAction(), 0.3, q=[0.4, -0.2])
    b = arm.simulation().run(_array_law, 0.3, q=[0.4, -0.2])
    assert np.array_equal(a.q, b.q) and np.array_equal(a.tau, b.tau)
    assert np.abs(a.q[-1] - a.q[0]).max() > 0.05  # the spring moved the arm


@pytest.mark.parametrize("bad, message", [
    (lambda t: np.array([1.0 + 1j, 0.0]), "complex"),
    (lambda t: ["1.0", "2.0"], "dtype <U3"),
    (lambda t: np.zeros((2, 1)), r"shape \(2, 1\)"),
    (lambda t: 3.0, r"shape \(\)"),
    (lambda t: [np.inf, 0.0], "refuses"),
])
def test_torques_that_are_not_n_real_numbers_stop_the_run_with_the_record(
        bad: Any, message: str) -> None:
    arm = pm.robots.load("planar2")

    class Bad(pm.Action):
        def torque(self, robot: Any, t: float) -> Any:
            return bad(t) if t >= 0.02 else [0.0, 0.0]

    with pytest.raises(ControllerError, match=message) as info:
        arm.simulation().run(Bad(), 0.1, q=[0, 0])
    assert len(info.value.record) == 20 and info.value.time == pytest.approx(0.02)
    assert np.all(info.value.record.tau == 0.0)


class _Reporting(pm.Action):
    """Reports a signal whose shape or key set changes at t = 0.05 s."""

    def __init__(self, change: str) -> None:
        self.change = change

    def torque(self, robot: Any, t: float) -> np.ndarray:
        return np.zeros(2)

    def bind(self, robot: Any, times: np.ndarray) -> pm.actions.BoundAction:
        change = self.change

        class Bound(pm.actions.BoundAction):
            signals: dict[str, Any] = {"x": np.zeros(3)}

            def torque(self, k: int, t: float) -> np.ndarray:
                if t >= 0.05:
                    if change == "shape":
                        self.signals["x"] = np.zeros(4)
                    elif change == "scalar":
                        self.signals["x"] = 1.0
                    else:
                        self.signals["y"] = 1.0
                else:
                    self.signals["x"] = np.full(3, t)
                return np.zeros(2)

        return Bound()


@pytest.mark.parametrize("change", ["shape", "scalar", "keys"])
def test_a_signal_that_changes_during_a_run_stops_it_with_the_record(change: str) -> None:
    arm = pm.robots.load("planar2")
    with pytest.raises(ControllerError, match="signal") as info:
        arm.simulation().run(_Reporting(change), 0.1, q=[0, 0])
    rec = info.value.record
    assert len(rec) == 50 and rec.signals["x"].shape == (50, 3)
    np.testing.assert_array_equal(rec.signals["x"][:, 0], rec.t)
