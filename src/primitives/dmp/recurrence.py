"""The exact recurrence of a rollout, ``x[k+1] = Phi x[k] + w[k]``, in whole-array NumPy.

A DMP's transformation system has two states per dimension, so every state component obeys the
same scalar second-order recurrence (Cayley-Hamilton), whose characteristic polynomial
``z^2 + a1 z + a2`` has the eigenvalues ``p1, p2`` of ``Phi``. It is solved as a cascade of two
first-order recurrences ``z[j] = p z[j-1] + r[j]``, each in closed form,
``z[j] = p^j (z[0] + sum_i p^-i r[i])``, i.e. one ``cumsum``, in blocks short enough that
``|p|^-j`` stays below 1e50. No partial fractions are needed, so the critically damped case (a
double eigenvalue, the DMP default) is no special case; complex eigenvalues (underdamped gains)
run in complex arithmetic. The rounding error is that of the step-by-step recursion
(``eps |r| / (1 - |p|)``).

This replaces ``scipy.signal.lfilter``: importing ``scipy.signal`` costs about 0.6 s cold (it
pulls in ``scipy.stats``), more than a hundred rollouts. Measured for 7 dimensions and 3000
steps on one core: 0.15 ms here against 0.9 ms for the two ``lfilter`` passes with their set-up.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["linear_recurrence", "first_order_recurrence"]

#: Largest ``|p|^-j`` inside a block of the closed form (its products stay far from overflow).
_LOG_GROWTH = math.log(1e50)


def first_order_recurrence(p: complex, z0: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``z[j] = p z[j-1] + r[j-1]`` for ``j = 1..M``: returns ``z[1..M]``, shape (M, d).

    Parameters
    ----------
    p : float or complex
        The pole, ``0 < |p| < 1`` (smaller values work, in shorter blocks).
    z0 : ndarray, shape (d,)
        The value before the first step.
    r : ndarray, shape (M, d)
        The inputs.
    """
    m = r.shape[0]
    mag = abs(p)
    if m == 0:
        return np.empty((0,) + r.shape[1:], dtype=np.result_type(r, p))
    if mag == 0.0:
        return r.astype(np.result_type(r, p), copy=True)
    decay = -math.log(mag)
    block = m if decay <= 0.0 else max(1, min(m, int(_LOG_GROWTH / decay)))
    j = np.arange(1, block + 1, dtype=float)
    up = np.power(p, j)[:, None]  # p^j
    down = np.power(p, -j)[:, None]  # p^-j (not (1/p)^j: its rounding grows with j)
    out = np.empty(r.shape, dtype=np.result_type(r, up))
    z = z0
    for i in range(0, m, block):
        rb = r[i:i + block]
        n = rb.shape[0]
        s = np.cumsum(rb * down[:n], axis=0)
        s += z
        np.multiply(s, up[:n], out=out[i:i + n])
        z = out[i + n - 1]
    return out


def linear_recurrence(phi: np.ndarray, x0: np.ndarray, w: np.ndarray,
                      poles: tuple[complex, complex] | None = None) -> np.ndarray:
    """States of ``x[k+1] = phi x[k] + w[k]``, ``k = 0..K-1``, for a 2-state system.

    Parameters
    ----------
    phi : ndarray, shape (2, 2)
        The step matrix.
    x0 : ndarray, shape (2, n)
        The initial state (one column per dimension).
    w : ndarray, shape (K, 2, n)
        The input of each step.
    poles : (complex, complex), optional
        The eigenvalues of ``phi``, ``exp(lambda h)``, when known in closed form. Roots of
        ``phi``'s characteristic polynomial lose digits near 1 (``1 + a1 + a2`` cancels):
        with gains ``alpha_z = 10``, ``beta_z = 1`` and 1 ms steps, 5e-12 relative against
        1e-15 from closed-form poles.

    Returns
    -------
    ndarray, shape (K + 1, 2, n)
        ``x[0..K]``.
    """
    k, _, n = w.shape
    x = np.empty((k + 1, 2, n))
    x[0] = x0
    if k == 0:
        return x
    x[1] = phi @ x0 + w[0]
    if k == 1:
        return x
    p1c, p2 = _poles(phi) if poles is None else poles
    # every component: x[j+2] + a1 x[j+1] + a2 x[j] = w[j+1] + (phi + a1 I) w[j]
    a1 = -float((p1c + p2).real)
    q = phi + a1 * np.eye(2)
    r = np.empty((k - 1, 2, n))
    r[:, 0] = w[1:, 0] + q[0, 0] * w[:-1, 0] + q[0, 1] * w[:-1, 1]
    r[:, 1] = w[1:, 1] + q[1, 0] * w[:-1, 0] + q[1, 1] * w[:-1, 1]
    # s[j] = x[j] - p2 x[j-1] obeys s[j] = p1 s[j-1] + r[j]; then x[j] = p2 x[j-1] + s[j]
    rr = r.reshape(k - 1, 2 * n)
    s1 = (x[1] - p2 * x[0]).reshape(2 * n)
    s = first_order_recurrence(p1c, s1, rr)
    xs = first_order_recurrence(p2, x[1].reshape(2 * n), s)
    x[2:] = (xs.real if np.iscomplexobj(xs) else xs).reshape(k - 1, 2, n)
    return x


def _poles(phi: np.ndarray) -> tuple[complex, complex]:
    """The eigenvalues of a 2x2 matrix from its trace and determinant."""
    a1 = -float(phi[0, 0] + phi[1, 1])
    a2 = float(phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0])
    mid = -0.5 * a1
    disc = mid * mid - a2
    if disc < 0.0:
        p = complex(mid, math.sqrt(-disc))
        return p, p.conjugate()
    root = math.sqrt(disc)
    # the larger root from the sum, the smaller from the product (no cancellation)
    p1 = mid + math.copysign(root, mid)
    return p1, (a2 / p1 if p1 != 0.0 else mid - math.copysign(root, mid))
