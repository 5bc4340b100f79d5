"""Longitudinal gain design by successive loop closure: pitch, airspeed, altitude (Sec. 4.1-4.2)."""

from __future__ import annotations

import numpy as np

from .airframe import NavionAirframe
from .dynamics import X_U, X_W
from .linear import split
from .spec import DesignSpec, pad, pair, place_structured, rate_lag
from .trim import TrimPoint


def altitude_bandwidth(tau_s: float, omega_pitch: float, spec: DesignSpec) -> float:
    """Altitude-loop natural frequency [rad/s] for turn duration ``tau_s`` (Sec. 4.1).

    A turn change disturbs the lift balance once every ``tau``; the loop is given the bandwidth
    that lets it settle (2 %, 4 / (zeta omega)) within ``alt_settle_fraction * tau``, capped at
    ``omega_pitch / alt_separation`` (it must stay slower than the pitch loop it drives) and
    floored at ``omega_alt_min``.
    """
    want = 4.0 / (spec.zeta_alt * spec.alt_settle_fraction * tau_s)
    return float(np.clip(want, spec.omega_alt_min, omega_pitch / spec.alt_separation))


def design_longitudinal(
    airframe: NavionAirframe,
    trim: TrimPoint,
    a_full: np.ndarray,
    b_full: np.ndarray,
    w_sp: float,
    tau_s: float,
    spec: DesignSpec,
) -> dict:
    """Longitudinal successive loop closure, states ``[u, w, q, theta, h]`` (h = -down).

    (1) pitch attitude + rate -> elevator: the short-period pair placed exactly;
    (2) airspeed PI -> throttle on ``V / dt = a_V2 / (s + a_V1)``;
    (3) altitude PID (D = vertical speed) -> pitch command on
        ``h / theta_c = K_theta V / (s (T_gamma s + 1))``, closed loop
        ``(s^2 + 2 zeta w s + w^2)(s + 1 / T_gamma)`` with ``w`` from :func:`altitude_bandwidth`.
    """
    sub = split(a_full, b_full)
    v0 = trim.speed_m_s
    u0, w0 = trim.state[X_U], trim.state[X_W]
    t = np.diag([1.0, 1.0, 1.0, 1.0, -1.0])
    a_lon = t @ sub["lon"][0] @ t
    b_lon = t @ sub["lon"][1]
    b_de, b_thr = b_lon[:, 0], b_lon[:, 1]
    c_u, c_w, c_q, c_th, c_h = np.eye(5)
    c_v = (u0 * c_u + w0 * c_w) / v0
    c_hdot = a_lon[4]
    targets: dict[str, list[complex]] = {}

    # (1) pitch, placed on the model with the elevator lag (input: elevator command).
    tau_e = rate_lag(airframe.elevator_rate_rad_s, spec)
    a_lag = np.zeros((6, 6))
    a_lag[:5, :5] = a_lon
    a_lag[:5, 5] = b_de
    a_lag[5, 5] = -1.0 / tau_e
    b_lag = np.eye(6)[5] / tau_e
    w_pitch = spec.omega_pitch or spec.pitch_frequency_ratio * w_sp
    targets["pitch"] = pair(w_pitch, spec.zeta_pitch)
    k_theta, k_q = place_structured(
        a_lag, b_lag, np.vstack([pad(c_th, 6), pad(c_q, 6)]), targets["pitch"]
    )
    # The outer loops are designed on the lag-free model with these gains.
    a1 = a_lon - np.outer(b_de, k_theta * c_th + k_q * c_q)
    b_thc = b_de * k_theta
    sp = [1, 2, 3]  # DC gain theta / theta_c on the short-period states (u held)
    k_dc = float(-np.linalg.solve(a1[np.ix_(sp, sp)], b_thc[sp])[2])

    a_v1 = -float(c_v @ a1 @ np.array([u0, w0, 0, 0, 0]) / v0)
    a_v2 = float(c_v @ b_thr)
    w_v, z_v = spec.omega_speed, spec.zeta_speed
    k_v = (2 * z_v * w_v - a_v1) / a_v2
    ki_v = w_v**2 / a_v2
    targets["speed"] = pair(w_v, z_v)

    t_gam = -1.0 / float(a_lon[1, 1])  # path lag behind pitch, -1 / Z_w
    w_alt = altitude_bandwidth(tau_s, w_pitch, spec)
    z_h = spec.zeta_alt
    kv_ = k_dc * v0
    k_hdot = 2 * z_h * w_alt * t_gam / kv_
    k_h = (t_gam * w_alt**2 + 2 * z_h * w_alt) / kv_
    ki_h = w_alt**2 / kv_
    targets["altitude"] = pair(w_alt, z_h) + [complex(-1.0 / t_gam)]

    # Check: full longitudinal closed loop with elevator and throttle lags,
    # states [u, w, q, theta, h, de, thr, xi_V, xi_h].
    n = 9
    e = np.eye(n)
    tau_t = spec.throttle_equiv_step / airframe.throttle_rate_1_s
    acl = np.zeros((n, n))
    acl[:5, :5] = a_lon
    acl[:5, 5] = b_de
    acl[:5, 6] = b_thr
    cv9, ch9, chd9 = pad(c_v, n), pad(c_h, n), pad(c_hdot, n)
    th_c = -(k_h * ch9 + ki_h * e[8] + k_hdot * chd9)
    de_c = -k_theta * (pad(c_th, n) - th_c) - k_q * pad(c_q, n)
    thr_c = -k_v * cv9 - ki_v * e[7]
    acl[5] = (de_c - e[5]) / tau_e
    acl[6] = (thr_c - e[6]) / tau_t
    acl[7] = cv9
    acl[8] = ch9
    poles = np.linalg.eigvals(acl)
    if np.any(poles.real > 1e-9):
        raise RuntimeError(f"longitudinal closed loop unstable: {poles}")
    return dict(
        k_theta=float(k_theta),
        k_q=float(k_q),
        k_v=float(k_v),
        ki_v=float(ki_v),
        k_h=float(k_h),
        ki_h=float(ki_h),
        k_hdot=float(k_hdot),
        omega_alt_rad_s=w_alt,
        targets=targets,
        poles=poles,
    )
