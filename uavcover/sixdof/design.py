"""The three autopilots' gains for one flight condition and turn duration, and the flat array
the jitted control laws (:mod:`.laws`) read them from."""

from __future__ import annotations

import math

import numpy as np

from .airframe import NavionAirframe
from .lateral import lateral_cached
from .linear import identify_modes, jacobians, split
from .longitudinal import design_longitudinal
from .spec import AutopilotDesign, DesignSpec
from .trim import T_PHI, TrimPoint, turn_trim

# ---------------------------------------------------------------------------------------------
# Gain / reference array layout for the jitted control law.
G_K_THETA = 0
G_K_Q = 1
G_K_V = 2
G_KI_V = 3
G_K_H = 4
G_KI_H = 5
G_K_HDOT = 6
G_K_BETA = 7
G_K_R = 8
G_K_PHI = 9
G_K_P = 10
G_KI_PHI = 11
G_K_PSI = 12
G_KI_PSI = 13
G_K_XTRACK = 14
G_V_REF = 15
G_H_REF = 16
G_PHI_MAX = 17
G_THETA_DEV_MAX = 18
G_XTRACK_HEADING_MAX = 19
G_XI_H_MAX = 20
G_XI_V_MAX = 21
G_XI_PHI_MAX = 22
G_XI_PSI_MAX = 23
G_PHI_CORR_MAX = 24
G_N_LIMIT = 25
G_P_CMD_MAX = 26
G_P_DOT_CMD_MAX = 27
N_GAINS = 28

# Integrator state layout.
I_H = 0
I_V = 1
I_PHI = 2
I_PSI = 3
I_PHI_CMD = 4  # not an integrator: the last bank command, for its rate limit
N_INTEG = 5


def design_autopilot(
    airframe: NavionAirframe,
    trim: TrimPoint,
    tau_s: float,
    spec: DesignSpec | None = None,
) -> AutopilotDesign:
    """Gains of the three autopilots for turn duration ``tau_s`` from the linear model at ``trim``.

    Longitudinal: :func:`.longitudinal.design_longitudinal` (successive loop closure; the
    altitude loop depends on ``tau_s``).  Lateral: :func:`.lateral.design_lateral` (successive
    loop closure refined by output-feedback LQR; independent of ``tau_s`` and cached).
    Raises ``RuntimeError`` if a closed loop is unstable.
    """
    spec = spec if spec is not None else DesignSpec()
    a_full, b_full = jacobians(airframe, trim)
    sub = split(a_full, b_full)
    modes_ = {m.name: m for m in identify_modes(sub["lon"][0], sub["lat"][0])}
    lon = design_longitudinal(
        airframe,
        trim,
        a_full,
        b_full,
        modes_["short_period"].natural_frequency_rad_s,
        tau_s,
        spec,
    )
    lat = lateral_cached(airframe, trim.speed_m_s, trim.altitude_m, spec)
    return AutopilotDesign(
        tau_s=float(tau_s),
        k_theta=lon["k_theta"],
        k_q=lon["k_q"],
        k_v=lon["k_v"],
        ki_v=lon["ki_v"],
        k_h=lon["k_h"],
        ki_h=lon["ki_h"],
        k_hdot=lon["k_hdot"],
        k_beta=lat["k_beta"],
        k_r=lat["k_r"],
        k_phi=lat["k_phi"],
        k_p=lat["k_p"],
        ki_phi=lat["ki_phi"],
        k_psi=lat["k_psi"],
        ki_psi=lat["ki_psi"],
        k_xtrack=lat["k_xtrack"],
        omega_alt_rad_s=lon["omega_alt_rad_s"],
        lateral_cost=lat["cost"],
        targets={**lon["targets"], **lat["targets"]},
        closed_loop_poles={"longitudinal": lon["poles"], "lateral": lat["poles"]},
    )


def bank_limit(
    airframe: NavionAirframe, speed_m_s: float, altitude_m: float, n_max: float, spec: DesignSpec
) -> float:
    """Largest bank the heading hold may command [rad]: that of the steady coordinated level
    turn at eq. (3)'s turn rate for ``n_max`` (the planner's tightest turn), plus
    ``spec.bank_margin_rad`` of room to correct in it.

    The trim bank is a little above acos(1 / n_max) because the thrust carries part of the
    weight; the margin left below acos(1 / n_max) + 2 deg is for the roll loop's overshoot.
    """
    omega = airframe.g_m_s2 * math.sqrt(n_max**2 - 1.0) / speed_m_s
    phi = turn_trim(airframe, speed_m_s, altitude_m, omega)[T_PHI]
    return float(phi) + spec.bank_margin_rad


def gains_array(
    design: AutopilotDesign, trim: TrimPoint, spec: DesignSpec, bank_max_rad: float, n_max: float
) -> np.ndarray:
    """The gains, references and limits as the float array the jitted control laws read.

    ``bank_max_rad`` bounds the bank command (:func:`bank_limit`); the altitude hold stops
    pulling above ``n_max + spec.load_factor_margin``.
    """
    gk = np.zeros(N_GAINS)
    gk[G_K_THETA] = design.k_theta
    gk[G_K_Q] = design.k_q
    gk[G_K_V] = design.k_v
    gk[G_KI_V] = design.ki_v
    gk[G_K_H] = design.k_h
    gk[G_KI_H] = design.ki_h
    gk[G_K_HDOT] = design.k_hdot
    gk[G_K_BETA] = design.k_beta
    gk[G_K_R] = design.k_r
    gk[G_K_PHI] = design.k_phi
    gk[G_K_P] = design.k_p
    gk[G_KI_PHI] = design.ki_phi
    gk[G_K_PSI] = design.k_psi
    gk[G_KI_PSI] = design.ki_psi
    gk[G_K_XTRACK] = design.k_xtrack
    gk[G_V_REF] = trim.speed_m_s
    gk[G_H_REF] = trim.altitude_m
    gk[G_PHI_MAX] = bank_max_rad
    gk[G_N_LIMIT] = n_max + spec.load_factor_margin
    gk[G_THETA_DEV_MAX] = spec.pitch_dev_max_rad
    gk[G_XTRACK_HEADING_MAX] = spec.xtrack_heading_max_rad
    gk[G_PHI_CORR_MAX] = spec.bank_correction_max_rad
    gk[G_P_CMD_MAX] = spec.bank_command_rate_ratio * spec.roll_rate_ref_rad_s
    gk[G_P_DOT_CMD_MAX] = spec.roll_accel_ref_rad_s2
    # Integrator clamps: the integral term alone may use at most the whole actuator range.
    gk[G_XI_H_MAX] = spec.pitch_dev_max_rad / max(abs(design.ki_h), 1e-12)
    gk[G_XI_V_MAX] = 1.0 / max(abs(design.ki_v), 1e-12)
    gk[G_XI_PHI_MAX] = math.radians(20.0) / max(abs(design.ki_phi), 1e-12)
    gk[G_XI_PSI_MAX] = spec.bank_correction_max_rad / max(abs(design.ki_psi), 1e-12)
    return gk
