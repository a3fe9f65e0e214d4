"""Small dense linear algebra for the callback: a 3 x 3 symmetric eigensolver, Lambda^(1/2).

Written out in loops (no LAPACK call, no allocation) so that it runs inside MuJoCo's control
callback; :func:`inertia_sqrt` equals the Python path's computation to rounding
(the native tests compare them). Imported only by a native run.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np

# numba's decorators confuse type checkers; everything below is typed by numba itself
numba: Any = importlib.import_module("numba")


@numba.njit(cache=True, error_model="numpy")
def sym3_eigen(A: Any, w: Any, V: Any) -> None:  # pragma: no cover - runs in compiled code
    """Eigenvalues ``w`` (3) and eigenvectors (columns of ``V``, 3 x 3) of the symmetric ``A``.

    Cyclic Jacobi rotations on the upper triangle of ``A`` (overwritten); exact zeros stay
    zero, so a planar arm's empty z direction keeps an eigenvalue of exactly 0.
    """
    for i in range(3):
        for j in range(3):
            V[i, j] = 1.0 if i == j else 0.0
        for j in range(i):
            A[i, j] = A[j, i]
    for _ in range(60):
        off = abs(A[0, 1]) + abs(A[0, 2]) + abs(A[1, 2])
        if off == 0.0:
            break
        for p in range(2):
            for q in range(p + 1, 3):
                apq = A[p, q]
                if apq == 0.0:
                    continue
                app = A[p, p]
                aqq = A[q, q]
                if abs(apq) <= 1e-300 or abs(apq) < 1e-19 * (abs(app) + abs(aqq)):
                    A[p, q] = 0.0
                    A[q, p] = 0.0
                    continue
                theta = (aqq - app) / (2.0 * apq)
                if abs(theta) > 1e150:
                    t = 0.5 / theta
                else:
                    t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                    if theta < 0.0:
                        t = -t
                c = 1.0 / np.sqrt(t * t + 1.0)
                sn = t * c
                for r in range(3):  # A <- A J (columns p, q)
                    arp = A[r, p]
                    arq = A[r, q]
                    A[r, p] = c * arp - sn * arq
                    A[r, q] = sn * arp + c * arq
                for r in range(3):  # A <- J^T A (rows p, q)
                    apr = A[p, r]
                    aqr = A[q, r]
                    A[p, r] = c * apr - sn * aqr
                    A[q, r] = sn * apr + c * aqr
                A[p, q] = 0.0
                A[q, p] = 0.0
                for r in range(3):
                    vrp = V[r, p]
                    vrq = V[r, q]
                    V[r, p] = c * vrp - sn * vrq
                    V[r, q] = sn * vrp + c * vrq
    for i in range(3):
        w[i] = A[i, i]


@numba.njit(cache=True, error_model="numpy")
def inertia_sqrt(jac: Any, M: Any, X: Any, work: Any, nv: int, out: Any
                 ) -> None:  # pragma: no cover - runs in compiled code
    """``Lambda^(1/2)`` of ``(J_v M^-1 J_v^T)^+`` into ``out`` (9), as the Python path's.

    ``M`` (nv x nv, destroyed) is solved against ``J_v^T`` by Gaussian elimination with
    partial pivoting (as LAPACK's ``gesv``), ``A = J_v X`` decomposed by :func:`sym3_eigen`;
    eigenvalues at most ``1e-10`` times the largest count as zero (the pseudo-inverse).
    """
    Mm = M.reshape((nv, nv))
    Xm = X.reshape((nv, 3))
    for j in range(nv):
        for b in range(3):
            Xm[j, b] = jac[b * nv + j]
    for col in range(nv):
        piv = col
        big = abs(Mm[col, col])
        for i in range(col + 1, nv):
            if abs(Mm[i, col]) > big:
                big = abs(Mm[i, col])
                piv = i
        if piv != col:
            for j in range(nv):
                tmp = Mm[col, j]
                Mm[col, j] = Mm[piv, j]
                Mm[piv, j] = tmp
            for b in range(3):
                tmp = Xm[col, b]
                Xm[col, b] = Xm[piv, b]
                Xm[piv, b] = tmp
        for i in range(col + 1, nv):
            f = Mm[i, col] / Mm[col, col]
            for j in range(col + 1, nv):
                Mm[i, j] -= f * Mm[col, j]
            for b in range(3):
                Xm[i, b] -= f * Xm[col, b]
    for col in range(nv - 1, -1, -1):
        for b in range(3):
            s = Xm[col, b]
            for j in range(col + 1, nv):
                s -= Mm[col, j] * Xm[j, b]
            Xm[col, b] = s / Mm[col, col]
    A = work[:9].reshape((3, 3))
    V = work[9:18].reshape((3, 3))
    w = work[18:21]
    for a in range(3):
        for b in range(3):
            s = 0.0
            for j in range(nv):
                s += jac[a * nv + j] * Xm[j, b]
            A[a, b] = s
    sym3_eigen(A, w, V)
    top = max(w[0], w[1], w[2])
    tol = 1e-10 * max(top, 1e-300)
    for i in range(3):
        w[i] = 0.0 if w[i] <= tol else 1.0 / np.sqrt(w[i])
    for a in range(3):
        for b in range(3):
            out[3 * a + b] = (V[a, 0] * w[0] * V[b, 0] + V[a, 1] * w[1] * V[b, 1]
                              + V[a, 2] * w[2] * V[b, 2])
