"""One discrete DMP from several demonstrations of different durations and time stamps.

Each demonstration ``k`` is time-normalised, ``u = (t - t_k0) / T_k`` in [0, 1], so one
shape is learned whatever each recording's pace; optionally re-timed first onto a reference's
timing profile by dynamic time warping (:mod:`~primitives.dmp.alignment`). The fit is the
fit from positions (``primitives.dmp.position_regression``) with all demonstrations in
one least-squares problem: with its own start ``y0_k`` and goal ``g_k``, demonstration ``k``
is modelled as ``y_free,k(u) + (g_k - y0_k) Y(u) w`` with one shared ``w``, so the weights
minimise the summed squared reproduction error, each demonstration's measured relative to its
own ``g_k - y0_k``. The learned DMP's ``tau`` is the mean duration, its start and goal the
mean start and goal.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..demonstrations import Demonstration, as_demonstrations
from ..errors import InvalidParameterError
from .alignment import align_to_reference
from .fit_report import FitReport, degenerate_mask
from .position_regression import DEFAULT_RIDGE, shared_position_operator

if TYPE_CHECKING:
    from .dmp import DMP

__all__ = ["fit_many"]


def _canonical(u: np.ndarray) -> np.ndarray:
    """``u``, or exactly ``linspace(0, 1, P)`` when it is that to rounding.

    Uniform sampling of any duration then gives one grid, so that demonstrations sampled
    alike share one operator.
    """
    grid = np.linspace(0.0, 1.0, u.shape[0])
    return grid if np.max(np.abs(u - grid)) <= 1e-9 / u.shape[0] else u


def fit_many(dmp: DMP, demos: Any, align: str | None, ridge: float | None) -> DMP:
    """See :meth:`DMP.fit_many`."""
    if dmp.kind != "discrete":
        raise InvalidParameterError("fit_many fits a discrete DMP; this one is rhythmic")
    if align not in (None, "dtw"):
        raise InvalidParameterError(f"align must be None or 'dtw'; got {align!r}")
    rho = DEFAULT_RIDGE if ridge is None else float(ridge)
    if not (np.isfinite(rho) and rho >= 0.0):
        raise InvalidParameterError(f"ridge must be a finite number >= 0; got {ridge!r}")
    ds: tuple[Demonstration, ...] = as_demonstrations(demos, "demos", n_dims=dmp.n_dims)
    for k, d in enumerate(ds):
        if d.n_samples < 3:
            raise InvalidParameterError(f"demos[{k}] needs at least 3 samples; got "
                                        f"{d.n_samples}")
    phases = [_canonical(np.asarray(d.phase)) for d in ds]
    if align == "dtw":
        phases = align_to_reference(phases, [np.asarray(d.positions) for d in ds])
    n, nb = dmp.n_dims, dmp.n_basis
    y0 = np.stack([d.positions[0] for d in ds])
    g = np.stack([d.positions[-1] for d in ds])
    # a dimension scales its forcing term only if it does so in every demonstration
    scaled = np.all(np.stack([degenerate_mask(np.asarray(d.positions)[None], y0[k:k + 1],
                                              g[k:k + 1])[0] for k, d in enumerate(ds)]), 0)
    scale = np.where(scaled, g - y0, 1.0)                                  # (B, n)
    # demonstrations on the same normalised grid share one operator
    groups: dict[bytes, list[int]] = {}
    for k, u in enumerate(phases):
        groups.setdefault(u.tobytes(), []).append(k)
    gram = np.zeros((nb, nb))
    rhs = np.zeros((nb, n))
    parts = []
    for idx in groups.values():
        u = phases[idx[0]]
        ops = shared_position_operator(dmp.forcing_term, dmp.transformation, dmp.alpha_s, u,
                                       0.0)
        _, resp, fs, fg, _ = ops
        r = np.stack([(np.asarray(ds[k].positions) - fs[:, None] * y0[k] - fg[:, None] * g[k])
                      / scale[k] for k in idx])                            # (b, P, n)
        gram += len(idx) * (resp.T @ resp)
        rhs += resp.T @ r.sum(axis=0)
        parts.append((idx, resp, r))
    lam = rho * float(np.trace(gram)) / nb
    reg = gram.copy()
    reg[np.diag_indices_from(reg)] += lam
    w = np.linalg.solve(reg, rhs)                                          # (N, n)
    d_ = np.abs(np.diag(np.linalg.cholesky(reg)))
    cond = float((d_.max() / d_.min()) ** 2)
    per = np.zeros((len(ds), n))
    for idx, resp, r in parts:
        e = (resp @ w)[None] - r                                           # (b, P, n)
        per[idx] = np.sqrt(np.mean(e * e, axis=1)) * np.abs(scale[idx])
    tau = float(np.mean([d.duration for d in ds]))
    ex = np.ptp(np.concatenate([np.asarray(d.positions) for d in ds]), axis=0)
    total = np.sqrt(np.mean(per * per, axis=0))
    # the residual of several demonstrations includes their spread: reported, not warned
    report = FitReport(total, total / np.where(ex > 0, ex, 1.0), cond, rho, "many", per)
    out = dmp._copy_with(weights=np.ascontiguousarray(w.T), tau=tau,
                         demo_start=y0.mean(axis=0), demo_goal=g.mean(axis=0),
                         amplitude=np.array(dmp.amplitude), scaled=scaled)
    object.__setattr__(out, "_fit_report", report)
    report.warn(stacklevel=4)
    return out
