"""Lateral-directional gain design (Sec. 4.3): successive loop closure refined by
output-feedback LQR over the cascade's eight structured gains."""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import minimize

from .airframe import NavionAirframe
from .dynamics import X_E, X_P, X_PHI, X_PSI, X_R, X_V
from .linear import LAT_CONTROLS, identify_modes, jacobians, split
from .spec import DesignSpec, pad, pair, place_structured, rate_lag
from .trim import TrimPoint, trim_level


class LateralModel:
    """Linear lateral model with the paper's cascade closed by eight structured gains.

    States ``[v, p, r, phi, psi, east, da, dr, xi_phi, xi_psi]`` (actuators as first-order
    lags).  Gains ``k = [k_beta, k_r, k_phi, k_p, ki_phi, k_psi, ki_psi, k_xtrack]``.
    """

    N = 10

    def __init__(self, a_lat, b_lat, v0, g, th0, tau_a, tau_r, spec: DesignSpec):
        n = self.N
        e6 = np.eye(6)
        self.e = np.eye(n)
        self.c_beta = pad(e6[0] / v0, n)
        # The law feeds back p + g tan(phi) sin(theta) / V and r - g sin(phi) cos(theta) / V
        # (the steady-turn rates); their linear parts in phi belong to the design model.
        self.c_p = pad(e6[1] + (g * math.sin(th0) / v0) * e6[3], n)
        self.c_r = pad(e6[2] - (g * math.cos(th0) / v0) * e6[3], n)
        self.c_phi = pad(e6[3], n)
        # The heading loop regulates the course, psi + beta at wings-level trim.
        self.c_psi = pad(e6[4] + e6[0] / v0, n)
        self.c_e = pad(e6[5], n)
        a0 = np.zeros((n, n))
        a0[:6, :6] = a_lat
        a0[:6, 6] = b_lat[:, 0]
        a0[:6, 7] = b_lat[:, 1]
        self.a0 = a0
        self.tau_a = tau_a
        self.tau_r = tau_r
        d = spec
        weights = [
            (self.c_beta, d.max_beta_rad),
            (self.c_phi, d.max_bank_error_rad),
            (self.c_psi, d.max_heading_error_rad),
            (self.c_p, d.max_roll_rate_rad_s),
            (self.c_r, d.max_yaw_rate_rad_s),
            (self.e[8], d.max_bank_error_integral_rad_s),
            (self.e[9], d.max_heading_error_integral_rad_s),
        ]
        if d.cross_track:
            weights.append((self.c_e, d.max_cross_track_m))
        self.q = sum(np.outer(c, c) / m**2 for c, m in weights)
        self.r = np.diag([1 / d.max_aileron_rad**2, 1 / d.max_rudder_rad**2])
        # Initial-deviation covariance: a bank/heading/position upset at a turn change.
        x0 = [
            v0 * d.max_beta_rad,
            math.radians(20),
            math.radians(10),
            math.radians(20),
            math.radians(3),
            0.5,
            0.0,
            0.0,
            0.01,
            0.01,
        ]
        self.x0 = np.diag(np.square(x0))
        # Without cross-track feedback the east state is dropped (it would be neutral).
        self.keep = list(range(n)) if d.cross_track else [i for i in range(n) if i != 5]

    def closed(self, k, lag_scale: float = 1.0):
        kb, kr, kphi, kp, kiphi, kpsi, kipsi, ky = k
        e = self.e
        psierr = self.c_psi + ky * self.c_e
        phic = -kpsi * psierr - kipsi * e[9]
        phierr = self.c_phi - phic
        da = -kphi * phierr - kp * self.c_p - kiphi * e[8]
        dr = -kb * self.c_beta - kr * self.c_r
        ta, tr = self.tau_a * lag_scale, self.tau_r * lag_scale
        ac = self.a0.copy()
        ac[6] += (da - e[6]) / ta
        ac[7] += (dr - e[7]) / tr
        ac[8] += phierr
        ac[9] += psierr
        kk = self.keep
        return ac[np.ix_(kk, kk)], np.vstack([da, dr])[:, kk]

    def _qc(self, kmat):
        kk = self.keep
        return self.q[np.ix_(kk, kk)] + kmat.T @ self.r @ kmat

    def cost(self, k, lag_scale: float = 1.0) -> float:
        """``J = trace(P X0)`` with ``A' P + P A + Q + K' R K = 0``; 1e12 if not stable."""
        ac, kmat = self.closed(k, lag_scale)
        if np.max(np.linalg.eigvals(ac).real) > -1e-3:
            return 1e12
        kk = self.keep
        p = solve_continuous_lyapunov(ac.T, -self._qc(kmat))
        return float(np.trace(p @ self.x0[np.ix_(kk, kk)]))

    def cost_and_gradient(self, k, free, lag_scale: float = 1.0):
        """:meth:`cost` and its gradient over the gains ``free`` (adjoint method).

        ``dJ = trace(L dQc) + 2 trace(L P dA)`` with ``A L + L A' + X0 = 0``; the derivatives
        of the (polynomial in k) matrices ``A`` and ``Qc`` are central differences.
        """
        ac, kmat = self.closed(k, lag_scale)
        if np.max(np.linalg.eigvals(ac).real) > -1e-3:
            return 1e12, np.zeros(len(free))
        kk = self.keep
        qc = self._qc(kmat)
        p = solve_continuous_lyapunov(ac.T, -qc)
        x0 = self.x0[np.ix_(kk, kk)]
        ell = solve_continuous_lyapunov(ac, -x0)
        grad = np.zeros(len(free))
        for j, i in enumerate(free):
            h = 1e-6 * max(1.0, abs(k[i]))
            kp, km = k.copy(), k.copy()
            kp[i] += h
            km[i] -= h
            ap_, kmp = self.closed(kp, lag_scale)
            am_, kmm = self.closed(km, lag_scale)
            da = (ap_ - am_) / (2 * h)
            dq = (self._qc(kmp) - self._qc(kmm)) / (2 * h)
            grad[j] = np.trace(ell @ dq) + 2.0 * np.trace(ell @ p @ da)
        return float(np.trace(p @ x0)), grad


def design_lateral(
    airframe: NavionAirframe,
    trim: TrimPoint,
    a_full: np.ndarray,
    b_full: np.ndarray,
    w_dutch: float,
    spec: DesignSpec,
) -> dict:
    """Lateral-directional gains, states ``[v, p, r, phi, psi, east]``.

    Successive loop closure for a start:
      (1) sideslip + coordinated yaw-rate error -> rudder: the Dutch-roll pair placed exactly;
      (2) bank PID -> aileron on ``phi / da = a_phi2 / (s (s + a_phi1))``, integral zero a
          ``roll_integral_ratio`` below the loop frequency;
      (3) heading PI -> bank command on ``psi / phi_c = g / (V s)``;
      (4) cross-track P -> heading offset on ``e_y / psi_c = V / s``.
    Then (``refine_lateral``) the eight gains minimise the output-feedback LQR cost
    ``trace(P X0)`` of :class:`LateralModel` (BFGS; continuation in the actuator lag when the
    start is not stable with the full lag).
    """
    v0 = trim.speed_m_s
    g = airframe.g_m_s2
    th0 = trim.theta_rad
    idx = [X_V, X_P, X_R, X_PHI, X_PSI, X_E]
    a_lat = a_full[np.ix_(idx, idx)]
    b_lat = b_full[np.ix_(idx, LAT_CONTROLS)]
    b_da, b_dr = b_lat[:, 0], b_lat[:, 1]
    model = LateralModel(
        a_lat,
        b_lat,
        v0,
        g,
        th0,
        rate_lag(airframe.aileron_rate_rad_s, spec),
        rate_lag(airframe.rudder_rate_rad_s, spec),
        spec,
    )
    c_beta = model.c_beta[:6]
    c_rerr = model.c_r[:6]
    targets: dict[str, list[complex]] = {}

    targets["yaw"] = pair(w_dutch, spec.zeta_dutch)
    k_beta, k_r = place_structured(a_lat, b_dr, np.vstack([c_beta, c_rerr]), targets["yaw"])
    l1 = a_lat - np.outer(b_dr, k_beta * c_beta + k_r * c_rerr)

    a_phi1 = -float(l1[1, 1])
    a_phi2 = float(b_da[1])
    phi_step = 2.0 * math.atan(spec.omega_design_rad_s * v0 / g)
    w_roll = math.sqrt(abs(a_phi2) * airframe.aileron_max_rad / phi_step)
    k_phi = w_roll**2 / a_phi2
    k_p = (2 * spec.zeta_roll * w_roll - a_phi1) / a_phi2
    ki_phi = k_phi * spec.roll_integral_ratio * w_roll
    targets["roll"] = pair(w_roll, spec.zeta_roll)

    w_head = w_roll / spec.heading_separation
    k_psi = 2 * spec.zeta_heading * w_head * v0 / g
    ki_psi = w_head**2 * v0 / g
    targets["heading"] = pair(w_head, spec.zeta_heading)

    k_xtrack = 0.0
    if spec.cross_track:
        w_xt = w_head / spec.xtrack_separation
        k_xtrack = w_xt / v0
        targets["cross_track"] = [complex(-w_xt)]

    k = np.array([k_beta, k_r, k_phi, k_p, ki_phi, k_psi, ki_psi, k_xtrack])
    cost = float("nan")
    if spec.refine_lateral:
        free = list(range(8)) if spec.cross_track else list(range(7))

        def refine(k_start, lag_scale):
            def f(z):
                kk = k_start.copy()
                kk[free] = z
                return model.cost_and_gradient(kk, free, lag_scale)

            res = minimize(f, k_start[free], jac=True, method="BFGS", options={"gtol": 1e-6})
            out = k_start.copy()
            out[free] = res.x
            return out

        # Continuation in the actuator lag: start where the initial gains are stable.
        scale = 1.0
        while model.cost(k, scale) >= 1e12 and scale > 1e-3:
            scale *= 0.5
        if model.cost(k, scale) >= 1e12:
            raise RuntimeError("no stabilising starting point for the lateral design")
        k = refine(k, scale)
        while scale < 1.0:
            scale = min(1.0, 2.0 * scale)
            k = refine(k, scale)
        cost = model.cost(k)
        if cost >= 1e12:
            raise RuntimeError("lateral refinement did not converge to a stable design")

    poles = np.linalg.eigvals(model.closed(k)[0])
    if np.any(poles.real > 1e-9):
        raise RuntimeError(f"lateral closed loop unstable: {poles}")
    names = ("k_beta", "k_r", "k_phi", "k_p", "ki_phi", "k_psi", "ki_psi", "k_xtrack")
    out = {name: float(v) for name, v in zip(names, k, strict=True)}
    out.update(targets=targets, poles=poles, cost=cost)
    return out


@functools.lru_cache(maxsize=32)
def lateral_cached(
    airframe: NavionAirframe, speed_m_s: float, altitude_m: float, spec: DesignSpec
) -> dict:
    trim = trim_level(airframe, speed_m_s, altitude_m)
    a_full, b_full = jacobians(airframe, trim)
    sub = split(a_full, b_full)
    modes_ = {m.name: m for m in identify_modes(sub["lon"][0], sub["lat"][0])}
    return design_lateral(
        airframe, trim, a_full, b_full, modes_["dutch_roll"].natural_frequency_rad_s, spec
    )
