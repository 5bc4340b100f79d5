"""Parameters of the paper's vehicle, sensor, battery and mission (Table 1, Section 5).

Every number here has a row in ``docs/reproduction.md`` (value, unit, source). Derived
quantities are properties, so they can never disagree with the numbers they come from.
The dataclasses are frozen: a parameter set is a value, safe to hand to parallel runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

G_M_S2 = 9.80665
"""Standard gravity [m/s^2]."""

PAPER_SQUARE_SIDE_M = 773.36
"""Side of the paper's square region [m]: sqrt(598,100 m^2), Section 5."""

PAPER_DISCRETE_SET_RAD_S = (-0.3142, -0.1571, 0.0, 0.1571, 0.3142)
"""The paper's discrete turn-rate set [rad/s], Section 5.3.1."""

PAPER_RANGE_BOUND_RAD_S = 0.3142
"""The paper's bound of the continuous range in Fig. 12 [rad/s], Section 5.3.1."""


class ParameterError(ValueError):
    """A parameter is outside what the model allows; the message names the field."""


def _require(ok: bool, name: str, allowed: str, value: object) -> None:
    if not ok:
        raise ParameterError(f"{name}={value!r}: must be {allowed}")


PAPER_LEVEL_POWER_W = 2200.0 / 1000.0 * 3600.0 * 11.1 * 0.9 / 420.0
"""Straight-and-level power of the paper's vehicle at v [W]: 188.383 W.

The paper gives no power; it states the battery (Table 1: 2200 mAh, 11.1 V, motor
efficiency 0.9, so E_total = 2.2 Ah x 11.1 V x 3600 s/h x 0.9 = 79,120.8 J) and that the
mission lasts 420 s (Sec. 5.3.3). The power that drains E_total in 420 s of level flight,
E_total / 420 s = 188.383 W, is the vehicle's level-flight power the paper's laws imply. It is
derived once, here, from those numbers and is a property of the vehicle: a larger battery
then flies longer. It is drawn from E_total, the energy the motor delivers (net of the motor
efficiency); the battery's own electric power is 188.383 / 0.9 = 209.3 W.
"""

PROPELLER_EFFICIENCY = 0.65
"""Propeller efficiency T v / P_shaft of a small fixed-pitch propeller at cruise [-].

Chosen, not from the paper: wind-tunnel tests of 79 small (9-11 in) UAV propellers (Brandt &
Selig, AIAA 2011-1255) peak at 0.5-0.75 at their best advance ratio; 0.65 sits in the middle.
Only ``power.law=airframe`` uses it.
"""


MAX_SPEED_M_S = 100.0
"""The fastest airspeed modelled [m/s]: the drag polar and the 6-DOF's aerodynamics are
incompressible, which holds to about Mach 0.3 (~100 m/s at sea level); a small survey UAV
flies 10-30 m/s."""

MAX_BUDGET_S = 24.0 * 3600.0
"""The longest mission budget modelled [s]: 24 h, beyond any battery-electric small UAV's
endurance (the paper's flies 420 s). The flight is simulated step by step, so a budget of
years would run for days rather than be refused."""


@dataclass(frozen=True)
class Vehicle:
    """The fixed-wing UAV: Table 1 plus the 1/10-scale Navion (airframe and its drag).

    Attributes
    ----------
    speed_m_s : constant airspeed v [m/s], derived from 598,100 m^2 / (2 r * 420 s); at most
        ``MAX_SPEED_M_S``.
    n_max : maximum load factor in a sustained turn [-], Table 1.
    oswald_e : Oswald efficiency e [-], Table 1.
    mass_kg, wing_area_m2, span_m, cd0 : 1/10-scale Navion (Nelson, scaled); the drag polar
        (``power.law=polar|airframe``) and the 6-DOF airframe use them.
    air_density_kg_m3 : ISA density at 121.92 m [kg/m^3].
    level_power_w : straight-and-level power at v drawn from the usable energy [W], the power
        ``power.law=simplified|polar`` scale with the load factor; default
        ``PAPER_LEVEL_POWER_W``. ``power.law=airframe`` computes its own from the drag.
    propeller_efficiency : thrust power over shaft power [-] (``power.law=airframe``).
    """

    speed_m_s: float = 14.2405
    n_max: float = 1.5
    oswald_e: float = 1.0
    mass_kg: float = 1.247
    wing_area_m2: float = 0.1709
    span_m: float = 1.018
    cd0: float = 0.05
    air_density_kg_m3: float = 1.2107
    level_power_w: float = PAPER_LEVEL_POWER_W
    propeller_efficiency: float = PROPELLER_EFFICIENCY

    def __post_init__(self) -> None:
        _require(
            0 < self.speed_m_s <= MAX_SPEED_M_S,
            "vehicle.speed_m_s",
            f"in (0, {MAX_SPEED_M_S:g}] [m/s] (the incompressible aerodynamics modelled)",
            self.speed_m_s,
        )
        _require(self.n_max > 1, "vehicle.n_max", "> 1 (a sustained turn needs n > 1)", self.n_max)
        _require(0 < self.oswald_e <= 1, "vehicle.oswald_e", "in (0, 1]", self.oswald_e)
        for name in ("mass_kg", "wing_area_m2", "span_m", "cd0", "air_density_kg_m3"):
            value = getattr(self, name)
            _require(value > 0, f"vehicle.{name}", "> 0", value)
        _require(self.level_power_w > 0, "vehicle.level_power_w", "> 0 [W]", self.level_power_w)
        _require(
            0 < self.propeller_efficiency <= 1,
            "vehicle.propeller_efficiency",
            "in (0, 1]",
            self.propeller_efficiency,
        )

    @property
    def omega_max_rad_s(self) -> float:
        """Largest sustained turn rate, eq. (3): g sqrt(n_max^2 - 1) / v [rad/s]."""
        return G_M_S2 * math.sqrt(self.n_max**2 - 1.0) / self.speed_m_s

    @property
    def min_turn_radius_m(self) -> float:
        """Turn radius at omega_max, v / omega_max [m]."""
        return self.speed_m_s / self.omega_max_rad_s

    @property
    def aspect_ratio(self) -> float:
        """Wing aspect ratio b^2 / S [-]."""
        return self.span_m**2 / self.wing_area_m2

    @property
    def weight_n(self) -> float:
        """Weight m g [N]."""
        return self.mass_kg * G_M_S2


@dataclass(frozen=True)
class Sensor:
    """Nadir-pointing (gimbaled) camera with a circular footprint, Table 1."""

    radius_m: float = 50.0

    def __post_init__(self) -> None:
        _require(self.radius_m > 0, "sensor.radius_m", "> 0 [m]", self.radius_m)


OVERLAP_MAX_PCT = 95.0
"""Largest camera frontlap or sidelap [%]: at 100 % the photos (or lanes) never advance."""


@dataclass(frozen=True)
class Camera:
    """A nadir (gimbaled) frame camera flown at ``altitude_m``: a rectangular footprint whose
    long side (the sensor's width) lies across the track, ``sensor=camera``.

    The defaults are a 1" sensor with an 8.8 mm lens, 20 MP: DJI's Phantom 4 Pro camera
    (FC6310), the body in QGroundControl's and Pix4D's camera lists; 75 % frontlap and 70 %
    sidelap are common survey defaults (docs/reproduction.md, parameter table).

    Attributes
    ----------
    sensor_width_mm, sensor_height_mm : the sensor's long and short sides [mm].
    focal_length_mm : the lens's focal length f [mm].
    image_width_px, image_height_px : the image's size along those sides [px].
    frontlap_pct : overlap of consecutive photos along the track [%].
    sidelap_pct : overlap of neighbouring lanes' footprints across the track [%].
    altitude_m : height above the ground the footprint is taken at (``sim.altitude_m``) [m].
    """

    sensor_width_mm: float = 13.2
    sensor_height_mm: float = 8.8
    focal_length_mm: float = 8.8
    image_width_px: int = 5472
    image_height_px: int = 3648
    frontlap_pct: float = 75.0
    sidelap_pct: float = 70.0
    altitude_m: float = 121.92

    def __post_init__(self) -> None:
        for name in ("sensor_width_mm", "sensor_height_mm", "focal_length_mm"):
            value = getattr(self, name)
            _require(value > 0, f"sensor.{name}", "> 0 [mm]", value)
        for name in ("image_width_px", "image_height_px"):
            value = getattr(self, name)
            whole = not isinstance(value, bool) and value == int(value)
            _require(whole and value >= 1, f"sensor.{name}", "an integer >= 1 [px]", value)
        for name in ("frontlap_pct", "sidelap_pct"):
            value = getattr(self, name)
            _require(
                0 <= value <= OVERLAP_MAX_PCT,
                f"sensor.{name}",
                f"in [0, {OVERLAP_MAX_PCT:g}] [%]",
                value,
            )
        _require(
            self.altitude_m > 0, "sim.altitude_m", "> 0 [m] (the camera's height)", self.altitude_m
        )

    @property
    def swath_m(self) -> float:
        """Footprint across the track, h w / f [m] (the sensor's long side across)."""
        return self.altitude_m * self.sensor_width_mm / self.focal_length_mm

    @property
    def along_m(self) -> float:
        """Footprint along the track, h h_s / f [m]."""
        return self.altitude_m * self.sensor_height_mm / self.focal_length_mm

    @property
    def gsd_cm_px(self) -> float:
        """Ground sample distance, 100 h w / (f n_px) [cm/px] (across the track)."""
        return 100.0 * self.swath_m / self.image_width_px

    @property
    def trigger_distance_m(self) -> float:
        """Distance between photos for the frontlap, along (1 - frontlap / 100) [m]."""
        return self.along_m * (1.0 - self.frontlap_pct / 100.0)

    @property
    def lane_spacing_m(self) -> float:
        """Distance between neighbouring lanes for the sidelap, swath (1 - sidelap / 100) [m]."""
        return self.swath_m * (1.0 - self.sidelap_pct / 100.0)

    def photo_count(self, distance_m: float) -> int:
        """Photos taken over ``distance_m`` [m] of path: one where triggering starts, then
        one each trigger distance, floor(L / d) + 1."""
        return int(math.floor(distance_m / self.trigger_distance_m + 1e-9)) + 1


WIND_KINDS = ("calm", "steady", "dryden")
TURBULENCE_INTENSITIES = ("light", "moderate", "severe")


@dataclass(frozen=True)
class Wind:
    """The air mass the mission flies in (``wind=``): calm (the paper's), a steady wind, or a
    steady wind with Dryden turbulence (MIL-F-8785C, ``dryden.py``) at the mission altitude.

    Attributes
    ----------
    kind : "calm", "steady" or "dryden".
    speed_m_s : mean wind speed [m/s] (steady, dryden).
    from_deg : where the wind blows from, clockwise from north (meteorological: 270 is a
        westerly, blowing towards the east) [deg].
    intensity : the turbulence's "light", "moderate" or "severe" (dryden).
    seed : seed of the turbulence's realisation (dryden): same seed, same gusts.
    altitude_m : the altitude the turbulence's scales and intensities are taken at [m]
        (``sim.altitude_m``).
    """

    kind: str = "calm"
    speed_m_s: float = 0.0
    from_deg: float = 0.0
    intensity: str = "light"
    seed: int = 0
    altitude_m: float = 121.92

    def __post_init__(self) -> None:
        _choice(self.kind, "wind", WIND_KINDS)
        _require(
            math.isfinite(self.speed_m_s) and self.speed_m_s >= 0,
            "wind.speed_m_s",
            ">= 0 [m/s]",
            self.speed_m_s,
        )
        _require(
            math.isfinite(self.from_deg), "wind.from_deg", "a finite angle [deg]", self.from_deg
        )
        _choice(self.intensity, "wind.intensity", TURBULENCE_INTENSITIES)

    @property
    def calm(self) -> bool:
        """No wind at all: the mission is the paper's, bit for bit."""
        return self.kind == "calm" or (self.kind == "steady" and self.speed_m_s == 0.0)

    @property
    def mean_ne_m_s(self) -> tuple[float, float]:
        """The mean wind's velocity (north, east) [m/s]: towards from_deg + 180 (0 when calm)."""
        if self.kind == "calm" or self.speed_m_s == 0.0:
            return (0.0, 0.0)
        towards = math.radians(self.from_deg) + math.pi
        return (self.speed_m_s * math.cos(towards), self.speed_m_s * math.sin(towards))

    def summary(self) -> dict:
        """The wind settings for summary.json (the turbulence's only with dryden)."""
        out = {"wind": self.kind}
        if self.kind != "calm":
            out.update(wind_speed_m_s=self.speed_m_s, wind_from_deg=self.from_deg)
        if self.kind == "dryden":
            out.update(wind_intensity=self.intensity, wind_seed=self.seed)
        return out


@dataclass(frozen=True)
class Battery:
    """Battery of Table 1: what it stores and how much of it the motor delivers.

    Attributes
    ----------
    capacity_mah : electric charge [mAh], Table 1.
    voltage_v : nominal voltage [V], Table 1.
    motor_efficiency : fraction of battery energy delivered as propulsive power, Table 1.

    Endurance is ``usable_energy_j`` over the vehicle's power (``energy.PowerModel``), so it
    grows in proportion to each of the three.
    """

    capacity_mah: float = 2200.0
    voltage_v: float = 11.1
    motor_efficiency: float = 0.9

    def __post_init__(self) -> None:
        _require(self.capacity_mah > 0, "battery.capacity_mah", "> 0 [mAh]", self.capacity_mah)
        _require(self.voltage_v > 0, "battery.voltage_v", "> 0 [V]", self.voltage_v)
        _require(
            0 < self.motor_efficiency <= 1,
            "battery.motor_efficiency",
            "in (0, 1]",
            self.motor_efficiency,
        )

    @property
    def stored_energy_j(self) -> float:
        """Charge times voltage [J] (87,912 J for Table 1)."""
        return self.capacity_mah / 1000.0 * 3600.0 * self.voltage_v

    @property
    def usable_energy_j(self) -> float:
        """E_total = capacity * voltage * motor efficiency [J] (79,120.8 J for Table 1)."""
        return self.stored_energy_j * self.motor_efficiency


@dataclass(frozen=True)
class Pose:
    """A planar vehicle state z = (x, y, psi) of eq. (1): [m], [m], [rad], and the turn rate
    the vehicle is flying at [rad/s] (what a command with roll-in starts from)."""

    x_m: float
    y_m: float
    psi_rad: float = 0.0
    omega_rad_s: float = 0.0


def paper_square_wkt() -> str:
    """The paper's region [10, 783.36] x [10, 783.36] m as WKT (Sec. 5: the square that holds
    the entry and the exit at two of its corners)."""
    lo, hi = 10.0, 10.0 + PAPER_SQUARE_SIDE_M
    return f"POLYGON (({lo:g} {lo:g}, {hi:g} {lo:g}, {hi:g} {hi:g}, {lo:g} {hi:g}, {lo:g} {lo:g}))"


HOMING_GUIDANCE_S = 0.5
"""How often rhc's follower updates its command once it flies the path home with
``exit_reserve=dubins`` [s]: the survey planners' default ``planner.guidance_s``."""


@dataclass(frozen=True)
class RhcSettings:
    """The paper's receding horizon (``planner=rhc``, Section 3): its step, candidate turn
    rates, optimiser, cost and exit reserve. Every run carries (and its summary reports)
    them, as the formulation's top-level keys; only ``rhc`` flies by them.

    Attributes
    ----------
    tau_s : turn duration, the receding-horizon step [s] (``tau``).
    turn_rates : "range" (continuous) or "discrete".
    discrete_set_rad_s : the discrete set [rad/s].
    optimizer : "fminbnd" (bounded Brent, the paper's) or "global" (grid then refine).
    xatol_rad_s : the bounded minimiser's tolerance on w (Matlab's default TolX) [rad/s].
    grid_points : coarse grid size of the global optimizer [-].
    decision : use eq. (8)'s second case (distance to the centroid of the uncovered area).
    min_new_area_m2 : a candidate covers new area when it covers more than this [m^2].
    flat_cost : A for a candidate that covers nothing when ``decision`` is off [-].
    exit_reserve : the path t_exit / t_safe assume: "straight" (the paper's direct path) or
        "dubins" (turn, then straight, at the rate bound: the heading-aware reserve).
    """

    STEP_KEY: ClassVar[str] = "tau"

    tau_s: float = 6.0
    turn_rates: str = "range"
    discrete_set_rad_s: tuple[float, ...] = PAPER_DISCRETE_SET_RAD_S
    optimizer: str = "fminbnd"
    xatol_rad_s: float = 1e-4
    grid_points: int = 13
    decision: bool = True
    min_new_area_m2: float = 1.0
    flat_cost: float = 1.0e3
    exit_reserve: str = "straight"

    def __post_init__(self) -> None:
        _require(self.tau_s > 0, "tau", "> 0 [s]", self.tau_s)
        _choice(self.turn_rates, "turn_rates", ("range", "discrete"))
        _choice(self.optimizer, "optimizer", ("fminbnd", "global"))
        _choice(self.exit_reserve, "exit_reserve", ("straight", "dubins"))
        _require(self.xatol_rad_s > 0, "optimizer_xatol_rad_s", "> 0 [rad/s]", self.xatol_rad_s)
        _require(self.grid_points >= 3, "optimizer_grid_points", ">= 3", self.grid_points)
        _require(
            self.min_new_area_m2 > 0, "cost.min_new_area_m2", "> 0 [m^2]", self.min_new_area_m2
        )
        _require(self.flat_cost > 0, "cost.flat_cost", "> 0", self.flat_cost)

    @property
    def step_s(self) -> float:
        """The planner's step: tau [s]."""
        return self.tau_s

    @property
    def shortest_step_s(self) -> float:
        """The shortest step it takes [s]: tau, or with ``exit_reserve=dubins`` the
        follower's ``HOMING_GUIDANCE_S`` once it flies the path home."""
        return min(self.tau_s, HOMING_GUIDANCE_S) if self.exit_reserve == "dubins" else self.tau_s


class StepSettings(Protocol):
    """What a planner's own settings tell the mission: how long one planning step is, and
    the key that sets it (for the messages). Its fields are the planner's config keys."""

    STEP_KEY: ClassVar[str]

    @property
    def step_s(self) -> float: ...

    @property
    def shortest_step_s(self) -> float:
        """The shortest step the planner may take [s] (``step_s`` if it never changes it):
        ``Scenario.step_limit`` counts in it."""
        ...


@dataclass(frozen=True)
class PlannerSettings:
    """The formulation every planner shares (Sections 3, 5.3), the paper's receding-horizon
    settings, and the chosen planner's own.

    Attributes
    ----------
    dt_s : integration step of eqs. (5h)-(5i) and of the recorded trajectory [s].
    range_bound_rad_s : bound on the turn rate [rad/s] (``turn_rates.bound_rad_s``): the
        continuous range of rhc, the tightest turn of a survey; None means eq. (3).
    constraint : "energy" (eqs. 10, 12) or "time" (eqs. 9, 11).
    duration_s : T_f of the time constraint [s].
    power_mode : "maneuver" (power at the step's load factor) or "constant" (level power).
    power_law : "simplified" (eq. 14, second line), "polar" (eq. 14, first line, scaled to
        the level power) or "airframe" (the airframe's drag polar, through the propeller).
    rhc : the paper's receding-horizon settings (``RhcSettings``), on every run.
    planner : the step planner (``planner=``), a name of ``planners.registry``.
    options : the chosen planner's own settings (its ``planner.*`` keys, e.g.
        ``planners.survey.SurveySettings``), or None for a planner that has none (``rhc``),
        which then steps every tau.
    wind_aware : whether the planner predicts, prices and lays out its flight in the mean
        wind (``planner.wind_aware``) or as in calm air; nothing changes in calm air.
    """

    dt_s: float = 0.1
    range_bound_rad_s: float | None = None
    constraint: str = "energy"
    duration_s: float = 420.0
    power_mode: str = "maneuver"
    power_law: str = "simplified"
    rhc: RhcSettings = field(default_factory=RhcSettings)
    planner: str = "rhc"
    options: Any = None
    wind_aware: bool = True

    def __post_init__(self) -> None:
        tau = self.rhc.tau_s
        _require(0 < self.dt_s <= tau, "dt_s", f"in (0, tau={tau:g}] [s]", self.dt_s)
        steps = tau / self.dt_s
        _require(
            abs(steps - round(steps)) < 1e-6,
            "dt_s",
            f"a divisor of tau={tau:g} s (n dt = tau)",
            self.dt_s,
        )
        _choice(self.constraint, "constraint", ("energy", "time"))
        _choice(self.power_mode, "power", ("maneuver", "constant"))
        _choice(self.power_law, "power.law", ("simplified", "polar", "airframe"))
        if self.range_bound_rad_s is not None:
            _require(
                self.range_bound_rad_s > 0,
                "turn_rates.bound_rad_s",
                "> 0 [rad/s] or null (eq. 3)",
                self.range_bound_rad_s,
            )
        _require(self.duration_s > 0, "constraint.duration_s", "> 0 [s]", self.duration_s)

    @property
    def step(self) -> StepSettings:
        """The settings that set the planner's step: its own, else rhc's (tau)."""
        return self.rhc if self.options is None else self.options

    @property
    def steps_per_tau(self) -> int:
        """n = tau / dt, eqs. (5f)-(5g)."""
        return int(round(self.rhc.tau_s / self.dt_s))


def finite(value: float, name: str) -> float:
    """``value`` as a finite float, else ``ParameterError`` naming ``name``."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}={value!r}: must be a number") from None
    if not math.isfinite(value):
        raise ParameterError(f"{name}={value!r}: must be a finite number")
    return value


def optional_finite(value, name: str) -> float | None:
    """None, or ``value`` as a finite float (``finite``)."""
    return None if value is None else finite(value, name)


def _choice(value: str, name: str, allowed: tuple[str, ...]) -> None:
    _require(value in allowed, name, "one of " + ", ".join(allowed), value)


NO_FLY_MARGIN_M = 15.0
"""How far every planned path keeps off the no-fly zones [m] (``mission.no_fly_margin_m``):
room for the follower's and the 6-DOF's tracking error, so that the flown path stays out.
Chosen by measurement (docs/reproduction.md, parameter table)."""

STEP_LIMIT_SLACK = 10
"""Steps added to the derived ``Scenario.step_limit`` (for a budget of only a few steps)."""


@dataclass(frozen=True)
class Scenario:
    """Everything one mission needs: vehicle, sensor, battery, region, entry/exit, formulation."""

    vehicle: Vehicle = field(default_factory=Vehicle)
    sensor: Sensor | Camera = field(default_factory=Sensor)
    battery: Battery = field(default_factory=Battery)
    settings: PlannerSettings = field(default_factory=PlannerSettings)
    region_wkt: str = field(default_factory=paper_square_wkt)
    no_fly_wkt: str = ""
    region_name: str = "paper_square"
    origin_lonlat: tuple[float, float] | None = None
    entry: Pose = Pose(10.0, 10.0, math.radians(45.0))
    exit_xy: tuple[float, float] = (10.0, 10.0 + PAPER_SQUARE_SIDE_M)
    capture_radius_m: float = 50.0
    no_fly_margin_m: float = NO_FLY_MARGIN_M
    max_steps: int | None = None  # None: derived from the budget (``step_limit``)
    scenario_index: int = 0  # 0: the mission as configured; k >= 1: entry drawn (scenarios.py)
    scenario_seed: int = 0
    wind: Wind = field(default_factory=Wind)

    def __post_init__(self) -> None:
        _require(
            self.capture_radius_m > 0, "mission.capture_radius_m", "> 0 [m]", self.capture_radius_m
        )
        _require(
            math.isfinite(self.no_fly_margin_m) and self.no_fly_margin_m >= 0,
            "mission.no_fly_margin_m",
            ">= 0 [m]",
            self.no_fly_margin_m,
        )
        if self.max_steps is not None:
            _require(
                self.max_steps >= 1, "mission.max_steps", ">= 1, or null (derived)", self.max_steps
            )
        self._check_budget()
        self._check_reach()
        omax = self.vehicle.omega_max_rad_s
        s = self.settings
        r = s.rhc
        if r.turn_rates == "discrete":
            _require(
                len(r.discrete_set_rad_s) > 0,
                "turn_rates.set_rad_s",
                "a non-empty list of turn rates [rad/s]",
                list(r.discrete_set_rad_s),
            )
            worst = max(abs(w) for w in r.discrete_set_rad_s)
            _require(
                worst <= omax + 1e-12,
                "turn_rates.set_rad_s",
                f"within +-w_max = +-{omax:.4f} rad/s (eq. 3)",
                list(r.discrete_set_rad_s),
            )
        if s.range_bound_rad_s is not None:
            _require(
                s.range_bound_rad_s <= omax + 1e-12,
                "turn_rates.bound_rad_s",
                f"<= w_max = {omax:.4f} rad/s (eq. 3)",
                s.range_bound_rad_s,
            )

    @property
    def step_s(self) -> float:
        """One planning step [s]: the planner's own (tau for ``rhc``, ``planner.guidance_s``
        for a survey pattern)."""
        return self.settings.step.step_s

    @property
    def level_power_w(self) -> float:
        """Straight-and-level power drawn from the battery under the chosen power law [W]."""
        from .energy import PowerModel

        s = self.settings
        model = PowerModel.build(self.vehicle, self.battery, s.power_mode, s.power_law)
        return float(model.power_w(1.0))

    @property
    def endurance_s(self) -> float:
        """Level-flight endurance of the battery, E_total / P_level [s]: no flight lasts
        longer (turns draw more than level flight)."""
        return self.battery.usable_energy_j / self.level_power_w

    @property
    def budget_s(self) -> float:
        """The longest the mission can last [s]: the endurance, and T_f under the time
        constraint."""
        s = self.settings
        end = self.endurance_s
        return min(end, s.duration_s) if s.constraint == "time" else end

    @property
    def step_limit(self) -> int:
        """``max_steps`` if set, else twice the steps the budget can pay for, plus 10: a
        bound that ends only a mission that outlives its budget (a bug), never a real one."""
        if self.max_steps is not None:
            return int(self.max_steps)
        shortest = self.settings.step.shortest_step_s
        return int(math.ceil(2.0 * self.budget_s / shortest)) + STEP_LIMIT_SLACK

    def _check_budget(self) -> None:
        """One planning step must fit in the budget (the battery's level-flight endurance,
        and T_f under the time constraint): a shorter budget flies nothing, a longer step can
        never be flown whole. The key blamed is the budget's when it cannot pay even for a
        step of the default length, else the step's (``tau`` or ``planner.guidance_s``)."""
        s = self.settings
        own = s.step
        step = own.step_s
        step_key = own.STEP_KEY
        default_step = type(own)().step_s  # the step of the planner's default settings
        if s.constraint == "time" and s.duration_s < step - 1e-9:
            if s.duration_s < min(step, default_step) - 1e-9:
                raise ParameterError(
                    f"constraint.duration_s={s.duration_s:g}: shorter than one planning step "
                    f"({step_key}={step:g} s); allowed: >= {step:g} [s], or a shorter {step_key}"
                )
            raise ParameterError(
                f"{step_key}={step:g}: one step is longer than the mission's T_f "
                f"(constraint.duration_s={s.duration_s:g} s); allowed: <= {s.duration_s:g} [s]"
            )
        power, end = self.level_power_w, self.endurance_s
        b = self.battery
        if self.budget_s > MAX_BUDGET_S:
            hours = MAX_BUDGET_S / 3600.0
            if s.constraint == "time":
                raise ParameterError(
                    f"constraint.duration_s={s.duration_s:g}: longer than the {hours:g} h "
                    f"modelled (with a battery that lasts {end / 3600.0:.3g} h); allowed: <= "
                    f"{MAX_BUDGET_S:g} [s]"
                )
            most = b.capacity_mah * MAX_BUDGET_S / end
            raise ParameterError(
                f"battery.capacity_mah={b.capacity_mah:g}: lasts {end / 3600.0:.3g} h at the "
                f"level power {power:.2f} W, longer than the {hours:g} h modelled; allowed: <= "
                f"{most:.4g} [mAh] at battery.voltage_v={b.voltage_v:g}"
            )
        if end >= step - 1e-9:
            return
        if end < min(step, default_step) - 1e-9:
            per_mah = b.usable_energy_j / b.capacity_mah
            need = power * step / per_mah
            raise ParameterError(
                f"battery.capacity_mah={b.capacity_mah:g}: holds {b.usable_energy_j:.3g} J, "
                f"{end:.3g} s at the level power {power:.2f} W, less than one planning step "
                f"({step_key}={step:g} s); allowed: >= {need:.3g} [mAh] at battery.voltage_v="
                f"{b.voltage_v:g}, battery.motor_efficiency={b.motor_efficiency:g}, or a "
                f"shorter {step_key}"
            )
        raise ParameterError(
            f"{step_key}={step:g}: one step is longer than the whole budget, the battery's "
            f"level-flight endurance of {end:.1f} s at {power:.2f} W; allowed: <= {end:.1f} [s] "
            "(or a larger battery.capacity_mah)"
        )

    @property
    def plans_in_wind(self) -> bool:
        """The planner is wind-aware and the air is not calm (a turbulent calm mean included):
        it then also corrects its reserve by the energy the flight is measured to draw."""
        return self.settings.wind_aware and not self.wind.calm

    @property
    def planning_wind_ne_m_s(self) -> tuple[float, float]:
        """The wind the planner plans in (north, east) [m/s]: the mean wind when it is
        wind-aware (``planner.wind_aware``), else none."""
        return self.wind.mean_ne_m_s if self.settings.wind_aware else (0.0, 0.0)

    def _check_reach(self) -> None:
        """Before take-off: the mission cannot be flown in a mean wind as fast as the aircraft
        (it could never make headway upwind), nor when the budget cannot pay for the straight
        flight from the entry to the exit at the ground speed the wind leaves along it (in
        calm air, at the airspeed: an exit farther than the battery flies is refused too), and
        an exit within the capture radius of the entry ends the mission as it starts."""
        v, w = self.vehicle.speed_m_s, self.wind.speed_m_s
        dx, dy = self.exit_xy[0] - self.entry.x_m, self.exit_xy[1] - self.entry.y_m
        apart = math.hypot(dx, dy)  # entry to exit [m]
        if apart <= self.capture_radius_m:
            raise ParameterError(
                f"mission.exit=({self.exit_xy[0]:.0f}, {self.exit_xy[1]:.0f}) m: "
                f"{apart:.0f} m from the entry, within mission.capture_radius_m="
                f"{self.capture_radius_m:g} m, so the mission would end where it starts; "
                f"allowed: an exit more than {self.capture_radius_m:g} m from the entry "
                "(mission.exit.x_m and mission.exit.y_m, or the region file's exit Point), or "
                "a smaller mission.capture_radius_m"
            )
        if self.wind.calm:
            reach = v * self.budget_s
            if apart > reach:
                raise ParameterError(
                    f"mission.exit=({self.exit_xy[0]:.0f}, {self.exit_xy[1]:.0f}) m: "
                    f"{apart:.0f} m from the entry, farther than the budget's "
                    f"{self.budget_s:.0f} s fly at vehicle.speed_m_s={v:g} m/s; allowed: an exit "
                    f"within {reach:.0f} m of the entry (mission.exit.x_m and mission.exit.y_m, "
                    "or the region file's exit Point), or a larger battery.capacity_mah"
                )
            return
        if w >= v:
            raise ParameterError(
                f"wind.speed_m_s={w:g}: the wind is as fast as the aircraft (vehicle.speed_m_s="
                f"{v:g} m/s), which could not make headway against it; allowed: < {v:g} [m/s]"
            )
        wn, we = self.wind.mean_ne_m_s
        across = (-wn * dy + we * dx) / max(apart, 1e-9)
        along = (wn * dx + we * dy) / max(apart, 1e-9)
        ground = along + math.sqrt(v * v - across * across)
        need = apart / ground
        if need > self.budget_s:
            raise ParameterError(
                f"wind.speed_m_s={w:g}: from wind.from_deg={self.wind.from_deg:g} the straight "
                f"flight from the entry to the exit takes {need:.0f} s at {ground:.1f} m/s over "
                f"the ground, longer than the budget's {self.budget_s:.0f} s; allowed: a "
                "lighter wind (or a larger battery.capacity_mah)"
            )

    @property
    def omega_bound_rad_s(self) -> float:
        """Bound of the continuous range: the configured one, else eq. (3)."""
        s = self.settings
        return self.vehicle.omega_max_rad_s if s.range_bound_rad_s is None else s.range_bound_rad_s

    @property
    def candidate_rates_rad_s(self) -> tuple[float, ...] | None:
        """The discrete set, or None for the continuous range."""
        r = self.settings.rhc
        return tuple(r.discrete_set_rad_s) if r.turn_rates == "discrete" else None
