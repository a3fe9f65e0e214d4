"""InverseDynamics and the Euler-consistent reference, in MuJoCo simulation."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import DT, minimum_jerk, ticks

import primitives as pm
from primitives.actions import FunctionAction, Superposition
from primitives.control import InverseDynamics, JointPD, consistent_reference
from primitives.trajectory import Constant


@pytest.fixture(scope="module")
def example1():
    """SETUP example 1: q from 0 to (1, 1), t0 = 0.3 s, D = 1 s, 3 s."""
    return minimum_jerk([0, 0], [1, 1], 0.3, 1.0, ticks(3.0))


def test_tracks_minimum_jerk_up_to_the_integrator(planar2, example1):
    run = planar2.simulation().run(InverseDynamics(example1), 3.0, q=[0, 0])
    err = np.abs(run.q - example1.position(run.t)).max()
    assert run.stopped is None and len(run.t) == 3000
    assert err < 5e-3
    assert err > 1e-4  # a continuous reference leaves the integrator's error: it is real
    assert np.allclose(run.q[-1], [1, 1], atol=5e-3)


@pytest.mark.parametrize("control_model", ["pinocchio", "mujoco"])
def test_euler_consistent_reference_tracks_to_round_off(planar2, example1, control_model):
    sim = planar2.simulation(control_model=control_model)
    run = sim.run(InverseDynamics(example1, reference="euler"), 3.0, q=[0, 0])
    # against the original positions, not only the re-discretised ones
    assert np.abs(run.q - example1.position(run.t)).max() < 1e-10


def test_consistent_reference_is_exactly_what_semi_implicit_euler_integrates(example1):
    times = ticks(3.0)
    ref = consistent_reference(example1, times)
    assert np.array_equal(ref.positions, example1.positions)
    q, dq = ref.positions[0].copy(), ref.velocities[0].copy()
    for k in range(len(times) - 1):
        dq = dq + DT * ref.accelerations[k]
        q = q + DT * dq
        assert np.allclose(dq, ref.velocities[k + 1], rtol=0, atol=1e-9)
    assert np.allclose(q, ref.positions[-1], rtol=0, atol=1e-12)
    # its velocities are backward differences: dt/2 |ddq| off the continuous ones
    bound = 0.5 * DT * np.abs(example1.accelerations).max()
    assert np.abs(ref.velocities - example1.velocities).max() < 1.01 * bound


def test_consistent_reference_keeps_a_nonzero_initial_velocity():
    times = ticks(1.0)
    w = np.pi
    from primitives.trajectory import SampledTrajectory
    osc = SampledTrajectory(times, np.sin(w * times)[:, None], w * np.cos(w * times)[:, None],
                            -w * w * np.sin(w * times)[:, None])
    ref = consistent_reference(osc, times)
    assert ref.velocities[0, 0] == pytest.approx(w)
    assert np.isfinite(ref.accelerations).all()
    assert np.abs(ref.accelerations[1:-1] - osc.accelerations[1:-1]).max() < 1e-2


def test_feedforward_is_M_ddq_plus_C_dq_plus_G_at_the_desired_state(rng):
    """Against the model's own M, Christoffel C and G (Panda: gravity on)."""
    panda = pm.robots.load("panda")
    model = panda.model
    n = model.dof
    q, dq, ddq = rng.uniform(-1, 1, (3, n))
    from primitives.trajectory import SampledTrajectory
    tr = SampledTrajectory(np.array([0.0, 1.0]), np.stack([q, q]), np.stack([dq, dq]),
                           np.stack([ddq, ddq]))
    model.update(q, dq)
    truth = model.mass_matrix() @ ddq + model.coriolis_matrix() @ dq + model.gravity()
    assert np.linalg.norm(model.gravity()) > 1.0
    assert np.allclose(InverseDynamics(tr).torque(model, 0.0), truth, atol=1e-9)
    assert np.allclose(InverseDynamics(tr, gravity=False).torque(model, 0.0),
                       truth - model.gravity(), atol=1e-9)
    bound = InverseDynamics(tr).bind(model, np.array([0.0, 1.0]))
    assert np.allclose(bound.torque(0, 0.0), truth, atol=1e-9)


def test_reports_reference_and_tracking_error(planar2, example1):
    run = planar2.simulation().run(InverseDynamics(example1), 3.0, q=[0, 0])
    assert np.array_equal(run.signals["q_ref"], example1.positions)
    assert np.array_equal(run.signals["dq_ref"], example1.velocities)
    assert np.allclose(run.signals["q_error"], run.signals["q_ref"] - run.q, atol=0)


def test_composes_with_joint_pd_like_impedances(planar2, example1):
    ctrl = InverseDynamics(example1) + JointPD(50, 30, example1)
    assert isinstance(ctrl, Superposition) and len(ctrl) == 2
    model = planar2.model
    model.update([0.2, 0.1], [0.3, -0.1])
    assert np.allclose(ctrl.torque(model, 0.8), ctrl[0].torque(model, 0.8)
                       + ctrl[1].torque(model, 0.8))
    # a constant disturbance: feedforward alone drifts away, the PD holds it near the reference
    push = FunctionAction(lambda robot, t: np.array([2.0, -2.0]))
    ff = planar2.simulation().run(InverseDynamics(example1) + push, 3.0, q=[0, 0])
    fb = planar2.simulation().run(ctrl + push, 3.0, q=[0, 0])
    err_ff = np.abs(ff.q - example1.positions).max()
    err_fb = np.abs(fb.q - example1.positions).max()
    assert err_ff > 1.0
    assert err_fb < 0.2
    assert "q_ref" in fb.signals and "q_ref_1" in fb.signals


def test_bad_input_names_the_argument(planar2):
    with pytest.raises(pm.InvalidParameterError, match="trajectory"):
        InverseDynamics([0.0, 1.0])
    with pytest.raises(pm.InvalidParameterError, match="reference"):
        InverseDynamics(Constant([0.0, 0.0]), reference="rk4")
    with pytest.raises(pm.InvalidParameterError, match="gravity"):
        InverseDynamics(Constant([0.0, 0.0]), gravity="yes")
    with pytest.raises(pm.ShapeError, match="trajectory"):
        planar2.simulation().run(InverseDynamics(Constant([0.0, 0.0, 0.0])), 0.01)
    assert "InverseDynamics(Constant" in repr(InverseDynamics(Constant([0.0, 0.0])))
