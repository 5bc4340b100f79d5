"""Hydra structured configs mirroring ``params``, and the one place config becomes a Scenario.

The schema's defaults are read from the frozen parameter dataclasses, so a number lives in
one place; ``conf/`` only picks options. ``build_scenario`` turns a composed config into a
validated ``Scenario``; every bad value raises ``ParameterError`` naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
import shapely
from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

from .params import (
    PAPER_DISCRETE_SET_RAD_S,
    Battery,
    ParameterError,
    PlannerSettings,
    Pose,
    RhcSettings,
    Scenario,
    Sensor,
    Vehicle,
    finite,
    optional_finite,
)
from .planners import registry
from .planners.survey import SurveySettings
from .regions import Area, check_entry_exit, load_area, region_label
from .scenarios import draw_entry

_P = PlannerSettings
_R = RhcSettings
_S = SurveySettings
_finite = finite
_optional = optional_finite


@dataclass
class VehicleConf:
    speed_m_s: float = Vehicle.speed_m_s
    n_max: float = Vehicle.n_max
    oswald_e: float = Vehicle.oswald_e
    mass_kg: float = Vehicle.mass_kg
    wing_area_m2: float = Vehicle.wing_area_m2
    span_m: float = Vehicle.span_m
    cd0: float = Vehicle.cd0
    air_density_kg_m3: float = Vehicle.air_density_kg_m3
    level_power_w: float = Vehicle.level_power_w  # power.law=simplified|polar, at speed_m_s
    propeller_efficiency: float = Vehicle.propeller_efficiency  # power.law=airframe


@dataclass
class SensorConf:
    radius_m: float = Sensor.radius_m


@dataclass
class BatteryConf:
    capacity_mah: float = Battery.capacity_mah
    voltage_v: float = Battery.voltage_v
    motor_efficiency: float = Battery.motor_efficiency


@dataclass
class EntryConf:
    """null = from the region file's entry Point, else the region's corner nearest its
    bounding box's lower-left, heading for the centroid: (10, 10) at 45 deg on the paper's
    square (Sec. 5)."""

    x_m: Optional[float] = None
    y_m: Optional[float] = None
    heading_deg: Optional[float] = None


@dataclass
class ExitConf:
    """null = from the region file's exit Point, else the region's corner nearest its
    bounding box's upper-left: (10, 783.36) on the paper's square (Sec. 5)."""

    x_m: Optional[float] = None
    y_m: Optional[float] = None


@dataclass
class MissionConf:
    entry: EntryConf = field(default_factory=EntryConf)
    exit: ExitConf = field(default_factory=ExitConf)
    capture_radius_m: float = Scenario.capture_radius_m
    no_fly_margin_m: float = Scenario.no_fly_margin_m  # planned paths keep this off zones [m]
    # null = derived from the budget: 2 x (level-flight endurance, or T_f) / step + 10
    max_steps: Optional[int] = Scenario.max_steps


@dataclass
class TurnRatesConf:
    kind: str = MISSING
    bound_rad_s: Optional[float] = None  # null = eq. (3)
    set_rad_s: list[float] = field(default_factory=lambda: list(PAPER_DISCRETE_SET_RAD_S))


@dataclass
class CostConf:
    decision: bool = MISSING
    min_new_area_m2: float = _R.min_new_area_m2
    flat_cost: float = _R.flat_cost


@dataclass
class ConstraintConf:
    kind: str = MISSING
    duration_s: float = _P.duration_s


@dataclass
class PowerConf:
    mode: str = MISSING
    law: str = _P.power_law  # simplified, polar or airframe


@dataclass
class PlannerConf:
    """The ``planner`` group: ``kind`` names the planner (``planners.registry``), the other
    keys are its own settings (the survey patterns' ``SurveySettings``; rhc has none here,
    its keys are the top-level ones)."""

    kind: str = MISSING
    sweep_angle_deg: Optional[float] = _S.sweep_angle_deg  # null = the best under the budget
    side_overlap_pct: float = _S.side_overlap_pct  # footprint overlap of neighbouring lanes [%]
    min_lane_m: float = _S.min_lane_m  # shorter lane pieces are not flown [m]
    guidance_s: float = _S.guidance_s
    energy_margin: float = _S.energy_margin


@dataclass
class ExportConf:
    """The exports: where local-metre regions sit on the globe, how the mission ends, the fence."""

    home_lat_deg: float = 47.397742  # PX4 SITL's default home, so plans load in simulation
    home_lon_deg: float = 8.545594
    waypoint_tolerance_m: float = 2.0
    end: str = "land"  # land: a landing at the path's end (the exit); rtl: return to launch
    fence_margin_m: float = 15.0  # inclusion fence beyond the farthest the flight goes [m]


@dataclass
class SimConf:
    kind: str = MISSING
    altitude_m: float = 121.92
    dt_int_s: float = 0.01


@dataclass
class ScenarioConf:
    """The scenario family (``scenarios.py``): 0 is the mission as configured (the paper's
    on its square); k >= 1 draws the entry on the region's boundary, heading within +-60 deg
    of the centroid, from stream k of ``seed``. A sweep with ``count`` > 1 flies scenarios
    0, ..., count - 1 of every job (as if ``scenario.index=range(0,count)`` were swept)."""

    index: int = 0
    seed: int = 0
    count: int = 1  # sweeps only: how many scenarios of each job


@dataclass
class UavcoverConf:
    experiment_name: str = "sweep"  # names results/<experiment_name>.csv of a sweep
    results_dir: str = "results"  # sweeps: per-experiment CSVs and the run cache
    plot: Optional[bool] = None  # mission.png (and tracking.png): null = single runs only
    export_trajectory_tau_s: Optional[float] = None  # copy this run to results/
    export_paths: bool = False  # sweeps: every run's flown path to results/<experiment>_paths.json
    tau: float = _R.tau_s
    dt_s: float = _P.dt_s
    optimizer: str = _R.optimizer
    exit_reserve: str = _R.exit_reserve  # straight (the paper's) or dubins
    optimizer_xatol_rad_s: float = _R.xatol_rad_s
    optimizer_grid_points: int = _R.grid_points
    region: str = "paper_square"  # a name (paper_square, l_shape, ...), a .geojson path, or WKT [m]
    no_fly: str = ""  # WKT [m] of no-fly zones for a WKT region (GeoJSON files carry their own)
    vehicle: VehicleConf = field(default_factory=VehicleConf)
    sensor: SensorConf = field(default_factory=SensorConf)
    battery: BatteryConf = field(default_factory=BatteryConf)
    mission: MissionConf = field(default_factory=MissionConf)
    turn_rates: TurnRatesConf = field(default_factory=TurnRatesConf)
    cost: CostConf = field(default_factory=CostConf)
    constraint: ConstraintConf = field(default_factory=ConstraintConf)
    power: PowerConf = field(default_factory=PowerConf)
    sim: SimConf = field(default_factory=SimConf)
    planner: PlannerConf = field(default_factory=PlannerConf)
    export: ExportConf = field(default_factory=ExportConf)
    scenario: ScenarioConf = field(default_factory=ScenarioConf)


def register_configs() -> None:
    """Register the schema so ``conf/config.yaml`` can build on it (``- schema`` default)."""
    ConfigStore.instance().store(name="schema", node=UavcoverConf)


def build_scenario(cfg: DictConfig | UavcoverConf) -> Scenario:
    """The validated ``Scenario`` for a composed config; ``ParameterError`` on bad input."""
    c = OmegaConf.to_container(
        OmegaConf.structured(cfg) if not isinstance(cfg, DictConfig) else cfg, resolve=True
    )
    vehicle = Vehicle(**{k: _finite(v, f"vehicle.{k}") for k, v in c["vehicle"].items()})
    sensor = Sensor(**{k: _finite(v, f"sensor.{k}") for k, v in c["sensor"].items()})
    battery = Battery(**{k: _finite(v, f"battery.{k}") for k, v in c["battery"].items()})
    tr, cost, con, pw = c["turn_rates"], c["cost"], c["constraint"], c["power"]
    bound = tr.get("bound_rad_s")
    rhc = RhcSettings(
        tau_s=_finite(c["tau"], "tau"),
        turn_rates=tr["kind"],
        discrete_set_rad_s=tuple(_finite(w, "turn_rates.set_rad_s") for w in tr["set_rad_s"]),
        optimizer=c["optimizer"],
        exit_reserve=c["exit_reserve"],
        xatol_rad_s=_finite(c["optimizer_xatol_rad_s"], "optimizer_xatol_rad_s"),
        grid_points=int(c["optimizer_grid_points"]),
        decision=bool(cost["decision"]),
        min_new_area_m2=_finite(cost["min_new_area_m2"], "cost.min_new_area_m2"),
        flat_cost=_finite(cost["flat_cost"], "cost.flat_cost"),
    )
    kind = c["planner"]["kind"]
    node = {k: v for k, v in c["planner"].items() if k != "kind"}
    settings = PlannerSettings(
        dt_s=_finite(c["dt_s"], "dt_s"),
        range_bound_rad_s=None if bound is None else _finite(bound, "turn_rates.bound_rad_s"),
        constraint=con["kind"],
        duration_s=_finite(con["duration_s"], "constraint.duration_s"),
        power_mode=pw["mode"],
        power_law=pw["law"],
        rhc=rhc,
        planner=kind,
        options=registry.settings_from_conf(kind, node),
    )
    area = load_area(str(c["region"]), str(c.get("no_fly") or ""))
    m = c["mission"]
    entry, exit_xy, sources = _entry_exit(area, m["entry"], m["exit"])
    index, seed = _scenario(c["scenario"], m["entry"])
    if index > 0:
        entry = draw_entry(
            area.region,
            area.no_fly,
            exit_xy,
            capture_radius_m=_finite(m["capture_radius_m"], "mission.capture_radius_m"),
            keep_off_m=_finite(m["no_fly_margin_m"], "mission.no_fly_margin_m")
            + vehicle.speed_m_s / (settings.range_bound_rad_s or vehicle.omega_max_rad_s),
            seed=seed,
            index=index,
        )
        sources = ((f"scenario {index}'s drawn entry", ""), sources[1])
    check_entry_exit(area.region, area.no_fly, (entry.x_m, entry.y_m), exit_xy, *sources)
    max_steps = m["max_steps"]
    if max_steps is not None:
        max_steps = _finite(max_steps, "mission.max_steps")
        if max_steps != int(max_steps) or max_steps < 1:
            raise ParameterError(
                f"mission.max_steps={m['max_steps']}: must be an integer >= 1, or null (derived "
                "from the budget)"
            )
        max_steps = int(max_steps)
    frame = area.frame
    name = region_label(str(c["region"]))
    return Scenario(
        vehicle=vehicle,
        sensor=sensor,
        battery=battery,
        settings=settings,
        region_wkt=area.region.wkt,
        no_fly_wkt="" if area.no_fly.is_empty else area.no_fly.wkt,
        region_name=name,
        origin_lonlat=None if frame is None else (frame.lon0, frame.lat0),
        entry=entry,
        exit_xy=exit_xy,
        capture_radius_m=_finite(m["capture_radius_m"], "mission.capture_radius_m"),
        no_fly_margin_m=_finite(m["no_fly_margin_m"], "mission.no_fly_margin_m"),
        max_steps=max_steps,
        scenario_index=index,
        scenario_seed=seed,
    )


def _count(value, key: str, least: int) -> int:
    """An integer config value >= ``least``, or ``ParameterError`` naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise ParameterError(f"{key}={value!r}: must be an integer >= {least}")
    if value < least:
        raise ParameterError(f"{key}={value!r}: must be an integer >= {least}")
    return int(value)


def _scenario(node: dict, entry_cfg: dict) -> tuple[int, int]:
    """The scenario's (index, seed), checked; a drawn entry and a set one are exclusive."""
    index = _count(node["index"], "scenario.index", 0)
    seed = _count(node["seed"], "scenario.seed", 0)
    _count(node["count"], "scenario.count", 1)
    if index > 0:
        given = [k for k in ("x_m", "y_m", "heading_deg") if entry_cfg[k] is not None]
        if given:
            raise ParameterError(
                f"scenario.index={index}: draws the entry, so mission.entry."
                f"{given[0]} must stay unset (or use scenario.index=0)"
            )
    return index, seed


DEFAULT_ENTRY = (
    "the default entry (the region's corner nearest the lower-left of its bounding box)",
    "; set mission.entry.x_m and mission.entry.y_m (or an entry Point in a GeoJSON file)",
)
DEFAULT_EXIT = (
    "the default exit (the region's corner nearest the upper-left of its bounding box)",
    "; set mission.exit.x_m and mission.exit.y_m (or an exit Point in a GeoJSON file)",
)
FILE_ENTRY = (
    "the region file's entry Point",
    "; move it, or set mission.entry.x_m and mission.entry.y_m",
)
FILE_EXIT = (
    "the region file's exit Point",
    "; move it, or set mission.exit.x_m and mission.exit.y_m",
)


def _entry_exit(
    area: Area, entry_cfg: dict, exit_cfg: dict
) -> tuple[Pose, tuple[float, float], tuple[tuple[str, str], tuple[str, str]]]:
    """Entry pose and exit point: the config's values, else the region file's, else corners;
    with where each came from, (label, hint), for the messages of ``check_entry_exit``."""
    region = area.region
    hull = region.convex_hull if region.geom_type == "MultiPolygon" else region
    corners = shapely.get_coordinates(hull.exterior if hasattr(hull, "exterior") else hull)
    minx, miny, maxx, maxy = region.bounds

    def corner(x, y):
        i = int(np.argmin(np.hypot(corners[:, 0] - x, corners[:, 1] - y)))
        return float(corners[i, 0]), float(corners[i, 1])

    if area.entry is not None:
        ex, ey, eh = area.entry
        entry_name = FILE_ENTRY
    else:
        (ex, ey), eh = corner(minx, miny), None
        entry_name = DEFAULT_ENTRY
    x = _optional(entry_cfg["x_m"], "mission.entry.x_m")
    y = _optional(entry_cfg["y_m"], "mission.entry.y_m")
    if x is not None or y is not None:
        entry_name = ("mission.entry", "")
    ex, ey = ex if x is None else x, ey if y is None else y
    h = _optional(entry_cfg["heading_deg"], "mission.entry.heading_deg")
    if h is not None:
        eh = math.radians(h)
    elif eh is None:
        c = region.centroid
        eh = math.atan2(c.y - ey, c.x - ex)
    if area.exit is not None:
        xx, xy = area.exit
        exit_name = FILE_EXIT
    else:
        xx, xy = corner(minx, maxy)
        exit_name = DEFAULT_EXIT
    x = _optional(exit_cfg["x_m"], "mission.exit.x_m")
    y = _optional(exit_cfg["y_m"], "mission.exit.y_m")
    if x is not None or y is not None:
        exit_name = ("mission.exit", "")
    exit_xy = (xx if x is None else x, xy if y is None else y)
    return Pose(ex, ey, eh), exit_xy, (entry_name, exit_name)


def sim_settings(cfg: DictConfig) -> dict:
    """The ``sim`` group as a plain dict (kind, altitude_m, dt_int_s)."""
    sim = OmegaConf.to_container(cfg.sim, resolve=True)
    if sim["kind"] not in ("kinematic", "sixdof"):
        raise ParameterError(f"sim={sim['kind']!r}: must be one of kinematic, sixdof")
    if sim["kind"] == "sixdof":
        dt_int = _finite(sim["dt_int_s"], "sim.dt_int_s")
        if not 0 < dt_int <= 0.01 + 1e-12:
            raise ParameterError(
                f"sim.dt_int_s={dt_int:g}: must be in (0, 0.01] s (100 Hz or finer)"
            )
        ratio = float(cfg.dt_s) / dt_int
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ParameterError(
                f"dt_s={float(cfg.dt_s):g}: must be a multiple of sim.dt_int_s={dt_int:g} s on "
                "the 6-DOF"
            )
        _finite(sim["altitude_m"], "sim.altitude_m")
    return sim
