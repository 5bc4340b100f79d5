"""The jitted control laws of the three autopilots (paper Sections 4.1-4.3), run inside the
flight loop at every integration step."""

from __future__ import annotations

import math

from numba import njit

from .airframe import (
    P_DA_MAX,
    P_DA_RATE,
    P_DE_MAX,
    P_DE_RATE,
    P_DR_MAX,
    P_DR_RATE,
    P_G,
    P_THR_RATE,
)
from .design import (
    G_H_REF,
    G_K_BETA,
    G_K_H,
    G_K_HDOT,
    G_K_P,
    G_K_PHI,
    G_K_PSI,
    G_K_Q,
    G_K_R,
    G_K_THETA,
    G_K_V,
    G_K_XTRACK,
    G_KI_H,
    G_KI_PHI,
    G_KI_PSI,
    G_KI_V,
    G_PHI_CORR_MAX,
    G_PHI_MAX,
    G_THETA_DEV_MAX,
    G_V_REF,
    G_XI_H_MAX,
    G_XI_PHI_MAX,
    G_XI_PSI_MAX,
    G_XI_V_MAX,
    G_XTRACK_HEADING_MAX,
    I_H,
    I_PHI,
    I_PSI,
    I_V,
)
from .dynamics import X_D, X_E, X_N, X_P, X_PHI, X_PSI, X_Q, X_R, X_THETA, X_U, X_V, X_W, _air_data
from .trim import T_DE, T_PHI, T_THETA, T_THR

# Per-call references.
R_PSI0 = 0
R_OMEGA = 1
R_X0 = 2
R_Y0 = 3
R_PHI_FF = 4
R_DA_FF = 5
R_DR_FF = 6
R_V_ARC = 7
N_REF = 8


@njit(cache=True)
def _interp_col(table, col, key_col, key):
    """Linear interpolation of ``table[:, col]`` at ``key`` on ascending ``table[:, key_col]``."""
    n = table.shape[0]
    if key <= table[0, key_col]:
        return table[0, col]
    if key >= table[n - 1, key_col]:
        return table[n - 1, col]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if table[mid, key_col] <= key:
            lo = mid
        else:
            hi = mid
    f = (key - table[lo, key_col]) / (table[hi, key_col] - table[lo, key_col])
    return table[lo, col] + f * (table[hi, col] - table[lo, col])


@njit(cache=True)
def _pid(err, rate_err, xi, kp, kd, ki, u_ff, lo, hi, xi_max, dt):
    """One PID update ``u = u_ff - kp err - kd rate_err - ki xi`` with anti-windup.

    The integrator (of ``err``) is frozen while the output is saturated and integrating would
    push it further into saturation (conditional integration), and clamped to ``+-xi_max``.
    Returns ``(u_saturated, xi_new)``.
    """
    u = u_ff - kp * err - kd * rate_err - ki * xi
    push = -ki * err  # du/dt contribution of integrating
    if not ((u >= hi and push > 0.0) or (u <= lo and push < 0.0)):
        xi = xi + err * dt
        if xi > xi_max:
            xi = xi_max
        elif xi < -xi_max:
            xi = -xi_max
        u = u_ff - kp * err - kd * rate_err - ki * xi
    if u > hi:
        u = hi
    elif u < lo:
        u = lo
    return u, xi


@njit(cache=True)
def _slew(cur, cmd, rate, lim_lo, lim_hi, dt):
    """Rate- then position-limited actuator update."""
    step = rate * dt
    d = cmd - cur
    if d > step:
        d = step
    elif d < -step:
        d = -step
    out = cur + d
    if out > lim_hi:
        out = lim_hi
    elif out < lim_lo:
        out = lim_lo
    return out


@njit(cache=True)
def _course(x):
    """Course angle [rad]: direction of the horizontal inertial velocity, unwrapped next to psi.

    This is the heading of eq. (1) (x_dot = v cos psi); it differs from the yaw angle by about
    beta cos(phi) + alpha sin(phi) (1-2 deg in the planner's turns).
    """
    phi = x[X_PHI]
    theta = x[X_THETA]
    psi = x[X_PSI]
    sphi = math.sin(phi)
    cphi = math.cos(phi)
    sth = math.sin(theta)
    cth = math.cos(theta)
    ub = x[X_U]
    vb = x[X_V]
    wb = x[X_W]
    # Velocity in the heading-aligned horizontal frame (yaw removed): forward and right.
    fwd = ub * cth + vb * sphi * sth + wb * cphi * sth
    right = vb * cphi - wb * sphi
    return psi + math.atan2(right, fwd)


@njit(cache=True)
def _autopilot_step(x, act, integ, gk, table, ref, t, prm, dt):
    """Run all autopilots once at time ``t`` [s] since the turn began; update ``act`` in place.

    ``act`` = actuator positions ``[de, da, dr, throttle]``, ``integ`` = integrator states,
    ``ref`` = per-turn references (see ``R_*``), ``table`` = turn-trim table.
    """
    g = prm[P_G]
    phi = x[X_PHI]
    theta = x[X_THETA]
    p = x[X_P]
    q = x[X_Q]
    r = x[X_R]
    vt, alpha, beta, n_lift = _air_data(x, act, prm)
    sphi = math.sin(phi)
    cphi = math.cos(phi)
    sth = math.sin(theta)
    cth = math.cos(theta)
    h = -x[X_D]
    hdot = x[X_U] * sth - x[X_V] * sphi * cth - x[X_W] * cphi * cth
    course = _course(x)

    # Longitudinal feedforward scheduled on the actual bank (even in phi, so no linear feedback).
    th_ff = _interp_col(table, T_THETA, T_PHI, phi)
    de_ff = _interp_col(table, T_DE, T_PHI, phi)
    thr_ff = _interp_col(table, T_THR, T_PHI, phi)

    # ---- heading hold -> bank command
    omega = ref[R_OMEGA]
    psi_ref = ref[R_PSI0] + omega * t
    k_xt = gk[G_K_XTRACK]
    if k_xt != 0.0:
        v_ref = ref[R_V_ARC]
        if abs(omega) > 1e-9:
            xp = ref[R_X0] + v_ref / omega * (math.sin(psi_ref) - math.sin(ref[R_PSI0]))
            yp = ref[R_Y0] + v_ref / omega * (math.cos(ref[R_PSI0]) - math.cos(psi_ref))
        else:
            xp = ref[R_X0] + v_ref * t * math.cos(ref[R_PSI0])
            yp = ref[R_Y0] + v_ref * t * math.sin(ref[R_PSI0])
        e_y = -(x[X_N] - xp) * math.sin(psi_ref) + (x[X_E] - yp) * math.cos(psi_ref)
        dpsi = -k_xt * e_y
        lim = gk[G_XTRACK_HEADING_MAX]
        if dpsi > lim:
            dpsi = lim
        elif dpsi < -lim:
            dpsi = -lim
        psi_ref += dpsi
    # PI on the course error; the correction to the bank feedforward is limited to
    # +-G_PHI_CORR_MAX (a saturated high-gain heading loop relay-oscillates otherwise), the bank
    # command to +-G_PHI_MAX.
    phi_max = gk[G_PHI_MAX]
    corr = gk[G_PHI_CORR_MAX]
    lo = ref[R_PHI_FF] - corr
    hi = ref[R_PHI_FF] + corr
    if lo < -phi_max:
        lo = -phi_max
    if hi > phi_max:
        hi = phi_max
    phi_c, integ[I_PSI] = _pid(
        course - psi_ref,
        0.0,
        integ[I_PSI],
        gk[G_K_PSI],
        0.0,
        gk[G_KI_PSI],
        ref[R_PHI_FF],
        lo,
        hi,
        gk[G_XI_PSI_MAX],
        dt,
    )

    # ---- bank PID -> aileron (rate error about the steady-turn roll rate)
    psidot_phi = g * math.tan(phi) / vt
    da_max = prm[P_DA_MAX]
    da_c, integ[I_PHI] = _pid(
        phi - phi_c,
        p + psidot_phi * sth,
        integ[I_PHI],
        gk[G_K_PHI],
        gk[G_K_P],
        gk[G_KI_PHI],
        ref[R_DA_FF],
        -da_max,
        da_max,
        gk[G_XI_PHI_MAX],
        dt,
    )

    # ---- coordination: sideslip + yaw-rate error -> rudder
    dr_max = prm[P_DR_MAX]
    r_ref = g * sphi * cth / vt
    dr_c = ref[R_DR_FF] - gk[G_K_BETA] * beta - gk[G_K_R] * (r - r_ref)
    if dr_c > dr_max:
        dr_c = dr_max
    elif dr_c < -dr_max:
        dr_c = -dr_max

    # ---- altitude PID (D = vertical speed) -> pitch command
    dth = gk[G_THETA_DEV_MAX]
    th_c, integ[I_H] = _pid(
        h - gk[G_H_REF],
        hdot,
        integ[I_H],
        gk[G_K_H],
        gk[G_K_HDOT],
        gk[G_KI_H],
        th_ff,
        th_ff - dth,
        th_ff + dth,
        gk[G_XI_H_MAX],
        dt,
    )

    # ---- pitch attitude + turn-compensated pitch rate -> elevator
    de_max = prm[P_DE_MAX]
    q_ref = psidot_phi * sphi * cth
    de_c = de_ff - gk[G_K_THETA] * (theta - th_c) - gk[G_K_Q] * (q - q_ref)
    if de_c > de_max:
        de_c = de_max
    elif de_c < -de_max:
        de_c = -de_max

    # ---- velocity hold -> throttle
    thr_c, integ[I_V] = _pid(
        vt - gk[G_V_REF],
        0.0,
        integ[I_V],
        gk[G_K_V],
        0.0,
        gk[G_KI_V],
        thr_ff,
        0.0,
        1.0,
        gk[G_XI_V_MAX],
        dt,
    )

    # ---- actuators
    act[0] = _slew(act[0], de_c, prm[P_DE_RATE], -de_max, de_max, dt)
    act[1] = _slew(act[1], da_c, prm[P_DA_RATE], -da_max, da_max, dt)
    act[2] = _slew(act[2], dr_c, prm[P_DR_RATE], -dr_max, dr_max, dt)
    act[3] = _slew(act[3], thr_c, prm[P_THR_RATE], 0.0, 1.0, dt)
    return vt, beta, n_lift
