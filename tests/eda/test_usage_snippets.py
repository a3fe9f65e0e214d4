"""USAGE.md snippets 1, 2, 3 and 5, verbatim (run in a temporary directory)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import primitives as pm


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)


def test_snippet_1_joint_space_eda() -> None:
    arm = pm.robots.load("planar2")  # the paper's 2-link arm: Pinocchio model + MuJoCo scene
    q0 = pm.eda.Submovement(start=[0, 0], goal=[1, 1], duration=1.0, t0=0.3)   # minimum-jerk
    Z = pm.eda.JointImpedance(stiffness=150, damping=50, virtual=q0)

    run = arm.simulation().run(Z, duration=3.0, q=[0, 0])
    err = np.abs(run.q - q0.position(run.t)).max()
    assert 0.05 < err < 0.3                   # EDA: a real, bounded tracking error
    assert np.allclose(run.q[-1], [1, 1], atol=1e-3)   # ... and convergence to the goal
    run.save("joint-discrete-eda.npz")

    # SETUP.md calibration: max |q0 - q| = 0.152 rad at 0.78 s; q(1 s) = (0.783, 0.804)
    e = np.linalg.norm(q0.position(run.t) - run.q, axis=1)
    assert e.max() == pytest.approx(0.152, abs=1e-2) and abs(run.t[e.argmax()] - 0.78) < 0.005
    np.testing.assert_allclose(run.q[np.searchsorted(run.t, 1.0)], [0.783, 0.804], atol=1e-2)


def test_snippet_2_superposition() -> None:
    arm = pm.robots.load("planar2")
    q_init = [np.pi / 12, 5 * np.pi / 6]
    p_i = arm.forward_kinematics(q_init, frame="ee")          # (0, 0.5176, 0)
    g = p_i + [0, 1.2, 0]
    o = [-0.001, 1.1176381, 0]

    p0 = pm.eda.Submovement(start=p_i, goal=g, duration=1.0, t0=0.3)
    Z = (pm.eda.TaskImpedance(60, 20, virtual=p0, frame="ee")
         + pm.eda.Repeller(o, k=0.1, n=6, frame="ee"))
    run = arm.simulation().run(Z, duration=3.0, q=q_init)
    assert np.linalg.norm(run.p - o, axis=1).min() > 0.2     # went around the obstacle
    assert (run.p[:, 0] > -0.01).all()  # on the +X side (SETUP.md: the 1 mm offset to -X)

    g_old, g_new = p_i + [-0.7, 0.7, 0], p_i + [0.8, 1.2, 0]
    p0 = (pm.eda.Submovement(start=p_i, goal=g_old, duration=1.0, t0=0.3)
          + pm.eda.Submovement(start=0, goal=g_new - g_old, duration=1.0, t0=0.8))
    assert np.allclose(p0.position(5.0), g_new)  # the second does not modify the first
    Z = pm.eda.TaskImpedance(90, 60, virtual=p0, frame="ee")
    run = arm.simulation().run(Z, duration=5.0, q=q_init)
    assert np.linalg.norm(run.p[-1] - g_new) < 0.01


def test_snippet_3_energy_limited_contact() -> None:
    arm = pm.robots.load("planar2-box")        # the 2-link arm with example 3's box
    q_init = [np.pi / 12, 5 * np.pi / 6]
    p_i = arm.forward_kinematics(q_init, frame="ee")
    p0 = pm.eda.Submovement(start=p_i, goal=p_i + [0, 1.2, 0], duration=1.0, t0=0.3)
    Z = pm.eda.EnergyLimited(pm.eda.TaskImpedance(60, 20, virtual=p0, frame="ee"), max_energy=2.5)

    sim = arm.simulation()
    sim.at(1.0, 2.0, lambda s: s.move_body("box", dx=[-0.0005, 0, 0]))   # slide the box away
    run = sim.run(Z, duration=3.0, q=q_init)
    assert run.signals["energy"].max() <= 2.5 + 1e-2
    assert run.signals["lambda"].min() < 0.1


def _snippet_5(virtual_from_dmp: bool) -> None:
    panda = pm.robots.load("panda")            # from example-robot-data, gravity on
    q_home = [0, -np.pi / 4, 0, -3 * np.pi / 4, 0, np.pi / 2, np.pi / 4]
    p_home = panda.forward_kinematics(q_home, frame="ee")
    t = np.linspace(0, 2, 200)
    demo = pm.eda.Submovement(start=p_home, goal=p_home + [0.2, -0.3, -0.1], duration=2.0)
    if virtual_from_dmp:
        dmp = pm.dmp.DMP.discrete(n_dims=3, n_basis=30).fit(t, demo.position(t))
        p0 = dmp.rollout(np.arange(0, 4, 1e-3), start=p_home, goal=p_home + [0.3, -0.2, 0.0],
                         tau=2.0)
    else:  # the same movement without the DMP: any Trajectory is a virtual trajectory
        p0 = pm.eda.Submovement(start=p_home, goal=p_home + [0.3, -0.2, 0.0], duration=2.0)

    Z = (pm.eda.TaskImpedance(800, 80, virtual=p0, frame="ee")
         + pm.eda.JointDamping(5.0)
         + pm.eda.GravityCompensation())
    run = panda.simulation().run(Z, duration=4.0, q=q_home)
    assert np.linalg.norm(run.p[-1] - (p_home + [0.3, -0.2, 0.0])) < 0.01


def test_snippet_5_best_of_both() -> None:
    if not hasattr(pm.dmp, "DMP"):
        pytest.skip("primitives.dmp.DMP is not implemented yet")
    _snippet_5(virtual_from_dmp=True)


def test_snippet_5_impedance_part_with_a_submovement() -> None:
    _snippet_5(virtual_from_dmp=False)
