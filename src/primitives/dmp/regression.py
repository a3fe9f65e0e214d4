"""Learning a DMP from demonstrations: regression operators and the fit of the weights.

The forcing term is linear in its weights, so a fit is one linear regression per dimension
on the demonstration's time grid: linear least squares over all basis functions, or the
paper's locally weighted regression (LWR). The operators depend only on the grid, the basis
and the gains, so a DMP caches them (see :class:`~primitives.dmp.DMP`, Notes).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import numpy.typing as npt
import scipy.linalg
import scipy.linalg.lapack
import scipy.sparse

from .._validation import as_matrix, as_times, positive
from ..errors import InvalidParameterError
from .forcing_term import ForcingTerm
from .period import estimate_period

if TYPE_CHECKING:
    from .dmp import DMP

__all__ = ["Method", "cached_operator", "fit_dmp", "gradient_matrix", "lstsq_operator",
           "lwr_operator"]

Method = Literal["lstsq", "lwr"]
#: A discrete dimension counts as degenerate (``g == y0``) below this relative size of g - y0.
DEGENERATE_TOL = 1e-10


def fit_dmp(dmp: DMP, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None,
            ddy: npt.ArrayLike | None, method: str, period: float | None, batch: bool
            ) -> tuple[DMP, ...]:
    """Fit ``dmp`` to one (``batch=False``) or ``B`` demonstrations; see :meth:`DMP.fit`."""
    if method not in ("lstsq", "lwr"):
        raise InvalidParameterError(f"method must be one of ['lstsq', 'lwr']; got {method!r}")
    ts = as_times(t, "t", min_len=3)
    p, n = ts.shape[0], dmp.n_dims
    if method == "lstsq" and p < dmp.n_basis:
        raise InvalidParameterError(
            f"y needs at least n_basis = {dmp.n_basis} samples for method='lstsq'; got {p} "
            "(use fewer basis functions or method='lwr')"
        )
    shape = (None, p, n) if batch else (p, n)
    ya = samples(y, "y", shape, n)
    derived = dy is None and ddy is None  # the whole fit is then linear in y: one product
    dya = ddya = ya
    if not derived:
        dya = np.gradient(ya, ts, axis=-2, edge_order=2) if dy is None \
            else samples(dy, "dy", ya.shape, n)
        ddya = np.gradient(dya, ts, axis=-2, edge_order=2) if ddy is None \
            else samples(ddy, "ddy", ya.shape, n)
    if not batch:
        ya, dya, ddya = ya[None], dya[None], ddya[None]
    b = ya.shape[0]
    ts0 = ts - ts[0]
    tr = dmp.transformation
    if dmp.kind == "discrete":
        tau = float(ts0[-1])
        y0, g = ya[:, 0, :], ya[:, -1, :]
        s = np.exp(-dmp.alpha_s / tau * ts0)
        tol = DEGENERATE_TOL * np.maximum(1.0, np.abs(ya).max(axis=1))
        scaled = np.abs(g - y0) > tol
        scale = np.where(scaled, g - y0, 1.0)
        amplitude = np.broadcast_to(dmp.amplitude, (b, n))
    else:
        per = estimate_period(ts, ya) if period is None else positive(period, "period")
        tau = per / (2.0 * math.pi)
        y0 = ya[:, 0, :]
        g = 0.5 * (ya.max(axis=1) + ya.min(axis=1))
        s = np.mod(ts0 / tau, 2.0 * math.pi)
        scaled = np.ones((b, n), dtype=bool)
        amplitude = np.broadcast_to(dmp.amplitude, (b, n))
        scale = amplitude
    # the regression operator depends only on the time grid: keep the last few, so that
    # fitting many demonstrations sampled alike solves one matrix product each
    key = (method, tau, ts0.tobytes())
    seen = key in dmp._cache
    op = cached_operator(dmp._cache, key, method, dmp.forcing_term, s,
                         s if dmp.kind == "discrete" else np.ones(p))
    if derived and not seen:  # first fit on this grid: differentiate, build no operator
        dya = np.gradient(ya, ts, axis=-2, edge_order=2)
        ddya = np.gradient(dya, ts, axis=-2, edge_order=2)
        derived = False
    if derived:
        # W = op (tau^2 D^2 + alpha tau D + alpha beta I) y - alpha beta (op 1) g, with D the
        # (second-order, as numpy.gradient) differentiation matrix of the grid
        dkey = ("derived", key)
        lin = dmp._cache.get(dkey)
        if lin is None:
            d1 = gradient_matrix(ts)
            full = (tau * tau) * (d1 @ d1) + (tr.alpha_z * tau) * d1 \
                + tr.stiffness * scipy.sparse.identity(p, format="csr")
            # full is banded: a sparse product costs O(N P), not O(N P^2)
            folded = np.asarray((full.T @ op.T).T)
            lin = (folded, tr.stiffness * op.sum(axis=1))
            dmp._cache[dkey] = lin
        yflat = np.moveaxis(ya, 1, 0).reshape(p, b * n)
        w = lin[0] @ yflat - np.outer(lin[1], g.reshape(-1))
        w = w / scale.reshape(-1)
    else:
        f = tr.forcing_target(ya, dya, ddya, g[:, None, :], tau)  # (B, P, n)
        rhs = np.moveaxis(f / scale[:, None, :], 1, 0).reshape(p, b * n)
        w = op @ rhs
    weights = np.ascontiguousarray(w.T.reshape(b, n, dmp.n_basis))
    tau_v = float(tau)
    return tuple(
        dmp._copy_with(weights=weights[i], tau=tau_v, demo_start=np.array(y0[i]),
                       demo_goal=np.array(g[i]), amplitude=np.array(amplitude[i]),
                       scaled=np.array(scaled[i]))
        for i in range(b)
    )


def cached_operator(cache: dict[Any, Any], key: Any, method: str, forcing_term: ForcingTerm,
                    s: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The regression operator (N, P) for phases ``s`` and phase factor ``a``, from ``cache``.

    Built and stored under ``key`` when missing; the cache holds at most 8 entries (it is
    cleared when full).
    """
    op = cache.get(key)
    if op is None:
        if method == "lstsq":
            op = lstsq_operator(forcing_term.design_matrix(s))
        else:
            op = lwr_operator(forcing_term.basis(s), a)  # basis (P, N)
        if len(cache) >= 8:
            cache.clear()
        cache[key] = op
    return op


def lwr_operator(psi: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Locally weighted regression, shape (N, P): ``w_i = a^T Phi_i f / a^T Phi_i a``.

    ``psi`` holds the basis functions (P, N) on the grid, ``a`` the phase factor (P,) of
    the forcing term (``s`` discrete, ones rhythmic).
    """
    den = (psi * (a * a)[:, None]).sum(axis=0)
    return np.divide((psi * a[:, None]).T, den[:, None],
                     out=np.zeros((psi.shape[1], psi.shape[0])), where=den[:, None] > 0)


def samples(x: npt.ArrayLike, name: str, shape: tuple[int | None, ...], n: int) -> np.ndarray:
    """Demonstrated samples as floats of ``shape`` (a trailing axis added when ``n == 1``)."""
    a = np.asarray(x, dtype=float) if not isinstance(x, np.ndarray) else x.astype(float)
    if a.ndim == len(shape) - 1 and n == 1:
        a = a[..., None]
    return as_matrix(a, name, shape)


def gradient_matrix(t: np.ndarray) -> scipy.sparse.csr_matrix:
    """Sparse (P, P) matrix of ``numpy.gradient(., t, edge_order=2)`` (second order)."""
    p = t.shape[0]
    h = np.diff(t)
    hl, hr = h[:-1], h[1:]
    rows = np.repeat(np.arange(p), 3)
    cols = np.empty((p, 3), dtype=int)
    vals = np.empty((p, 3))
    cols[1:-1] = np.arange(p - 2)[:, None] + np.arange(3)
    vals[1:-1, 0] = -hr / (hl * (hl + hr))
    vals[1:-1, 1] = (hr - hl) / (hl * hr)
    vals[1:-1, 2] = hl / (hr * (hl + hr))
    d1, d2 = h[0], h[1]
    cols[0] = [0, 1, 2]
    vals[0] = [-(2 * d1 + d2) / (d1 * (d1 + d2)), (d1 + d2) / (d1 * d2), -d1 / (d2 * (d1 + d2))]
    d1, d2 = h[-2], h[-1]
    cols[-1] = [p - 3, p - 2, p - 1]
    vals[-1] = [d2 / (d1 * (d1 + d2)), -(d2 + d1) / (d1 * d2), (2 * d2 + d1) / (d2 * (d1 + d2))]
    return scipy.sparse.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(p, p))


def lstsq_operator(x: np.ndarray) -> np.ndarray:
    """``pinv(x)``, shape (N, P): Cholesky of the normal equations when well conditioned."""
    c, w, info = scipy.linalg.lapack.dposv(x.T @ x, np.ascontiguousarray(x.T))
    if info == 0:
        d = np.abs(np.diag(c))
        if d.min() > 1e-5 * d.max():  # cond(x) below ~1e5: the normal equations lose nothing
            return w
    return np.linalg.pinv(x)
