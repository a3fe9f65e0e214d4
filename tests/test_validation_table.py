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
from primitives import _validation, control, dmp, eda, native, paper
from primitives.errors import (
    FileFormatError,
    InvalidParameterError,
    MissingFileError,
    PrimitivesError,
    ShapeError,
    UnknownNameError,
)
from primitives.robots.library import RobotArm, _asset
from primitives.robots.pinocchio_model import PinocchioModel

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
    ("push frame not a str", lambda: ARM.simulation().push(3, [0, 0, 1], 0.0, 1.0),
     InvalidParameterError, "frame must be a frame name .*got 3"),
    ("robots.load unhashable", lambda: pm.robots.load(["x"]), UnknownNameError,
     r"unknown robot \['x'\]"),
    ("run duration overflow", lambda: ARM.simulation().run(Z, duration=1e308),
     InvalidParameterError, "duration = 1e\\+308 s is .* more than any run can hold"),
    ("native.run duration overflow", lambda: native.run(ARM, Z, 1e308),
     InvalidParameterError, "duration = 1e\\+308 s"),
    ("real of a boolean", lambda: _validation.real(True, "k"), InvalidParameterError,
     "k must be a real number; got the boolean True"),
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
     lambda: eda.RotationalImpedance(80, 8, virtual=2 * np.eye(3)),
     InvalidParameterError, "virtual"),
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
    # --- hostile inputs (issue 11): complex, text, booleans, NaN/inf, wrong shapes, empty ----
    # the shared helpers
    ("as_vector complex", lambda: pm.Constant([1 + 2j, 0.0]), InvalidParameterError,
     "value must be real; got a complex"),
    ("as_vector text", lambda: pm.Constant(["1.5"]), InvalidParameterError,
     "value must be numeric; got"),
    ("as_vector booleans", lambda: pm.Constant([True, False]), InvalidParameterError,
     "value must be numeric; got booleans"),
    ("as_vector ragged", lambda: pm.Constant([[1.0], [1.0, 2.0]]), InvalidParameterError,
     "value must be numeric"),
    ("as_vector empty", lambda: pm.Constant([]), ShapeError, "value must be"),
    ("as_vector object", lambda: pm.Constant(object()), InvalidParameterError, "value must be"),
    # the action algebra and trajectory sums
    ("Superposition weight NaN", lambda: pm.Superposition((Z, Z), (1.0, NAN)),
     InvalidParameterError, r"weights\[1\] must be finite"),
    ("Superposition weight inf", lambda: pm.Superposition((Z, Z), (np.inf, 1.0)),
     InvalidParameterError, r"weights\[0\] must be finite"),
    ("Superposition weight text", lambda: pm.Superposition((Z, Z), (1.0, "2")),
     InvalidParameterError, r"weights\[1\] must be a real number"),
    ("Superposition weight complex", lambda: pm.Superposition((Z,), (1j,)),
     InvalidParameterError, r"weights\[0\] must be a real number; got a complex"),
    ("Superposition weight bool", lambda: pm.Superposition((Z,), (True,)),
     InvalidParameterError, r"weights\[0\] must be a real number"),
    ("Superposition weights scalar", lambda: pm.Superposition((Z,), 2.0),
     InvalidParameterError, "weights must be a sequence"),
    ("Superposition terms not a sequence", lambda: pm.Superposition(Z),
     InvalidParameterError, "terms must be a sequence"),
    ("Superposition weight count", lambda: pm.Superposition((Z, Z), (1.0,)),
     InvalidParameterError, "weights must have one entry per term"),
    ("TrajectorySum weight NaN", lambda: pm.trajectory.TrajectorySum((SUB, SUB), (1.0, NAN)),
     InvalidParameterError, r"weights\[1\] must be finite"),
    ("TrajectorySum weight text", lambda: pm.trajectory.TrajectorySum((SUB,), ("a",)),
     InvalidParameterError, r"weights\[0\] must be a real number"),
    ("TrajectorySum weight huge", lambda: pm.trajectory.TrajectorySum((SUB,), (1e300,)),
     InvalidParameterError, r"weights\[0\] must be finite and at most"),
    ("TrajectorySum empty", lambda: pm.trajectory.TrajectorySum(()), InvalidParameterError,
     "at least one term"),
    ("complex * action", lambda: (1 + 1j) * Z, InvalidParameterError,
     "weight must be a real number"),
    ("text * action", lambda: "2" * Z, InvalidParameterError, "weight must be a real number"),
    ("array * action", lambda: np.ones(2) * Z, InvalidParameterError,
     "weight must be a real number"),
    ("action * None", lambda: Z * None, InvalidParameterError, "weight must be a real number"),
    ("inf * trajectory", lambda: np.inf * SUB, InvalidParameterError, "weight must be finite"),
    ("number + action", lambda: 1 + Z, InvalidParameterError,
     "cannot combine int 1 with JointImpedance"),
    ("action + trajectory", lambda: Z + SUB, InvalidParameterError,
     "combine one Action with another: cannot combine Submovement"),
    ("trajectory - action", lambda: SUB - Z, InvalidParameterError,
     "combine one Trajectory with another: cannot combine JointImpedance"),
    ("trajectory + list", lambda: SUB + [1.0, 2.0], InvalidParameterError,
     "wrap a constant position in primitives.Constant"),
    ("as_action", lambda: pm.actions.as_action(3.0), InvalidParameterError, "controller must"),
    ("Trajectory.position text", lambda: SUB.position("0.5"), InvalidParameterError,
     "t must be numeric"),
    ("Trajectory.position complex", lambda: SUB.position(0.5j), InvalidParameterError,
     "t must be real"),
    ("Trajectory.position NaN", lambda: SUB.position([0.0, NAN]), InvalidParameterError,
     "t must be finite"),
    ("Trajectory.sample unordered", lambda: SUB.sample([0.0, 1.0, 0.5]),
     InvalidParameterError, "times must be strictly increasing"),
    ("SampledTrajectory velocities size", lambda: pm.SampledTrajectory(
        [0, 1], [[0.0], [1.0]], velocities=[0.0, 1.0, 2.0]), ShapeError, "velocities"),
    ("SampledTrajectory complex", lambda: pm.SampledTrajectory([0, 1], [1j, 0]),
     InvalidParameterError, "positions must be real"),
    ("SampledTrajectory one sample", lambda: pm.SampledTrajectory([0.0], [[0.0]]),
     InvalidParameterError, "times needs at least 2 samples"),
    # eda: trajectories
    ("Submovement start text", lambda: eda.Submovement(start="a", goal=[1.0], duration=1.0),
     InvalidParameterError, "start must be numeric"),
    ("Submovement goal complex", lambda: eda.Submovement(start=0, goal=[1j], duration=1.0),
     InvalidParameterError, "goal must be real"),
    ("Submovement goal empty", lambda: eda.Submovement(start=0, goal=[], duration=1.0),
     ShapeError, "goal must have at least one dimension"),
    ("Submovement t0 text", lambda: eda.Submovement(start=0, goal=[1], duration=1.0, t0="0"),
     InvalidParameterError, "t0 must be a real number"),
    ("Submovement t0 NaN", lambda: eda.Submovement(start=0, goal=[1], duration=1.0, t0=NAN),
     InvalidParameterError, "t0 must be finite"),
    ("Submovement duration inf", lambda: eda.Submovement(start=0, goal=[1], duration=np.inf),
     InvalidParameterError, "duration must be finite"),
    ("Submovement duration bool", lambda: eda.Submovement(start=0, goal=[1], duration=True),
     InvalidParameterError, "duration must be a real number"),
    ("Submovement both ends", lambda: eda.Submovement(start=0, goal=[1], displacement=[1],
                                                      duration=1.0),
     InvalidParameterError, "exactly one of goal and displacement"),
    ("Submovement displacement shape", lambda: eda.Submovement(start=[0, 0], displacement=[1],
                                                               duration=1.0),
     ShapeError, "start and displacement must have the same shape"),
    ("BetaProfile a", lambda: eda.BetaProfile(a=-1.0, b=2.0), InvalidParameterError, "a must"),
    ("Oscillation amplitude complex", lambda: eda.Oscillation(amplitude=[1j], frequency=1.0),
     InvalidParameterError, "amplitude must be real"),
    ("Oscillation phase text", lambda: eda.Oscillation(amplitude=[1.0], frequency=1.0,
                                                       phase="0"),
     InvalidParameterError, "phase must be numeric"),
    ("Oscillation frequency huge", lambda: eda.Oscillation(amplitude=[1.0], frequency=1e300),
     InvalidParameterError, "frequency must be positive and at most"),
    ("Oscillation shapes", lambda: eda.Oscillation(amplitude=[1.0, 1.0], frequency=[1, 2, 3]),
     ShapeError, "matching shapes"),
    ("Oscillation.circle phase", lambda: eda.Oscillation.circle([0, 0], 1.0, 1.0, phase=[0]),
     InvalidParameterError, "phase must be a real number"),
    ("Oscillation.circle axes", lambda: eda.Oscillation.circle([0, 0], 1.0, 1.0,
                                                               axes=[[1, 0], [1, 0]]),
     InvalidParameterError, "axes must be two orthonormal"),
    ("FourierSeries cosines text", lambda: eda.FourierSeries(1.0, "abc", [0.0]),
     InvalidParameterError, "cosines must be numeric"),
    ("FourierSeries.fit n_harmonics", lambda: eda.FourierSeries.fit(
        DEMO_T, np.sin(DEMO_T), 1.0, n_harmonics=2.5), InvalidParameterError,
     "n_harmonics must be an integer"),
    ("FourierSeries.fit n_harmonics NaN", lambda: eda.FourierSeries.fit(
        DEMO_T, np.sin(DEMO_T), 1.0, n_harmonics=NAN), InvalidParameterError,
     "n_harmonics must be an integer"),
    # eda: impedances
    ("JointImpedance stiffness inf", lambda: eda.JointImpedance(np.inf, 1.0, virtual=[0, 0]),
     InvalidParameterError, "stiffness must be finite"),
    ("JointImpedance stiffness huge", lambda: eda.JointImpedance(1e200, 1.0, virtual=[0, 0]),
     InvalidParameterError, "stiffness must be at most"),
    ("JointImpedance stiffness complex", lambda: eda.JointImpedance([1j, 1], 1.0,
                                                                    virtual=[0, 0]),
     InvalidParameterError, "stiffness must be real"),
    ("JointImpedance damping text", lambda: eda.JointImpedance(1.0, "50", virtual=[0, 0]),
     InvalidParameterError, "damping must be numeric"),
    ("JointImpedance virtual text", lambda: eda.JointImpedance(1.0, 1.0, virtual="home"),
     InvalidParameterError, "virtual must be numeric"),
    ("JointImpedance virtual empty", lambda: eda.JointImpedance(1.0, 1.0, virtual=[]),
     ShapeError, "virtual must be a Trajectory or a position"),
    ("JointImpedance virtual NaN", lambda: eda.JointImpedance(1.0, 1.0, virtual=[0, NAN]),
     InvalidParameterError, "virtual must be finite"),
    ("JointDamping empty", lambda: eda.JointDamping([]), ShapeError, "damping must be"),
    ("JointDamping text", lambda: eda.JointDamping("3"), InvalidParameterError,
     "damping must be numeric"),
    ("TaskImpedance frame list", lambda: eda.TaskImpedance(1, 1, virtual=[0, 0, 0],
                                                           frame=["ee"]),
     InvalidParameterError, "frame must be a non-empty name"),
    ("TaskImpedance virtual 2-D", lambda: eda.TaskImpedance(1, 1, virtual=np.zeros((2, 3))),
     ShapeError, "virtual must be a Trajectory or a position"),
    ("RotationalImpedance frame", lambda: eda.RotationalImpedance(1, 1, np.eye(3), frame=3),
     InvalidParameterError, "frame must be a non-empty name"),
    ("RotationalImpedance damping NaN", lambda: eda.RotationalImpedance(1, NAN, np.eye(3)),
     InvalidParameterError, "damping must be finite"),
    ("Repeller n NaN", lambda: eda.Repeller([0, 1, 0], k=1.0, n=NAN), InvalidParameterError,
     "n must be finite"),
    ("Repeller k huge", lambda: eda.Repeller([0, 1, 0], k=1e200, n=6), InvalidParameterError,
     "k must be at most"),
    ("Repeller epsilon negative", lambda: eda.Repeller([0, 1, 0], k=1.0, n=6, epsilon=-1e-3),
     InvalidParameterError, "epsilon must be finite and non-negative"),
    ("Repeller epsilon huge", lambda: eda.Repeller([0, 1, 0], k=1.0, n=6, epsilon=1e200),
     InvalidParameterError, "epsilon must be at most"),
    ("Repeller frame", lambda: eda.Repeller([0, 1, 0], k=1.0, n=6, frame=""),
     InvalidParameterError, "frame must be a non-empty name"),
    ("TorqueLimit text", lambda: eda.TorqueLimit(Z, "abc"), InvalidParameterError,
     "limits must be numeric"),
    ("TorqueLimit complex", lambda: eda.TorqueLimit(Z, 5j), InvalidParameterError,
     "limits must be real"),
    ("TorqueLimit NaN", lambda: eda.TorqueLimit(Z, [1.0, NAN]), InvalidParameterError,
     "limits must be positive"),
    ("TorqueLimit empty", lambda: eda.TorqueLimit(Z, []), ShapeError, "limits must be"),
    ("TorqueLimit 2-D", lambda: eda.TorqueLimit(Z, [[1.0, 1.0]]), ShapeError, "limits must be"),
    ("TorqueLimit size", lambda: _bind(eda.TorqueLimit(Z, [1.0, 2.0, 3.0])), ShapeError,
     r"limits must be a scalar or shape \(2,\)"),
    ("TorqueLimit action", lambda: eda.TorqueLimit("Z", 1.0), InvalidParameterError,
     "action must be an Action"),
    ("EnergyLimited max_energy NaN", lambda: eda.EnergyLimited(
        eda.JointImpedance(1, 1, virtual=[0, 0]), max_energy=NAN), InvalidParameterError,
     "max_energy must be finite"),
    ("EnergyLimited modulate_damping", lambda: eda.EnergyLimited(
        eda.JointImpedance(1, 1, virtual=[0, 0]), max_energy=1.0, modulate_damping="yes"),
     InvalidParameterError, "modulate_damping must be True or False"),
    ("energy_modulation kinetic", lambda: eda.energy_modulation(NAN, 1.0, 1.0),
     InvalidParameterError, "kinetic must be finite"),
    ("energy_modulation potential", lambda: eda.energy_modulation(1.0, -1.0, 1.0),
     InvalidParameterError, "potential must be finite and non-negative"),
    ("energy_modulation max_energy", lambda: eda.energy_modulation(1.0, 1.0, "2"),
     InvalidParameterError, "max_energy must be a real number"),
    # control
    ("JointPD gain text", lambda: control.JointPD("50", 30, SUB), InvalidParameterError,
     "stiffness must be numeric"),
    ("JointPD gain empty", lambda: control.JointPD([], 30, SUB), ShapeError, "stiffness"),
    ("SlidingMode lambda2 complex", lambda: control.SlidingMode(SUB, lambda2=1j),
     InvalidParameterError, "lambda2 must be real"),
    ("TaskSpaceInverseDynamics gravity", lambda: control.TaskSpaceInverseDynamics(
        SUB, gravity=NAN), InvalidParameterError, "gravity must be True or False"),
    ("TaskSpaceInverseDynamics damping huge", lambda: control.TaskSpaceInverseDynamics(
        SUB, damping=1e300), InvalidParameterError, "damping must be at most"),
    ("TaskSpaceInverseDynamics frame", lambda: control.TaskSpaceInverseDynamics(
        SUB, frame=None), InvalidParameterError, "frame must be a non-empty name"),
    ("InverseDynamics reference array", lambda: control.InverseDynamics(
        SUB, reference=np.array(["a", "b"])), InvalidParameterError, "reference must be one of"),
    ("planar2_ik lengths", lambda: control.planar2_ik([1.0, 1.0], lengths=1.0),
     InvalidParameterError, "lengths must be two link lengths"),
    ("planar2_ik text", lambda: control.planar2_ik("far"), InvalidParameterError,
     "position must be numeric"),
    ("numerical_ik robot", lambda: control.numerical_ik(ARM, [1.0, 1.0, 0.0], [0.1, 0.2]),
     InvalidParameterError, r"robot must be a Robot model .*\(pass arm.model\)"),
    ("numerical_ik max_iter", lambda: control.numerical_ik(ARM.model, [1.0, 1.0, 0.0],
                                                           [0.1, 0.2], max_iter=2.5),
     InvalidParameterError, "max_iter must be an integer"),
    ("numerical_ik max_iter zero", lambda: control.numerical_ik(ARM.model, [1.0, 1.0, 0.0],
                                                                [0.1, 0.2], max_iter=0),
     InvalidParameterError, "max_iter must be at least 1"),
    ("joint_reference trajectory", lambda: control.joint_reference(
        ARM.model, [1.0, 1.0], DEMO_T, [0.1, 0.2]), InvalidParameterError,
     "trajectory must be a Trajectory"),
    ("joint_reference times", lambda: control.joint_reference(
        ARM.model, SUB, DEMO_T[::-1], [0.1, 0.2]), InvalidParameterError,
     "times must be strictly increasing"),
    ("consistent_reference trajectory", lambda: control.consistent_reference("q", DEMO_T),
     InvalidParameterError, "trajectory must be a Trajectory"),
    # robots
    ("RobotArm home", lambda: RobotArm("x", ARM.model, ARM._mj_model, [0.0, 0.0, 0.0]),
     ShapeError, r"home must have shape \(2,\)"),
    ("RobotArm home NaN", lambda: RobotArm("x", ARM.model, ARM._mj_model, [0.0, NAN]),
     InvalidParameterError, "home must be finite"),
    ("from_file missing", lambda: PinocchioModel.from_file("/nonexistent/arm.urdf"),
     MissingFileError, "path '/nonexistent/arm.urdf' does not exist"),
    ("from_file gravity", lambda: PinocchioModel.from_file(_asset("planar2.xml"),
                                                           gravity=[0, 0, NAN]),
     InvalidParameterError, "gravity must be finite"),
    ("from_file gravity shape", lambda: PinocchioModel.from_file(_asset("planar2.xml"),
                                                                 gravity=-9.81),
     ShapeError, "gravity must have shape"),
    ("from_file path", lambda: PinocchioModel.from_file(3), InvalidParameterError,
     "path must be a file path"),
    ("model.update complex", lambda: ARM.model.update([0, 1j], [0, 0]), InvalidParameterError,
     "q must be real"),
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
