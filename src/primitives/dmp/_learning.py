"""Imitation learning, the part of the :class:`~primitives.dmp.DMP` facade that makes new DMPs.

:class:`~primitives.dmp.DMP` takes ``fit``, ``fit_batch``, ``fit_many`` and ``fit_report``
from here as its own methods (assigned in its body, so they are documented there); the
regressions themselves are in :mod:`~primitives.dmp.regression`,
:mod:`~primitives.dmp.position_regression` and :mod:`~primitives.dmp.fit_many`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy.typing as npt

from .fit_report import FitReport
from .regression import FitMethod, fit_dmp

if TYPE_CHECKING:  # pragma: no cover
    from .dmp import DMP


def fit_report(self: DMP) -> FitReport | None:
    """The residual and conditioning of the fit that made this DMP (None if not fitted)."""
    rep: FitReport | None = self.__dict__.get("_fit_report")
    return rep


def fit(self: DMP, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None = None,
        ddy: npt.ArrayLike | None = None, *, method: FitMethod = "auto",
        period: float | None = None, ridge: float | None = None,
        scale_forcing: bool = True) -> DMP:
    """Imitation learning from one demonstration; returns a new, fitted DMP.

    Discrete: ``tau = t[-1] - t[0]``, ``y0 = y[0]``, ``g = y[-1]``. Rhythmic: ``tau`` is the
    period / (2 pi), ``g`` the midpoint of each dimension's range.

    Parameters
    ----------
    t : array_like, shape (P,), [s]
        Strictly increasing sample times (``P >= 3``).
    y : array_like, shape (P, n) (or (P,) when n = 1)
        Demonstrated positions.
    dy, ddy : array_like, shape (P, n), optional
        Velocities and accelerations. When both are omitted a discrete DMP is fitted from
        the positions alone, differentiating nothing (``method="positions"``, see
        ``primitives.dmp.position_regression``); otherwise a missing one is
        differentiated numerically (second order) and the paper's ``f_target`` is fitted.
    method : {"auto", "positions", "lstsq", "lwr"}
        ``"auto"``: ``"positions"`` for a discrete DMP given positions only, else
        ``"lstsq"``. ``"positions"``: least squares of the rollout's reproduction error at
        the samples (robust to noise and irregular time stamps). ``"lstsq"``: linear least
        squares of ``f_target`` over all basis functions (needs ``P >= N``). ``"lwr"``: the
        paper's locally weighted regression ``w_i = a^T Phi_i f / a^T Phi_i a``.
    ridge : float, optional
        Relative ridge ``rho >= 0``: ``rho tr(X^T X) / N`` is added to the normal
        matrix. Default: ``1e-6`` for ``"positions"`` (chosen by measurement, see
        ``primitives.dmp.position_regression``), none (exact least squares, as the
        paper) for ``"lstsq"``; ignored by ``"lwr"``.
    scale_forcing : bool
        Discrete only: scale the forcing term with ``g - y0`` (the paper's choice, and
        pydmps'); ``False`` keeps it in absolute units whatever the new start and goal,
        as movement_primitives does (every dimension then has ``scaled == False``).
    period : float, optional, [s]
        Rhythmic only: the period. If omitted it is estimated from the autocorrelation of
        the demonstration; a demonstration shorter than two periods is taken to span
        exactly one period (``t[-1] - t[0]`` when it closes on itself, else one more
        sample interval).

    Raises
    ------
    InvalidParameterError, ShapeError
        NaN or infinite samples, too few samples, time stamps not increasing, shapes that
        do not match, an unknown method, a non-positive period, a negative ridge.

    Warns
    -----
    FitWarning
        The regression is ill-conditioned or the residual is large (above 5 % of a
        dimension's excursion); the numbers are in the result's :attr:`fit_report`.

    References
    ----------
    Paper, Section "Imitation Learning" (f_target and Eq. 6).
    """
    return fit_dmp(self, t, y, dy, ddy, method, period, batch=False, ridge=ridge,
                   scale_forcing=scale_forcing)[0]


def fit_batch(self: DMP, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None = None,
              ddy: npt.ArrayLike | None = None, *, method: FitMethod = "auto",
              period: float | None = None, ridge: float | None = None
              ) -> tuple[DMP, ...]:
    """Fit ``B`` demonstrations sampled at the same times in one call.

    The regression matrix is the same for every demonstration, so all ``B n`` right-hand
    sides are solved together.

    Parameters
    ----------
    t : array_like, shape (P,), [s]
        Common sample times.
    y : array_like, shape (B, P, n)
        Demonstrations; ``dy``, ``ddy`` likewise (optional).
    method, period, ridge
        As for :meth:`fit` (a rhythmic period, if given, is shared).

    Returns
    -------
    tuple of DMP, length B
    """
    return fit_dmp(self, t, y, dy, ddy, method, period, batch=True, ridge=ridge)


def fit_many(self: DMP, demos: Any, *, align: str | None = None, ridge: float | None = None
             ) -> DMP:
    """One discrete DMP from several demonstrations of different durations and time stamps.

    Each is time-normalised (optionally aligned first by dynamic time warping) and all are
    fitted together from their positions. ``tau``, start and goal are the means;
    ``fit_report.per_demonstration`` holds each demonstration's RMS reproduction error.

    Parameters
    ----------
    demos : sequence of (t, y) pairs or Demonstration
        ``t`` of shape (P_k,) [s], strictly increasing, any spacing; ``y`` (P_k, n).
    align : {None, "dtw"}
        Temporal alignment before the fit.
    ridge : float, optional
        Relative ridge, as for :meth:`fit`.

    Raises
    ------
    InvalidParameterError, ShapeError
        A demonstration that is not valid (named by index), a rhythmic DMP, an unknown
        ``align``.

    Warns
    -----
    FitWarning
        As :meth:`fit`.
    """
    from .fit_many import fit_many

    return fit_many(self, demos, align, ridge)
