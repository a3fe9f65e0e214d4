"""`Simulation.push`: a force in world axes on a frame over a time window, recorded as a signal."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives.errors import InvalidParameterError, UnknownNameError


def test_a_push_on_the_tip_deflects_a_joint_spring_by_the_static_law() -> None:
    # Equilibrium of a joint spring K (q0 - q) with a force F at the tip: K (q - q0) = J(q)^T F.
    # The force must act at the frame's origin: on the link's centre of mass the moment arm,
    # and so the deflection of joint 1, would differ.
    arm = pm.robots.load("planar2")
    q0 = np.array([0.3, 1.2])
    K = 40.0
    F = np.array([1.5, -2.0, 0.0])
    sim = arm.simulation()
    sim.push("ee", force=F, t0=0.5, t1=8.0)
    run = sim.run(pm.eda.JointImpedance(K, 20.0, virtual=q0), 14.0, q=q0)
    k = int(7.99 / 1e-3)
    model = arm.model.fresh()
    model.update(run.q[k], [0.0, 0.0])
    expected = q0 + model.jacobian("ee")[:3].T @ F / K
    np.testing.assert_allclose(run.q[k], expected, atol=1e-6)
    np.testing.assert_allclose(run.q[-1], q0, atol=1e-4)  # released, it returns
    pushed = run.signals["push_force"]
    on = (run.t >= 0.5) & (run.t < 8.0)
    assert np.array_equal(pushed[on], np.tile(F, (on.sum(), 1))) and not pushed[~on].any()
    assert np.all(run.q[: int(0.5 / 1e-3)] == q0)  # nothing before the window


def test_push_arguments_are_checked() -> None:
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(UnknownNameError, match="hand"):
        sim.push("hand", force=[1, 0, 0], t0=0, t1=1)
    with pytest.raises(InvalidParameterError, match="t1"):
        sim.push("ee", force=[1, 0, 0], t0=1, t1=0.5)
    with pytest.raises(InvalidParameterError, match="force"):
        sim.push("ee", force=[1, 0], t0=0, t1=1)


def test_usage_snippet_pushing_the_panda_and_a_figure_of_the_run(tmp_path: Path,
                                                                monkeypatch: pytest.MonkeyPatch
                                                                ) -> None:
    monkeypatch.chdir(tmp_path)
    panda = pm.robots.load("panda")
    p_home = panda.forward_kinematics(panda.home, frame="ee")
    Z = (pm.eda.TaskImpedance(800, 80, virtual=p_home, frame="ee")
         + pm.eda.JointDamping(5.0) + pm.eda.GravityCompensation())
    sim = panda.simulation()
    sim.push("ee", force=[0, 0, -30], t0=1.0, t1=1.5)   # an external force [N], world axes
    run = sim.run(Z, duration=3.0, q=panda.home)
    dz = run.p[:, 2].min() - p_home[2]
    assert -0.042 < dz < -0.035                          # about F / K = 37.5 mm down
    assert np.linalg.norm(run.p[-1] - p_home) < 2e-3    # and back
    fig = run.plot(reference=p_home)                    # works for any run: joint or task reference
    fig.savefig("push.png")
    assert (tmp_path / "push.png").stat().st_size > 1000
