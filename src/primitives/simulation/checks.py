"""What the loop checks, outside the hot path: initial states, memory, torques, MuJoCo warnings.

MuJoCo guards itself silently: it zeroes every control when one is not finite or above
``mjMAXVAL`` (1e10; ``mjWARN_BADCTRL``), resets the whole state when a position, velocity or
acceleration is (``mjWARN_BADQPOS``, ``BADQVEL``, ``BADQACC``), and drops contacts when its
arena is full (``CONTACTFULL``, ``CNSTRFULL``). Each raises a counter in ``MjData.warning``; the
loop compares all counters with zero after every step (one bytes comparison) and stops on any.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np

from ..errors import ControllerError, InvalidParameterError, PrimitivesError, SimulationDiverged

#: MuJoCo's bound on a "good" value (mju_isBad): above it MuJoCo resets or zeroes.
MJ_MAXVAL = 1e10

_ROWS_HELP = ("record less: pass record_every=k to keep every k-th step, frames=() to skip "
              "frame positions and rotations, or run a shorter duration")


def check_initial_state(q: np.ndarray, dq: np.ndarray, max_velocity: float) -> None:
    """Refuse states MuJoCo would reset at the first step, or that count as diverged already."""
    for name, x, bound, why in (("q", q, MJ_MAXVAL, "MuJoCo resets any state with |q| > 1e10"),
                                ("dq", dq, min(MJ_MAXVAL, max_velocity),
                                 f"joint speeds above max_velocity = {max_velocity:g} rad/s "
                                 "count as divergence")):
        big = np.flatnonzero(np.abs(x) > bound)
        if big.size:
            i = int(big[0])
            raise InvalidParameterError(
                f"{name}[{i}] = {x[i]:g} is out of range: {why}")


def step_count(duration: float, dt: float) -> int:
    """The number of physics steps of ``duration`` [s]; a count no array could hold is refused."""
    steps = duration / dt
    if not steps < 2.0**62:  # also inf: int() would raise a bare OverflowError
        raise InvalidParameterError(
            f"duration = {duration:g} s is {steps:g} physics steps of {dt:g} s, more than any "
            "run can hold; run a shorter duration")
    return int(round(steps))


def available_memory() -> int:
    """Bytes of memory available to a new allocation (Linux MemAvailable, else physical)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover - not Linux
        pass
    try:  # pragma: no cover - not Linux
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 2**40


def check_memory(steps: int, rows: int, row_floats: int, duration: float) -> None:
    """Refuse a run whose grid and record would not fit in the available memory.

    The estimate counts the tick grid (8 bytes a step, also the controller's precomputed
    grids, about as large) and twice the record (the loop's buffer and the record's arrays).
    """
    need = 8 * 2 * steps + 2 * 8 * rows * row_floats
    have = available_memory()
    if need > have:
        raise InvalidParameterError(
            f"a run of duration {duration:g} s is {steps:,} steps and needs about "
            f"{need / 2**30:,.1f} GiB ({rows:,} recorded rows of {row_floats} floats, twice, "
            f"and the tick grid); {have / 2**30:,.1f} GiB is available. To {_ROWS_HELP}")


def memory_error(duration: float, steps: int) -> InvalidParameterError:
    """The error for a MemoryError raised while preparing a run (e.g. binding the grids)."""
    return InvalidParameterError(
        f"a run of duration {duration:g} s ({steps:,} steps) does not fit in memory while the "
        f"controller samples its trajectories on the tick grid; run a shorter duration, or "
        f"{_ROWS_HELP}")


def coerce_torque(tau: object, n: int, t: float) -> np.ndarray:
    """A torque that is not a float64 array of shape (n,): convert an array-like or refuse."""
    a = np.asarray(tau)
    if a.dtype.kind not in "fiu" or a.dtype == np.float16:
        raise ControllerError(
            f"the controller returned a torque of type {type(tau).__name__} with dtype "
            f"{a.dtype} at t = {t:.4f} s; expected {n} real numbers", time=t)
    if a.shape != (n,):
        raise ControllerError(
            f"the controller returned tau of shape {a.shape} at t = {t:.4f} s; expected "
            f"shape ({n},)", time=t)
    return a.astype(float)


def warning_error(now: np.ndarray, t: float, tau: np.ndarray | None,
                  q: np.ndarray, dq: np.ndarray) -> tuple[PrimitivesError, bool]:
    """The error for MuJoCo warnings raised in a step.

    Also returns whether MuJoCo reset the state in its position/velocity stage.
    """
    names = [mujoco.mjtWarning(i).name for i in np.flatnonzero(now)]
    bad_ctrl = int(mujoco.mjtWarning.mjWARN_BADCTRL)
    reset_early = bool(now[int(mujoco.mjtWarning.mjWARN_BADQPOS)]
                       or now[int(mujoco.mjtWarning.mjWARN_BADQVEL)])
    if now[bad_ctrl] and not reset_early:
        return ControllerError(
            f"the controller returned tau = {tau} at t = {t:.4f} s, which MuJoCo refuses (not "
            f"finite, or above {MJ_MAXVAL:g} N m) and would replace by zero (warnings: "
            f"{names})", time=t, q=q, dq=dq), False
    return SimulationDiverged(
        f"the simulation diverged at t = {t:.4f} s: MuJoCo reported {names} and reset or "
        f"altered the state; last good state q = {q}, dq = {dq}", time=t, q=q, dq=dq), reset_early
