"""The paper's examples, written with the public API only.

Nah, Lachner and Hogan, *Robot Control based on Motor Primitives: A Comparison of Two
Approaches*. One module per example; each variant is a function returning a :class:`PaperRun`.
The setups follow the authors' simulations as written down in the documentation's page
:doc:`/paper_setups` (start
times, initial configurations, the link inertia actually used); each module's docstring says
where that departs from the paper's captions.

>>> from primitives import paper
>>> run = paper.run("joint-discrete", "eda")          # doctest: +SKIP
>>> run.metrics()["max_tracking_error"]                # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ._registry import EXAMPLES, Example, PaperRun, example, register, run, summarize

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["EXAMPLES", "Example", "PaperRun", "example", "example_figure", "run", "summarize",
           "register"]


def example_figure(example: Example, runs: Sequence[PaperRun]) -> Figure:
    """The figure of one of the paper's examples, in the layout of the paper's figure.

    Each example has its own panels (paths with the robot drawn, time traces on shared time
    axes, signals on their own axes); with only some of its variants given, the panels that
    need the others are left out rather than left empty. An example without a figure of its
    own gets a column per run (traces and path). The builders (``primitives.paper.figures``)
    are imported on the first call.

    Parameters
    ----------
    example : Example
        The example (for the title and the choice of panels).
    runs : sequence of PaperRun
        Some or all of its runs.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .figures import example_figure as build

    return build(example, runs)

register(
    "joint-discrete",
    "A goal-directed discrete movement in joint space",
    "joint_discrete",
    {
        "dmp": "DMP imitating a minimum-jerk trajectory, executed by inverse dynamics",
        "eda": "joint impedance (150, 50) on a minimum-jerk virtual trajectory",
    },
)
register(
    "task-discrete",
    "A goal-directed discrete movement in task space",
    "task_discrete",
    {
        "dmp": "task-space DMP, inverse kinematics and inverse dynamics",
        "eda": "task impedance (60, 20) on a minimum-jerk virtual trajectory",
        "dmp-singular": "the DMP toward the stretched arm: stops at the singularity (by design)",
        "eda-singular": "the EDA toward the stretched arm: passes through the singularity",
        "dmp-damped": "the DMP toward the stretched arm with a damped least-squares inverse + PD",
    },
)
register(
    "unexpected-contact",
    "A discrete movement with unexpected physical contact",
    "unexpected_contact",
    {
        "dmp": "DMP with inverse dynamics only: bounces off the box",
        "dmp-pd": "DMP with inverse dynamics plus joint PD (50, 30)",
        "eda": "task impedance (60, 20)",
        "eda-modulated": "task impedance with energy limit L_max = 2.5 J",
    },
)
register(
    "obstacle-avoidance",
    "A discrete movement around an obstacle",
    "obstacle_avoidance",
    {
        "dmp": "DMP with the obstacle coupling term, online from the measured state",
        "eda": "task impedance plus a repeller impedance at the obstacle",
    },
)
register(
    "rhythmic",
    "Rhythmic movements in joint and task space",
    "rhythmic",
    {
        "dmp-joint": "rhythmic DMP of a sinusoid, inverse dynamics",
        "eda-joint": "joint impedance on a sinusoidal virtual trajectory",
        "dmp-task": "rhythmic DMP of a circle, inverse kinematics and inverse dynamics",
        "eda-task": "task impedance on a circular virtual trajectory",
    },
)
register(
    "discrete-rhythmic",
    "A combination of discrete and rhythmic movements",
    "discrete_rhythmic",
    {
        "dmp-joint": "rhythmic DMP whose goal is driven by a second-order goal system",
        "eda-joint": "submovements plus an oscillation, one joint impedance",
        "dmp-task": "the same in task space",
        "eda-task": "submovements plus a circle, one task impedance",
    },
)
register(
    "sequencing",
    "A sequence of discrete movements",
    "sequencing",
    {
        "dmp": "DMP whose goal switches from g_old to g_new through a first-order filter",
        "eda": "a second submovement added to the first, unchanged",
    },
)
register(
    "redundancy",
    "Managing kinematic redundancy (5-link arm)",
    "redundancy",
    {
        "dmp": "DMP with sliding-mode control (Lambda_1 = 80, Lambda_2 = 100)",
        "eda": "task impedance (300, 100) plus joint damping 30",
        "dmp-sequence": "the DMP with a goal change",
        "eda-sequence": "two superimposed submovements",
    },
)
register(
    "pose",
    "Position and orientation of a 7-DOF arm (Panda)",
    "pose",
    {
        "dmp": "position and quaternion DMPs on one time base, resolved rate + inverse dynamics",
        "eda": "translational, rotational and joint-damping impedances, gravity compensated",
    },
)
