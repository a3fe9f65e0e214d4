"""The controllers driven by real DMP rollouts: USAGE snippet 4 and the paper's singular run."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import Q_INIT

import primitives as pm


def fitted_dmp(start, goal):
    t = np.linspace(0, 1, 100)
    demo = pm.eda.Submovement(start=start, goal=goal, duration=1.0)
    dmp = pm.dmp.DMP.discrete(n_dims=len(start), n_basis=50, alpha_z=10, beta_z=2.5, alpha_s=1)
    return dmp.fit(t, demo.position(t), demo.velocity(t), demo.acceleration(t))


def test_usage_snippet_4_inverse_dynamics_of_a_dmp(planar2, tmp_path):
    dmp = fitted_dmp([0, 0], [1, 1])
    ref = dmp.rollout(np.arange(0, 3, 1e-3), start=[0, 0], goal=[1, 1], tau=1.0, t0=0.3)
    run = planar2.simulation().run(pm.control.InverseDynamics(ref), duration=3.0, q=[0, 0])
    assert np.abs(run.q - ref.position(run.t)).max() < 5e-3
    exact = planar2.simulation().run(pm.control.InverseDynamics(ref, reference="euler"),
                                     duration=3.0, q=[0, 0])
    assert np.abs(exact.q - ref.position(exact.t)).max() < 1e-10
    dmp.save(tmp_path / "reach.dmp.npz")
    assert np.array_equal(pm.dmp.DMP.load(tmp_path / "reach.dmp.npz").weights, dmp.weights)


def test_task_space_dmp_halts_near_the_stretch_as_in_the_paper(planar2):
    p_i = planar2.forward_kinematics(Q_INIT)[:2]
    ref = fitted_dmp(p_i, [0, 2.0]).rollout(np.arange(0, 3, 1e-3), start=p_i, goal=[0, 2.0],
                                            tau=1.0, t0=0.0)
    ctrl = pm.control.TaskSpaceInverseDynamics(ref, ik="planar2")
    with pytest.raises(pm.SingularityError) as info:
        planar2.simulation().run(ctrl, 3.0, q=Q_INIT)
    assert 0.985 <= info.value.time <= 0.995
    assert np.isfinite(info.value.record.tau).all()
