"""Preparing recordings: resampling onto a grid and trimming the rest at both ends."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from .._validation import as_times, positive
from ..errors import InvalidParameterError
from .demonstration import Demonstration, DemonstrationLike, as_demonstrations

__all__ = ["resample", "trim_rest", "speed", "stack"]

_METHODS = ("linear", "cubic")


def _interp(t: np.ndarray, y: np.ndarray, ts: np.ndarray, method: str) -> np.ndarray:
    if method == "linear":
        return np.column_stack([np.interp(ts, t, y[:, j]) for j in range(y.shape[1])])
    from scipy.interpolate import CubicSpline

    return np.asarray(CubicSpline(t, y, axis=0, bc_type="natural")(np.clip(ts, t[0], t[-1])))


def resample(demo: DemonstrationLike, times: npt.ArrayLike | None = None, *,
             n_samples: int | None = None, method: str = "linear") -> Demonstration:
    """Interpolate a demonstration onto a time grid.

    Parameters
    ----------
    demo : Demonstration or (t, y) pair
    times : array_like, shape (k,), optional
        The new, strictly increasing time stamps [s], inside the recording's span (values
        outside are held at the end positions).
    n_samples : int, optional
        Instead of ``times``: that many evenly spaced samples over the recording's span
        (the median sampling interval's worth by default).
    method : {"linear", "cubic"}
        Piecewise-linear interpolation (never overshoots; the default) or a natural cubic
        spline through the samples (smooth, but it follows sensor noise).

    Returns
    -------
    Demonstration
        On the new grid; measured velocities and accelerations are interpolated likewise.
    """
    d = as_demonstrations([demo], "demo")[0]
    if method not in _METHODS:
        raise InvalidParameterError(f"method must be one of {list(_METHODS)}; got {method!r}")
    if times is not None and n_samples is not None:
        raise InvalidParameterError("give times or n_samples, not both")
    if times is None:
        if n_samples is None:
            n_samples = int(round(d.duration / float(np.median(np.diff(d.times))))) + 1
        if isinstance(n_samples, bool) or int(n_samples) != n_samples or n_samples < 2:
            raise InvalidParameterError(f"n_samples must be an integer >= 2; got {n_samples!r}")
        ts = np.linspace(d.times[0], d.times[-1], int(n_samples))
    else:
        ts = as_times(times, "times", min_len=2)

    def on_grid(y: np.ndarray | None) -> np.ndarray | None:
        return None if y is None else _interp(d.times, y, ts, method)

    return Demonstration(ts, _interp(d.times, d.positions, ts, method), on_grid(d.velocities),
                         on_grid(d.accelerations), d.name)


def speed(demo: DemonstrationLike, window: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Speed of a demonstration, estimated so that sensor noise does not dominate it.

    The positions are interpolated onto an even grid at the median sampling interval and
    differentiated by a Savitzky-Golay filter (local quadratic fits over ``window`` seconds),
    which averages the noise out instead of amplifying it as a finite difference would.

    Parameters
    ----------
    demo : Demonstration or (t, y) pair
    window : float, optional
        Length of the local fits [s]; 5 % of the duration by default.

    Returns
    -------
    times : ndarray, shape (k,)
        The even grid [s].
    speed : ndarray, shape (k,)
        Norm of the velocity on it [unit of the positions / s].
    """
    ts, _, s = _smoothed(as_demonstrations([demo], "demo")[0], window)
    return ts, s


def _smoothed(d: Demonstration, window: float | None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from scipy.signal import savgol_filter

    dt = float(np.median(np.diff(d.times)))
    k = int(min(max(round(d.duration / dt) + 1, 5), 200_000))
    ts = np.linspace(d.times[0], d.times[-1], k)
    h = ts[1] - ts[0]
    w = 0.05 * d.duration if window is None else positive(window, "window")
    n = int(round(w / h)) | 1  # an odd number of samples
    n = max(5, min(n, k if k % 2 else k - 1))
    y = _interp(d.times, d.positions, ts, "linear")
    order = min(2, n - 1)
    ys = savgol_filter(y, n, order, axis=0, mode="interp")
    v = savgol_filter(y, n, order, deriv=1, delta=h, axis=0, mode="interp")
    return ts, ys, np.linalg.norm(v, axis=1)


def trim_rest(demo: DemonstrationLike, threshold: float = 0.05, *, window: float | None = None,
              margin: float = 0.0) -> Demonstration:
    """Cut the rest at the start and at the end of a demonstration.

    The movement is taken to last while the speed (see :func:`speed`, which is robust to
    noise) exceeds ``threshold * E / T``, where ``E`` is the movement's own excursion (the
    diagonal of the box its positions span) and ``T`` its duration: the threshold is a fraction
    of the mean speed the movement would need to cover its extent, so it does not depend on
    units or on how fast the demonstrator was.

    Parameters
    ----------
    demo : Demonstration or (t, y) pair
    threshold : float
        The fraction, > 0 (0.05 by default).
    window : float, optional
        The speed estimate's smoothing window [s] (5 % of the duration by default).
    margin : float
        Rest [s] kept before the first and after the last moving instant.

    Returns
    -------
    Demonstration
        The original samples within the moving span (at least 2), original time stamps; use
        ``.retimed(0.0)`` to start it at zero.

    Raises
    ------
    InvalidParameterError
        The demonstration never moves faster than the threshold.
    """
    d = as_demonstrations([demo], "demo")[0]
    positive(threshold, "threshold")
    positive(margin, "margin", allow_zero=True)
    ts, ys, s = _smoothed(d, window)
    limit = threshold * d.excursion() / d.duration
    # Anchor at instants that surely belong to the movement (10 % of the excursion away from
    # where it rests), then walk outwards while the speed stays above the limit: speed spikes
    # of sensor noise during the rest are never reached.
    away0 = np.flatnonzero(np.linalg.norm(ys - ys[0], axis=1) > 0.1 * d.excursion())
    away1 = np.flatnonzero(np.linalg.norm(ys - ys[-1], axis=1) > 0.1 * d.excursion())
    slow = s <= limit
    if limit == 0.0 or away0.size == 0 or away1.size == 0 or np.all(slow):
        raise InvalidParameterError(
            f"{d.name or 'the demonstration'} never moves faster than threshold * excursion / "
            f"duration = {limit:.3g}; nothing to keep")
    before = np.flatnonzero(slow[: away0[0]])
    after = np.flatnonzero(slow[away1[-1]:])
    moving = np.array([before[-1] + 1 if before.size else 0,
                       away1[-1] + after[0] - 1 if after.size else ts.shape[0] - 1])
    t0, t1 = ts[moving[0]] - margin, ts[moving[-1]] + margin
    i0 = max(int(np.searchsorted(d.times, t0, side="right")) - 1, 0)
    i1 = min(int(np.searchsorted(d.times, t1, side="left")), d.n_samples - 1)
    if i1 - i0 < 1:
        i0, i1 = max(i1 - 1, 0), max(i1, 1)
    return d.select(slice(i0, i1 + 1))


def stack(demos: Iterable[DemonstrationLike] | Demonstration, n_samples: int = 100,
          method: str = "linear") -> tuple[np.ndarray, np.ndarray]:
    """Resample every demonstration onto one normalised-time grid and stack them.

    Parameters
    ----------
    demos : sequence of Demonstration or (t, y) pairs
    n_samples : int
        Grid size, >= 2.
    method : {"linear", "cubic"}
        See :func:`resample`.

    Returns
    -------
    phase : ndarray, shape (n_samples,)
        The grid, evenly spaced on [0, 1].
    positions : ndarray, shape (k, n_samples, n)
        Demonstration ``i`` at phase ``s`` is ``positions[i]``.
    """
    ds = as_demonstrations(demos)
    if isinstance(n_samples, bool) or not isinstance(n_samples, int | np.integer) \
            or n_samples < 2:
        raise InvalidParameterError(f"n_samples must be an integer >= 2; got {n_samples!r}")
    s = np.linspace(0.0, 1.0, int(n_samples))
    out = np.stack([resample(d.normalized(), s, method=method).positions for d in ds])
    return s, out
