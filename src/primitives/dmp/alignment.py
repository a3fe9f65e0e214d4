"""Temporal alignment of demonstrations by dynamic time warping (DTW).

Demonstrations of one skill often differ in their timing profile (one hesitates early,
another late), not only in duration. :func:`align_to_reference` re-times each of them onto
a reference's timing: DTW finds the monotone matching of samples that minimises the summed
distance between matched positions, and each demonstration's normalised time stamps are
replaced by the reference's normalised times they match (averaged where one sample matches
several). The recorded positions are unchanged.
"""

from __future__ import annotations

import numpy as np

__all__ = ["align_to_reference", "dtw_path"]

#: Demonstrations are compared on at most this many samples (DTW costs O(P^2)).
MAX_DTW_SAMPLES = 300


def dtw_path(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The optimal DTW matching of ``a`` (P, n) and ``b`` (Q, n): index pairs ``(i, j)``.

    Squared Euclidean distances, steps (1, 0), (0, 1), (1, 1). Each row of the cumulative
    cost is computed in one vectorised pass: with ``t_j = c_ij + min(D_{i-1,j-1},
    D_{i-1,j})`` and ``C`` the running sum of row ``i`` of the cost,
    ``D_ij = C_j + min_{k <= j} (t_k - C_k)``.
    """
    c = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1)
    p, q = c.shape
    d = np.empty((p, q))
    d[0] = np.cumsum(c[0])
    for i in range(1, p):
        prev = d[i - 1]
        diag = np.concatenate(([np.inf], prev[:-1]))
        t = c[i] + np.minimum(diag, prev)
        cs = np.cumsum(c[i])
        d[i] = cs + np.minimum.accumulate(t - cs)
    i, j = p - 1, q - 1
    path = [(i, j)]
    while i > 0 or j > 0:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            k = int(np.argmin((d[i - 1, j - 1], d[i - 1, j], d[i, j - 1])))
            i, j = (i - 1, j - 1) if k == 0 else (i - 1, j) if k == 1 else (i, j - 1)
        path.append((i, j))
    arr = np.array(path[::-1])
    return arr[:, 0], arr[:, 1]


def _on_grid(u: np.ndarray, y: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    grid = np.linspace(0.0, 1.0, min(m, u.shape[0]))
    return grid, np.column_stack([np.interp(grid, u, y[:, j]) for j in range(y.shape[1])])


def align_to_reference(phases: list[np.ndarray], positions: list[np.ndarray],
                       reference: int | None = None) -> list[np.ndarray]:
    """New normalised time stamps for each demonstration, on the reference's timing.

    Parameters
    ----------
    phases : list of ndarray, shape (P_k,)
        Each demonstration's normalised time stamps in [0, 1] (strictly increasing).
    positions : list of ndarray, shape (P_k, n)
    reference : int, optional
        Index of the reference; by default the demonstration whose summed DTW distance to
        the others is smallest is not searched for (that costs B^2 alignments): the one of
        median duration-normalised path length is used.

    Returns
    -------
    list of ndarray, shape (P_k,)
        Strictly increasing, from 0 to 1; the reference's are its own.
    """
    if reference is None:
        length = [float(np.sum(np.linalg.norm(np.diff(y, axis=0), axis=1))) for y in positions]
        reference = int(np.argsort(length)[len(length) // 2])
    gr, yr = _on_grid(phases[reference], positions[reference], MAX_DTW_SAMPLES)
    out = []
    for k, (u, y) in enumerate(zip(phases, positions, strict=True)):
        if k == reference:
            out.append(u)
            continue
        gk, yk = _on_grid(u, y, MAX_DTW_SAMPLES)
        i, j = dtw_path(yr, yk)
        # the reference time matched to each of this demonstration's grid points (mean)
        sums = np.bincount(j, weights=gr[i], minlength=gk.shape[0])
        counts = np.bincount(j, minlength=gk.shape[0])
        warp = sums / counts
        new = np.interp(u, gk, warp)
        new = np.maximum.accumulate(new)
        # keep the stamps strictly increasing (ties where many samples match one)
        new = new + 1e-9 * np.arange(new.shape[0])
        new = (new - new[0]) / (new[-1] - new[0])
        out.append(new)
    return out
