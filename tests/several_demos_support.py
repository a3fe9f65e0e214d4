"""The eight noisy, irregularly sampled via-point reaches of the several-demonstrations example."""

from __future__ import annotations

import numpy as np

import primitives as pm


def via_point_demos() -> tuple[list[tuple[np.ndarray, np.ndarray]], list[np.ndarray]]:
    """Return the demonstrations ``(t, y)`` and their via-points, drawn as the docs draw them."""
    rng = np.random.default_rng(0)
    demos, vias = [], []
    for _k in range(8):
        T = 1.0 + 0.1 * rng.standard_normal()
        t = np.sort(rng.uniform(0, T, 300))
        t[0], t[-1] = 0.0, T
        via = np.array([0.5, 0.8 + 0.1 * rng.standard_normal()])
        vias.append(via)
        y = (pm.eda.Submovement(start=[0, 0], goal=via, duration=T / 2).position(t)
             + pm.eda.Submovement(start=[0, 0], goal=[1, 0] - via, duration=T / 2,
                                  t0=T / 2).position(t))
        demos.append((t, y + 1e-3 * rng.standard_normal(y.shape)))
    return demos, vias
