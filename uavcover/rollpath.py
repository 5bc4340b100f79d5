"""``kinematics.TurnModel.propagate`` with a roll, compiled with numba: the planner predicts
thousands of candidate turns a 6-DOF mission, each a few dozen samples, and the numpy form
spent most of its time in Python between them. Imported when a turn model with a roll rate
first flies a roll, so runs without one (the paper's 3-DOF) never load numba for it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _roll_time(d, p, a):
    """``TurnModel.roll_time_s`` for a bank change of ``d`` [s]."""
    if d >= p * p / a:
        return d / p + p / a
    return 2.0 * math.sqrt(d / a)


@njit(cache=True)
def roll_path(x0, y0, psi0, omega0, omega1, v, dt, steps, p, a, g, substeps):
    """``TurnModel.propagate`` with a roll from the bank of ``omega0`` to that of ``omega1``:
    the bank follows ``TurnModel.bank``; the heading turned, g tan(phi) / v, is integrated by
    the trapezoid rule on ``substeps`` sub-steps per interval over the roll, then grows at
    ``omega1``; each interval's mean rate is then flown as eqs. (5h)-(5i)."""
    phi0, phi1 = math.atan(omega0 * v / g), math.atan(omega1 * v / g)
    d = abs(phi1 - phi0)
    sign = 1.0 if phi1 >= phi0 else -1.0
    total = _roll_time(d, p, a) if math.isfinite(a) else d / p
    t_end = dt * steps
    t_roll = min(total, t_end)
    nf = max(2, int(math.ceil(t_roll / dt)) * substeps + 1)
    fine = np.linspace(0.0, t_roll, nf)
    turned_fine = np.zeros(nf)
    w_prev = 0.0
    for j in range(nf):
        t = fine[j]
        if not math.isfinite(a):
            rolled = min(p * t, d)
        else:
            peak = min(p, math.sqrt(d * a))
            ta = peak / a
            tt = min(max(t, 0.0), total)
            rise = 0.5 * a * min(tt, ta) ** 2
            hold = peak * min(max(tt - ta, 0.0), total - 2.0 * ta)
            tail = min(max(tt - (total - ta), 0.0), ta)
            fall = peak * tail - 0.5 * a * tail * tail
            rolled = min(rise + hold + fall, d)
        w = g * math.tan(phi0 + sign * rolled) / v
        if j > 0:
            turned_fine[j] = turned_fine[j - 1] + 0.5 * (w + w_prev) * (fine[j] - fine[j - 1])
        w_prev = w
    times = dt * np.arange(steps + 1)
    turned = np.empty(steps + 1)
    for i in range(steps + 1):
        if times[i] <= t_roll:
            turned[i] = np.interp(times[i], fine, turned_fine)
        else:
            turned[i] = turned_fine[nf - 1] + omega1 * (times[i] - t_roll)
    rate = np.empty(steps)
    x, y, psi = np.empty(steps), np.empty(steps), np.empty(steps)
    heading, px, py, step = psi0, 0.0, 0.0, v * dt
    for i in range(steps):
        rate[i] = (turned[i + 1] - turned[i]) / dt
        heading += rate[i] * dt
        px += math.cos(heading)
        py += math.sin(heading)
        psi[i], x[i], y[i] = heading, x0 + step * px, y0 + step * py
    return x, y, psi, rate
