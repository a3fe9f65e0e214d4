"""Helpers of the DMP tests: independent closed forms and an ODE reference."""

import numpy as np


def min_jerk(t, a, b, duration=1.0, t_start=0.0):
    """Independent closed form of the minimum-jerk submovement and its derivatives."""
    a, b = np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))
    u = np.clip((np.asarray(t, float) - t_start) / duration, 0.0, 1.0)[:, None]
    p = a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)
    v = (b - a) * (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    acc = (b - a) * (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return p, v, acc


def dmp_ode(dmp, times, start, goal, tau=1.0, t0=0.0, *, goal_fn=None, window=True,
            breaks=(), start_velocity=None):
    """Independent truth: ``solve_ivp`` of the DMP ODE (tight tolerances), resting before t0.

    ``goal`` is the goal the forcing term scales with (``g - y0``); ``goal_fn(t)`` the
    attractor (``goal`` when omitted). ``breaks`` are extra times where the input jumps.
    """
    from scipy.integrate import solve_ivp

    times = np.asarray(times, float)
    start = np.asarray(start, float)
    goal = np.asarray(goal, float)
    n = start.shape[0]
    k, az = dmp.transformation.stiffness, dmp.alpha_z

    def rhs(t, x):
        f = dmp.forcing(np.array([t]), start=start, goal=goal, tau=tau, t0=t0,
                        forcing_window=window)[0]
        g = goal if goal_fn is None else goal_fn(t)
        return np.concatenate([x[n:], (k * (g - x[:n]) - az * tau * x[n:] + f) / tau**2])

    out = np.empty((times.shape[0], n))
    out[:] = start
    end = float(times[-1])
    stops = sorted({t0, end, *(b for b in ([t0 + tau] if window else []) + list(breaks)
                               if t0 < b < end)})
    x = np.concatenate([start, np.zeros(n) if start_velocity is None else start_velocity])
    for a, b in zip(stops[:-1], stops[1:]):
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=True, max_step=tau / 100)
        sel = (times >= a) & (times <= b)
        if np.any(sel):
            out[sel] = sol.sol(times[sel])[:n].T
        x = sol.y[:, -1]
    return out
