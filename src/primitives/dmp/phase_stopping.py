r"""Phase stopping: a DMP run that waits while the robot cannot follow it (Ijspeert et al. 2013).

The canonical system is slowed by the tracking error ``e = |y_measured - y_desired|``,

.. math::

    \tau \dot s = -\frac{\alpha_s s}{1 + \alpha_e e^2},

and, so that the desired state stays on the learned path, the transformation system with it:
every step of ``dt`` advances the DMP's own clock by ``dt / (1 + alpha_e e^2)`` (the time
scaling that pydmps calls error coupling). A blocked arm therefore sees its reference wait
instead of running ahead; once the block is removed the error shrinks and the movement
resumes where it stopped. The desired velocity reported is in real time (the DMP's velocity
times the same factor).

Use: wrap a fitted DMP, ``stopping = PhaseStopping(dmp, alpha_e=1e4)``, start it like a DMP
(``run = stopping.start(...)``) and give each step the measured position,
``run.step(dt, measured=p)``.

References
----------
Ijspeert, Nakanishi, Hoffmann, Pastor, Schaal (2013), Dynamical Movement Primitives: Learning
Attractor Models for Motor Behaviors, Neural Computation 25(2), section 3.2.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .._validation import as_vector, positive
from ..errors import InvalidParameterError

__all__ = ["PhaseStopping", "PhaseStoppingRunner"]


class PhaseStopping:
    """A DMP (or any object with ``start(**kwargs)`` returning a runner) with error coupling.

    Parameters
    ----------
    dmp : DMP
        The movement.
    alpha_e : float, [1 / units^2]
        Gain of the error coupling; the clock runs at ``1 / (1 + alpha_e e^2)`` of real time.
    """

    def __init__(self, dmp: Any, alpha_e: float) -> None:
        if not callable(getattr(dmp, "start", None)):
            raise InvalidParameterError(
                f"dmp must have a start(**kwargs) method (a DMP); got {type(dmp).__name__}")
        self.dmp = dmp
        self.alpha_e = positive(alpha_e, "alpha_e")

    def start(self, **kwargs: Any) -> PhaseStoppingRunner:
        """Begin an online run; keyword arguments are those of ``DMP.start``."""
        return PhaseStoppingRunner(self.dmp.start(**kwargs), self.alpha_e)

    def __repr__(self) -> str:
        return f"PhaseStopping({self.dmp!r}, alpha_e={self.alpha_e:g})"


class PhaseStoppingRunner:
    """The online run of a :class:`PhaseStopping` DMP (mutable; one per run).

    Attributes
    ----------
    time : float, [s]
        Real time.
    dmp_time : float, [s]
        The DMP's own (slowed) clock.
    rate : float
        ``1 / (1 + alpha_e e^2)`` of the last step.
    """

    def __init__(self, runner: Any, alpha_e: float) -> None:
        self._run = runner
        self.alpha_e = alpha_e
        self.time = float(runner.time)
        self.rate = 1.0

    @property
    def dmp_time(self) -> float:
        """The DMP's clock [s]."""
        return float(self._run.time)

    @property
    def position(self) -> np.ndarray:
        """Desired position, shape (n,)."""
        return np.asarray(self._run.position)

    @property
    def velocity(self) -> np.ndarray:
        """Desired velocity in real time, shape (n,)."""
        return np.asarray(self._run.velocity) * self.rate

    @property
    def phase(self) -> float:
        """The canonical system's phase."""
        return float(self._run.phase)

    def step(self, dt: float, coupling: Any = None, *,
             measured: npt.ArrayLike | None = None) -> np.ndarray:
        """Advance real time by ``dt`` [s], the DMP by ``dt / (1 + alpha_e e^2)``.

        ``measured`` is the robot's position (shape (n,)); without it the error is zero
        (the run advances at full speed). ``coupling`` is passed to the DMP's step.
        """
        dt = positive(dt, "dt")
        if measured is None:
            e2 = 0.0
        else:
            m = as_vector(measured, "measured", self.position.shape[0])
            e2 = float(np.sum((m - self.position) ** 2))
        self.rate = 1.0 / (1.0 + self.alpha_e * e2)
        self._run.step(dt * self.rate, coupling)
        self.time += dt
        return self.position

    def __repr__(self) -> str:
        return (f"PhaseStoppingRunner(time={self.time:.4g} s, dmp_time={self.dmp_time:.4g} s, "
                f"rate={self.rate:.3g})")
