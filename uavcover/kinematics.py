"""Planar Dubins kinematics of the paper: eq. (1) integrated as eqs. (5h)-(5i).

Conventions: x along the first axis, y along the second, psi the angle of the velocity
from the x axis towards the y axis; psi_dot = omega. The 6-DOF uses x = north, y = east,
psi = yaw, which is the same equation, so states pass between the two unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .params import G_M_S2


def load_factor(omega_rad_s: float | np.ndarray, speed_m_s: float) -> float | np.ndarray:
    """Load factor of a level coordinated turn, eq. (15): sqrt((omega v / g)^2 + 1) [-]."""
    return np.sqrt((np.asarray(omega_rad_s) * speed_m_s / G_M_S2) ** 2 + 1.0)


def propagate(
    x_m: float,
    y_m: float,
    psi_rad: float,
    omega_rad_s: float,
    speed_m_s: float,
    dt_s: float,
    steps: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fly a constant turn rate for ``steps`` steps of ``dt_s``, eqs. (5h)-(5i).

    x_n = x_(n-1) + v dt cos(psi_(n-1) + omega dt), likewise for y, psi_n = psi_(n-1) + omega dt.

    Returns
    -------
    x, y, psi : arrays of length ``steps`` at t = dt, 2 dt, ..., steps dt (the start excluded).
    """
    psi = psi_rad + omega_rad_s * dt_s * np.arange(1, steps + 1)
    step = speed_m_s * dt_s
    x = x_m + step * np.cumsum(np.cos(psi))
    y = y_m + step * np.cumsum(np.sin(psi))
    return x, y, psi


ROLL_SUBSTEPS = 10
"""Sub-steps per integration step over which a roll's heading change is integrated."""


def bank_angle(omega_rad_s: float | np.ndarray, speed_m_s: float) -> float | np.ndarray:
    """Bank of a level coordinated turn at turn rate omega: atan(omega v / g) [rad]."""
    return np.arctan(np.asarray(omega_rad_s) * speed_m_s / G_M_S2)


@dataclass(frozen=True)
class TurnModel:
    """How the vehicle's turn rate follows a commanded one: the planner's prediction model.

    With ``roll_rate_rad_s=None`` the turn rate changes at once, eq. (1) integrated as
    eqs. (5h)-(5i): the paper's Dubins car (``sim=kinematic``). With a roll rate, the bank of
    a level coordinated turn, atan(omega v / g), moves from the current turn's to the
    commanded one's at that rate, speeding up and slowing down at ``roll_accel_rad_s2``, and
    the turn rate follows it, g tan(phi) / v: the reference the 6-DOF's autopilots can fly (a
    bank cannot jump), which the planner then predicts too.
    """

    speed_m_s: float
    roll_rate_rad_s: float | None = None
    roll_accel_rad_s2: float = math.inf

    def roll_time_s(self, phi0_rad: float, phi1_rad: float) -> float:
        """Time to roll from bank phi0 to phi1 [s] (0 without a roll rate)."""
        if self.roll_rate_rad_s is None:
            return 0.0
        d, p, a = abs(phi1_rad - phi0_rad), self.roll_rate_rad_s, self.roll_accel_rad_s2
        if d >= p * p / a:
            return d / p + p / a
        return 2.0 * math.sqrt(d / a)

    def bank(self, phi0_rad: float, phi1_rad: float, t_s: np.ndarray) -> np.ndarray:
        """Bank [rad] at times ``t_s`` into a roll from phi0 to phi1: the roll rate rises at the
        roll acceleration to the roll rate (or as far as it gets), holds, and falls again."""
        d = abs(phi1_rad - phi0_rad)
        sign = 1.0 if phi1_rad >= phi0_rad else -1.0
        p, a = self.roll_rate_rad_s, self.roll_accel_rad_s2
        total = self.roll_time_s(phi0_rad, phi1_rad)
        if not math.isfinite(a):
            rolled = np.minimum(p * t_s, d)
        else:
            peak = min(p, math.sqrt(d * a))
            ta = peak / a  # time to reach the peak rate
            t = np.clip(t_s, 0.0, total)
            rise = 0.5 * a * np.minimum(t, ta) ** 2
            hold = peak * np.clip(t - ta, 0.0, total - 2.0 * ta)
            tail = np.clip(t - (total - ta), 0.0, ta)
            fall = peak * tail - 0.5 * a * tail**2
            rolled = np.minimum(rise + hold + fall, d)
        return phi0_rad + sign * rolled

    def rates(self, omega0: float, omega1: float, dt_s: float, steps: int) -> np.ndarray:
        """Mean turn rate over each of ``steps`` intervals of ``dt_s`` after a command of
        ``omega1`` given while turning at ``omega0`` [rad/s]."""
        if self.roll_rate_rad_s is None or omega0 == omega1:
            return np.full(steps, float(omega1))
        return self.propagate(0.0, 0.0, 0.0, omega1, dt_s, steps, omega0)[3]

    def propagate(
        self,
        x_m: float,
        y_m: float,
        psi_rad: float,
        omega_rad_s: float,
        dt_s: float,
        steps: int,
        omega0_rad_s: float | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Fly a command from a pose turning at ``omega0_rad_s`` (default: already at the
        command), eqs. (5h)-(5i) with the turn rate of each interval.

        Returns x, y, psi at t = dt, ..., steps dt (as :func:`propagate`) and the turn rate of
        each interval. The roll is flown by ``_roll_path`` (compiled: the planner predicts
        thousands of candidates a mission, each a few dozen samples).
        """
        omega0 = omega_rad_s if omega0_rad_s is None else omega0_rad_s
        if self.roll_rate_rad_s is None or omega0 == omega_rad_s:
            x, y, psi = propagate(x_m, y_m, psi_rad, omega_rad_s, self.speed_m_s, dt_s, steps)
            return x, y, psi, np.full(steps, float(omega_rad_s))
        return _roll_path(
            float(x_m),
            float(y_m),
            float(psi_rad),
            float(omega0),
            float(omega_rad_s),
            float(self.speed_m_s),
            float(dt_s),
            int(steps),
            float(self.roll_rate_rad_s),
            float(self.roll_accel_rad_s2),
            G_M_S2,
            ROLL_SUBSTEPS,
        )


@njit(cache=True)
def _roll_time(d, p, a):
    """``TurnModel.roll_time_s`` for a bank change of ``d`` [s]."""
    if d >= p * p / a:
        return d / p + p / a
    return 2.0 * math.sqrt(d / a)


@njit(cache=True)
def _roll_path(x0, y0, psi0, omega0, omega1, v, dt, steps, p, a, g, substeps):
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
