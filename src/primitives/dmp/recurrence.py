"""The exact recurrence ``x[k+1] = Phi x[k] + w[k]`` of a rollout with a goal filter.

(Rollouts without a filter run the same recurrence on their input directly, in
:meth:`TransformationSystem.propagate`.)

A DMP's transformation system has two states per dimension, so every state component obeys the
same scalar second-order recurrence (Cayley-Hamilton),
``x[j+2] + a1 x[j+1] + a2 x[j] = w[j+1] + (Phi + a1 I) w[j]``, run in compiled code by
``scipy.signal.lfilter``. Its coefficients come from the closed-form eigenvalues
``exp(lambda h)`` of the continuous system when known: computed from ``Phi``'s trace and
determinant they lose digits near 1 (with ``alpha_z = 10``, ``beta_z = 1`` and 1 ms steps,
5e-12 relative error instead of 1e-14).

``scipy.signal`` is imported on the first rollout, not with the package: it costs about 0.6 s
cold (it pulls in ``scipy.stats``). A NumPy closed form (cascaded first-order sections, one
``cumsum`` each) avoided the import but was 2-3x slower for 7 dimensions and 10 000 steps
(about 15 passes over the data against ``lfilter``'s one), so the filter stays.
"""

from __future__ import annotations

import numpy as np

__all__ = ["linear_recurrence"]


def linear_recurrence(phi: np.ndarray, x0: np.ndarray, w: np.ndarray,
                      poles: tuple[complex, complex] | None = None) -> np.ndarray:
    """States of ``x[k+1] = phi x[k] + w[k]``, ``k = 0..K-1``, for a 2-state system.

    Parameters
    ----------
    phi : ndarray, shape (2, 2)
        The step matrix.
    x0 : ndarray, shape (2, n)
        The initial state (one column per dimension).
    w : ndarray, shape (2, n, K)
        The input of each step (time last).
    poles : (complex, complex), optional
        The eigenvalues of ``phi`` in closed form (more accurate coefficients).

    Returns
    -------
    ndarray, shape (2, n, K + 1)
        ``x[0..K]`` (time last).
    """
    from scipy.signal import lfilter  # ~0.6 s cold: on the first rollout, not at import

    _, n, k = w.shape
    x = np.empty((2, n, k + 1))
    x[:, :, 0] = x0
    if k == 0:
        return x
    x[:, :, 1] = phi @ x0 + w[:, :, 0]
    if k == 1:
        return x
    if poles is None:
        a1 = -float(phi[0, 0] + phi[1, 1])
        a2 = float(phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0])
    else:
        a1 = -float((poles[0] + poles[1]).real)
        a2 = float((poles[0] * poles[1]).real)
    q = phi + a1 * np.eye(2)
    den = np.array([1.0, a1, a2])
    num = np.array([1.0])
    for c in range(2):
        r = w[c, :, 1:] + q[c, 0] * w[0, :, :-1] + q[c, 1] * w[1, :, :-1]  # (n, K - 1)
        x1, x0c = x[c, :, 1], x[c, :, 0]
        zi2 = np.empty((n, 2))
        zi2[:, 0] = -a1 * x1 - a2 * x0c
        zi2[:, 1] = -a2 * x1
        x[c, :, 2:], _ = lfilter(num, den, r, axis=-1, zi=zi2)
    return x
