"""The jitted control laws of the three autopilots (paper Sections 4.1-4.3), run inside the
flight loop at every integration step."""

from __future__ import annotations

import math

from numba import njit

from .airframe import (
    P_B,
    P_CL0,
    P_CLA,
    P_CLDA,
    P_CLDE,
    P_CLP,
    P_DA_MAX,
    P_DA_RATE,
    P_DE_MAX,
    P_DE_RATE,
    P_DR_MAX,
    P_DR_RATE,
    P_G,
    P_MASS,
    P_S,
    P_THR_RATE,
)
from .atmosphere import isa_density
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
    G_N_LIMIT,
    G_P_CMD_MAX,
    G_P_DOT_CMD_MAX,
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
    I_PHI_CMD,
    I_PSI,
    I_V,
)
from .dynamics import (
    X_D,
    X_E,
    X_N,
    X_P,
    X_PHI,
    X_PSI,
    X_Q,
    X_R,
    X_THETA,
    X_U,
    X_V,
    X_W,
    _air_data_wind,
)
from .trim import T_DA, T_DE, T_DR, T_OMEGA, T_PHI, T_THETA, T_THR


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
def reference_at(t, dt_ref, ref_x, ref_y, ref_psi, ref_w):
    """The reference at ``t`` [s] into a call: (north [m], east [m], course [rad], turn rate
    [rad/s]).

    The reference is the planner's own prediction sampled every ``dt_ref``: points
    ``ref_x, ref_y`` (the start included), the heading ``ref_psi`` and turn rate ``ref_w`` of
    each chord between them.  The position runs along the chords; the course and turn rate are
    the chords' values at their mid-times, linear in between.
    """
    n = ref_psi.shape[0]
    u = t / dt_ref
    k = int(u)
    if k > n - 1:
        k = n - 1
    f = u - k
    px = ref_x[k] + f * (ref_x[k + 1] - ref_x[k])
    py = ref_y[k] + f * (ref_y[k + 1] - ref_y[k])
    j = u - 0.5
    if j <= 0.0:
        return px, py, ref_psi[0] + j * ref_w[0] * dt_ref, ref_w[0]
    if j >= n - 1:
        return px, py, ref_psi[n - 1] + (j - (n - 1)) * ref_w[n - 1] * dt_ref, ref_w[n - 1]
    i = int(j)
    g = j - i
    psi = ref_psi[i] + g * (ref_psi[i + 1] - ref_psi[i])
    w = ref_w[i] + g * (ref_w[i + 1] - ref_w[i])
    return px, py, psi, w


@njit(cache=True)
def heading_hold(x, course, vt, beta, px, py, psi_ref, w_ref, integ, gk, table, prm, dt):
    """Heading hold / directional autopilot (Sec. 4.3): aileron and rudder commands.

    The bank command is the coordinated-turn bank of the reference's turn rate plus PI on the
    course error against the reference course, shifted towards the reference path by the
    cross-track error; the correction is limited to +-G_PHI_CORR_MAX and the command to the
    load-factor bank limit +-G_PHI_MAX.  PID on the bank error drives the ailerons; sideslip
    and the yaw-rate error against the steady turn's drive the rudder.
    """
    g = prm[P_G]
    phi = x[X_PHI]
    sth = math.sin(x[X_THETA])
    cth = math.cos(x[X_THETA])
    phi_ff = _interp_col(table, T_PHI, T_OMEGA, w_ref)
    da_ff = _interp_col(table, T_DA, T_OMEGA, w_ref)
    dr_ff = _interp_col(table, T_DR, T_OMEGA, w_ref)

    psi_c = psi_ref
    k_xt = gk[G_K_XTRACK]
    if k_xt != 0.0:
        e_y = -(x[X_N] - px) * math.sin(psi_ref) + (x[X_E] - py) * math.cos(psi_ref)
        dpsi = -k_xt * e_y
        lim = gk[G_XTRACK_HEADING_MAX]
        if dpsi > lim:
            dpsi = lim
        elif dpsi < -lim:
            dpsi = -lim
        psi_c += dpsi
    phi_max = gk[G_PHI_MAX]
    corr = gk[G_PHI_CORR_MAX]
    lo = phi_ff - corr
    hi = phi_ff + corr
    if lo < -phi_max:
        lo = -phi_max
    if hi > phi_max:
        hi = phi_max
    if lo > hi:  # a feedforward beyond the limit: hold the limit
        lo = hi = phi_max if phi_ff > 0.0 else -phi_max
    phi_c, integ[I_PSI] = _pid(
        course - psi_c,
        0.0,
        integ[I_PSI],
        gk[G_K_PSI],
        0.0,
        gk[G_KI_PSI],
        phi_ff,
        lo,
        hi,
        gk[G_XI_PSI_MAX],
        dt,
    )

    # the bank command moves at most G_P_CMD_MAX; its rate is the roll rate the bank loop
    # tracks, with the aileron that holds it against roll damping (Cl_da da = -Cl_p p b / 2V)
    # Towards the bank limit it slows down so that it could stop there at the roll
    # acceleration G_P_DOT_CMD_MAX: the bank loop then arrives without overshooting the limit.
    prev = integ[I_PHI_CMD]
    p_max = gk[G_P_CMD_MAX]
    room = phi_max - abs(prev)
    p_stop = math.sqrt(2.0 * gk[G_P_DOT_CMD_MAX] * room) if room > 0.0 else 0.0
    up = p_max * dt
    down = p_max * dt
    if prev >= 0.0 and p_stop < p_max:
        up = p_stop * dt
    if prev <= 0.0 and p_stop < p_max:
        down = p_stop * dt
    if phi_c > prev + up:
        phi_c = prev + up
    elif phi_c < prev - down:
        phi_c = prev - down
    integ[I_PHI_CMD] = phi_c
    p_ref = (phi_c - prev) / dt
    da_ff -= prm[P_CLP] / prm[P_CLDA] * prm[P_B] / (2.0 * vt) * p_ref

    # bank PID -> aileron (rate error about the steady-turn roll rate plus the command's)
    psidot_phi = g * math.tan(phi) / vt
    da_max = prm[P_DA_MAX]
    da_c, integ[I_PHI] = _pid(
        phi - phi_c,
        x[X_P] + psidot_phi * sth - p_ref,
        integ[I_PHI],
        gk[G_K_PHI],
        gk[G_K_P],
        gk[G_KI_PHI],
        da_ff,
        -da_max,
        da_max,
        gk[G_XI_PHI_MAX],
        dt,
    )

    # coordination: sideslip + yaw-rate error -> rudder
    dr_max = prm[P_DR_MAX]
    r_ref = g * math.sin(phi) * cth / vt
    dr_c = dr_ff - gk[G_K_BETA] * beta - gk[G_K_R] * (x[X_R] - r_ref)
    if dr_c > dr_max:
        dr_c = dr_max
    elif dr_c < -dr_max:
        dr_c = -dr_max
    return da_c, dr_c


@njit(cache=True)
def altitude_hold(x, vt, alpha, act_de, integ, gk, table, prm, dt):
    """Altitude hold (Sec. 4.1): elevator command.

    PID on the altitude error (the D term is the vertical speed) commands the pitch, about the
    steady turn's pitch at the actual bank; pitch attitude and turn-compensated pitch rate
    feedback drive the elevator.  The pull is limited: the pitch command never asks for more
    angle of attack than gives the load factor G_N_LIMIT (an alpha limiter), and the altitude
    integrator holds while it is limited. ``vt`` and ``alpha`` are the air data (through the
    air), the vertical speed the inertial one.
    """
    g = prm[P_G]
    phi = x[X_PHI]
    theta = x[X_THETA]
    sphi = math.sin(phi)
    cphi = math.cos(phi)
    sth = math.sin(theta)
    cth = math.cos(theta)
    h = -x[X_D]
    hdot = x[X_U] * sth - x[X_V] * sphi * cth - x[X_W] * cphi * cth
    th_ff = _interp_col(table, T_THETA, T_PHI, phi)
    de_ff = _interp_col(table, T_DE, T_PHI, phi)
    dth = gk[G_THETA_DEV_MAX]
    # Pull limit: the angle of attack whose lift gives the load factor G_N_LIMIT at this
    # airspeed bounds the pitch command above the flight path (theta - gamma = alpha cos(phi)).
    qbar_s = 0.5 * isa_density(h) * vt * vt * prm[P_S]
    cl_lim = gk[G_N_LIMIT] * prm[P_MASS] * g / qbar_s
    alpha_lim = (cl_lim - prm[P_CL0] - prm[P_CLDE] * act_de) / prm[P_CLA]
    th_top = theta - (alpha - alpha_lim) * cphi
    hi = th_ff + dth
    if th_top < hi:
        hi = th_top
    lo = th_ff - dth
    if hi < lo:
        lo = hi
    xi_h = integ[I_H]
    th_c, integ[I_H] = _pid(
        h - gk[G_H_REF],
        hdot,
        xi_h,
        gk[G_K_H],
        gk[G_K_HDOT],
        gk[G_KI_H],
        th_ff,
        lo,
        hi,
        gk[G_XI_H_MAX],
        dt,
    )
    de_max = prm[P_DE_MAX]
    q_ref = g * math.tan(phi) / vt * sphi * cth
    de_c = de_ff - gk[G_K_THETA] * (theta - th_c) - gk[G_K_Q] * (x[X_Q] - q_ref)
    if de_c > de_max:
        de_c = de_max
    elif de_c < -de_max:
        de_c = -de_max
    return de_c


@njit(cache=True)
def velocity_hold(vt, phi, integ, gk, table, dt):
    """Velocity hold (Sec. 4.2): PI on the airspeed error to the throttle, about the steady
    turn's throttle at the actual bank (the plant is first order, so no D term)."""
    thr_ff = _interp_col(table, T_THR, T_PHI, phi)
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
    return thr_c


@njit(cache=True)
def autopilot_step(x, act, integ, gk, table, px, py, psi_ref, w_ref, prm, dt, wn, we, wd):
    """Run the three autopilots once against the reference (position, course, turn rate) and
    slew the actuators ``act = [de, da, dr, throttle]`` in place.  Returns (airspeed, alpha,
    beta, load factor) at the step's start, in the wind (north, east, down) [m/s] there:
    the air data come from the velocity through the air, the course and the cross-track error
    from the inertial velocity and position, so the heading hold crabs into a crosswind."""
    vt, alpha, beta, n_lift = _air_data_wind(x, act, prm, wn, we, wd)
    course = _course(x)
    da_c, dr_c = heading_hold(
        x, course, vt, beta, px, py, psi_ref, w_ref, integ, gk, table, prm, dt
    )
    de_c = altitude_hold(x, vt, alpha, act[0], integ, gk, table, prm, dt)
    thr_c = velocity_hold(vt, x[X_PHI], integ, gk, table, dt)
    de_max = prm[P_DE_MAX]
    da_max = prm[P_DA_MAX]
    dr_max = prm[P_DR_MAX]
    act[0] = _slew(act[0], de_c, prm[P_DE_RATE], -de_max, de_max, dt)
    act[1] = _slew(act[1], da_c, prm[P_DA_RATE], -da_max, da_max, dt)
    act[2] = _slew(act[2], dr_c, prm[P_DR_RATE], -dr_max, dr_max, dt)
    act[3] = _slew(act[3], thr_c, prm[P_THR_RATE], 0.0, 1.0, dt)
    return vt, alpha, beta, n_lift
