"""How good a fit is: the residual and conditioning of a DMP regression, and when to warn."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .._validation import readonly
from ..errors import FitWarning

__all__ = ["CONDITION_LIMIT", "FitReport", "RESIDUAL_LIMIT", "degenerate_mask", "DEGENERATE_REL",
           "extremes"]

#: A fit warns when its normal matrix is more ill-conditioned than this.
CONDITION_LIMIT = 1e12
#: A fit warns when a dimension's RMS residual exceeds this fraction of its excursion.
RESIDUAL_LIMIT = 0.05
#: A discrete dimension is degenerate when ``|g - y0|`` is below this fraction of its range.
DEGENERATE_REL = 0.01


def degenerate_mask(y: np.ndarray, y0: np.ndarray, g: np.ndarray,
                    ext: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Which dimensions scale their forcing term with ``g - y0``: shape (B, n) of bool.

    A dimension is *not* scaled when ``|g - y0|`` is below ``DEGENERATE_REL`` (1 %) of the
    dimension's own excursion ``max y - min y`` over the demonstration (noisy end points of
    a movement that returns to its start differ only by sensor noise: scaling by that
    difference would blow the shape up by its inverse), or below ``1e-10 max(1, |y|)``
    (a constant dimension). ``ext`` is ``extremes(y)`` if already known.
    """
    mx, mn = extremes(y) if ext is None else ext
    excursion = mx - mn                                         # (B, n): np.ptp
    floor = 1e-10 * np.maximum(1.0, np.maximum(mx, -mn))        # max |y|, exactly
    return np.abs(g - y0) > np.maximum(DEGENERATE_REL * excursion, floor)


def extremes(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Maximum and minimum of ``y`` (B, P, n) over the samples, each (B, n), exactly.

    The samples are made the contiguous axis first: reductions over a short inner axis are
    slow.
    """
    yt = np.ascontiguousarray(np.swapaxes(y, 1, 2))
    return yt.max(axis=2), yt.min(axis=2)


@dataclass(frozen=True, eq=False)
class FitReport:
    """The numbers of one DMP fit (``DMP.fit_report``).

    Attributes
    ----------
    residual : ndarray, shape (n,), [units of y]
        RMS residual per dimension. A fit from positions: the reproduction error of the
        rollout at the samples. A fit with given derivatives: the forcing-term residual
        divided by ``alpha_z beta_z``, the shift of the attractor it amounts to.
    relative : ndarray, shape (n,)
        ``residual`` over each dimension's excursion (``max y - min y``; 1 where zero).
    condition : float
        (Estimated) condition number of the regression's normal matrix.
    ridge : float
        The relative ridge ``rho`` (``lambda = rho tr(Y^T Y) / N`` added to the diagonal;
        0 for none).
    method : str
        ``"positions"`` (no differentiation), ``"lstsq"`` or ``"lwr"`` on ``f_target``,
        ``"many"`` (:meth:`DMP.fit_many`: positions of several demonstrations).
    per_demonstration : ndarray, shape (B, n), [units of y]
        For :meth:`DMP.fit_many`: each demonstration's RMS residual; else shape (1, n).
    """

    residual: np.ndarray
    relative: np.ndarray
    condition: float
    ridge: float
    method: str
    per_demonstration: np.ndarray

    def __post_init__(self) -> None:
        for k in ("residual", "relative", "per_demonstration"):
            object.__setattr__(self, k, readonly(np.array(getattr(self, k), dtype=float)))

    @property
    def ok(self) -> bool:
        """Neither ill-conditioned nor a large residual (no ``FitWarning``)."""
        return not self.problems()

    def problems(self) -> list[str]:
        """Sentences naming what is wrong with the fit (empty when nothing is)."""
        out = []
        if not math.isfinite(self.condition) or self.condition > CONDITION_LIMIT:
            out.append(f"the regression is ill-conditioned (condition number "
                       f"{self.condition:.3g} > {CONDITION_LIMIT:g}); use fewer basis "
                       "functions, more samples or a larger ridge")
        worst = int(np.argmax(self.relative))
        # an f_target residual is not a reproduction error (the rollout feeds back), so only
        # a fit from positions is judged by it; every fit is judged by its conditioning
        if self.method == "positions" and (not np.all(np.isfinite(self.relative))
                                           or self.relative[worst] > RESIDUAL_LIMIT):
            out.append(f"the residual is large: dimension {worst} has RMS "
                       f"{self.residual[worst]:.3g} ({100 * self.relative[worst]:.3g} % of its "
                       f"excursion, limit {100 * RESIDUAL_LIMIT:g} %); use more basis "
                       "functions or check the demonstration")
        return out

    def warn(self, stacklevel: int = 4) -> None:
        """Issue a ``FitWarning`` listing the problems, if any."""
        p = self.problems()
        if p:
            warnings.warn("DMP fit: " + "; ".join(p), FitWarning, stacklevel=stacklevel)

    def __repr__(self) -> str:
        return (f"FitReport(method={self.method!r}, max residual={self.residual.max():.3g}, "
                f"max relative={self.relative.max():.3g}, condition={self.condition:.3g}, "
                f"ridge={self.ridge:.3g})")


def relative_residual(residual: np.ndarray, y: np.ndarray,
                      ext: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """``residual`` (..., n) over the excursion of ``y`` (B, P, n), pooled over demos."""
    mx, mn = extremes(y) if ext is None else ext
    ex = mx.max(axis=0) - mn.min(axis=0)  # np.ptp over every sample of every demonstration
    return residual / np.where(ex > 0, ex, 1.0)
