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

from ..kinematics import TurnModel
from ..wind import WindField, air_heading
from .airframe import P_T_MAX, P_THRUST_ON, NavionAirframe
from .design import G_PHI_MAX, N_INTEG, bank_limit, design_autopilot, gains_array
from .dynamics import (
    X_D,
    X_E,
    X_N,
    X_PHI,
    X_PSI,
    X_THETA,
    X_U,
    X_V,
    X_W,
    _air_data_wind,
    _body_wind,
    _rk4_step_into,
    _rk4_step_wind_into,
)
from .laws import _course, autopilot_step, reference_at
from .spec import DesignSpec
from .trim import TrimPoint, trim_level, turn_trim_table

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
    "load_factor_peak",
    "bank_peak_rad",
    "alpha_peak_rad",
    "ground_speed_m_s",
    "wind_n_m_s",
    "wind_e_m_s",
)


@njit(cache=True)
def _ground_velocity(x):
    """The horizontal inertial velocity (north, east) [m/s] of state ``x``."""
    sphi = math.sin(x[X_PHI])
    cphi = math.cos(x[X_PHI])
    sth = math.sin(x[X_THETA])
    cth = math.cos(x[X_THETA])
    spsi = math.sin(x[X_PSI])
    cpsi = math.cos(x[X_PSI])
    ub = x[X_U]
    vb = x[X_V]
    wb = x[X_W]
    vn = (
        ub * cth * cpsi
        + vb * (sphi * sth * cpsi - cphi * spsi)
        + wb * (cphi * sth * cpsi + sphi * spsi)
    )
    ve = (
        ub * cth * spsi
        + vb * (sphi * sth * spsi + cphi * cpsi)
        + wb * (cphi * sth * spsi - sphi * cpsi)
    )
    return vn, ve


@njit(cache=True)
def _fly_kernel(
    x, act, integ, prm, gk, table, ref_x, ref_y, ref_psi, ref_w, ref_dt, n_sub, dt, wind, windy
):
    """Closed-loop flight along a reference: one sample every ``n_sub`` RK4 steps of ``dt`` [s].

    The reference (:func:`~.laws.reference_at`) has one chord per sample.  The autopilots run
    at every integration step (sample-and-hold controls over the step).  ``x``, ``act`` and
    ``integ`` are advanced in place.  ``wind`` holds the wind (north, east, down) [m/s] at
    every integration step's start and the last one's end (``n_out n_sub + 1`` rows), linear
    over each step; ``windy`` false is calm air (the wind is then never read).  Returns the
    samples, one column per key of :data:`OUTPUT_KEYS`; the ``*_peak`` columns are the largest
    values over the integration steps since the previous sample.
    """
    n_out = ref_psi.shape[0]
    out = np.empty((n_out, len(OUTPUT_KEYS)))
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    tmp = np.empty(12)
    step = 0
    wn = 0.0
    we = 0.0
    wd = 0.0
    for i in range(n_out):
        n_peak = 0.0
        bank_peak = 0.0
        alpha_peak = -10.0
        for _ in range(n_sub):
            px, py, psi_r, w_r = reference_at(step * dt, ref_dt, ref_x, ref_y, ref_psi, ref_w)
            if windy:
                wn = wind[step, 0]
                we = wind[step, 1]
                wd = wind[step, 2]
            _vt, alpha, _beta, n_lift = autopilot_step(
                x, act, integ, gk, table, px, py, psi_r, w_r, prm, dt, wn, we, wd
            )
            if windy:
                _rk4_step_wind_into(
                    x, act, prm, dt, wind[step], wind[step + 1], k1, k2, k3, k4, tmp
                )
            else:
                _rk4_step_into(x, act, prm, dt, k1, k2, k3, k4, tmp)
            step += 1
            n_peak = max(n_peak, n_lift)
            bank_peak = max(bank_peak, abs(x[X_PHI]))
            alpha_peak = max(alpha_peak, alpha)
        # Outputs at the sample instant, with the controls now applied.
        if windy:
            wn = wind[step, 0]
            we = wind[step, 1]
            wd = wind[step, 2]
        vt, alpha, beta, n_lift = _air_data_wind(x, act, prm, wn, we, wd)
        vn, ve = _ground_velocity(x)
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
        out[i, 13] = max(n_peak, n_lift)
        out[i, 14] = max(bank_peak, abs(x[X_PHI]))
        out[i, 15] = max(alpha_peak, alpha)
        out[i, 16] = math.sqrt(vn * vn + ve * ve)
        out[i, 17] = wn
        out[i, 18] = we
    return out


@functools.lru_cache(maxsize=32)
def _setup(
    airframe: NavionAirframe,
    speed_m_s: float,
    altitude_m: float,
    tau_s: float,
    spec: DesignSpec,
    n_max: float,
):
    trim = trim_level(airframe, speed_m_s, altitude_m)
    design = design_autopilot(airframe, trim, tau_s, spec)
    # Feedforward table up to the load factor limit of the pull limiter, and a little beyond.
    n_table = n_max + 2.0 * spec.load_factor_margin + 0.04
    omega_max = airframe.g_m_s2 * math.sqrt(n_table**2 - 1.0) / speed_m_s
    table = turn_trim_table(airframe, speed_m_s, altitude_m, omega_max, 16)
    bank = bank_limit(airframe, speed_m_s, altitude_m, n_max, spec)
    gk = gains_array(design, trim, spec, bank, n_max)
    gk.setflags(write=False)
    return trim, design, table, gk


class SixDofAircraft:
    """The 6-DOF 1/10-scale Navion with altitude, velocity and heading hold (paper Section 4).

    Each :meth:`fly` call tracks a reference the aircraft can fly: the planner's 3-DOF
    prediction with the bank moving at ``spec.roll_rate_ref_rad_s`` and
    ``spec.roll_accel_ref_rad_s2`` (:attr:`turn_model`, the
    same model the planner predicts with), never banking beyond the load-factor limit
    ``n_max`` allows (:func:`~.design.bank_limit`) and limiting the altitude hold's pull.

    Parameters
    ----------
    speed_m_s : mission airspeed v [m/s] the velocity hold keeps and the trim is solved at.
    altitude_m : mission altitude [m] (altitude hold reference and trim altitude).
    tau_s : turn duration [s]; the altitude-hold gains are designed for it (Sec. 4.1).
    dt_int_s : fixed RK4 step [s]; the autopilots run at the same rate.
    airframe : defaults to :class:`NavionAirframe` (1/10-scale Navion).
    spec : autopilot design targets, :class:`~uavcover.sixdof.spec.DesignSpec`.
    n_max : the vehicle's load-factor limit [-] (Table 1: 1.5).
    """

    def __init__(
        self,
        speed_m_s: float,
        altitude_m: float = 121.92,
        tau_s: float = 6.0,
        dt_int_s: float = 0.01,
        airframe: NavionAirframe | None = None,
        spec: DesignSpec | None = None,
        n_max: float = 1.5,
    ) -> None:
        if dt_int_s <= 0:
            raise ValueError("dt_int_s must be positive")
        self.airframe = airframe if airframe is not None else NavionAirframe()
        self.speed_m_s = float(speed_m_s)
        self.altitude_m = float(altitude_m)
        self.tau_s = float(tau_s)
        self.dt_int_s = float(dt_int_s)
        self.spec = spec if spec is not None else DesignSpec()
        self.n_max = float(n_max)
        self.trim: TrimPoint
        self.trim, self.design, self._table, self._gk = _setup(
            self.airframe, self.speed_m_s, self.altitude_m, self.tau_s, self.spec, self.n_max
        )
        self.turn_model = TurnModel(
            self.speed_m_s, self.spec.roll_rate_ref_rad_s, self.spec.roll_accel_ref_rad_s2
        )
        """What the autopilots track and the planner predicts with: bank at a limited rate."""
        self.bank_limit_rad = float(self._gk[G_PHI_MAX])
        """Largest bank the heading hold commands [rad]."""
        self.alpha_stall_rad = self.airframe.alpha_stall_rad
        """Angle of attack beyond which the airframe stalls [rad]."""
        self._prm = self.airframe.to_array()
        self._x = np.zeros(12)
        self._act = np.zeros(4)
        self._integ = np.zeros(N_INTEG)
        self._omega_ref = 0.0
        self._started = False
        self.wind = WindField()
        """The air mass flown through (``start``); calm by default."""
        self.time_s = 0.0
        """Simulated time since :meth:`start` [s]."""

    def start(self, x_m: float, y_m: float, psi_rad: float, wind: WindField | None = None) -> None:
        """Place the aircraft trimmed straight-and-level at (x, y), on course psi over the
        ground, mission airspeed and altitude; actuators at trim, integrators zeroed,
        reference wings level. In ``wind`` (None: calm air) it is trimmed through the air
        mass, crabbed into the wind so that its course is psi, and the wind's velocity is
        added to its inertial one."""
        self.wind = wind if wind is not None else WindField()
        self._x = self.trim.state.copy()
        self._x[X_N] = x_m
        self._x[X_E] = y_m
        self._x[X_PSI] = psi_rad
        if not self.wind.calm:
            w0 = self.wind.at(np.zeros(1))[0]
            self._x[X_PSI] = air_heading(self.speed_m_s, (w0[0], w0[1]), psi_rad)
            bx, by, bz = _body_wind(self._x, w0[0], w0[1], w0[2])
            self._x[X_U] += bx
            self._x[X_V] += by
            self._x[X_W] += bz
        self._act = self.trim.controls.copy()
        self._integ = np.zeros(N_INTEG)
        self._omega_ref = 0.0
        self._started = True
        self.time_s = 0.0

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        """Fly the commanded turn rate for tau_s seconds with the autopilots in the loop.

        Continues from the current state (integrators included).  The reference is
        :attr:`turn_model`'s prediction from the current position and course at ``dt_s``:
        the bank moves from the previous reference's to the command's at the roll rate, the
        course and position follow it (eqs. (5h)-(5i) with that turn rate).
        Returns samples at t = dt_s, 2 dt_s, ..., tau_s relative to the call
        (``n = round(tau_s / dt_s)`` samples) with keys ``t_s``, ``x_m`` (north), ``y_m``
        (east), ``psi_rad`` (course, unwrapped), ``z_m`` (altitude), ``phi_rad``,
        ``theta_rad``, ``airspeed_m_s``, ``load_factor`` (lift / weight), ``beta_rad``,
        ``yaw_rad`` (Euler yaw, unwrapped), ``alpha_rad`` (angle of attack), ``thrust_n``
        (propeller thrust [N]), ``load_factor_peak``, ``bank_peak_rad`` (largest |bank|) and
        ``alpha_peak_rad`` (largest over the integration steps since the previous sample),
        ``ground_speed_m_s`` (horizontal, over the ground), ``wind_n_m_s`` and ``wind_e_m_s``
        (the wind there), and ``omega_ref_rad_s`` (the reference's turn rate over the sample).
        ``airspeed_m_s``, ``alpha_rad`` and ``beta_rad`` are through the air.

        In wind the reference is the turn through the air mass drifting with the mean wind
        (``TurnModel.in_wind``) from the current course: what the autopilots can fly at
        their airspeed. The gusts are what they reject.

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

        x0, y0, course0 = float(self._x[X_N]), float(self._x[X_E]), float(_course(self._x))
        windy = not self.wind.calm
        turn = self.turn_model.in_wind(self.wind.mean_ne_m_s) if windy else self.turn_model
        rx, ry, rpsi, rw = turn.propagate(
            x0, y0, course0, float(omega_rad_s), dt_s, n_out, self._omega_ref
        )
        n_int = n_out * n_sub
        if windy:
            wind = self.wind.at(self.time_s + self.dt_int_s * np.arange(n_int + 1))
        else:
            wind = np.zeros((1, 3))
        out = _fly_kernel(
            self._x,
            self._act,
            self._integ,
            self._prm,
            self._gk,
            self._table,
            np.concatenate(([x0], rx)),
            np.concatenate(([y0], ry)),
            np.ascontiguousarray(rpsi),
            np.ascontiguousarray(rw),
            float(dt_s),
            n_sub,
            self.dt_int_s,
            wind,
            windy,
        )
        res = {key: out[:, i].copy() for i, key in enumerate(OUTPUT_KEYS)}
        res["omega_ref_rad_s"] = rw
        self._omega_ref = float(rw[-1])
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
