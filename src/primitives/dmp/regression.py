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

from .._validation import as_matrix, as_times, positive
from ..errors import InvalidParameterError
from .fit_report import FitReport, degenerate_mask, extremes, relative_residual
from .forcing_term import ForcingTerm
from .period import estimate_period
from .position_regression import DEFAULT_RIDGE, shared_position_operator

if TYPE_CHECKING:
    import scipy.sparse

    from .dmp import DMP

__all__ = ["FitMethod", "Method", "cached_operator", "fit_dmp", "gradient_matrix",
           "lstsq_operator", "lwr_operator"]

Method = Literal["lstsq", "lwr"]
#: The methods of :meth:`DMP.fit`: ``"auto"`` is ``"positions"`` for a discrete DMP fitted
#: from positions alone, else ``"lstsq"``.
FitMethod = Literal["auto", "positions", "lstsq", "lwr"]
METHODS = ("auto", "positions", "lstsq", "lwr")


def fit_dmp(dmp: DMP, t: npt.ArrayLike, y: npt.ArrayLike, dy: npt.ArrayLike | None,
            ddy: npt.ArrayLike | None, method: str, period: float | None, batch: bool,
            ridge: float | None = None, scale_forcing: bool = True) -> tuple[DMP, ...]:
    """Fit ``dmp`` to one (``batch=False``) or ``B`` demonstrations; see :meth:`DMP.fit`."""
    if method not in METHODS:
        raise InvalidParameterError(f"method must be one of {list(METHODS)}; got {method!r}")
    ts = as_times(t, "t", min_len=3)
    p, n = ts.shape[0], dmp.n_dims
    if ridge is not None:
        ridge = float(ridge)
        if not (np.isfinite(ridge) and ridge >= 0.0):
            raise InvalidParameterError(f"ridge must be a finite number >= 0; got {ridge!r}")
    given = dy is not None or ddy is not None
    if method == "auto":
        method = "positions" if dmp.kind == "discrete" and not given else "lstsq"
    if method == "positions" and (dmp.kind != "discrete" or given):
        raise InvalidParameterError(
            "method='positions' fits a discrete DMP from positions only (no dy, ddy)")
    if method in ("lstsq", "positions") and p < dmp.n_basis:
        raise InvalidParameterError(
            f"y needs at least n_basis = {dmp.n_basis} samples for method={method!r}; got {p} "
            "(use fewer basis functions or method='lwr')"
        )
    shape = (None, p, n) if batch else (p, n)
    ya = samples(y, "y", shape, n)
    if not batch:
        ya = ya[None]
    if method == "positions":
        return _fit_positions(dmp, ts, ya, DEFAULT_RIDGE if ridge is None else ridge,
                              scale_forcing)
    derived = not given and ridge is None  # the whole fit is then linear in y: one product
    dya = ddya = ya
    if not derived:
        dya = np.gradient(ya, ts, axis=-2, edge_order=2) if dy is None \
            else samples(dy, "dy", shape, n).reshape(ya.shape)
        ddya = np.gradient(dya, ts, axis=-2, edge_order=2) if ddy is None \
            else samples(ddy, "ddy", shape, n).reshape(ya.shape)
    b = ya.shape[0]
    ts0 = ts - ts[0]
    tr = dmp.transformation
    if dmp.kind == "discrete":
        tau = float(ts0[-1])
        y0, g = ya[:, 0, :], ya[:, -1, :]
        s = np.exp(-dmp.alpha_s / tau * ts0)
        scaled = degenerate_mask(ya, y0, g) & scale_forcing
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
    a = s if dmp.kind == "discrete" else np.ones(p)
    key = (method, tau, ridge, ts0.tobytes())
    seen = key in dmp._cache
    op = cached_operator(dmp._cache, key, method, dmp.forcing_term, s, a, ridge)
    xkey = ("design", key)
    x = dmp._cache.get(xkey)
    if x is None:
        x = dmp.forcing_term.design_matrix(s)  # the forcing model, whatever the method
        dmp._cache[xkey] = x
    if derived and not seen:  # first fit on this grid: differentiate, build no operator
        dya = np.gradient(ya, ts, axis=-2, edge_order=2)
        ddya = np.gradient(dya, ts, axis=-2, edge_order=2)
        derived = False
    f = None
    if derived:
        # W = op (tau^2 D^2 + alpha tau D + alpha beta I) y - alpha beta (op 1) g, with D the
        # (second-order, as numpy.gradient) differentiation matrix of the grid
        dkey = ("derived", key)
        lin = dmp._cache.get(dkey)
        if lin is None:
            import scipy.sparse  # not with the package: the fit from positions needs no SciPy

            d1 = gradient_matrix(ts)
            full = (tau * tau) * (d1 @ d1) + (tr.alpha_z * tau) * d1 \
                + tr.stiffness * scipy.sparse.identity(p, format="csr")
            # full is banded: a sparse product costs O(N P), not O(N P^2)
            folded = np.asarray((full.T @ op.T).T)
            lin = (folded, tr.stiffness * op.sum(axis=1), full)
            dmp._cache[dkey] = lin
        yflat = np.moveaxis(ya, 1, 0).reshape(p, b * n)
        w = lin[0] @ yflat - np.outer(lin[1], g.reshape(-1))
        rhs = (np.asarray(lin[2] @ yflat) - tr.stiffness * g.reshape(-1)) / scale.reshape(-1)
        w = w / scale.reshape(-1)
    else:
        f = tr.forcing_target(ya, dya, ddya, g[:, None, :], tau)  # (B, P, n)
        rhs = np.moveaxis(f / scale[:, None, :], 1, 0).reshape(p, b * n)
        w = op @ rhs
    # residual of the forcing regression, as a shift of the attractor [units of y]
    res = ((x @ w - rhs) * scale.reshape(-1)) / tr.stiffness
    rms = np.sqrt(np.mean(res * res, axis=0)).reshape(b, n)
    weights = np.ascontiguousarray(w.T.reshape(b, n, dmp.n_basis))
    cond = dmp._cache.get(("condition", key))
    if cond is None:
        cond = condition_estimate(x, ridge)
        dmp._cache[("condition", key)] = cond
    return _finish(dmp, weights, float(tau), y0, g, amplitude, scaled, ya, rms, cond,
                   0.0 if ridge is None else ridge, method)


def _fit_positions(dmp: DMP, ts: np.ndarray, ya: np.ndarray, ridge: float,
                   scale_forcing: bool = True) -> tuple[DMP, ...]:
    """The fit from positions alone: see ``primitives.dmp.position_regression``."""
    b, p, n = ya.shape
    ts0 = ts - ts[0]
    tau = float(ts0[-1])
    ops = shared_position_operator(dmp.forcing_term, dmp.transformation, dmp.alpha_s, ts0,
                                   ridge)
    op, resp, free_start, free_goal, cond = ops
    y0, g = ya[:, 0, :], ya[:, -1, :]
    ext = extremes(ya)
    scaled = degenerate_mask(ya, y0, g, ext) & scale_forcing
    scale = np.where(scaled, g - y0, 1.0)                          # (B, n)
    if b == 1:  # the same products in two dimensions (broadcasting three costs more)
        free = (free_start[:, None] * y0[0] + free_goal[:, None] * g[0])[None]
    else:
        free = free_start[None, :, None] * y0[:, None, :] \
            + free_goal[None, :, None] * g[:, None, :]
    rhs = ((ya - free) / scale[:, None, :]).transpose(1, 0, 2).reshape(p, b * n)
    w = op @ rhs                                                    # (N, B n)
    res = (resp @ w - rhs) * scale.reshape(-1)
    rms = np.sqrt(np.add.reduce(res * res, axis=0) / p).reshape(b, n)  # np.mean, bit for bit
    weights = np.ascontiguousarray(w.T.reshape(b, n, dmp.n_basis))
    return _finish(dmp, weights, tau, y0, g, dmp.amplitude, scaled, ya, rms, cond, ridge,
                   "positions", stacklevel=6, ext=ext)


def _finish(dmp: DMP, weights: np.ndarray, tau: float, y0: np.ndarray, g: np.ndarray,
            amplitude: np.ndarray, scaled: np.ndarray, ya: np.ndarray, rms: np.ndarray,
            cond: float, ridge: float, method: str, stacklevel: int = 5,
            ext: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[DMP, ...]:
    """The fitted DMPs, each with its :class:`FitReport`; warns once for the batch.

    ``amplitude`` is (B, n), or (n,) when it is the same for every demonstration.
    """
    out = []
    reports = []
    rel = relative_residual(rms, ya, ext)
    for i in range(weights.shape[0]):
        amp = amplitude if amplitude.ndim == 1 else amplitude[i]  # (n,): one for all
        d = dmp._copy_with(weights=weights[i], tau=tau, demo_start=np.array(y0[i]),
                           demo_goal=np.array(g[i]), amplitude=np.array(amp),
                           scaled=np.array(scaled[i]))
        rep = FitReport(rms[i], rel[i], cond, ridge, method, rms[i][None])
        object.__setattr__(d, "_fit_report", rep)
        out.append(d)
        reports.append(rep)
    worst = 0 if len(reports) == 1 else int(np.argmax(rel.max(axis=1)))
    reports[worst].warn(stacklevel=stacklevel)
    return tuple(out)


def condition_estimate(x: np.ndarray, ridge: float | None) -> float:
    """Condition number of ``x^T x`` (plus the relative ridge), estimated from Cholesky."""
    gram = x.T @ x
    if ridge:
        gram[np.diag_indices_from(gram)] += ridge * float(np.trace(gram)) / gram.shape[0]
    try:
        c = np.linalg.cholesky(gram)
    except np.linalg.LinAlgError:
        return math.inf
    d = np.abs(np.diag(c))
    return math.inf if d.min() == 0.0 else float((d.max() / d.min()) ** 2)


def cached_operator(cache: dict[Any, Any], key: Any, method: str, forcing_term: ForcingTerm,
                    s: np.ndarray, a: np.ndarray, ridge: float | None = None) -> np.ndarray:
    """The regression operator (N, P) for phases ``s`` and phase factor ``a``, from ``cache``.

    Built and stored under ``key`` when missing; the cache holds at most 8 entries (it is
    cleared when full).
    """
    op = cache.get(key)
    if op is None:
        if method == "lstsq":
            op = lstsq_operator(forcing_term.design_matrix(s), ridge)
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
    import scipy.sparse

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


def lstsq_operator(x: np.ndarray, ridge: float | None = None) -> np.ndarray:
    """``pinv(x)``, shape (N, P): Cholesky of the normal equations when well conditioned.

    With a ``ridge`` ``rho``, ``(x^T x + lambda I)^-1 x^T`` with ``lambda = rho tr(x^T x) / N``.
    """
    import scipy.linalg.lapack  # ~0.4 s cold: only for method="lstsq"

    gram = x.T @ x
    if ridge:
        gram[np.diag_indices_from(gram)] += ridge * float(np.trace(gram)) / gram.shape[0]
        return np.linalg.solve(gram, x.T)
    c, w, info = scipy.linalg.lapack.dposv(gram, np.ascontiguousarray(x.T))
    if info == 0:
        d = np.abs(np.diag(c))
        if d.min() > 1e-5 * d.max():  # cond(x) below ~1e5: the normal equations lose nothing
            return w
    return np.linalg.pinv(x)
