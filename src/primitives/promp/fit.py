r"""Learning a ProMP from demonstrations of different durations and irregular time stamps.

Each demonstration is put on its own phase ``s = (t - t_0) / T_k`` (so durations and sampling
times may differ), its weights are found by ridge regression,

.. math:: W_k = (\Phi_k^T \Phi_k + \lambda I)^{-1} \Phi_k^T Y_k, \qquad
          \lambda = \text{ridge} \cdot \operatorname{tr}(\Phi_k^T \Phi_k) / K,

and the weight distribution is their sample mean and (regularised) covariance,

.. math:: \mu_w = \frac 1N \sum_k w_k, \qquad
          \Sigma_w = \frac 1{N-1} \sum_k (w_k - \mu_w)(w_k - \mu_w)^T + \epsilon I,
          \qquad \epsilon = \text{regularization} \cdot \operatorname{tr}(\Sigma_w) / (DK)

(Paraschos et al. 2018, Sec. 3.1). ``method="em"`` refines this by expectation-maximisation
of the hierarchical model ``y_k = Phi_k w_k + noise``, ``w_k ~ N(mu_w, Sigma_w)``, which weighs
each demonstration by how well its samples determine its weights (Lazaric and Ghavamzadeh
2010; Gomez-Gonzalez et al. 2016).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import numpy as np

from .._validation import integer, positive
from ..demonstrations import DemonstrationLike, as_demonstrations
from ..errors import InvalidParameterError

if TYPE_CHECKING:
    from .promp import ProMP

__all__ = ["fit"]


def fit(promp: ProMP, demos: Iterable[DemonstrationLike], *, method: str = "ridge",
        ridge: float = 1e-8, regularization: float = 1e-6, iterations: int = 30,
        tol: float = 1e-6) -> ProMP:
    """Learn the weight distribution from demonstrations, keeping the ProMP's basis.

    Parameters
    ----------
    promp : ProMP
        Gives the basis and the number of dimensions.
    demos : sequence of Demonstration or (t, y) pairs
        ``t`` shape (m_k,) [s], ``y`` shape (m_k, D); each its own duration and time stamps
        (at least 2 samples, more than the basis size is advisable). One demonstration gives a
        mean and only the regularisation as covariance.
    method : {"ridge", "em"}
        Ridge regression per demonstration then sample statistics, or EM from there.
    ridge : float
        Relative ridge ``lambda`` (see the module's equations), >= 0. With 0, plain least
        squares: the minimum-norm weights where the features are linearly dependent (a
        normalised basis sums to one, so with an offset the constant is there twice).
    regularization : float
        Relative diagonal added to the weight covariance, >= 0; a floor of ``1e-12`` times the
        squared scale of the weights keeps it positive definite when all demonstrations agree.
    iterations, tol : int, float
        EM only: the most iterations, and the relative change of ``mu_w`` that stops them.

    Returns
    -------
    ProMP
        With the duration set to the mean of the demonstrations' durations and the noise to the
        residual variance per dimension.
    """
    if method not in ("ridge", "em"):
        raise InvalidParameterError(f"method must be one of ['ridge', 'em']; got {method!r}")
    positive(ridge, "ridge", allow_zero=True)
    positive(regularization, "regularization", allow_zero=True)
    integer(iterations, "iterations", minimum=1)
    positive(tol, "tol", allow_zero=True)
    ds = as_demonstrations(demos, "demos", n_dims=promp.n_dims)
    basis, D = promp.basis, promp.n_dims
    K = basis.size
    Phis, Ys, W = [], [], []
    for d in ds:
        Phi = basis.features(d.phase)
        if ridge > 0.0:
            A = Phi.T @ Phi
            lam = ridge * np.trace(A) / K
            w = np.linalg.solve(A + lam * np.eye(K), Phi.T @ d.positions)
        else:  # plain least squares: the minimum-norm weights where the features are dependent
            w = np.linalg.lstsq(Phi, d.positions, rcond=None)[0]  # (normalised basis + offset)
        W.append(w.T.ravel())
        Phis.append(Phi)
        Ys.append(d.positions)
    Wm = np.asarray(W)  # (N, D K), dimension-major
    mu = Wm.mean(axis=0)
    n = D * K
    cov = np.cov(Wm, rowvar=False).reshape(n, n) if len(ds) > 1 else np.zeros((n, n))
    floor = 1e-12 * max(float(np.mean(mu**2)), 1e-12)

    def regularised(c: np.ndarray) -> np.ndarray:
        c = 0.5 * (c + c.T)
        return c + (regularization * np.trace(c) / (D * K) + floor) * np.eye(D * K)

    cov = regularised(cov)
    noise = _residual_variance(Phis, Ys, Wm.reshape(len(ds), D, K))
    if method == "em":
        mu, cov, noise = _em(Phis, Ys, mu, cov, noise, regularised, iterations, tol)
    duration = float(np.mean([d.duration for d in ds]))
    return promp._replace(mean=mu, covariance=cov, noise=noise, duration=duration)


def _residual_variance(Phis: list[np.ndarray], Ys: list[np.ndarray], W: np.ndarray
                       ) -> np.ndarray:
    sq = sum(((Y - Phi @ Wk.T) ** 2).sum(axis=0) for Phi, Y, Wk in zip(Phis, Ys, W))
    return np.asarray(sq, dtype=float) / sum(Y.shape[0] for Y in Ys)


def _em(Phis: list[np.ndarray], Ys: list[np.ndarray], mu: np.ndarray, cov: np.ndarray,
        noise: np.ndarray, regularised: Callable[[np.ndarray], np.ndarray],
        iterations: int, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    D = Ys[0].shape[1]
    K = Phis[0].shape[1]
    n_total = sum(Y.shape[0] for Y in Ys)
    floor = 1e-12 * max(float(np.max(noise)), 1e-12) + 1e-18
    for _ in range(int(iterations)):
        r = np.maximum(noise, floor)
        P0 = np.linalg.inv(cov)
        P0mu = P0 @ mu
        means, covs = [], []
        cache: dict[bytes, np.ndarray] = {}  # demonstrations on one time grid share S_k
        for Phi, Y in zip(Phis, Ys):
            A = Phi.T @ Phi
            b = P0mu.copy()
            for d in range(D):
                b[d * K:(d + 1) * K] += Phi.T @ Y[:, d] / r[d]
            key = A.tobytes()
            if key not in cache:
                P = P0.copy()
                for d in range(D):
                    P[d * K:(d + 1) * K, d * K:(d + 1) * K] += A / r[d]
                cache[key] = np.linalg.inv(0.5 * (P + P.T))
            S = cache[key]
            means.append(S @ b)
            covs.append(S)
        M = np.asarray(means)
        new_mu = M.mean(axis=0)
        dev = M - new_mu
        new_cov = regularised(dev.T @ dev / len(Ys) + np.mean(covs, axis=0))
        sq = np.zeros(D)
        for Phi, Y, m, S in zip(Phis, Ys, M, covs):
            E = Y - Phi @ m.reshape(D, K).T
            for d in range(D):
                sl = slice(d * K, (d + 1) * K)
                sq[d] += E[:, d] @ E[:, d] + np.sum((Phi.T @ Phi) * S[sl, sl])
        change = np.linalg.norm(new_mu - mu) / max(np.linalg.norm(mu), 1e-300)
        mu, cov, noise = new_mu, new_cov, sq / n_total
        if change < tol:
            break
    return mu, cov, noise
