"""Hydra structured configs mirroring ``params``, and the one place config becomes a Scenario.

The schema's defaults are read from the frozen parameter dataclasses, so a number lives in
one place; ``conf/`` only picks options. ``build_scenario`` turns a composed config into a
validated ``Scenario``; every bad value raises ``ParameterError`` naming the field.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Optional

import numpy as np
import shapely
from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

from .params import (
    PAPER_DISCRETE_SET_RAD_S,
    Battery,
    Camera,
    ParameterError,
    PlannerSettings,
    Pose,
    RhcSettings,
    Scenario,
    Sensor,
    Vehicle,
    Wind,
    finite,
    optional_finite,
)
from .planners import registry
from .planners.survey import SurveySettings
from .regions import FILE_POINT_SNAP_M, Area, check_entry_exit, load_area, region_label
from .scenarios import draw_entry

CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")
"""The repository's conf/ (the package is installed editable): Hydra's config folder."""
_P = PlannerSettings
_R = RhcSettings
_S = SurveySettings
_finite = finite
_optional = optional_finite


@dataclass
class VehicleConf:
    """The ``vehicle`` keys: the fixed-wing UAV (Table 1, the 1/10-scale Navion's airframe).

    Attributes
    ----------
    speed_m_s : [m/s] constant airspeed v (Table 1's 14.2405, from 598,100 m^2 / (2 r 420 s));
        at most 100 (incompressible aerodynamics).
    n_max : [-] largest load factor in a sustained turn; sets eq. (3)'s turn-rate bound.
    oswald_e : [-] Oswald efficiency e of eq. (14)'s induced drag.
    mass_kg : [kg] mass m of the airframe (the polar's weight, the 6-DOF's mass).
    wing_area_m2 : [m^2] wing area S (the polar and the 6-DOF airframe).
    span_m : [m] wing span b (aspect ratio b^2 / S).
    cd0 : [-] zero-lift drag coefficient of the polar (power.law=polar|airframe).
    air_density_kg_m3 : [kg/m^3] air density rho (ISA at 121.92 m).
    level_power_w : [W] straight-and-level power at speed_m_s, which power.law=simplified|polar
        scale with the load factor; with the battery it sets the endurance (420 s by default).
    propeller_efficiency : [-] thrust power over shaft power (power.law=airframe only).
    """

    speed_m_s: float = Vehicle.speed_m_s
    n_max: float = Vehicle.n_max
    oswald_e: float = Vehicle.oswald_e
    mass_kg: float = Vehicle.mass_kg
    wing_area_m2: float = Vehicle.wing_area_m2
    span_m: float = Vehicle.span_m
    cd0: float = Vehicle.cd0
    air_density_kg_m3: float = Vehicle.air_density_kg_m3
    level_power_w: float = Vehicle.level_power_w
    propeller_efficiency: float = Vehicle.propeller_efficiency


@dataclass
class SensorConf:
    """The ``sensor`` group: the paper's circular footprint (sensor=disk, Table 1) or a
    nadir frame camera (sensor=camera) at ``sim.altitude_m``, its long side across the
    track; each option reads its own keys and ignores the other's.

    Attributes
    ----------
    kind : [choice] disk (the paper's footprint of radius r) or camera (a rectangle from
        the camera's geometry); the group's option.
    radius_m : [m] radius r of the footprint on the ground; the swept width is 2 r (disk).
    sensor_width_mm : [mm] the camera sensor's long side, across the track (camera).
    sensor_height_mm : [mm] the camera sensor's short side, along the track (camera).
    focal_length_mm : [mm] the lens's focal length f; the footprint is h w / f across by h
        h_s / f along at h = sim.altitude_m (camera).
    image_width_px : [px] image width along the sensor's long side; GSD = 100 h w / (f
        image_width_px) [cm/px] (camera).
    image_height_px : [px] image height along the sensor's short side (camera).
    frontlap_pct : [%] overlap of consecutive photos along the track; sets the trigger
        distance, along (1 - frontlap / 100) (camera).
    sidelap_pct : [%] overlap of neighbouring lanes; the surveys' lane spacing is swath (1 -
        sidelap / 100), planner.side_overlap_pct then does not apply (camera).
    """

    kind: str = MISSING
    radius_m: float = Sensor.radius_m
    sensor_width_mm: float = Camera.sensor_width_mm
    sensor_height_mm: float = Camera.sensor_height_mm
    focal_length_mm: float = Camera.focal_length_mm
    image_width_px: int = Camera.image_width_px
    image_height_px: int = Camera.image_height_px
    frontlap_pct: float = Camera.frontlap_pct
    sidelap_pct: float = Camera.sidelap_pct


@dataclass
class WindConf:
    """The ``wind`` group (``wind.py``): calm air (the paper's, the default), a steady wind,
    or a steady wind with Dryden turbulence (MIL-F-8785C) at ``sim.altitude_m``; both
    simulators fly it. Each option reads its own keys and ignores the others', except that
    calm air refuses a wind speed other than 0 (a wind asked for would not be flown).

    Attributes
    ----------
    kind : [choice] calm, steady or dryden; the group's option.
    speed_m_s : [m/s] mean wind speed; below the airspeed vehicle.speed_m_s (steady, dryden).
    from_deg : [deg] where the wind blows from, clockwise from north (270 = a westerly,
        blowing east) (steady, dryden).
    intensity : [choice] light, moderate or severe turbulence (W20 of 15, 30, 45 kt) (dryden).
    seed : [-] seed of the turbulence's realisation: same seed, same gusts (dryden).
    """

    kind: str = MISSING
    speed_m_s: float = 0.0
    from_deg: float = 0.0
    intensity: str = "light"
    seed: int = 0


@dataclass
class BatteryConf:
    """The ``battery`` keys (Table 1). The endurance is derived, not a key: usable energy
    capacity_mah / 1000 x 3600 x voltage_v x motor_efficiency [J] over the level power
    [W], 79,120.8 J / 188.38 W = 420 s by default (double the capacity, double the time).

    Attributes
    ----------
    capacity_mah : [mAh] electric charge of the battery; its level-flight endurance at most
        24 h.
    voltage_v : [V] nominal voltage.
    motor_efficiency : [-] fraction of the battery's energy delivered as propulsive power.
    """

    capacity_mah: float = Battery.capacity_mah
    voltage_v: float = Battery.voltage_v
    motor_efficiency: float = Battery.motor_efficiency


@dataclass
class EntryConf:
    """The ``mission.entry`` keys. null = from the region file's entry Point, else the
    region's vertex nearest its bounding box's south-west corner (min x = south, min y =
    west), heading for the centroid: (10, 10) at 45 deg on the paper's square (Sec. 5).

    Attributes
    ----------
    x_m : [m] entry's local x, north of the origin (null: the file's Point or the corner rule).
    y_m : [m] entry's local y, east of the origin (null: the file's Point or the corner rule).
    heading_deg : [deg] initial heading, clockwise from north (90 = east); null = the
        file's, else toward the region's centroid.
    """

    x_m: Optional[float] = None
    y_m: Optional[float] = None
    heading_deg: Optional[float] = None


@dataclass
class ExitConf:
    """The ``mission.exit`` keys. null = from the region file's exit Point, else the
    region's vertex nearest its bounding box's south-east corner (min x = south, max y =
    east): (10, 783.36) on the paper's square (Sec. 5).

    Attributes
    ----------
    x_m : [m] exit's local x, north of the origin (null: the file's Point or the corner rule).
    y_m : [m] exit's local y, east of the origin (null: the file's Point or the corner rule).
    """

    x_m: Optional[float] = None
    y_m: Optional[float] = None


@dataclass
class MissionConf:
    """The ``mission`` keys: where it starts and ends, and its guards.

    Attributes
    ----------
    capture_radius_m : [m] the mission ends at the exit once within this distance of it.
    no_fly_margin_m : [m] how far every planned path keeps off the no-fly zones (for the
        flight's tracking error).
    max_steps : [steps] guard on the planning steps; null = derived from the budget, 2 x
        (level-flight endurance, or T_f) / step + 10.
    """

    entry: EntryConf = field(default_factory=EntryConf)
    exit: ExitConf = field(default_factory=ExitConf)
    capture_radius_m: float = Scenario.capture_radius_m
    no_fly_margin_m: float = Scenario.no_fly_margin_m
    max_steps: Optional[int] = Scenario.max_steps


@dataclass
class TurnRatesConf:
    """The ``turn_rates`` group (Sec. 3.1, 5.3.1).

    Attributes
    ----------
    kind : [choice] range (a continuous range of turn rates) or discrete (a set); the
        group's option, turn_rates=range|discrete.
    bound_rad_s : [rad/s] bound of the range (rhc) and the tightest turn of a survey; null =
        eq. (3)'s w_max (0.770 rad/s); the paper's Fig. 10 mission uses 0.3142.
    set_rad_s : [rad/s] the discrete set of turn rates (turn_rates=discrete).
    """

    kind: str = MISSING
    bound_rad_s: Optional[float] = None
    set_rad_s: list[float] = field(default_factory=lambda: list(PAPER_DISCRETE_SET_RAD_S))


@dataclass
class CostConf:
    """The ``cost`` group: eq. (8)'s area term (Sec. 5.3.2).

    Attributes
    ----------
    decision : [bool] a candidate covering nothing costs its distance [m] to the centroid
        of the uncovered area (cost=decision) rather than flat_cost (cost=no_decision).
    min_new_area_m2 : [m^2] a candidate covers new area when it covers more than this.
    flat_cost : [1/m^2] the cost of a candidate that covers nothing without the decision
        term, on the scale of a covering one's 1 / new area.
    """

    decision: bool = MISSING
    min_new_area_m2: float = _R.min_new_area_m2
    flat_cost: float = _R.flat_cost


@dataclass
class ConstraintConf:
    """The ``constraint`` group (eqs. 9-12).

    Attributes
    ----------
    kind : [choice] energy (the battery, eqs. 10, 12) or time (T_f, eqs. 9, 11); the
        group's option.
    duration_s : [s] T_f, the mission time of constraint=time; at most 86,400 (24 h).
    """

    kind: str = MISSING
    duration_s: float = _P.duration_s


@dataclass
class PowerConf:
    """The ``power`` group (eqs. 13-15).

    Attributes
    ----------
    mode : [choice] maneuver (power at the step's load factor) or constant (level-flight
        power whatever the turn); the group's option.
    law : [choice] simplified (eq. 14's second line), polar (its first line) or airframe
        (the airframe's drag through the propeller).
    """

    mode: str = MISSING
    law: str = _P.power_law


@dataclass
class PlannerConf:
    """The ``planner`` group: ``kind`` names the planner (``planners.registry``), the other
    keys are its own settings (the survey patterns' ``SurveySettings``; rhc has none here,
    its keys are the top-level ones).

    Attributes
    ----------
    kind : [choice] rhc (the paper's), boustrophedon or spiral; the group's option.
    sweep_angle_deg : [deg] boustrophedon's lane direction, clockwise from north (0 =
        north-south lanes, 90 = east-west), within +-360; null = the direction covering most
        under the budget.
    side_overlap_pct : [%] how much neighbouring lanes' (or rings') footprints overlap
        (sensor=disk; with sensor=camera, sensor.sidelap_pct sets it).
    min_lane_m : [m] a survey's lane pieces shorter than this are not flown.
    guidance_s : [s] a survey's step: how often its follower updates the turn command, at
        most the time it takes to fly 1.5 turn radii.
    energy_margin : [-] fraction of the battery a survey keeps in reserve for tracking
        (0.02 = 2 %).
    remnants : [-] after the pattern, a survey spends what its budget holds beyond the way
        home flying over the largest uncovered remnants (true) or goes home (false).
    wind_aware : [-] the planner predicts, prices and lays out its flight in the mean wind
        (true), or plans as if the air were calm (false; the wind still blows); every planner.
    """

    kind: str = MISSING
    sweep_angle_deg: Optional[float] = _S.sweep_angle_deg
    side_overlap_pct: float = _S.side_overlap_pct
    min_lane_m: float = _S.min_lane_m
    guidance_s: float = _S.guidance_s
    energy_margin: float = _S.energy_margin
    remnants: bool = _S.remnants
    wind_aware: bool = _P.wind_aware


@dataclass
class ExportConf:
    """The exports: where local-metre regions sit on the globe, how the mission ends, the fence.

    Attributes
    ----------
    home_lat_deg : [deg] latitude of a WKT region's origin in the exports (PX4 SITL's home,
        so plans load in simulation); region files keep their own place.
    home_lon_deg : [deg] longitude of a WKT region's origin in the exports.
    waypoint_tolerance_m : [m] the exported waypoints thin the path (Douglas-Peucker) to
        within this distance of every sample.
    end : [-] how mission.plan ends: land (a landing at the path's end, the exit when the
        mission reached it) or rtl (return to launch).
    fence_margin_m : [m] the inclusion fence lies this far beyond the farthest the flight
        goes outside the region.
    files : [-] write mission.plan, .waypoints, .kml and .geojson: null (a single run
        does, a sweep's runs do not), true or false.
    """

    home_lat_deg: float = 47.397742
    home_lon_deg: float = 8.545594
    waypoint_tolerance_m: float = 2.0
    end: str = "land"
    fence_margin_m: float = 15.0
    files: bool | None = None


@dataclass
class SimConf:
    """The ``sim`` group (Sec. 4).

    Attributes
    ----------
    kind : [choice] sixdof (the 1/10 Navion with its autopilots) or kinematic (the 3-DOF
        model); the group's option.
    altitude_m : [m] flight altitude: the 6-DOF's trim and the exported waypoints.
    dt_int_s : [s] the 6-DOF's integration step (at most 0.01 s; divides dt_s).
    """

    kind: str = MISSING
    altitude_m: float = 121.92
    dt_int_s: float = 0.01


@dataclass
class ScenarioConf:
    """The scenario family (``scenarios.py``): 0 is the mission as configured (the paper's
    on its square); k >= 1 draws the entry on the region's boundary, heading within +-60 deg
    of the centroid, from stream k of ``seed``. A sweep with ``count`` > 1 flies scenarios
    0, ..., count - 1 of every job (as if ``scenario.index=range(0,count)`` were swept).

    Attributes
    ----------
    index : [-] which scenario: 0 = as configured, k >= 1 = an entry drawn from stream k.
    seed : [-] seed of the drawn entries (same seed and index, same entry).
    count : [-] sweeps only: how many scenarios (0, ..., count - 1) of each job to fly.
    """

    index: int = 0
    seed: int = 0
    count: int = 1


@dataclass
class UavcoverConf:
    """The whole config (``uavcover --cfg job``); the groups are the nested nodes.

    Attributes
    ----------
    experiment_name : [name] names results/<experiment_name>.csv of a named sweep.
    results_dir : [path] sweeps: folder of the per-experiment CSVs and the run cache.
    plot : [bool] write mission.png (and tracking.png on the 6-DOF); null = single runs
        do, sweeps do not.
    trajectory : [bool] write trajectory.csv; null = single runs do, and of a sweep's runs
        those it exports (export_paths, the export_trajectory_tau_s run), the others not.
    export_trajectory_tau_s : [s] sweeps: copy the run with this tau to
        results/<experiment>_tau<tau>_* (Figs. 10-11); null = none.
    export_paths : [bool] sweeps: every run's flown path to results/<experiment>_paths.json.
    tau : [s] turn duration, the receding horizon's step (rhc, Sec. 3).
    dt_s : [s] integration step of eqs. (5h)-(5i) and of trajectory.csv; divides tau.
    optimizer : [choice] fminbnd (bounded Brent, Matlab's, the paper's) or global (a coarse
        grid, then a bounded refine): how rhc searches the range.
    exit_reserve : [choice] straight (the paper's direct path) or dubins (turn at the
        bound, then straight, one step to spare): the way home rhc's reserve prices.
    optimizer_xatol_rad_s : [rad/s] fminbnd's tolerance on the turn rate (Matlab's TolX).
    optimizer_grid_points : [points] size of optimizer=global's coarse grid (>= 3).
    region : [name, file or WKT] paper_square, a shipped example or field, a region file
        (.geojson, .kml, .kmz, .shp, .zip, .gpkg) or WKT in local metres (x north, y east).
    no_fly : [WKT, m] no-fly zones of a WKT region (region files carry their own).
    """

    experiment_name: str = "sweep"
    results_dir: str = "results"
    plot: Optional[bool] = None
    trajectory: Optional[bool] = None
    export_trajectory_tau_s: Optional[float] = None
    export_paths: bool = False
    tau: float = _R.tau_s
    dt_s: float = _P.dt_s
    optimizer: str = _R.optimizer
    exit_reserve: str = _R.exit_reserve
    optimizer_xatol_rad_s: float = _R.xatol_rad_s
    optimizer_grid_points: int = _R.grid_points
    region: str = "paper_square"
    no_fly: str = ""
    vehicle: VehicleConf = field(default_factory=VehicleConf)
    sensor: SensorConf = field(default_factory=SensorConf)
    wind: WindConf = field(default_factory=WindConf)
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


@functools.cache
def _schema_keys() -> dict:
    """The schema's key tree (``UavcoverConf``): each node's keys, nested nodes as dicts."""

    def tree(node) -> dict:  # nodes, not values: a MISSING value is not read
        return {
            k: tree(node._get_node(k)) if OmegaConf.is_dict(node._get_node(k)) else None
            for k in node
        }

    return tree(OmegaConf.structured(UavcoverConf))


def check_keys(config: dict) -> None:
    """``ParameterError`` for a key the schema does not have (added with ``+key=...``: a
    typo would otherwise be ignored) or one it has that is gone (deleted with ``~key``),
    naming the key and what is allowed. ``config`` is a composed config as plain
    containers (``OmegaConf.to_container``); its ``hydra`` node is Hydra's own."""

    def walk(node: dict, schema: dict, prefix: str) -> None:
        for key, value in node.items():
            path = f"{prefix}{key}"
            if not prefix and key == "hydra":
                continue
            if key not in schema:
                where = f"under {prefix[:-1]}" if prefix else "at the top level"
                raise ParameterError(
                    f"{path}: unknown key (added with +{path}=...); allowed {where}: "
                    f"{', '.join(sorted(schema))} (uavcover --cfg job lists every key)"
                )
            if schema[key] is not None and isinstance(value, dict):
                walk(value, schema[key], path + ".")
        for key in schema:
            if key not in node:
                raise ParameterError(
                    f"{prefix}{key}: a required key is missing (deleted with ~{prefix}{key}?); "
                    f"allowed: set it ({prefix}{key}=...), not delete it"
                )

    walk(config, _schema_keys(), "")


def register_configs() -> None:
    """Register the schema so ``conf/config.yaml`` can build on it (``- schema`` default)."""
    ConfigStore.instance().store(name="schema", node=UavcoverConf)


def build_scenario(cfg: DictConfig | UavcoverConf) -> Scenario:
    """The validated ``Scenario`` for a composed config; ``ParameterError`` on bad input."""
    c = OmegaConf.to_container(
        OmegaConf.structured(cfg) if not isinstance(cfg, DictConfig) else cfg, resolve=True
    )
    check_keys(c)
    vehicle = Vehicle(**{k: _finite(v, f"vehicle.{k}") for k, v in c["vehicle"].items()})
    sensor = _sensor(c["sensor"], c["sim"]["altitude_m"])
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
    node = _planner_node(c["planner"])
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
        wind_aware=_flag(c["planner"].get("wind_aware", _P.wind_aware), "planner.wind_aware"),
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
    check_entry_exit(
        area.region,
        area.no_fly,
        (entry.x_m, entry.y_m),
        exit_xy,
        *sources,
        entry_tolerance_m=FILE_POINT_SNAP_M if sources[0] == FILE_ENTRY else None,
        margin_m=_finite(m["no_fly_margin_m"], "mission.no_fly_margin_m"),
    )
    max_steps = m["max_steps"]
    if max_steps is not None:
        max_steps = _finite(max_steps, "mission.max_steps")
        if max_steps != int(max_steps) or max_steps < 1:
            raise ParameterError(
                f"mission.max_steps={m['max_steps']}: must be an integer >= 1, or null (derived "
                "from the budget)"
            )
        max_steps = int(max_steps)
    wind = _wind(c["wind"], c["sim"]["altitude_m"])
    frame = area.frame
    name = region_label(str(c["region"]))
    return Scenario(
        vehicle=vehicle,
        sensor=sensor,
        wind=wind,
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


CAMERA_KEYS = tuple(f.name for f in fields(Camera) if f.name != "altitude_m")


PLANNER_SHARED_KEYS = ("kind", "wind_aware")
"""Keys of the ``planner`` group every planner reads; the rest are a planner's own settings."""


def _planner_node(planner) -> dict:
    """The ``planner`` group's keys that are the planner's own settings."""
    return {k: v for k, v in planner.items() if k not in PLANNER_SHARED_KEYS}


def unread_planner_keys(cfg: DictConfig) -> list[str]:
    """``planner.<key>=<value>`` for each key of the ``planner`` group set away from its
    default that the chosen planner does not read (``PlannerSpec.unread``; every one for
    rhc, whose keys are the top-level ones): the command warns of them, since a lane
    direction given to rhc or the spiral changes nothing."""
    c = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else cfg
    kind = c["planner"]["kind"]
    spec = registry.get(kind)
    node = _planner_node(c["planner"])
    unread = node if spec.settings is None else {k: node[k] for k in spec.unread if k in node}
    defaults = {f.name: f.default for f in fields(PlannerConf)}
    return [
        f"planner.{k}={'null' if v is None else v}"
        for k, v in unread.items()
        if k in defaults and v != defaults[k]
    ]


def _sensor(node: dict, altitude_m) -> Sensor | Camera:
    """The ``sensor`` group's option: the disc, or the camera at the mission altitude."""
    kind = node["kind"]
    if kind == "disk":
        return Sensor(radius_m=_finite(node["radius_m"], "sensor.radius_m"))
    if kind == "camera":
        values = {k: _finite(node[k], f"sensor.{k}") for k in CAMERA_KEYS}
        for k in ("image_width_px", "image_height_px"):
            values[k] = whole_number(values[k], f"sensor.{k}", 1)
        return Camera(**values, altitude_m=_finite(altitude_m, "sim.altitude_m"))
    raise ParameterError(f"sensor={kind!r}: must be one of camera, disk")


def _wind(node: dict, altitude_m) -> Wind:
    """The ``wind`` group's option as a ``Wind`` (calm ignores the other keys)."""
    kind = node.get("kind")
    if kind == "calm":
        speed = _finite(node["speed_m_s"], "wind.speed_m_s")
        if speed != 0.0:  # a wind asked for and not flown would pass unnoticed
            raise ParameterError(
                f"wind.speed_m_s={speed:g}: wind=calm has no wind; allowed: wind=steady or "
                f"wind=dryden for a {speed:g} m/s wind, or wind.speed_m_s=0 in calm air"
            )
        return Wind()
    if kind not in ("steady", "dryden"):
        raise ParameterError(f"wind={kind!r}: must be one of calm, dryden, steady")
    return Wind(
        kind=kind,
        speed_m_s=_finite(node["speed_m_s"], "wind.speed_m_s"),
        from_deg=_finite(node["from_deg"], "wind.from_deg"),
        intensity=str(node["intensity"]),
        seed=whole_number(node["seed"], "wind.seed", 0),
        altitude_m=_finite(altitude_m, "sim.altitude_m"),
    )


def _flag(value, key: str) -> bool:
    """A yes/no key: true or false only."""
    if isinstance(value, bool):
        return value
    raise ParameterError(f"{key}={value!r}: must be true or false")


def whole_number(value, key: str, least: int) -> int:
    """An integer config value >= ``least``, or ``ParameterError`` naming ``key``."""
    number = not isinstance(value, bool) and isinstance(value, (int, float))
    if not number or value != int(value) or value < least:
        raise ParameterError(f"{key}={value!r}: must be an integer >= {least}")
    return int(value)


def _scenario(node: dict, entry_cfg: dict) -> tuple[int, int]:
    """The scenario's (index, seed), checked; a drawn entry and a set one are exclusive."""
    index = whole_number(node["index"], "scenario.index", 0)
    seed = whole_number(node["seed"], "scenario.seed", 0)
    whole_number(node["count"], "scenario.count", 1)
    if index > 0:
        given = [k for k in ("x_m", "y_m", "heading_deg") if entry_cfg[k] is not None]
        if given:
            raise ParameterError(
                f"scenario.index={index}: draws the entry, so mission.entry."
                f"{given[0]} must stay unset (or use scenario.index=0)"
            )
    return index, seed


DEFAULT_ENTRY = (
    "the default entry (the region's vertex nearest the south-west corner of its bounding box)",
    "; set mission.entry.x_m and mission.entry.y_m (or an entry Point in a GeoJSON file)",
)
DEFAULT_EXIT = (
    "the default exit (the region's vertex nearest the south-east corner of its bounding box)",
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
