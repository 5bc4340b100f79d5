"""The executor the planner flies: the 6-DOF Navion UAV with its three autopilots in the loop.

Frame handed to the planner (eq. (1)): ``x_m`` = north, ``y_m`` = east, ``psi_rad`` = heading
from north, positive clockwise seen from above, so a positive turn rate is a right turn; ``z_m``
is the altitude (positive up).  The heading reported as ``psi_rad`` is the *course* (direction
of the horizontal velocity), which is what eq. (1) moves along; the Euler yaw, which differs
from it by about alpha sin(phi) in a turn, is ``yaw_rad``.  See ``docs/sixdof.md``.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from .airframe import P_T_MAX, P_THRUST_ON, NavionAirframe
from .design import N_INTEG, design_autopilot, gains_array
from .dynamics import X_D, X_E, X_N, X_PHI, X_PSI, X_THETA, _air_data, _rk4_step_into
from .laws import (
    N_REF,
    R_DA_FF,
    R_DR_FF,
    R_OMEGA,
    R_PHI_FF,
    R_PSI0,
    R_V_ARC,
    R_X0,
    R_Y0,
    _autopilot_step,
    _course,
    _interp_col,
)
from .spec import DesignSpec
from .trim import T_DA, T_DR, T_OMEGA, T_PHI, TrimPoint, trim_level, turn_trim_table

# Columns of the jitted kernel's output.
OUTPUT_KEYS = (
    "t_s",
    "x_m",
    "y_m",
    "psi_rad",
    "z_m",
    "phi_rad",
    "theta_rad",
    "airspeed_m_s",
    "load_factor",
    "beta_rad",
    "yaw_rad",
    "alpha_rad",
    "thrust_n",
)


@njit(cache=True)
def _fly_kernel(x, act, integ, prm, gk, table, ref, n_out, n_sub, dt):
    """Closed-loop flight: ``n_out`` samples, each ``n_sub`` RK4 steps of ``dt`` [s].

    The autopilot runs at every integration step (sample-and-hold controls over the step).
    ``x``, ``act`` and ``integ`` are advanced in place.  Returns the samples, one column per
    key of :data:`OUTPUT_KEYS`.
    """
    out = np.empty((n_out, 13))
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    tmp = np.empty(12)
    step = 0
    for i in range(n_out):
        for _ in range(n_sub):
            _autopilot_step(x, act, integ, gk, table, ref, step * dt, prm, dt)
            _rk4_step_into(x, act, prm, dt, k1, k2, k3, k4, tmp)
            step += 1
        # Outputs at the sample instant, with the controls now applied.
        vt, alpha, beta, n_lift = _air_data(x, act, prm)
        out[i, 0] = step * dt
        out[i, 1] = x[X_N]
        out[i, 2] = x[X_E]
        out[i, 3] = _course(x)
        out[i, 4] = -x[X_D]
        out[i, 5] = x[X_PHI]
        out[i, 6] = x[X_THETA]
        out[i, 7] = vt
        out[i, 8] = n_lift
        out[i, 9] = beta
        out[i, 10] = x[X_PSI]
        out[i, 11] = alpha
        out[i, 12] = act[3] * prm[P_T_MAX] * prm[P_THRUST_ON]
    return out


@functools.lru_cache(maxsize=32)
def _setup(
    airframe: NavionAirframe, speed_m_s: float, altitude_m: float, tau_s: float, spec: DesignSpec
):
    trim = trim_level(airframe, speed_m_s, altitude_m)
    design = design_autopilot(airframe, trim, tau_s, spec)
    # Feedforward table up to the eq.-(3) limit of load factor 1.6 (beyond the planner's 1.5).
    n_max = 1.6
    omega_max = airframe.g_m_s2 * math.sqrt(n_max**2 - 1.0) / speed_m_s
    table = turn_trim_table(airframe, speed_m_s, altitude_m, omega_max, 16)
    gk = gains_array(design, trim, spec)
    gk.setflags(write=False)
    return trim, design, table, gk


class SixDofAircraft:
    """The 6-DOF 1/10-scale Navion with altitude, velocity and heading hold (paper Section 4).

    Parameters
    ----------
    speed_m_s : mission airspeed v [m/s] the velocity hold keeps and the trim is solved at.
    altitude_m : mission altitude [m] (altitude hold reference and trim altitude).
    tau_s : turn duration [s]; the altitude-hold gains are designed for it (Sec. 4.1).
    dt_int_s : fixed RK4 step [s]; the autopilots run at the same rate.
    airframe : defaults to :class:`NavionAirframe` (1/10-scale Navion).
    spec : autopilot design targets, :class:`~uavcover.sixdof.autopilot.DesignSpec`.
    reference : path the heading hold tracks in each :meth:`fly` call: ``"planner"`` (default)
        the planner's eq. (5h)-(5i) prediction at the call's ``dt_s`` (heading lead
        omega dt / 2), or ``"arc"`` the exact Dubins arc from the current course.
    """

    def __init__(
        self,
        speed_m_s: float,
        altitude_m: float = 121.92,
        tau_s: float = 6.0,
        dt_int_s: float = 0.01,
        airframe: NavionAirframe | None = None,
        spec: DesignSpec | None = None,
        reference: str = "planner",
    ) -> None:
        if dt_int_s <= 0:
            raise ValueError("dt_int_s must be positive")
        if reference not in ("planner", "arc"):
            raise ValueError(f"reference must be 'planner' or 'arc', not {reference!r}")
        self.reference = reference
        self.airframe = airframe if airframe is not None else NavionAirframe()
        self.speed_m_s = float(speed_m_s)
        self.altitude_m = float(altitude_m)
        self.tau_s = float(tau_s)
        self.dt_int_s = float(dt_int_s)
        self.spec = spec if spec is not None else DesignSpec()
        self.trim: TrimPoint
        self.trim, self.design, self._table, self._gk = _setup(
            self.airframe, self.speed_m_s, self.altitude_m, self.tau_s, self.spec
        )
        self._prm = self.airframe.to_array()
        self._x = np.zeros(12)
        self._act = np.zeros(4)
        self._integ = np.zeros(N_INTEG)
        self._started = False
        self.time_s = 0.0
        """Simulated time since :meth:`start` [s]."""

    def start(self, x_m: float, y_m: float, psi_rad: float) -> None:
        """Place the aircraft trimmed straight-and-level at (x, y), heading psi, mission speed
        and altitude; actuators at trim, integrators zeroed."""
        self._x = self.trim.state.copy()
        self._x[X_N] = x_m
        self._x[X_E] = y_m
        self._x[X_PSI] = psi_rad
        self._act = self.trim.controls.copy()
        self._integ = np.zeros(N_INTEG)
        self._started = True
        self.time_s = 0.0

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        """Fly the commanded turn rate for tau_s seconds with the autopilots in the loop.

        Continues from the current state (integrators included).  The heading reference ramps
        from the current course at ``omega_rad_s`` (so the turn ends at psi0 + omega tau).
        Returns samples at t = dt_s, 2 dt_s, ..., tau_s relative to the call
        (``n = round(tau_s / dt_s)`` samples) with keys ``t_s``, ``x_m`` (north), ``y_m``
        (east), ``psi_rad`` (course, unwrapped), ``z_m`` (altitude), ``phi_rad``,
        ``theta_rad``, ``airspeed_m_s``, ``load_factor`` (lift / weight), ``beta_rad``,
        ``yaw_rad`` (Euler yaw, unwrapped), ``alpha_rad`` (angle of attack) and ``thrust_n``
        (propeller thrust [N]).

        Raises ``ValueError`` if ``dt_s`` is not a multiple of ``dt_int_s`` (within 1e-9),
        if ``tau_s`` or ``dt_s`` is not positive, or if :meth:`start` was not called.
        """
        if not self._started:
            raise ValueError("call start() before fly()")
        if dt_s <= 0 or tau_s <= 0:
            raise ValueError("tau_s and dt_s must be positive")
        ratio = dt_s / self.dt_int_s
        n_sub = int(round(ratio))
        if n_sub < 1 or abs(ratio - n_sub) > 1e-9:
            raise ValueError(f"dt_s = {dt_s} is not a multiple of dt_int_s = {self.dt_int_s}")
        n_out = int(round(tau_s / dt_s))
        if n_out < 1:
            raise ValueError(f"tau_s = {tau_s} is shorter than dt_s = {dt_s}")

        omega = float(omega_rad_s)
        table = self._table
        ref = np.empty(N_REF)
        course0 = _course(self._x)
        ref[R_OMEGA] = omega
        half = 0.5 * omega * dt_s
        if self.reference == "planner" and abs(half) > 1e-12:
            # Eq. (5h)-(5i), x_k = x_(k-1) + v dt cos(psi_(k-1) + omega dt): its points lie on
            # the arc that starts with heading psi0 + omega dt / 2 and runs at
            # v (omega dt / 2) / sin(omega dt / 2).
            ref[R_PSI0] = course0 + half
            ref[R_V_ARC] = self.speed_m_s * half / math.sin(half)
        else:
            ref[R_PSI0] = course0
            ref[R_V_ARC] = self.speed_m_s
        ref[R_X0] = self._x[X_N]
        ref[R_Y0] = self._x[X_E]
        ref[R_PHI_FF] = _interp_col(table, T_PHI, T_OMEGA, omega)
        ref[R_DA_FF] = _interp_col(table, T_DA, T_OMEGA, omega)
        ref[R_DR_FF] = _interp_col(table, T_DR, T_OMEGA, omega)
        out = _fly_kernel(
            self._x,
            self._act,
            self._integ,
            self._prm,
            self._gk,
            table,
            ref,
            n_out,
            n_sub,
            self.dt_int_s,
        )
        res = {key: out[:, i].copy() for i, key in enumerate(OUTPUT_KEYS)}
        self.time_s += n_out * n_sub * self.dt_int_s
        return res

    @property
    def state(self) -> np.ndarray:
        """Copy of the 12-state ``[north, east, down [m], phi, theta, psi [rad], u, v, w [m/s],
        p, q, r [rad/s]]`` (``psi`` unwrapped; altitude = -down)."""
        return self._x.copy()

    @property
    def course_rad(self) -> float:
        """Current course [rad] (the ``psi_rad`` that :meth:`fly` reports), unwrapped."""
        return float(_course(self._x))

    @property
    def altitude_m_now(self) -> float:
        """Current altitude [m] (= -state[2])."""
        return float(-self._x[X_D])

    @property
    def controls(self) -> np.ndarray:
        """Copy of the actuator positions ``[elevator, aileron, rudder [rad], throttle]``."""
        return self._act.copy()
