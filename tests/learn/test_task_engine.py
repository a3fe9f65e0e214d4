"""Task(engine="native"): the same episodes as the Python path, disturbances included."""

from __future__ import annotations

import warnings

import cloudpickle as pickle
import numpy as np
import pytest
from learn_support import small_task

import primitives as pm
from primitives.errors import InvalidParameterError
from primitives.native import NativeFallbackWarning

pytest.importorskip("numba", reason="the native path needs numba (the dev extra installs it)")


def _engines(control_model: str = "pinocchio") -> tuple[pm.learn.Task, pm.learn.Task]:
    t = small_task(disturbed=True, duration=0.4)
    dist = t.disturbance  # sensor noise included: the controller reads it, the arm does not
    make = lambda engine: pm.learn.Task(  # noqa: E731
        t.robot, t.policy, t.cost, t.duration, q=t.q, disturbance=dist, repeats=2,
        control_model=control_model, engine=engine)
    return make("python"), make("native")


@pytest.mark.parametrize("control_model", ["pinocchio", "mujoco"])
def test_disturbed_native_episodes_equal_the_python_path(control_model):
    py, nat = _engines(control_model)
    th = py.policy.parameters + 0.2
    with warnings.catch_warnings():
        warnings.simplefilter("error", NativeFallbackWarning)  # none of these falls back
        for key in (None, 1, 2):
            a, b = py.rollout(th, key), nat.rollout(th, key)
            assert b.meta["engine"] == "native" and a.meta.get("engine") != "native"
            np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-12)
            np.testing.assert_allclose(b.p, a.p, rtol=0, atol=1e-12)
            assert list(b.signals) == list(a.signals)
            for s in a.signals:
                np.testing.assert_allclose(b.signals[s], a.signals[s], rtol=0, atol=1e-9)
        ea, eb = py.evaluate(th, [1, 2]), nat.evaluate(th, [1, 2])
    assert eb.cost == pytest.approx(ea.cost, rel=1e-12, abs=1e-12)
    draw = py.disturbance.draw(1, py.duration, len(py.times), 2)
    assert draw["noise"] is not None
    assert draw["payload"] > 0 and np.any(draw["forces"])


def test_a_task_with_an_engine_pickles_and_old_pickles_mean_python():
    _, nat = _engines()
    back = pickle.loads(pickle.dumps(nat))
    assert back.engine == "native"
    th = nat.policy.parameters
    assert back.evaluate(th, [1]).cost == nat.evaluate(th, [1]).cost
    state = nat.__getstate__()
    del state["engine"]
    old = pm.learn.Task.__new__(pm.learn.Task)
    old.__setstate__(state)
    assert old.engine == "python"


class _FunctionPolicy:
    """A policy whose action has no compiled form (a plain function of the robot)."""

    def __init__(self, gain: float = 1.0) -> None:
        self.gain = gain
        self.parameters = np.array([gain])

    def with_parameters(self, theta):
        return _FunctionPolicy(float(np.asarray(theta)[0]))

    def action(self, times):
        return pm.actions.FunctionAction(lambda robot, t: -self.gain * robot.dq)


def test_an_action_without_a_compiled_form_falls_back_with_a_warning():
    arm = pm.robots.load("planar2")
    cost = lambda run: float(np.sum(run.dq[-1] ** 2))  # noqa: E731
    task = pm.learn.Task(arm, _FunctionPolicy(), cost, 0.2, dq=[1.0, 0.0], engine="native")
    ref = pm.learn.Task(arm, _FunctionPolicy(), cost, 0.2, dq=[1.0, 0.0])
    with pytest.warns(NativeFallbackWarning, match="FunctionAction"):
        ep = task.episode([2.0])
    assert ep.cost == ref.episode([2.0]).cost


def test_an_unknown_engine_is_refused_by_name():
    t = small_task()
    with pytest.raises(InvalidParameterError, match="engine"):
        pm.learn.Task(t.robot, t.policy, t.cost, 0.3, engine="c++")


def test_sensor_noise_moves_what_the_controller_reads_not_the_arm():
    # With a MuJoCo control model the noisy state must not reach the simulation's own data: a
    # joint damping acting on a zero true velocity sees only noise, so the arm at rest stays at
    # rest up to that noise's torque, and the record's q is the true (smooth) motion.
    arm = pm.robots.load("planar2")
    noise = np.zeros((100, 2, 2))
    noise[:, 0] = 0.3  # a large, constant position error: dq of the arm must not jump
    from primitives.learn.task import _Noisy

    run = arm.simulation(control_model="mujoco").run(
        _Noisy(pm.eda.JointDamping(1.0), noise), 0.1, q=[0.2, 0.4])
    assert np.abs(run.q - [0.2, 0.4]).max() < 1e-9  # the arm never saw the offset
    np.testing.assert_allclose(run.tau, 0.0, atol=1e-12)
