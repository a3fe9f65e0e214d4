"""The two families meet through the shared interfaces: DMP rollouts as EDA virtual motions."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

import primitives as pm


def _angle(R1: np.ndarray, R2: np.ndarray) -> float:
    return float(np.degrees(Rotation.from_matrix(R1.T @ R2).magnitude()))


def test_a_quaternion_dmp_drives_a_rotational_impedance_on_the_panda() -> None:
    panda = pm.robots.load("panda")
    q = panda.home
    p_s, R_s = panda.model.frame_pose(q, "ee")
    R_g = R_s @ Rotation.from_rotvec([0.0, 0.0, 0.6]).as_matrix()   # turn the hand 34 degrees
    demo = pm.eda.OrientationSubmovement(R_s, R_g, duration=1.0)
    t = np.linspace(0.0, 1.0, 100)
    orientation = pm.dmp.QuaternionDMP.discrete(n_basis=30).fit(t, demo.rotation(t))
    R0 = orientation.rollout(np.arange(0.0, 3.0, 1e-3), t0=0.5)    # a DMP rollout ...
    assert isinstance(R0, pm.OrientationTrajectory)

    Z = (pm.eda.RotationalImpedance(40, 4, virtual=R0, frame="ee")  # ... as R0(t)
         + pm.eda.TaskImpedance(1000, 100, virtual=p_s, frame="ee")
         + pm.eda.JointDamping([5, 5, 5, 5, 2, 2, 1])
         + pm.eda.GravityCompensation())
    run = panda.simulation().run(Z, duration=3.0, q=q)
    assert _angle(run.R[0], R_s) < 1e-6
    assert _angle(run.R[-1], R_g) < 1.0                 # reached the DMP's goal orientation
    k = np.searchsorted(run.t, 1.0)                     # and followed it on the way
    assert _angle(run.R[k], R0.rotation(1.0)) < 5.0
    assert np.linalg.norm(run.p[-1] - p_s) < 5e-3       # while the hand stayed in place
