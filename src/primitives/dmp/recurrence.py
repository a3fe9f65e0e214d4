"""The exact recurrence ``x[k+1] = Phi x[k] + w[k]`` of a rollout, and the matrix exponential.

Every rollout of a DMP's transformation system (two states per dimension) ends here. The
recurrence is run in blocks of ``BLOCK`` steps with matrix products, all dimensions and blocks
at once: within a block the state is ``Phi^i x[start] + sum_j Phi^(i-1-j) w[j]`` (one product
with a cached (2L, 2L) matrix of powers of ``Phi``), and the states where blocks start obey the
same recurrence with ``Phi^L``, solved by the same function (a few levels deep). This is NumPy
only: ``scipy.signal.lfilter``, which ran the recurrence before, costs 0.6-1.5 s to import cold
(it pulls in ``scipy.stats``), more than a whole first DMP should. The state-space form keeps
the accuracy of the closed-form poles (no second-order scalar recurrence whose coefficients lose
digits near 1); it agrees with the sequential loop to rounding (about 1e-15 relative per block).

:func:`expm` is the scaling-and-squaring Pade approximant (degree 13, Higham 2005), as
``scipy.linalg.expm``, for the small matrices of the exact discretisation: ``scipy.linalg``
costs about 0.4 s to import cold.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

__all__ = ["BLOCK", "expm", "hold_recurrence", "linear_recurrence", "hold_plan", "run_hold"]

#: Steps per block of :func:`linear_recurrence` (the cost is about ``4 BLOCK`` multiply-adds
#: per state and step, in one matrix product).
BLOCK = 32

_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
           129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
           40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm(a: np.ndarray) -> np.ndarray:
    """The matrix exponential of a small square matrix ``a`` (Pade 13, scaling and squaring).

    A matrix that would need more than 4 squarings (a very stiff step, far outside the usual
    gains: a DMP step of 1 ms has a norm near 0.2) is left to SciPy's ``expm``, whose norm
    estimates square fewer times.
    """
    a = np.asarray(a, dtype=float)
    norm = float(np.abs(a).sum(axis=0).max()) if a.size else math.inf
    if norm <= 16.0 * _THETA13:  # <= 4 squarings
        r = _pade13(a, norm)
        if np.all(np.isfinite(r)):
            return r
    import scipy.linalg  # many squarings of a stiff step lose digits: SciPy's estimates

    out: np.ndarray = scipy.linalg.expm(a)
    return out


def _pade13(a: np.ndarray, norm: float) -> np.ndarray:
    # norm: the 1-norm of a, which expm has checked
    s = max(0, math.ceil(math.log2(norm / _THETA13))) if norm > _THETA13 else 0
    if s:
        a = a / 2.0**s
    b = _PADE13
    ident = np.eye(a.shape[0])
    a2 = a @ a
    a4 = a2 @ a2
    a6 = a4 @ a2
    u = a @ (a6 @ (b[13] * a6 + b[11] * a4 + b[9] * a2) + b[7] * a6 + b[5] * a4 + b[3] * a2
             + b[1] * ident)
    v = a6 @ (b[12] * a6 + b[10] * a4 + b[8] * a2) + b[6] * a6 + b[4] * a4 + b[2] * a2 \
        + b[0] * ident
    r: np.ndarray = np.linalg.solve(v - u, v + u)
    for _ in range(s):
        r = r @ r
    return r


def _powers(phi: np.ndarray, m: int) -> np.ndarray:
    """``phi^0 .. phi^m``, shape (m + 1, 2, 2), by doubling (log2 m batched products)."""
    p = np.empty((m + 1, 2, 2))
    p[0] = np.eye(2)
    if m:
        p[1] = phi
    have = 2
    while have <= m:
        step = min(have - 1, m + 1 - have)
        p[have:have + step] = p[have - 1] @ p[1:step + 1]
        have += step
    return p


@functools.lru_cache(maxsize=32)
def _block_matrices(phi_bytes: bytes, length: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The matrices of blocks of ``length`` steps: ``h``, ``free`` and ``phi^L``.

    ``h`` (2L, 2L) maps the inputs (component, step) of a block to its states (component,
    step) from rest, ``free`` (2, 2L) its start state to them; ``phi^L`` is (2, 2).
    """
    phi = np.frombuffer(phi_bytes).reshape(2, 2)
    p = _powers(phi, length)
    lag = np.arange(length)[:, None] - np.arange(length)[None, :]  # i - j: x[i+1] gets w[j]
    blocks = p[np.maximum(lag, 0)] * (lag >= 0)[:, :, None, None]  # (L, L, 2, 2): [i, j, c, d]
    h = np.ascontiguousarray(blocks.transpose(3, 1, 2, 0).reshape(2 * length, 2 * length))
    free = np.ascontiguousarray(p[1:].transpose(2, 1, 0).reshape(2, 2 * length))
    for a in (h, free):
        a.setflags(write=False)
    return h, free, p[length]


@functools.lru_cache(maxsize=32)
def _hold_matrix(phi_bytes: bytes, b_bytes: bytes, length: int) -> np.ndarray:
    """The zero-state map (L + 1, 2L) of a block from first-order-hold samples ``u[0..L]``.

    The input of a step is then ``w[j] = b0 u[j] + b1 u[j+1]``.
    """
    h = _block_matrices(phi_bytes, length)[0].reshape(2, length, 2 * length)  # [d, j, out]
    b0, b1 = np.frombuffer(b_bytes).reshape(2, 2)
    hu = np.zeros((length + 1, 2 * length))
    hu[:-1] = b0[0] * h[0] + b0[1] * h[1]
    hu[1:] += b1[0] * h[0] + b1[1] * h[1]
    hu.setflags(write=False)
    return hu


def linear_recurrence(phi: np.ndarray, x0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """States of ``x[k+1] = phi x[k] + w[k]``, ``k = 0..K-1``, for a 2-state system.

    Parameters
    ----------
    phi : ndarray, shape (2, 2)
        The step matrix.
    x0 : ndarray, shape (2, n)
        The initial state (one column per dimension).
    w : ndarray, shape (2, n, K)
        The input of each step (time last).

    Returns
    -------
    ndarray, shape (2, n, K + 1)
        ``x[0..K]`` (time last).
    """
    _, n, k = w.shape
    x = np.empty((2, n, k + 1))
    x[:, :, 0] = x0
    if k == 0:
        return x
    phi = np.ascontiguousarray(phi, dtype=float)
    if _stiff(phi):
        x[:, :, 1:] = _sequential(phi, np.asarray(x0, dtype=float), w)
        return x
    with np.errstate(over="ignore", invalid="ignore"):
        x[:, :, 1:] = _run(_plan(phi.tobytes(), k), np.asarray(x0, dtype=float), w)
    if not np.all(np.isfinite(x[:, :, -1])):
        x[:, :, 1:] = _sequential(phi, np.asarray(x0, dtype=float), w)
    return x


def _stiff(phi: np.ndarray) -> bool:
    """Whether ``phi`` is far from the identity (entries above 10).

    Its explicit powers then lose digits, so the recurrence runs step by step (never for the
    usual gains and steps).
    """
    return bool(np.abs(phi).max() > 10.0)


def _sequential(phi: np.ndarray, x0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``x[1..K]``, one step after the other.

    The fallback when the powers of ``phi`` in a block overflow or lose digits (a very stiff
    system whose state stays finite).
    """
    out = np.empty(w.shape)
    x = x0
    for j in range(w.shape[2]):
        x = phi @ x + w[:, :, j]
        out[:, :, j] = x
    return out


class Plan(NamedTuple):
    """The matrices of a run of steps of one step matrix, every level of blocks (internal).

    ``length`` steps per block, ``nb`` blocks; ``h``, ``free`` and ``phi_l`` as
    :func:`_block_matrices`; ``sub`` the plan of the recurrence of the block starts (``phi_l``,
    ``nb - 1`` steps), None for one block. Rollouts on one grid reuse it (no look-ups).
    """

    length: int
    nb: int
    h: np.ndarray
    free: np.ndarray
    phi_l: np.ndarray
    sub: Plan | None


class HoldPlan(NamedTuple):
    """A :class:`Plan` of :func:`hold_recurrence`: ``phi``, ``b0``, ``b1`` and the block map."""

    phi: np.ndarray
    b0: np.ndarray
    b1: np.ndarray
    stiff: bool
    hu: np.ndarray
    plan: Plan


@functools.lru_cache(maxsize=64)
def _plan(phi_bytes: bytes, k: int) -> Plan:
    length = min(k, BLOCK)
    nb = -(-k // length)
    h, free, phi_l = _block_matrices(phi_bytes, length)
    sub = _plan(phi_l.tobytes(), nb - 1) if nb > 1 else None
    return Plan(length, nb, h, free, phi_l, sub)


@functools.lru_cache(maxsize=64)
def _hold_plan(phi_bytes: bytes, b_bytes: bytes, k: int) -> HoldPlan:
    phi = np.frombuffer(phi_bytes).reshape(2, 2)
    b0, b1 = np.frombuffer(b_bytes).reshape(2, 2)
    plan = _plan(phi_bytes, k)
    return HoldPlan(phi, b0, b1, _stiff(phi), _hold_matrix(phi_bytes, b_bytes, plan.length),
                    plan)


def hold_plan(phi: np.ndarray, b0: np.ndarray, b1: np.ndarray, k: int) -> HoldPlan:
    """The plan of :func:`hold_recurrence` for ``k >= 1`` steps (cached; read-only)."""
    return _hold_plan(np.ascontiguousarray(phi, dtype=float).tobytes(),
                      np.stack([b0, b1]).astype(float).tobytes(), int(k))


def hold_recurrence(phi: np.ndarray, b0: np.ndarray, b1: np.ndarray, x0: np.ndarray,
                    u: np.ndarray) -> np.ndarray:
    """States ``x[1..K]`` (2, n, K) of ``x[k+1] = phi x[k] + b0 u[k] + b1 u[k+1]``.

    ``u`` (n, K + 1) is the input at the nodes (time last), ``x0`` (2, n) the initial state:
    :func:`linear_recurrence` without forming ``w`` (one product of ``L + 1`` multiply-adds
    per state and step instead of ``2 L``).
    """
    return run_hold(hold_plan(phi, b0, b1, u.shape[1] - 1), x0, u)


def run_hold(hp: HoldPlan, x0: np.ndarray, u: np.ndarray) -> np.ndarray:
    """:func:`hold_recurrence` with its plan (``u`` of one more sample than its steps)."""
    n, k1 = u.shape
    k = k1 - 1
    plan = hp.plan
    length, nb = plan.length, plan.nb
    up = np.zeros((n, nb * length + 1))
    up[:, :k1] = u
    # overlapping windows u[bL .. bL + L] of every block, one row per (dimension, block)
    st = up.strides[1]
    win = np.ndarray((n, nb, length + 1), float, up, 0,
                     (up.strides[0], length * st, st)).reshape(n * nb, length + 1)
    x0 = np.asarray(x0, dtype=float)
    phi = hp.phi
    if not hp.stiff:
        with np.errstate(over="ignore", invalid="ignore"):
            x = _finish(plan, x0, (win @ hp.hu).reshape(n, nb, 2, length), k)
        if np.isfinite(x[:, :, -1]).all():
            return x
    # a step matrix far from the identity, or an overflow in the blocks: step by step
    b0, b1 = hp.b0, hp.b1
    w = b0[:, None, None] * u[None, :, :-1] + b1[:, None, None] * u[None, :, 1:]
    return _sequential(phi, x0, w)


def _run(plan: Plan, x0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``x[1..K]`` (2, n, K) of the recurrence; blocks of ``BLOCK`` steps, recursively."""
    _, n, k = w.shape
    length, nb = plan.length, plan.nb
    if nb * length != k:
        wp = np.zeros((2, n, nb * length))
        wp[:, :, :k] = w
    else:
        wp = w
    # (2, n, nb, L) -> rows (dimension, block), columns (component, step)
    wb = wp.reshape(2, n, nb, length).transpose(1, 2, 0, 3).reshape(n * nb, 2 * length)
    return _finish(plan, x0, (wb @ plan.h).reshape(n, nb, 2, length), k)


def _finish(plan: Plan, x0: np.ndarray, zs: np.ndarray, k: int) -> np.ndarray:
    """Add the free response of each block (n, nb, 2, L) to its start state; ``x[1..K]``."""
    n, nb, _, length = zs.shape
    if plan.sub is None:
        starts = x0.T  # (n, 2)
    else:
        ends = np.ascontiguousarray(zs[:, :-1, :, -1].transpose(2, 0, 1))  # (2, n, nb - 1)
        s = np.empty((2, n, nb))
        s[:, :, 0] = x0
        s[:, :, 1:] = _run(plan.sub, x0, ends)  # the block starts: the same recurrence
        starts = s.transpose(1, 2, 0).reshape(n * nb, 2)
    out = zs.reshape(n * nb, 2 * length)  # zs is the caller's fresh product: add in place
    out += starts @ plan.free
    res: np.ndarray = out.reshape(n, nb, 2, length).transpose(2, 0, 1, 3).reshape(
        2, n, nb * length)
    return res[:, :, :k]
