"""Example 7: a sequence of discrete movements (paper Fig. "sequence").

Start p_i; first goal g_old = p_i + (-0.7, 0.7); the new goal g_new = g_old + (1.5, 0.5).
EDA (5 s): sub(0.3 s, 1 s, p_i -> g_old) + sub(0.8 s, 1 s, 0 -> g_new - g_old), the second
added without changing the first; **Kp = 90, Bp = 60** (the caption says 60/20; setups page).
DMP (5 s, as long as the EDA; the authors ran 4 s): the movement starts at 0.5 s with weights
learned for p_i -> g_old; the goal is p_i until 0.5 s, g_old until 1.0 s, then
g_new + (g_old - g_new) exp(-(t - 1)) (alpha_g = 1, tau = 1).
"""

from __future__ import annotations

import numpy as np

from .. import eda
from ._common import Q_INIT, minimum_jerk, p_i, planar2, task_run
from ._registry import PaperRun

#: When the second movement starts: the EDA's second submovement, the DMP's goal switch [s].
T_G_EDA, T_G_DMP = 0.8, 1.0


def goals() -> tuple[np.ndarray, np.ndarray]:
    """g_old and g_new."""
    g_old = p_i() + [-0.7, 0.7, 0.0]
    return g_old, g_old + [1.5, 0.5, 0.0]


def run_eda() -> PaperRun:
    """Two submovements superimposed; one task impedance."""
    g_old, g_new = goals()
    p0 = minimum_jerk(p_i(), g_old, 1.0, 0.3) + eda.Submovement(
        start=0.0, goal=g_new - g_old, duration=1.0, t0=T_G_EDA
    )
    record = (
        planar2()
        .simulation()
        .run(eda.TaskImpedance(90, 60, virtual=p0, frame="ee"), duration=5.0, q=Q_INIT)
    )
    return task_run("sequencing", "eda", record, p0, g_new)


def run_dmp() -> PaperRun:
    """Goal switched through a first-order filter; IK and inverse dynamics."""
    from ._dmp_common import sequencing_dmp

    g_old, g_new = goals()
    return sequencing_dmp(p_i(), g_old, g_new)
