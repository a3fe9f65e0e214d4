"""The simulation loop: energy conservation, events, records, divergence and bad controllers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives.errors import ControllerError, FileFormatError, SimulationDiverged, UnknownNameError


def _mass_planar2(q: np.ndarray) -> np.ndarray:
    c = np.cos(q[1])
    return np.array([[3.5 + c, 1.25 + 0.5 * c], [1.25 + 0.5 * c, 1.25]])


@pytest.mark.parametrize("control_model", ["pinocchio", "mujoco"])
def test_passive_run_conserves_kinetic_energy(control_model: str) -> None:
    arm = pm.robots.load("planar2")
    run = arm.simulation(control_model=control_model).run(
        lambda robot, t: np.zeros(2), duration=2.0, q=[0.3, 0.5], dq=[1.0, -2.0])
    energy = np.array([0.5 * v @ _mass_planar2(q) @ v for q, v in zip(run.q, run.dq)])
    # Semi-implicit Euler at 1 ms is symplectic: the energy error stays bounded at O(dt).
    assert np.abs(energy - energy[0]).max() < 2e-3 * energy[0]
    # q1 is cyclic: its conjugate momentum (M dq)[0], the angular momentum about the base, is
    # conserved exactly by the continuous system.
    momentum = np.array([(_mass_planar2(q) @ v)[0] for q, v in zip(run.q, run.dq)])
    assert np.abs(momentum - momentum[0]).max() < 1e-3 * abs(momentum[0])


def test_record_has_the_documented_shapes_and_round_trips(tmp_path: Path) -> None:
    arm = pm.robots.load("planar2")
    run = arm.simulation().run(lambda r, t: np.array([0.1, -0.1]), duration=0.5, q=[0, 0])
    assert run.t.shape == (500,) and run.q.shape == (500, 2) and run.p.shape == (500, 3)
    assert run.R.shape == (500, 3, 3)
    np.testing.assert_allclose(np.diff(run.t), 1e-3)
    np.testing.assert_allclose(run.p[:, 2], 0.0, atol=1e-12)
    path = run.save(tmp_path / "run.npz")
    back = pm.Record.load(path)
    for name in ("t", "q", "dq", "tau", "p", "R"):
        assert np.array_equal(getattr(back, name), getattr(run, name)), name
    assert back.meta == run.meta


def test_torque_is_applied_during_the_step_it_was_computed_for() -> None:
    # A constant torque from rest: after one step of semi-implicit Euler, dq = dt M^-1 tau.
    arm = pm.robots.load("planar2")
    tau = np.array([1.0, 0.5])
    run = arm.simulation().run(lambda r, t: tau, duration=0.002, q=[0.0, 0.3])
    expected = 1e-3 * np.linalg.solve(_mass_planar2(np.array([0.0, 0.3])), tau)
    np.testing.assert_allclose(run.dq[1], expected, rtol=1e-9)


def test_scripted_event_moves_the_box_over_its_window() -> None:
    arm = pm.robots.load("planar2-box")
    sim = arm.simulation()
    sim.at(0.1, 0.2, lambda s: s.move_body("box", dx=[-0.001, 0, 0]))
    sim.run(lambda r, t: np.zeros(2), duration=0.3, q=[0, 0])
    x = sim.mj_data.mocap_pos[0, 0]
    assert x == pytest.approx(-0.101, abs=1e-9)  # 101 steps in [0.1, 0.2] inclusive
    with pytest.raises(UnknownNameError, match="box"):
        sim.move_body("link1", dx=[0, 0, 0])


def test_a_diverging_run_stops_with_the_time_and_keeps_the_record() -> None:
    arm = pm.robots.load("planar2")
    with pytest.raises(SimulationDiverged, match=r"t = ") as info:
        arm.simulation().run(lambda r, t: 1e6 * np.ones(2) * (t > 0.05), duration=1.0, q=[0, 0])
    err = info.value
    assert 0.05 < err.time < 0.2
    assert err.record is not None and len(err.record) > 40
    assert np.all(np.isfinite(err.record.q)) and err.record.stopped


def test_a_controller_returning_nan_or_wrong_shape_is_stopped() -> None:
    arm = pm.robots.load("planar2")
    with pytest.raises(ControllerError, match=r"nan.*t = 0.01"):
        arm.simulation().run(lambda r, t: np.array([np.nan, 0.0]) if t > 0.01 else np.zeros(2),
                             duration=0.1)
    with pytest.raises(ControllerError, match="shape"):
        arm.simulation().run(lambda r, t: np.zeros(3), duration=0.1)


def test_a_controller_that_raises_is_wrapped_with_the_time() -> None:
    arm = pm.robots.load("planar2")

    def broken(robot: object, t: float) -> np.ndarray:
        if t > 0.02:
            raise ZeroDivisionError("oops")
        return np.zeros(2)

    with pytest.raises(ControllerError, match=r"t = 0.02") as info:
        arm.simulation().run(broken, duration=0.1)
    assert len(info.value.record) == 21


def test_truncated_or_foreign_record_files_are_refused(tmp_path: Path) -> None:
    arm = pm.robots.load("planar2")
    path = arm.simulation().run(lambda r, t: np.zeros(2), duration=0.05).save(tmp_path / "r.npz")
    data = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError, match="cut.npz"):
        pm.Record.load(tmp_path / "cut.npz")
    np.savez(tmp_path / "other.npz", t=np.zeros(3))
    with pytest.raises(FileFormatError, match="no format header"):
        pm.Record.load(tmp_path / "other.npz")


def test_an_interrupted_save_leaves_the_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                                 ) -> None:
    arm = pm.robots.load("planar2")
    run = arm.simulation().run(lambda r, t: np.zeros(2), duration=0.05)
    path = run.save(tmp_path / "r.npz")
    before = path.read_bytes()

    def fail(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr("primitives._io.os.replace", fail)
    longer = arm.simulation().run(lambda r, t: np.ones(2), duration=0.1)
    with pytest.raises(KeyboardInterrupt):
        longer.save(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["r.npz"]  # no temporary left behind


def test_bad_run_arguments_are_named() -> None:
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(ValueError, match="duration"):
        sim.run(lambda r, t: np.zeros(2), duration=-1.0)
    with pytest.raises(ValueError, match="q must have shape"):
        sim.run(lambda r, t: np.zeros(2), duration=0.1, q=[0, 0, 0])
    with pytest.raises(ValueError, match="controller"):
        sim.run("not a controller", duration=0.1)  # type: ignore[arg-type]
    with pytest.raises(UnknownNameError, match="frame 'hand'"):
        sim.run(lambda r, t: np.zeros(2), duration=0.1, frames=["hand"])


def test_the_torque_comes_from_the_state_at_the_start_of_its_step() -> None:
    # tau = -K q - B dq, from a moving state: replay semi-implicit Euler by hand with the
    # torque computed from the state at the start of each step; a one-step-stale or a
    # post-step state would differ at the first step already.
    arm = pm.robots.load("planar2")
    K, B = np.diag([30.0, 20.0]), np.diag([3.0, 2.0])
    run = arm.simulation().run(lambda r, t: -K @ r.q - B @ r.dq, duration=0.05,
                               q=[0.3, -0.4], dq=[1.0, 0.5])
    q, dq = np.array([0.3, -0.4]), np.array([1.0, 0.5])
    for k in range(len(run) - 1):
        np.testing.assert_allclose(run.tau[k], -K @ q - B @ dq, rtol=1e-12, atol=1e-12)
        c = _coriolis_planar2(q, dq)
        ddq = np.linalg.solve(_mass_planar2(q), run.tau[k] - c)
        dq = dq + 1e-3 * ddq
        q = q + 1e-3 * dq
        np.testing.assert_allclose(run.q[k + 1], q, rtol=0, atol=1e-12)
        np.testing.assert_allclose(run.dq[k + 1], dq, rtol=0, atol=1e-12)


def _coriolis_planar2(q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    # closed form for the bundled arm (unit links, mid-link centres of mass): h = 0.5 sin q2
    h = 0.5 * np.sin(q[1])
    return np.array([-h * (2 * dq[0] * dq[1] + dq[1] ** 2), h * dq[0] ** 2])


def test_a_run_needs_two_steps_and_its_record_is_read_only() -> None:
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(ValueError, match="duration must be at least two physics steps"):
        sim.run(lambda r, t: np.zeros(2), duration=0.001)
    run = sim.run(lambda r, t: np.zeros(2), duration=0.01)
    with pytest.raises(TypeError):
        run.meta["stopped"] = "tampered"  # type: ignore[index]
    with pytest.raises(ValueError):
        run.q[0, 0] = 1.0
    arm = pm.robots.load("planar2")
    with pytest.raises(ValueError):
        arm.home[0] = 1.0


def test_signals_named_like_savez_arguments_are_saved(tmp_path: Path) -> None:
    # np.savez(file, allow_pickle=..., **arrays) would take these names as its own arguments
    class Named(pm.Action):
        def torque(self, robot, t):  # type: ignore[no-untyped-def]
            return np.zeros(2)

        def bind(self, robot, times):  # type: ignore[no-untyped-def]
            class Bound(pm.actions.BoundAction):
                signals = {"file": 1.0, "allow_pickle": 2.0}

                def torque(self, k, t):  # type: ignore[no-untyped-def]
                    return np.zeros(2)

            return Bound()

    run = pm.robots.load("planar2").simulation().run(Named(), duration=0.01)
    back = pm.Record.load(run.save(tmp_path / "r.npz"))
    np.testing.assert_array_equal(back.signals["file"], np.ones(10))
    np.testing.assert_array_equal(back.signals["allow_pickle"], 2 * np.ones(10))
    with np.load(tmp_path / "r.npz", allow_pickle=False) as f:   # plain numpy reads it too
        assert float(f["signal:allow_pickle"][0]) == 2.0
        assert "allow_pickle" not in f.files  # stored once, under its prefixed name
