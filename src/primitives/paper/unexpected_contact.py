"""Example 3: a discrete movement with unexpected physical contact (paper Fig. "contact").

The 2-link arm of example 2 reaches toward p_i + (0, 1.2) through a fixed 0.2 m box centred at
(0, 1.2); between 1.0 s and 2.0 s the box slides away in -x by 0.5 mm per 1 ms step (setups page).
**The EDA starts at 0.3 s, the DMP at 0.** DMP: inverse dynamics alone bounces back; with joint
PD (Kq = 50, Bq = 30, on the IK of the DMP trajectory) it recovers toward the goal. Its weights
were learned by locally weighted regression. EDA: Kp = 60, Bp = 20, and with energy modulation
(L_max = 2.5 J; lambda scales stiffness and damping).
"""

from __future__ import annotations

import numpy as np

from .. import control, eda
from ..simulation import Simulation
from ._common import Q_INIT, minimum_jerk, p_i, planar2, task_run
from ._registry import PaperRun

D, DURATION, EDA_T0 = 1.0, 3.0, 0.3
#: The box slides in -x by this much every physics step [m] within this window [s].
BOX_STEP, BOX_WINDOW = -0.0005, (1.0, 2.0)


def goal() -> np.ndarray:
    """p_i + (0, 1.2, 0)."""
    return p_i() + [0.0, 1.2, 0.0]


def simulation() -> Simulation:
    """The box scene, with the box sliding away over [1, 2] s."""
    sim = planar2("planar2-box").simulation()
    sim.at(*BOX_WINDOW, lambda s: s.move_body("box", dx=[BOX_STEP, 0.0, 0.0]))
    return sim


def _eda(variant: str, modulated: bool) -> PaperRun:
    p0 = minimum_jerk(p_i(), goal(), D, EDA_T0)
    Z = eda.TaskImpedance(60, 20, virtual=p0, frame="ee")
    action = eda.EnergyLimited(Z, max_energy=2.5, modulate_damping=True) if modulated else Z
    record = simulation().run(action, duration=DURATION, q=Q_INIT)
    if modulated:
        return task_run("unexpected-contact", variant, record, p0, goal(),
                        lam=record.signals["lambda"], energy=record.signals["energy"])
    return task_run("unexpected-contact", variant, record, p0, goal())


def _dmp(variant: str, pd: bool) -> PaperRun:
    from ._dmp_common import imitate_minimum_jerk

    times = np.arange(0.0, DURATION, 1e-3)
    start, g = p_i(), goal()
    ref = imitate_minimum_jerk(start, g, D, method="lwr").rollout(times, start=start, goal=g, tau=D)
    ctrl = control.TaskSpaceInverseDynamics(
        ref, ik="planar2", reference="euler", pd=(50, 30) if pd else None
    )
    record = simulation().run(ctrl, duration=DURATION, q=Q_INIT)
    return task_run("unexpected-contact", variant, record, ref, g)


def run_eda() -> PaperRun:
    """Constant task impedance: pushes on the box, then reaches the goal."""
    return _eda("eda", modulated=False)


def run_eda_modulated() -> PaperRun:
    """Energy-limited task impedance: L_c <= 2.5 J, a slower, gentler approach."""
    return _eda("eda-modulated", modulated=True)


def run_dmp() -> PaperRun:
    """Inverse dynamics only: the arm bounces off the box."""
    return _dmp("dmp", pd=False)


def run_dmp_pd() -> PaperRun:
    """Inverse dynamics plus low-gain joint PD: recovers toward the goal."""
    return _dmp("dmp-pd", pd=True)
