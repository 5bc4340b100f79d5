"""Planar Dubins kinematics of the paper: eq. (1) integrated as eqs. (5h)-(5i).

Conventions: x along the first axis, y along the second, psi the angle of the velocity
from the x axis towards the y axis; psi_dot = omega. The 6-DOF uses x = north, y = east,
psi = yaw, which is the same equation, so states pass between the two unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .params import G_M_S2
from .wind import air_heading, ground_course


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

    With a wind (``wind_ne_m_s``, a steady one) the turn is flown through the air mass, which
    drifts with the wind: the heading through the air turns at omega as above and the ground
    position moves at air velocity + wind (a circle becomes a trochoid). Poses stay on the
    ground: the heading handed in and out is the course over the ground (``wind.py``).
    """

    speed_m_s: float
    roll_rate_rad_s: float | None = None
    roll_accel_rad_s2: float = math.inf
    wind_ne_m_s: tuple[float, float] = (0.0, 0.0)

    def in_wind(self, wind_ne_m_s: tuple[float, float]) -> TurnModel:
        """The same vehicle flying in the steady wind ``wind_ne_m_s`` (north, east) [m/s]."""
        return replace(self, wind_ne_m_s=(float(wind_ne_m_s[0]), float(wind_ne_m_s[1])))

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
        each interval. The roll is flown by ``rollpath.roll_path`` (compiled: the planner
        predicts thousands of candidates a mission, each a few dozen samples).
        """
        if self.wind_ne_m_s != (0.0, 0.0):
            return self._propagate_in_wind(
                x_m, y_m, psi_rad, omega_rad_s, dt_s, steps, omega0_rad_s
            )
        omega0 = omega_rad_s if omega0_rad_s is None else omega0_rad_s
        if self.roll_rate_rad_s is None or omega0 == omega_rad_s:
            x, y, psi = propagate(x_m, y_m, psi_rad, omega_rad_s, self.speed_m_s, dt_s, steps)
            return x, y, psi, np.full(steps, float(omega_rad_s))
        from .rollpath import roll_path  # numba, loaded by the roll model's first use only

        return roll_path(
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

    def _propagate_in_wind(self, x_m, y_m, course_rad, omega_rad_s, dt_s, steps, omega0_rad_s):
        """:meth:`propagate` through an air mass drifting with the wind: the calm flight from
        the heading that holds ``course_rad`` (the crab), the drift added, courses out."""
        wind = self.wind_ne_m_s
        heading = air_heading(self.speed_m_s, wind, course_rad)
        calm = replace(self, wind_ne_m_s=(0.0, 0.0))
        x, y, psi, w = calm.propagate(x_m, y_m, heading, omega_rad_s, dt_s, steps, omega0_rad_s)
        t = dt_s * np.arange(1, steps + 1)
        course = ground_course(self.speed_m_s, wind, psi)
        return x + wind[0] * t, y + wind[1] * t, course, w
