"""A mission's result: the trajectory table, per-step decisions and the summary figures."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from shapely.geometry.base import BaseGeometry

from . import tracking
from .airspace import Airspace
from .footprint import footprint_of
from .params import Camera, Scenario

if TYPE_CHECKING:
    import pandas as pd


def _clearance(scenario: Scenario, x: np.ndarray, y: np.ndarray) -> float | None:
    """The flown path's closest approach to the no-fly zones over every sample (negative:
    the depth of its deepest point inside one) [m]; None without zones."""
    airspace = Airspace.build(scenario)
    return None if airspace.empty else airspace.clearance_m(x, y)


NORMAL_ENDS = ("exit", "energy", "time")
"""The ends a mission is meant to have: at the exit, or with its budget spent. Any other
(``max_steps``, ``stall``) is reported loudly and exits 3."""

TRAJECTORY_COLUMNS = (
    "t_s",
    "x_m",
    "y_m",
    "psi_rad",
    "omega_cmd_rad_s",
    "energy_left_j",
    "covered_area_m2",
    "step",
    "load_factor",
    "x_plan_m",
    "y_plan_m",
)
"""Columns of trajectory.csv every mission writes; the 6-DOF adds its own (docs/schema.md)."""


@dataclass(frozen=True)
class StepRecord:
    """One receding-horizon step: when, what was chosen, at what cost, and what it covered."""

    step: int
    t_start_s: float
    omega_rad_s: float
    cost: float
    priority: float
    evaluations: int
    predicted_new_area_m2: float
    new_area_m2: float


@dataclass
class MissionResult:
    """What ``run_mission`` returns; ``to_frame()`` and ``summary()`` are what gets written."""

    scenario: Scenario
    trajectory: dict[str, np.ndarray]
    steps: list[StepRecord]
    region: BaseGeometry
    uncovered: BaseGeometry
    end_reason: str
    wall_time_s: float
    no_fly_violation_m: float = 0.0
    reference_xy: np.ndarray | None = None  # a pattern planner's survey path [m]
    altitude_m: float | None = None  # the altitude the executor holds (6-DOF) [m]
    labels: dict[str, str] = field(default_factory=dict)

    @property
    def covered(self) -> BaseGeometry:
        """The covered part of the region."""
        return self.region.difference(self.uncovered)

    def to_frame(self) -> pd.DataFrame:
        """The trajectory, one row per integration step (the start state is row 0)."""
        import pandas as pd  # here: a command that fails on its input never loads it

        e = self.scenario.entry
        seen = float(
            footprint_of(self.scenario.sensor)
            .sweep(np.array([e.x_m]), np.array([e.y_m]), e.psi_rad)
            .intersection(self.region)
            .area
        )
        head = {
            "t_s": 0.0,
            "x_m": e.x_m,
            "y_m": e.y_m,
            "psi_rad": e.psi_rad,
            "omega_cmd_rad_s": np.nan,
            "energy_left_j": self.scenario.battery.usable_energy_j,
            "covered_area_m2": seen,
            "step": 0,
            "load_factor": 1.0,
            "x_plan_m": e.x_m,
            "y_plan_m": e.y_m,
        }
        body = pd.DataFrame(self.trajectory)
        # the 6-DOF's own columns are sampled from t = dt on; row 0 leaves them empty
        first = {k: [head.get(k, np.nan)] for k in body.columns}
        frame = pd.concat([pd.DataFrame(first), body], ignore_index=True)
        frame["step"] = frame["step"].astype(int)
        ordered = [c for c in TRAJECTORY_COLUMNS if c in frame] + [
            c for c in frame.columns if c not in TRAJECTORY_COLUMNS
        ]
        return frame[ordered]

    def summary(self) -> dict:
        """Mission figures for summary.json (docs/schema.md lists every key)."""
        sc, st = self.scenario, self.scenario.settings
        rhc = st.rhc
        tr = self.trajectory
        x = np.concatenate(([sc.entry.x_m], tr["x_m"]))
        y = np.concatenate(([sc.entry.y_m], tr["y_m"]))
        flown = float(np.sum(np.hypot(np.diff(x), np.diff(y))))
        covered = float(self.region.area - self.uncovered.area)
        budget = sc.battery.usable_energy_j
        left = float(tr["energy_left_j"][-1]) if len(tr["energy_left_j"]) else budget
        exit_d = math.hypot(x[-1] - sc.exit_xy[0], y[-1] - sc.exit_xy[1])
        out = {
            "coverage_pct": 100.0 * covered / float(self.region.area),
            "covered_area_m2": covered,
            "region_area_m2": float(self.region.area),
            "region_wkt": self.region.wkt,
            "no_fly_wkt": sc.no_fly_wkt,
            "camera_radius_m": None if isinstance(sc.sensor, Camera) else sc.sensor.radius_m,
            "exit_distance_m": exit_d,
            "entry_x_m": sc.entry.x_m,
            "entry_y_m": sc.entry.y_m,
            "entry_heading_deg": math.degrees(sc.entry.psi_rad),
            "exit_x_m": sc.exit_xy[0],
            "exit_y_m": sc.exit_xy[1],
            "origin_lon_deg": None if sc.origin_lonlat is None else sc.origin_lonlat[0],
            "origin_lat_deg": None if sc.origin_lonlat is None else sc.origin_lonlat[1],
            "reached_exit": self.end_reason == "exit",
            "end_reason": self.end_reason,
            "duration_s": float(tr["t_s"][-1]) if len(tr["t_s"]) else 0.0,
            "distance_flown_m": flown,
            "energy_used_j": budget - left,
            "energy_left_j": left,
            "energy_budget_j": budget,
            "steps": len(self.steps),
            "candidate_evaluations": int(sum(s.evaluations for s in self.steps)),
            "tau_s": rhc.tau_s,
            "duration_budget_s": st.duration_s if st.constraint == "time" else None,
            "dt_s": st.dt_s,
            "speed_m_s": sc.vehicle.speed_m_s,
            "omega_max_rad_s": sc.vehicle.omega_max_rad_s,
            "omega_bound_rad_s": (
                sc.omega_bound_rad_s
                if rhc.turn_rates == "range"
                else max(abs(w) for w in rhc.discrete_set_rad_s)
            ),
            "turn_rates": rhc.turn_rates,
            "cost": "decision" if rhc.decision else "no_decision",
            "constraint": st.constraint,
            "power": st.power_mode,
            "power_law": st.power_law,
            "optimizer": rhc.optimizer,
            "exit_reserve": rhc.exit_reserve,
            "no_fly_violation_m": self.no_fly_violation_m,
            "no_fly_clearance_m": _clearance(sc, x, y),
            "no_fly_margin_m": sc.no_fly_margin_m,
            "scenario_index": sc.scenario_index,
            "scenario_seed": sc.scenario_seed,
            "planner": st.planner,
            "wall_time_s": self.wall_time_s,
            **sc.wind.summary(),
            "wind_aware": st.wind_aware,
        }
        if "x_plan_m" in tr and flown > 0:
            # Fig. 11's readings A (the paper's), B and C: docs/reproduction.md, tracking.py
            out.update(
                tracking.summary(
                    x,
                    y,
                    np.concatenate(([sc.entry.x_m], tr["x_plan_m"])),
                    np.concatenate(([sc.entry.y_m], tr["y_plan_m"])),
                    # the rates the planner's turn model flies (roll-in included, if any)
                    np.concatenate(([np.nan], tr.get("omega_ref_rad_s", tr["omega_cmd_rad_s"]))),
                    sc.entry.psi_rad,
                    sc.vehicle.speed_m_s,
                    st.dt_s,
                )
            )
        if isinstance(sc.sensor, Camera):
            out.update(camera_figures(sc.sensor, flown))
        out.update(envelope(tr, sc.vehicle.n_max, st.dt_s))
        if self.altitude_m is not None and "z_m" in tr and len(tr["z_m"]):
            out["max_altitude_error_m"] = float(np.max(np.abs(tr["z_m"] - self.altitude_m)))
            out["max_airspeed_error_m_s"] = float(
                np.max(np.abs(tr["airspeed_m_s"] - sc.vehicle.speed_m_s))
            )
        out.update(self.labels)
        return out


CSV_FLOAT = "%.6f"
"""How ``trajectory.csv`` writes a float (pandas' ``float_format``)."""


def write_csv(frame: pd.DataFrame, path) -> None:
    """Write ``frame`` as ``frame.to_csv(path, index=False, float_format=CSV_FLOAT)`` does,
    byte for byte, a row at a time with one format string (pandas formats every float in
    Python; for a 6-DOF trajectory that took as long as flying it). NaN is an empty field."""
    if frame.empty or any(t.kind not in "fiub" for t in frame.dtypes):
        frame.to_csv(path, index=False, float_format=CSV_FLOAT)
        return
    fmts, columns, nan_rows = [], [], np.zeros(len(frame), dtype=bool)
    for name in frame.columns:
        values = frame[name].to_numpy()
        fmts.append(CSV_FLOAT if values.dtype.kind == "f" else "%s")  # ints, bools: as str
        columns.append(values.tolist())
        if values.dtype.kind == "f":
            nan_rows |= np.isnan(values)
    line = ",".join(fmts)
    rows = [line % row for row in zip(*columns, strict=True)]
    for i in np.flatnonzero(nan_rows):  # pandas writes NaN as an empty field
        fields = (f % c[i] for f, c in zip(fmts, columns, strict=True))
        rows[i] = ",".join("" if v == "nan" else v for v in fields)
    header = ",".join(_csv_field(str(name)) for name in frame.columns)
    with open(path, "w", newline="") as out:
        out.write(header + "\n" + "\n".join(rows) + "\n")


def _csv_field(text: str) -> str:
    """A header field quoted as the csv module quotes it (minimal quoting)."""
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""') + '"'
    return text


def camera_figures(camera: Camera, distance_flown_m: float) -> dict:
    """What a survey pilot sets first, for ``sensor=camera`` (absent with the disc): the
    ground sample distance [cm/px], the swath [m], the trigger distance [m] and the photos
    over the flown path (one at its start, then one each trigger distance)."""
    return {
        "gsd_cm_px": camera.gsd_cm_px,
        "swath_m": camera.swath_m,
        "trigger_distance_m": camera.trigger_distance_m,
        "photo_count": camera.photo_count(distance_flown_m),
    }


def envelope(trajectory: dict[str, np.ndarray], n_max: float, dt_s: float) -> dict:
    """The flight envelope a mission used: largest load factor, |bank| and angle of attack,
    and the time spent above ``n_max`` (from the 6-DOF's per-sample peaks when it has them;
    the 3-DOF's bank is that of a level coordinated turn at its load factor)."""
    n = trajectory.get("load_factor_peak", trajectory.get("load_factor"))
    if n is None or not len(n):
        return {}
    if "bank_peak_rad" in trajectory:
        bank = np.abs(trajectory["bank_peak_rad"])
    else:
        bank = np.arccos(1.0 / np.maximum(np.asarray(n, dtype=float), 1.0))
    out = {
        "max_load_factor": float(np.max(n)),
        "max_bank_deg": float(np.degrees(np.max(bank))),
        "time_above_n_max_s": float(np.count_nonzero(np.asarray(n) > n_max) * dt_s),
    }
    if "alpha_peak_rad" in trajectory:
        out["max_alpha_deg"] = float(np.degrees(np.max(trajectory["alpha_peak_rad"])))
    return out
