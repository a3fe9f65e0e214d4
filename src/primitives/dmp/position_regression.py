r"""Fitting a discrete DMP from positions alone, without differentiating the demonstration.

The classic fit differentiates the demonstration twice to form ``f_target``; on recorded data
that amplifies sensor noise by ``1 / dt^2`` (1 mm of noise at 200 Hz is 100 m/s^2 of noise in
the acceleration) and on irregular time stamps it can be arbitrarily bad. Here the rollout
itself is the model: with the start ``y0``, goal ``g`` and ``tau`` fixed, the transformation
system is linear, so the rollout from rest is

.. math::

    y(t) = y_\text{free}(t) + (g - y_0) \sum_i w_i\, Y_i(t),

where ``Y_i`` is the system's response to the ``i``-th regressor of the forcing term (its
normalised basis function times the phase) and ``y_free`` the response to the goal alone. Both
are computed once per time grid by the same exact discretisation the rollout uses, on a
uniform grid no coarser than the rollout's (``tau / 400``), and read at the sample times. The
weights then minimise the reproduction error at the samples plus a small ridge term,

.. math::

    \min_w \|y - y_\text{free} - (g - y_0) Y w\|^2 + \lambda \|w\|^2, \qquad
    \lambda = \rho\, \operatorname{tr}(Y^T Y) / N,

so nothing is differentiated and any sampling works.

Why this estimator (measured on a minimum-jerk-plus-bump movement, 2 s, alpha_z = 10 and 25):

========================================  =========================  =========================
case                                      twice ``numpy.gradient``   this regression
========================================  =========================  =========================
401 samples at 200 Hz, 1 mm noise, N=40   29-51 mm RMS               0.41-0.44 mm RMS
100 sorted random times, N=90, clean      weights 3e9, 1e5 m RMS     weights < 500, 3 um RMS
100 uniform samples, clean                7 um RMS                   0.2-2 um RMS
========================================  =========================  =========================

A smoothing spline (``scipy.interpolate.make_smoothing_spline``) with its automatic (GCV)
smoothing also survives noise but costs 130 ms for 100 samples (1000x a fit);
Savitzky-Golay needs a resampled grid, a window to tune and ``scipy.signal`` (0.6 s to
import); integrating the equation twice (an equation-error fit) cut the noisy error only to
2-7 mm and lost accuracy on clean data (0.2-0.3 mm). The relative ridge ``rho = 1e-6`` was
the best of 1e-10 ... 1e-4 on the noisy case at both gain sets while costing clean data at
most a few micrometres; it also bounds the weights when basis functions outnumber the samples
in a phase interval.

The start and goal stay the first and last samples, as for every fit (the documented
meaning of ``demo_start`` and ``demo_goal``); on noisy data the rollout so ends
within the sensor noise of the true goal.
"""

from __future__ import annotations

import numpy as np

from .._cache import BoundedCache
from .forcing_term import ForcingTerm
from .transformation_system import TransformationSystem

__all__ = ["DEFAULT_RIDGE", "MIN_NODES", "position_operator", "shared_position_operator"]

#: The relative ridge ``rho`` of a fit from positions (see the module docstring).
DEFAULT_RIDGE = 1e-6
#: The response grid has at least this many intervals over ``tau`` (the rollout's step).
MIN_NODES = 400
#: Operators kept for the whole process (least recently used dropped first).
SHARED_SIZE = 8
_SHARED: BoundedCache[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]] = \
    BoundedCache(SHARED_SIZE, 2**30)


def shared_position_operator(forcing_term: ForcingTerm, transformation: TransformationSystem,
                             alpha_s: float, t0: np.ndarray, ridge: float
                             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """:func:`position_operator`, kept for the process by value of everything it depends on.

    The operator is a pure function of the basis (centres, widths), the gains, ``alpha_s``,
    the normalised time grid and the ridge, so any DMP built alike (a new skill learned from
    a new recording by the same sensor) reuses it: a freshly constructed DMP then costs one
    matrix product to fit, as a refit does. The cache holds ``SHARED_SIZE`` entries (a 7-DOF
    entry with 100 basis functions and 1000 samples is 1.6 MB); the arrays are read-only.
    """
    key = (forcing_term.centers.tobytes(), forcing_term.widths.tobytes(),
           transformation.alpha_z, transformation.beta_z, float(alpha_s), t0.tobytes(),
           float(ridge))
    hit = _SHARED.get(key)  # fits may run in several threads at once: the cache locks
    if hit is not None:
        return hit
    out = position_operator(forcing_term, transformation, alpha_s, t0, ridge)
    for a in out[:4]:
        a.setflags(write=False)  # type: ignore[union-attr]
    _SHARED.put(key, out, sum(a.nbytes for a in out[:4]))  # type: ignore[union-attr]
    return out


def position_operator(forcing_term: ForcingTerm, transformation: TransformationSystem,
                      alpha_s: float, t0: np.ndarray, ridge: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """What a fit from positions on the grid ``t0`` (P,) needs, for any demonstration on it.

    Returns
    -------
    op : ndarray, shape (N, P)
        ``(Y^T Y + lambda I)^-1 Y^T``: weights from ``(y - y_free) / (g - y0)``.
    resp : ndarray, shape (P, N)
        ``Y`` at the samples (for the residual).
    free_start, free_goal : ndarray, shape (P,)
        ``y_free = free_start y0 + free_goal g`` (the response to start and goal, from rest).
    condition : float
        Estimated condition number of the regularised normal matrix (from its Cholesky
        factor; ``inf`` when it is singular).
    """
    tau = float(t0[-1])
    p = t0.shape[0]
    dt = np.diff(t0)
    uniform = np.max(np.abs(dt - dt.mean())) <= 1e-9 * dt.mean()
    if uniform:
        # refine the sample grid itself, so the samples are nodes: no interpolation
        r = max(1, -(-MIN_NODES // (p - 1)))
        grid = np.linspace(0.0, tau, (p - 1) * r + 1)
        pick: np.ndarray | None = np.arange(0, grid.shape[0], r)
    else:
        grid = np.linspace(0.0, tau, max(MIN_NODES, 2 * p) + 1)
        pick = None
    s = np.exp(-alpha_s / tau * grid)
    x = forcing_term.design_matrix(s)                          # (M, N)
    n_basis = x.shape[1]
    k = transformation.stiffness
    # channels: N regressors (input f / k, from rest at 0), the start (from 1, input 0), the
    # goal (from 0, input 1); propagate runs them all through one filter
    u = np.empty((grid.shape[0], n_basis + 2))
    u[:, :n_basis] = x / k
    u[:, n_basis] = 0.0
    u[:, n_basis + 1] = 1.0
    y0 = np.zeros(n_basis + 2)
    y0[n_basis] = 1.0
    # propagate's equilibrium input is forcing / k + goal: u is given whole, as the forcing
    resp_all, _ = transformation.propagate(grid, k * u, y0, np.zeros(n_basis + 2), tau,
                                           np.zeros_like(u))
    if pick is not None:
        at = resp_all[pick]
    else:
        j = np.clip(np.searchsorted(grid, t0, side="right") - 1, 0, grid.shape[0] - 2)
        frac = ((t0 - grid[j]) / (grid[j + 1] - grid[j]))[:, None]
        at = resp_all[j] * (1.0 - frac) + resp_all[j + 1] * frac
    resp = at[:, :n_basis]
    gram = resp.T @ resp
    lam = ridge * float(np.trace(gram)) / n_basis
    gram[np.diag_indices_from(gram)] += lam
    # Cholesky in NumPy (scipy.linalg costs ~0.4 s to import cold, more than a first fit)
    try:
        c = np.linalg.cholesky(gram)
    except np.linalg.LinAlgError:  # only if lambda = 0 and the responses are dependent
        return (np.linalg.pinv(resp), resp, at[:, n_basis], at[:, n_basis + 1], np.inf)
    op = np.linalg.solve(c.T, np.linalg.solve(c, resp.T))
    d = np.abs(np.diag(c))
    condition = float((d.max() / d.min()) ** 2)  # an estimate from the Cholesky factor
    return op, resp, at[:, n_basis], at[:, n_basis + 1], condition
