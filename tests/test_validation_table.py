"""Every public entry point rejects bad input with our error, naming the argument.

One row per entry point: the call, the error class (ours, and so also the built-in it refines)
and a pattern the message must contain: the argument's name and what was wrong.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import primitives as pm
from primitives import control, dmp, eda, paper
from primitives.errors import (
    FileFormatError,
    InvalidParameterError,
    PrimitivesError,
    ShapeError,
    UnknownNameError,
)

NAN = float("nan")
ARM = pm.robots.load("planar2")
SUB = eda.Submovement(start=[0, 0], goal=[1, 1], duration=1.0)
DEMO_T = np.linspace(0, 1, 100)
DMP2 = dmp.DMP.discrete(n_dims=2, n_basis=20)
FITTED = DMP2.fit(DEMO_T, SUB.position(DEMO_T))
Z = eda.JointImpedance(150, 50, virtual=SUB)


def _bind(action: pm.Action) -> None:
    ARM.model.update([0.1, 0.2], [0.0, 0.0])
    action.bind(ARM.model, np.arange(3) * 1e-3)


ROWS: list[tuple[str, Callable[[], object], type[Exception], str]] = [
    # robots and simulation
    ("robots.load", lambda: pm.robots.load("planar9"), UnknownNameError, "unknown robot 'planar9'"),
    ("forward_kinematics q", lambda: ARM.forward_kinematics([0, 0, 0]), ShapeError, r"q must"),
    ("forward_kinematics frame", lambda: ARM.forward_kinematics([0, 0], "tool"),
     UnknownNameError, "frame 'tool'"),
    ("model.update dq", lambda: ARM.model.update([0, 0], [NAN, 0]), InvalidParameterError,
     "dq must be finite"),
    ("inverse_dynamics ddq", lambda: ARM.model.inverse_dynamics([0, 0], [0, 0], [0]),
     ShapeError, "ddq"),
    ("Simulation control_model", lambda: ARM.simulation(control_model="bullet"),
     InvalidParameterError, "control_model"),
    ("Simulation max_velocity", lambda: ARM.simulation(max_velocity=-1), InvalidParameterError,
     "max_velocity"),
    ("run duration", lambda: ARM.simulation().run(Z, duration=0.0), InvalidParameterError,
     "duration"),
    ("run dq", lambda: ARM.simulation().run(Z, duration=0.1, dq=[0, NAN]),
     InvalidParameterError, "dq must be finite"),
    ("run frames", lambda: ARM.simulation().run(Z, duration=0.1, frames=["tip"]),
     UnknownNameError, "frame 'tip'"),
    ("at t_end", lambda: ARM.simulation().at(2.0, 1.0, lambda s: None), InvalidParameterError,
     "t_end"),
    ("at action", lambda: ARM.simulation().at(1.0, 2.0, "move"), InvalidParameterError,
     "action"),
    ("move_body", lambda: ARM.simulation().move_body("box", [0, 0, 0]), UnknownNameError,
     "body 'box'"),
    # trajectories and the action algebra
    ("SampledTrajectory times", lambda: pm.SampledTrajectory([0, 1, 1], np.zeros((3, 1))),
     InvalidParameterError, "times must be strictly increasing"),
    ("SampledTrajectory positions", lambda: pm.SampledTrajectory([0, 1], np.zeros((3, 1))),
     ShapeError, "positions"),
    ("Constant value", lambda: pm.Constant([NAN]), InvalidParameterError, "value must be finite"),
    ("Trajectory.position t", lambda: SUB.position(np.zeros((2, 2))), ShapeError, "t must"),
    ("TrajectorySum dims", lambda: SUB + pm.Constant([0.0]), ShapeError, "dimensions"),
    ("Superposition terms", lambda: pm.Superposition(("z",)), InvalidParameterError, "terms"),
    ("scalar weight", lambda: NAN * Z, InvalidParameterError, "weight"),
    # eda
    ("Submovement duration", lambda: eda.Submovement(start=0, goal=[1], duration=0.0),
     InvalidParameterError, "duration"),
    ("Submovement goal", lambda: eda.Submovement(start=[0, 0], goal=[1, NAN], duration=1.0),
     InvalidParameterError, "goal"),
    ("Submovement shapes", lambda: eda.Submovement(start=[0, 0], goal=[1, 1, 1], duration=1.0),
     ShapeError, "start"),
    ("Submovement profile", lambda: eda.Submovement(start=0, goal=[1], duration=1.0,
                                                    profile="cubic"),
     UnknownNameError, "profile 'cubic'"),
    ("Oscillation frequency", lambda: eda.Oscillation(amplitude=[1.0], frequency=-1.0),
     InvalidParameterError, "frequency"),
    ("Oscillation.circle radius", lambda: eda.Oscillation.circle([0, 0], -1.0, 1.0),
     InvalidParameterError, "radius"),
    ("JointImpedance stiffness SPD", lambda: _bind(eda.JointImpedance(-1.0, 50, virtual=SUB)),
     InvalidParameterError, "stiffness must be symmetric positive"),
    ("JointImpedance stiffness symmetric",
     lambda: _bind(eda.JointImpedance([[1.0, 2.0], [0.0, 1.0]], 50, virtual=SUB)),
     InvalidParameterError, "stiffness must be symmetric"),
    ("JointImpedance damping size", lambda: _bind(eda.JointImpedance(1.0, [1, 2, 3],
                                                                     virtual=SUB)),
     ShapeError, "damping"),
    ("JointImpedance virtual dims", lambda: _bind(eda.JointImpedance(1.0, 1.0, virtual=[0.0])),
     ShapeError, "virtual"),
    ("TaskImpedance frame", lambda: _bind(eda.TaskImpedance(60, 20, virtual=[0, 0, 0],
                                                            frame="tool")),
     UnknownNameError, "frame 'tool'"),
    ("RotationalImpedance orientation",
     lambda: eda.RotationalImpedance(80, 8, virtual_orientation=2 * np.eye(3)),
     InvalidParameterError, "virtual_orientation"),
    ("Repeller k", lambda: eda.Repeller([0, 1, 0], k=0.0, n=6), InvalidParameterError, "k must"),
    ("Repeller obstacle", lambda: eda.Repeller([0, 1], k=0.1, n=6), ShapeError, "obstacle"),
    ("JointDamping damping", lambda: _bind(eda.JointDamping(-3.0)), InvalidParameterError,
     "damping"),
    ("EnergyLimited max_energy", lambda: eda.EnergyLimited(
        eda.TaskImpedance(60, 20, virtual=[0, 0, 0]), max_energy=-1.0),
     InvalidParameterError, "max_energy"),
    ("TorqueLimit limits", lambda: _bind(eda.TorqueLimit(Z, limits=[1.0, -1.0])),
     InvalidParameterError, "limits"),
    # dmp
    ("DMP.discrete n_dims", lambda: dmp.DMP.discrete(n_dims=0), InvalidParameterError, "n_dims"),
    ("DMP.discrete n_basis", lambda: dmp.DMP.discrete(n_dims=1, n_basis=0),
     InvalidParameterError, "n_basis"),
    ("DMP.discrete alpha_z", lambda: dmp.DMP.discrete(n_dims=1, alpha_z=-10.0),
     InvalidParameterError, "alpha_z"),
    ("DMP.rhythmic widths", lambda: dmp.DMP.rhythmic(n_dims=1, widths=-1.0),
     InvalidParameterError, "widths"),
    ("fit t", lambda: DMP2.fit(DEMO_T[::-1], SUB.position(DEMO_T)), InvalidParameterError,
     "t must be strictly increasing"),
    ("fit y", lambda: DMP2.fit(DEMO_T, np.full((100, 2), NAN)), InvalidParameterError,
     "y must be finite"),
    ("fit shapes", lambda: DMP2.fit(DEMO_T, np.zeros((99, 2))), ShapeError, "y"),
    ("fit samples", lambda: DMP2.fit(DEMO_T[:2], np.zeros((2, 2))), InvalidParameterError,
     "samples"),
    ("fit method", lambda: DMP2.fit(DEMO_T, SUB.position(DEMO_T), method="gpr"),
     InvalidParameterError, "method"),
    ("rollout tau", lambda: FITTED.rollout(DEMO_T, tau=0.0), InvalidParameterError, "tau"),
    ("rollout times", lambda: FITTED.rollout([0.0, 0.0, 1.0]), InvalidParameterError, "times"),
    ("rollout goal", lambda: FITTED.rollout(DEMO_T, goal=[1, 2, 3]), ShapeError, "goal"),
    ("runner step dt", lambda: FITTED.start().step(-1e-3), InvalidParameterError, "dt"),
    ("ObstacleCoupling obstacle", lambda: dmp.ObstacleCoupling([0, 0, 0, 0]), ShapeError,
     "obstacle"),
    ("FirstOrderGoal alpha_g", lambda: dmp.FirstOrderGoal(alpha_g=0.0), InvalidParameterError,
     "alpha_g"),
    # control
    ("InverseDynamics trajectory", lambda: control.InverseDynamics("ref"),
     InvalidParameterError, "trajectory"),
    ("InverseDynamics reference", lambda: control.InverseDynamics(SUB, reference="rk4"),
     InvalidParameterError, "reference"),
    ("JointPD stiffness", lambda: _bind(control.JointPD(-50, 30, SUB)), InvalidParameterError,
     "stiffness"),
    ("TaskSpaceInverseDynamics ik", lambda: control.TaskSpaceInverseDynamics(SUB, ik="fabrik"),
     InvalidParameterError, "ik"),
    ("TaskSpaceInverseDynamics inverse",
     lambda: control.TaskSpaceInverseDynamics(SUB, inverse="pinv"), InvalidParameterError,
     "inverse"),
    ("SlidingMode lambda1", lambda: control.SlidingMode(SUB, lambda1=-80.0),
     InvalidParameterError, "lambda1"),
    ("planar2_ik position", lambda: control.planar2_ik([NAN, 1.0]), InvalidParameterError,
     "position"),
    # paper
    ("paper.run name", lambda: paper.run("joint-discrte", "eda"), UnknownNameError,
     "example 'joint-discrte'"),
    ("paper.run variant", lambda: paper.run("joint-discrete", "pd"), UnknownNameError,
     "variant"),
]


@pytest.mark.parametrize("call, error, pattern", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_bad_input_raises_our_error_naming_the_argument(call: Callable[[], object],
                                                        error: type[Exception],
                                                        pattern: str) -> None:
    with pytest.raises(error, match=pattern) as info:
        call()
    assert isinstance(info.value, PrimitivesError)


def test_errors_are_also_the_builtin_they_refine() -> None:
    assert issubclass(InvalidParameterError, ValueError)
    assert issubclass(ShapeError, ValueError)
    assert issubclass(UnknownNameError, LookupError)
    assert issubclass(pm.SingularityError, RuntimeError)
    assert issubclass(pm.SimulationDiverged, RuntimeError)
    assert issubclass(FileFormatError, ValueError)


def test_loading_files_of_another_kind_or_version_is_refused(tmp_path: Path) -> None:
    path = FITTED.save(tmp_path / "reach.dmp.npz")
    data = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 3])
    with pytest.raises(FileFormatError, match="cut.npz"):
        dmp.DMP.load(tmp_path / "cut.npz")
    rec = ARM.simulation().run(Z, duration=0.01).save(tmp_path / "run.npz")
    with pytest.raises(FileFormatError):
        dmp.DMP.load(rec)        # a run record is not a DMP
    with pytest.raises(FileFormatError):
        pm.Record.load(path)     # nor a DMP a run record
