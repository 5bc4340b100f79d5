"""What the autopilot design aims for, what it produces, and the structured pole-placement tools.

:class:`DesignSpec` holds the design targets and weights (paper Sec. 4 gives none; the choices
are argued in ``docs/sixdof.md``); :class:`AutopilotDesign` the designed gains and poles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class DesignSpec:
    """Design targets and weights for the autopilot gains (frequencies [rad/s], angles [rad]).

    Longitudinal (successive loop closure):
    the pitch loop is placed at ``pitch_frequency_ratio`` times the open-loop short-period
    frequency (attitude feedback must stiffen the short period: at the open-loop frequency
    k_theta is about 0 and the speed modes go unstable); airspeed at ``omega_speed``; altitude
    from :func:`altitude_bandwidth` (depends on tau).

    Lateral-directional: a successive-loop-closure design (Dutch roll damped to
    ``zeta_dutch``; roll loop by the aileron-saturation rule for a bank reversal at
    ``omega_design_rad_s``; heading and cross-track separated by ``heading_separation`` and
    ``xtrack_separation``) is the starting point; with ``refine_lateral`` its eight gains are
    then refined by output-feedback LQR with Bryson weights (``max_*``: the largest acceptable
    excursion of each quantity) on the linear model augmented with actuator lags
    ``actuator_equiv_deflection_rad / rate_limit`` (the lag of a rate limiter at that amplitude).

    Envelope (the control laws' limits): the bank command stays within ``bank_margin_rad`` of
    the steady turn at the load-factor limit (see ``design.bank_limit``), a correction to the
    bank feedforward within ``bank_correction_max_rad``; the reference's bank moves at
    ``roll_rate_ref_rad_s``, speeding up and slowing down at ``roll_accel_ref_rad_s2``; the
    bank command moves at most ``bank_command_rate_ratio`` times as fast (room to correct),
    slowing towards the bank limit as if it decelerated at that roll acceleration; the
    altitude hold never asks for more angle of attack than gives
    ``n_max + load_factor_margin``.
    """

    # longitudinal
    omega_pitch: float | None = None
    pitch_frequency_ratio: float = 1.5
    zeta_pitch: float = 0.8
    omega_speed: float = 1.0
    zeta_speed: float = 0.8
    zeta_alt: float = 0.8
    alt_separation: float = 4.0
    alt_settle_fraction: float = 0.5
    omega_alt_min: float = 0.5
    # lateral, successive loop closure (starting point)
    zeta_dutch: float = 0.7
    omega_design_rad_s: float = 0.3142
    zeta_roll: float = 0.8
    roll_integral_ratio: float = 0.1
    heading_separation: float = 8.0
    zeta_heading: float = 0.9
    xtrack_separation: float = 4.0
    cross_track: bool = True
    # lateral, output-feedback LQR refinement (Bryson's rule)
    refine_lateral: bool = True
    max_beta_rad: float = math.radians(2.0)
    max_bank_error_rad: float = math.radians(20.0)
    max_heading_error_rad: float = math.radians(2.0)
    max_cross_track_m: float = 0.1
    max_roll_rate_rad_s: float = math.radians(60.0)
    max_yaw_rate_rad_s: float = math.radians(20.0)
    max_bank_error_integral_rad_s: float = math.radians(2.0)
    max_heading_error_integral_rad_s: float = math.radians(1.0)
    max_aileron_rad: float = math.radians(10.0)
    max_rudder_rad: float = math.radians(10.0)
    actuator_equiv_deflection_rad: float = math.radians(5.0)
    throttle_equiv_step: float = 0.1
    # envelope and command limits in the control laws
    bank_margin_rad: float = math.radians(0.25)
    bank_correction_max_rad: float = math.radians(20.0)
    roll_rate_ref_rad_s: float = math.radians(60.0)
    roll_accel_ref_rad_s2: float = math.radians(200.0)
    bank_command_rate_ratio: float = 1.5
    load_factor_margin: float = 0.02
    pitch_dev_max_rad: float = math.radians(15.0)
    xtrack_heading_max_rad: float = math.radians(20.0)


def pair(omega: float, zeta: float) -> list[complex]:
    return [complex(-zeta * omega, omega * math.sqrt(max(0.0, 1.0 - zeta * zeta)))]


def place_structured(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, poles: list[complex]
) -> np.ndarray:
    """Gains ``k`` of ``u = -k @ (c @ x)`` that make ``poles`` closed-loop eigenvalues.

    For a single input the characteristic polynomial of ``a - b k^T c`` is affine in ``k``:
    ``det(sI - a) (1 + k^T c (sI - a)^-1 b)``.  Each target ``s`` (not an open-loop eigenvalue)
    gives ``k^T G(s) = -1`` with ``G(s) = c (sI - a)^-1 b``; a complex ``s`` (its conjugate
    implied) gives two real equations, a real one one.  The number of real equations must equal
    the number of gains (rows of ``c``).  The other closed-loop poles fall where they fall and
    must be checked by the caller.
    """
    rows = []
    rhs = []
    n = a.shape[0]
    for s in poles:
        g = c @ np.linalg.solve(s * np.eye(n) - a, b)
        if abs(complex(s).imag) > 0:
            rows.append(g.real)
            rhs.append(-1.0)
            rows.append(g.imag)
            rhs.append(0.0)
        else:
            rows.append(g.real)
            rhs.append(-1.0)
    m = np.array(rows)
    if m.shape[0] != c.shape[0]:
        raise ValueError(f"{m.shape[0]} pole conditions for {c.shape[0]} gains")
    return np.linalg.solve(m, np.array(rhs))


def pad(v: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros(n)
    out[: v.shape[0]] = v
    return out


@dataclass(frozen=True)
class AutopilotDesign:
    """Designed gains and the closed-loop poles of the linear design models.

    Gain signs follow ``u = u_ff - k (y - y_ref)``; units are those of the control over those of
    the output (rad/rad, rad/(rad/s), rad/m, rad/(m/s), throttle/(m/s), ...).
    """

    tau_s: float
    k_theta: float
    k_q: float
    k_v: float
    ki_v: float
    k_h: float
    ki_h: float
    k_hdot: float
    k_beta: float
    k_r: float
    k_phi: float
    k_p: float
    ki_phi: float
    k_psi: float
    ki_psi: float
    k_xtrack: float
    omega_alt_rad_s: float = 0.0
    lateral_cost: float = float("nan")
    """Output-feedback LQR cost of the lateral gains (nan if not refined)."""
    targets: dict[str, list[complex]] = field(default_factory=dict)
    closed_loop_poles: dict[str, np.ndarray] = field(default_factory=dict)


def rate_lag(rate_rad_s: float, spec: DesignSpec) -> float:
    return spec.actuator_equiv_deflection_rad / rate_rad_s
