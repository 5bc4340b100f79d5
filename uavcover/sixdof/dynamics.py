"""Flat-earth rigid-body 6-DOF equations of motion (paper Box 1) with Navion aerodynamics.

State (12, SI, angles in rad): ``[north_m, east_m, down_m, phi, theta, psi, u, v, w, p, q, r]``
(NED position, 3-2-1 Euler angles, body-axis velocity [m/s] and body rates [rad/s]).  ``psi`` is
not wrapped: it integrates continuously.  Controls (4): ``[de, da, dr, throttle]`` (elevator,
aileron, rudder [rad], throttle in [0, 1]).

Box 1 prints the rotational equations with four misprints against their source form (Stevens &
Lewis, *Aircraft Control and Simulation*, eq. 1.7-13: ``c2`` lacks the factor Jxz, ``c8`` has the
wrong sign on Jxz^2, the ``c6`` term and the ``c2 r q`` term in r_dot have the wrong sign); the
source form is implemented.  With Jxz = 0 (the Navion) only the ``c2`` misprint would matter.

The jitted functions (leading underscore) take plain float arrays so they can run inside the
jitted flight loop; :func:`derivatives`, :func:`rk4_step` and :func:`simulate` are the Python
entry points.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .airframe import (
    P_AERO_ON,
    P_B,
    P_C,
    P_CDMIN,
    P_CL0,
    P_CLA,
    P_CLB,
    P_CLDA,
    P_CLDE,
    P_CLDR,
    P_CLMIND,
    P_CLP,
    P_CLQ,
    P_CLR,
    P_CM0,
    P_CMA,
    P_CMAD,
    P_CMDE,
    P_CMQ,
    P_CNB,
    P_CNDA,
    P_CNDR,
    P_CNP,
    P_CNR,
    P_CYB,
    P_CYDR,
    P_G,
    P_JX,
    P_JXZ,
    P_JY,
    P_JZ,
    P_KIND,
    P_MASS,
    P_S,
    P_T_MAX,
    P_THRUST_ON,
    NavionAirframe,
)
from .atmosphere import isa_density

# State indices.
X_N, X_E, X_D, X_PHI, X_THETA, X_PSI, X_U, X_V, X_W, X_P, X_Q, X_R = range(12)
STATE_NAMES = ("north_m", "east_m", "down_m", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
# Control indices.
U_DE, U_DA, U_DR, U_THR = range(4)
CONTROL_NAMES = ("elevator_rad", "aileron_rad", "rudder_rad", "throttle")

_V_MIN_M_S = 1e-3  # below this airspeed the aerodynamic terms are set to zero


@njit(cache=True)
def _derivatives_into(x, u, prm, out):
    """Write dx/dt for state ``x`` and controls ``u`` (parameter array ``prm``) into ``out``,
    in calm air."""
    _derivatives_wind_into(x, u, prm, 0.0, 0.0, 0.0, out)


@njit(cache=True)
def _body_wind(x, wn, we, wd):
    """The wind (north, east, down) [m/s] in body axes: the NED-to-body rotation of ``x``."""
    sphi = math.sin(x[X_PHI])
    cphi = math.cos(x[X_PHI])
    sth = math.sin(x[X_THETA])
    cth = math.cos(x[X_THETA])
    spsi = math.sin(x[X_PSI])
    cpsi = math.cos(x[X_PSI])
    bx = cth * cpsi * wn + cth * spsi * we - sth * wd
    by = (sphi * sth * cpsi - cphi * spsi) * wn + (sphi * sth * spsi + cphi * cpsi) * we
    by += sphi * cth * wd
    bz = (cphi * sth * cpsi + sphi * spsi) * wn + (cphi * sth * spsi - sphi * cpsi) * we
    bz += cphi * cth * wd
    return bx, by, bz


@njit(cache=True)
def _derivatives_wind_into(x, u, prm, wn, we, wd, out):
    """Write dx/dt into ``out`` in a wind (north, east, down) [m/s].

    The state's body velocity is the inertial one (over the ground); the aerodynamics see the
    velocity through the air, the inertial less the wind in body axes. Its rate, for the
    alpha-dot derivative, is the inertial rate plus the body's rotation against the wind
    (omega x wind_body: a steady wind is fixed on the ground, not in the body); the gusts'
    own rate is left out of alpha-dot. With no wind every term is the calm one exactly.
    """
    phi = x[X_PHI]
    theta = x[X_THETA]
    psi = x[X_PSI]
    ub = x[X_U]
    vb = x[X_V]
    wb = x[X_W]
    p = x[X_P]
    q = x[X_Q]
    r = x[X_R]

    m = prm[P_MASS]
    g = prm[P_G]
    jx = prm[P_JX]
    jy = prm[P_JY]
    jz = prm[P_JZ]
    jxz = prm[P_JXZ]

    sphi = math.sin(phi)
    cphi = math.cos(phi)
    sth = math.sin(theta)
    cth = math.cos(theta)
    spsi = math.sin(psi)
    cpsi = math.cos(psi)

    # Navigation equations (body velocity rotated to NED).
    out[X_N] = (
        ub * cth * cpsi
        + vb * (sphi * sth * cpsi - cphi * spsi)
        + wb * (cphi * sth * cpsi + sphi * spsi)
    )
    out[X_E] = (
        ub * cth * spsi
        + vb * (sphi * sth * spsi + cphi * cpsi)
        + wb * (cphi * sth * spsi - sphi * cpsi)
    )
    out[X_D] = -ub * sth + vb * sphi * cth + wb * cphi * cth

    # Euler-angle kinematics (Box 1).
    out[X_PHI] = p + (q * sphi + r * cphi) * sth / cth
    out[X_THETA] = q * cphi - r * sphi
    out[X_PSI] = (q * sphi + r * cphi) / cth

    # Forces: thrust along body x, aerodynamic forces from stability-axis CL, CD and body CY.
    fx = prm[P_THRUST_ON] * u[U_THR] * prm[P_T_MAX]
    fy = 0.0
    fz = 0.0
    ua = ub
    va = vb
    wa = wb
    bx = 0.0
    by = 0.0
    bz = 0.0
    windy = wn != 0.0 or we != 0.0 or wd != 0.0
    if windy:
        bx, by, bz = _body_wind(x, wn, we, wd)
        ua = ub - bx
        va = vb - by
        wa = wb - bz
    vt = math.sqrt(ua * ua + va * va + wa * wa)
    aero = prm[P_AERO_ON] > 0.5 and vt > _V_MIN_M_S
    alpha = 0.0
    beta = 0.0
    qbar_s = 0.0
    half_v = 1.0
    if aero:
        alpha = math.atan2(wa, ua)
        beta = math.asin(va / vt)
        qbar_s = 0.5 * isa_density(-x[X_D]) * vt * vt * prm[P_S]
        half_v = 0.5 / vt
        c_hat = prm[P_C] * half_v
        cl = prm[P_CL0] + prm[P_CLA] * alpha + prm[P_CLQ] * q * c_hat + prm[P_CLDE] * u[U_DE]
        # Parabolic polar through Nelson's CD0, CD_alpha at CL0 (NavionAirframe.drag_coefficient).
        cd = prm[P_CDMIN] + prm[P_KIND] * (cl - prm[P_CLMIND]) ** 2
        cy = prm[P_CYB] * beta + prm[P_CYDR] * u[U_DR]
        sa = math.sin(alpha)
        ca = math.cos(alpha)
        # Stability axes -> body axes: lift is normal to the stability x-axis, drag along -x_s.
        fx += qbar_s * (cl * sa - cd * ca)
        fz += qbar_s * (-cl * ca - cd * sa)
        fy += qbar_s * cy

    udot = r * vb - q * wb + fx / m - g * sth
    vdot = -r * ub + p * wb + fy / m + g * cth * sphi
    wdot = q * ub - p * vb + fz / m + g * cth * cphi
    out[X_U] = udot
    out[X_V] = vdot
    out[X_W] = wdot

    # Moments.  alpha_dot follows from u_dot, w_dot (no CL_alphadot term), so no implicit loop.
    mom_l = 0.0
    mom_m = 0.0
    mom_n = 0.0
    if aero:
        sa = math.sin(alpha)
        ca = math.cos(alpha)
        uadot = udot
        wadot = wdot
        if windy:
            uadot += q * bz - r * by
            wadot += p * by - q * bx
        uw2 = ua * ua + wa * wa
        alphadot = (ua * wadot - wa * uadot) / uw2 if uw2 > 0.0 else 0.0
        c_hat = prm[P_C] * half_v
        b_hat = prm[P_B] * half_v
        cm = (
            prm[P_CM0]
            + prm[P_CMA] * alpha
            + prm[P_CMQ] * q * c_hat
            + prm[P_CMAD] * alphadot * c_hat
            + prm[P_CMDE] * u[U_DE]
        )
        # Body rates into stability axes, stability-axis moments back to body axes.
        ps = p * ca + r * sa
        rs = -p * sa + r * ca
        cl_s = (
            prm[P_CLB] * beta
            + prm[P_CLP] * ps * b_hat
            + prm[P_CLR] * rs * b_hat
            + prm[P_CLDA] * u[U_DA]
            + prm[P_CLDR] * u[U_DR]
        )
        cn_s = (
            prm[P_CNB] * beta
            + prm[P_CNP] * ps * b_hat
            + prm[P_CNR] * rs * b_hat
            + prm[P_CNDA] * u[U_DA]
            + prm[P_CNDR] * u[U_DR]
        )
        qsb = qbar_s * prm[P_B]
        mom_l = qsb * (cl_s * ca - cn_s * sa)
        mom_n = qsb * (cl_s * sa + cn_s * ca)
        mom_m = qbar_s * prm[P_C] * cm

    # Rotational dynamics (Box 1 in the Stevens & Lewis form, see module docstring).
    gam = jx * jz - jxz * jxz
    c1 = ((jy - jz) * jz - jxz * jxz) / gam
    c2 = (jx - jy + jz) * jxz / gam
    c3 = jz / gam
    c4 = jxz / gam
    c5 = (jz - jx) / jy
    c6 = jxz / jy
    c7 = 1.0 / jy
    c8 = ((jx - jy) * jx + jxz * jxz) / gam
    c9 = jx / gam
    out[X_P] = (c1 * r + c2 * p) * q + c3 * mom_l + c4 * mom_n
    out[X_Q] = c5 * p * r - c6 * (p * p - r * r) + c7 * mom_m
    out[X_R] = (c8 * p - c2 * r) * q + c4 * mom_l + c9 * mom_n


@njit(cache=True)
def _derivatives(x, u, prm):
    """dx/dt as a new array (see :func:`_derivatives_into`)."""
    out = np.empty(12)
    _derivatives_into(x, u, prm, out)
    return out


@njit(cache=True)
def _rk4_step_into(x, u, prm, dt, k1, k2, k3, k4, tmp):
    """Advance ``x`` in place by one classical RK4 step of ``dt`` [s], controls held (ZOH).

    ``k1..k4`` and ``tmp`` are caller-owned 12-element work arrays (no allocation in the loop).
    """
    n = x.shape[0]
    _derivatives_into(x, u, prm, k1)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * dt * k1[i]
    _derivatives_into(tmp, u, prm, k2)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * dt * k2[i]
    _derivatives_into(tmp, u, prm, k3)
    for i in range(n):
        tmp[i] = x[i] + dt * k3[i]
    _derivatives_into(tmp, u, prm, k4)
    for i in range(n):
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True)
def _rk4_step_wind_into(x, u, prm, dt, w0, w1, k1, k2, k3, k4, tmp):
    """:func:`_rk4_step_into` in a wind that moves linearly from ``w0`` to ``w1`` (NED [m/s],
    3 each) over the step: the stages see it at their own times."""
    n = x.shape[0]
    mn = 0.5 * (w0[0] + w1[0])
    me = 0.5 * (w0[1] + w1[1])
    md = 0.5 * (w0[2] + w1[2])
    _derivatives_wind_into(x, u, prm, w0[0], w0[1], w0[2], k1)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * dt * k1[i]
    _derivatives_wind_into(tmp, u, prm, mn, me, md, k2)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * dt * k2[i]
    _derivatives_wind_into(tmp, u, prm, mn, me, md, k3)
    for i in range(n):
        tmp[i] = x[i] + dt * k3[i]
    _derivatives_wind_into(tmp, u, prm, w1[0], w1[1], w1[2], k4)
    for i in range(n):
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True)
def _simulate(x0, u, prm, dt, n_steps):
    """Open-loop RK4 flight with controls frozen; returns the (n_steps + 1, 12) trajectory."""
    traj = np.empty((n_steps + 1, 12))
    x = x0.copy()
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    tmp = np.empty(12)
    traj[0] = x
    for i in range(n_steps):
        _rk4_step_into(x, u, prm, dt, k1, k2, k3, k4, tmp)
        traj[i + 1] = x
    return traj


@njit(cache=True)
def _air_data(x, u, prm):
    """(airspeed [m/s], alpha [rad], beta [rad], load factor lift / weight [-]) at ``x``, ``u``."""
    return _air_data_wind(x, u, prm, 0.0, 0.0, 0.0)


@njit(cache=True)
def _air_data_wind(x, u, prm, wn, we, wd):
    """:func:`_air_data` in a wind (north, east, down) [m/s]: from the velocity through the air."""
    ub = x[X_U]
    vb = x[X_V]
    wb = x[X_W]
    if wn != 0.0 or we != 0.0 or wd != 0.0:
        bx, by, bz = _body_wind(x, wn, we, wd)
        ub -= bx
        vb -= by
        wb -= bz
    vt = math.sqrt(ub * ub + vb * vb + wb * wb)
    if vt <= _V_MIN_M_S:
        return vt, 0.0, 0.0, 0.0
    alpha = math.atan2(wb, ub)
    beta = math.asin(vb / vt)
    n_lift = 0.0
    if prm[P_AERO_ON] > 0.5:
        qbar_s = 0.5 * isa_density(-x[X_D]) * vt * vt * prm[P_S]
        cl = (
            prm[P_CL0]
            + prm[P_CLA] * alpha
            + prm[P_CLQ] * x[X_Q] * prm[P_C] * 0.5 / vt
            + prm[P_CLDE] * u[U_DE]
        )
        n_lift = qbar_s * cl / (prm[P_MASS] * prm[P_G])
    return vt, alpha, beta, n_lift


def _as_params(params: NavionAirframe | np.ndarray) -> np.ndarray:
    if isinstance(params, NavionAirframe):
        return params.to_array()
    return np.ascontiguousarray(params, dtype=np.float64)


def derivatives(x: np.ndarray, u: np.ndarray, params: NavionAirframe | np.ndarray) -> np.ndarray:
    """State derivative dx/dt of the 6-DOF model (Box 1).

    Parameters
    ----------
    x : (12,) state ``[north, east, down [m], phi, theta, psi [rad], u, v, w [m/s], p, q, r
        [rad/s]]``.
    u : (4,) controls ``[elevator, aileron, rudder [rad], throttle [0-1]]``; no limits applied.
    params : airframe, or its :meth:`~NavionAirframe.to_array` form.
    """
    return _derivatives(
        np.ascontiguousarray(x, dtype=np.float64),
        np.ascontiguousarray(u, dtype=np.float64),
        _as_params(params),
    )


def rk4_step(
    x: np.ndarray, u: np.ndarray, dt_s: float, params: NavionAirframe | np.ndarray
) -> np.ndarray:
    """One classical RK4 step of ``dt_s`` [s] with the controls held; returns the new state."""
    xn = np.array(x, dtype=np.float64)
    w = [np.empty(12) for _ in range(5)]
    _rk4_step_into(xn, np.ascontiguousarray(u, dtype=np.float64), _as_params(params), dt_s, *w)
    return xn


def simulate(
    x0: np.ndarray,
    u: np.ndarray,
    t_s: float,
    dt_s: float,
    params: NavionAirframe | np.ndarray,
) -> np.ndarray:
    """Open-loop flight for ``t_s`` [s] with the controls frozen at ``u``.

    Returns the ``(round(t_s / dt_s) + 1, 12)`` state history, first row ``x0``.
    """
    n = int(round(t_s / dt_s))
    return _simulate(
        np.ascontiguousarray(x0, dtype=np.float64),
        np.ascontiguousarray(u, dtype=np.float64),
        _as_params(params),
        float(dt_s),
        n,
    )


def air_data(
    x: np.ndarray, u: np.ndarray, params: NavionAirframe | np.ndarray
) -> tuple[float, float, float, float]:
    """Airspeed [m/s], angle of attack [rad], sideslip [rad] and load factor L / W [-]."""
    return _air_data(
        np.ascontiguousarray(x, dtype=np.float64),
        np.ascontiguousarray(u, dtype=np.float64),
        _as_params(params),
    )
