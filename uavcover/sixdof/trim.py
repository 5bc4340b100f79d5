"""Trim of the 6-DOF model, solved numerically: straight-and-level flight, and the steady
coordinated level turns whose table the autopilots take their feedforwards from."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from .airframe import NavionAirframe
from .dynamics import (
    X_D,
    X_P,
    X_PHI,
    X_Q,
    X_R,
    X_THETA,
    X_U,
    X_V,
    X_W,
    _derivatives,
    air_data,
)


@dataclass(frozen=True)
class TrimPoint:
    """A trimmed flight condition.

    ``state`` is the 12-vector at north = east = 0, heading 0; ``controls`` is
    ``[elevator [rad], aileron [rad], rudder [rad], throttle [-]]``.
    """

    speed_m_s: float
    altitude_m: float
    alpha_rad: float
    theta_rad: float
    elevator_rad: float
    throttle: float
    thrust_N: float
    state: np.ndarray
    controls: np.ndarray
    residual: float
    """Largest |u_dot|, |w_dot|, |q_dot| at the solution [SI]."""


def level_state(speed_m_s: float, altitude_m: float, alpha_rad: float) -> np.ndarray:
    """State of wings-level, zero-sideslip flight at flight-path angle 0 (theta = alpha)."""
    x = np.zeros(12)
    x[X_D] = -altitude_m
    x[X_THETA] = alpha_rad
    x[X_U] = speed_m_s * math.cos(alpha_rad)
    x[X_W] = speed_m_s * math.sin(alpha_rad)
    return x


def trim_level(airframe: NavionAirframe, speed_m_s: float, altitude_m: float = 121.92) -> TrimPoint:
    """Straight-and-level trim: alpha = theta, elevator, throttle with u_dot = w_dot = q_dot = 0.

    The lateral-directional variables are zero by symmetry.  Raises ``ValueError`` if the trim
    needs a throttle outside [0, 1] or an elevator beyond its limit.
    """
    prm = airframe.to_array()

    def residual(z: np.ndarray) -> np.ndarray:
        alpha, de, thr = z
        x = level_state(speed_m_s, altitude_m, alpha)
        dx = _derivatives(x, np.array([de, 0.0, 0.0, thr]), prm)
        # Scale q_dot by a length so all three residuals are accelerations [m/s^2].
        return np.array([dx[X_U], dx[X_W], dx[X_Q] * airframe.chord_m])

    sol = least_squares(residual, x0=np.array([0.05, 0.0, 0.5]), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    alpha, de, thr = (float(v) for v in sol.x)
    x = level_state(speed_m_s, altitude_m, alpha)
    u = np.array([de, 0.0, 0.0, thr])
    dx = _derivatives(x, u, prm)
    res = float(np.max(np.abs([dx[X_U], dx[X_W], dx[X_Q]])))
    if not 0.0 <= thr <= 1.0:
        raise ValueError(f"trim at {speed_m_s} m/s needs throttle {thr:.3f} outside [0, 1]")
    if abs(de) > airframe.elevator_max_rad:
        raise ValueError(f"trim at {speed_m_s} m/s needs elevator {math.degrees(de):.1f} deg")
    if res > 1e-8:
        raise ValueError(f"trim did not converge (residual {res:.2e})")
    _, alpha_chk, _, _ = air_data(x, u, prm)
    assert abs(alpha_chk - alpha) < 1e-12
    return TrimPoint(
        speed_m_s=float(speed_m_s),
        altitude_m=float(altitude_m),
        alpha_rad=alpha,
        theta_rad=alpha,
        elevator_rad=de,
        throttle=thr,
        thrust_N=thr * airframe.max_thrust_N,
        state=x,
        controls=u,
        residual=res,
    )


# Columns of the turn-trim table (rows: turn rates), see turn_trim_table.
T_OMEGA = 0
T_PHI = 1
T_THETA = 2
T_ALPHA = 3
T_DE = 4
T_DA = 5
T_DR = 6
T_THR = 7
N_TRIM_COLS = 8


def _turn_state(v, h, alpha, theta, phi, omega):
    x = np.zeros(12)
    x[X_D] = -h
    x[X_PHI] = phi
    x[X_THETA] = theta
    x[X_U] = v * math.cos(alpha)
    x[X_W] = v * math.sin(alpha)
    x[X_P] = -omega * math.sin(theta)
    x[X_Q] = omega * math.sin(phi) * math.cos(theta)
    x[X_R] = omega * math.cos(phi) * math.cos(theta)
    return x


def turn_trim(
    airframe: NavionAirframe,
    speed_m_s: float,
    altitude_m: float,
    omega_rad_s: float,
    guess: np.ndarray | None = None,
) -> np.ndarray:
    """Steady, level, coordinated (beta = 0) turn at turn rate ``omega_rad_s``.

    Returns ``[omega, phi, theta, alpha, de, da, dr, throttle]`` (:data:`T_OMEGA` ... columns).
    """
    prm = airframe.to_array()
    b, c = airframe.span_m, airframe.chord_m

    def residual(z):
        alpha, theta, phi, de, da, dr, thr = z
        x = _turn_state(speed_m_s, altitude_m, alpha, theta, phi, omega_rad_s)
        d = _derivatives(x, np.array([de, da, dr, thr]), prm)
        return np.array([d[X_U], d[X_V], d[X_W], d[X_P] * b, d[X_Q] * c, d[X_R] * b, d[X_D]])

    if guess is None:
        lvl = trim_level(airframe, speed_m_s, altitude_m)
        phi0 = math.atan(omega_rad_s * speed_m_s / airframe.g_m_s2)
        guess = np.array([lvl.alpha_rad, lvl.theta_rad, phi0, lvl.elevator_rad, 0, 0, lvl.throttle])
    sol = least_squares(residual, guess, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    if np.max(np.abs(residual(sol.x))) > 1e-7:
        raise ValueError(f"no coordinated turn trim at omega = {omega_rad_s} rad/s")
    alpha, theta, phi, de, da, dr, thr = sol.x
    return np.array([omega_rad_s, phi, theta, alpha, de, da, dr, thr])


@functools.lru_cache(maxsize=32)
def turn_trim_table(
    airframe: NavionAirframe, speed_m_s: float, altitude_m: float, omega_max_rad_s: float, n: int
) -> np.ndarray:
    """Turn trims on ``2 n + 1`` turn rates evenly spaced in ``[-omega_max, omega_max]``.

    Solved for ``omega >= 0`` and mirrored (phi, da, dr odd; the rest even in omega).
    Cached per airframe and flight condition; treat the result as read-only.
    """
    omegas = np.linspace(0.0, omega_max_rad_s, n + 1)
    rows = []
    guess = None
    for w in omegas:
        row = turn_trim(airframe, speed_m_s, altitude_m, float(w), guess)
        guess = np.array(
            [row[T_ALPHA], row[T_THETA], row[T_PHI], row[T_DE], row[T_DA], row[T_DR], row[T_THR]]
        )
        rows.append(row)
    pos = np.array(rows)
    neg = pos[:0:-1].copy()
    for col in (T_OMEGA, T_PHI, T_DA, T_DR):
        neg[:, col] *= -1.0
    table = np.vstack([neg, pos])
    table.setflags(write=False)
    return table
