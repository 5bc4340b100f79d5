"""Beyond the paper: the three planners on the 13 real field boundaries of examples/fields.

Top: one map per field, north up, with its no-fly zones (red) and the flown path and covered
area of the field's best planner: the highest coverage among its runs that ended at the exit
with no no-fly violation. Bottom: coverage per field and planner, with the field's coverage
upper bound (``coverage_bound_pct``) as a black tick. All under the paper's battery on the
6-DOF. Reads ``results/fields.csv`` and, for the paths and fields,
``results/fields_paths.json`` (both committed: the figure needs no run cache).
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fields.py`

import numpy as np
import pandas as pd
import shapely
from matplotlib.figure import Figure

from figures import common
from figures.baselines import COLOURS, PLANNERS, planner_bars
from uavcover.coverage import sweep
from uavcover.plots import add_geometry

NAME = "fields"
EXPERIMENT = "fields"
COLUMNS = 5
"""Maps per row of the top grid."""


def level_flight_distance_m(row: Mapping[str, object]) -> float:
    """D: the distance the run's battery flies in straight-and-level flight [m].

    D = E_total / P_level * v, with E_total the run's ``energy_budget_j`` [J], v its
    ``speed_m_s`` [m/s] and P_level [W] the level power of its power law
    (``PowerModel.build(...).power_w(1.0)``, as the planners budget with; not a column of
    the table). Table 1's battery and eq. (13): 79,120.8 J / 188.383 W * 14.2405 m/s
    = 420 s * 14.2405 m/s = 5981 m.

    Parameters
    ----------
    row : a row of the results table (``energy_budget_j``; ``speed_m_s``, ``power`` and
        ``power_law`` when present, else Table 1's speed, maneuver power, simplified law).
    """
    from uavcover.energy import PowerModel
    from uavcover.params import Battery, Vehicle

    def value(key: str, default):
        got = row.get(key, default)
        return default if got is None or (isinstance(got, float) and math.isnan(got)) else got

    vehicle = Vehicle(speed_m_s=float(value("speed_m_s", Vehicle().speed_m_s)))
    model = PowerModel.build(
        vehicle, Battery(), str(value("power", "maneuver")), str(value("power_law", "simplified"))
    )
    level_w = float(model.power_w(1.0))
    return float(row["energy_budget_j"]) / level_w * vehicle.speed_m_s


def coverage_bound_pct(row: Mapping[str, object]) -> float:
    """The most of a field any path the battery can fly could cover [% of the field].

    min(100, 100 (2 r D + pi r^2) / A): a path of length D [m] seen by a camera footprint of
    radius r [m] (``camera_radius_m``) sweeps at most a 2 r wide band plus the two end half
    discs; A [m^2] is the area to cover (``region_area_m2``: holes and no-fly zones out).
    D from :func:`level_flight_distance_m` (turns only cost more energy, so it is the
    longest path the budget allows).

    Parameters
    ----------
    row : a row of the results table (``camera_radius_m``, ``region_area_m2``,
        ``energy_budget_j``; see :func:`level_flight_distance_m`).
    """
    r = float(row["camera_radius_m"])
    swept = 2.0 * r * level_flight_distance_m(row) + math.pi * r**2
    return min(100.0, 100.0 * swept / float(row["region_area_m2"]))


def with_bounds(frame: pd.DataFrame) -> pd.DataFrame:
    """The table with ``bound_pct`` (:func:`coverage_bound_pct`) and ``gap_pts`` (bound minus
    coverage [percentage points]) per row."""
    out = frame.copy()
    out["bound_pct"] = [coverage_bound_pct(r) for _, r in out.iterrows()]
    out["gap_pts"] = out["bound_pct"] - out["coverage_pct"]
    return out


def best_runs(frame: pd.DataFrame) -> dict[str, pd.Series]:
    """Per field, its best run: the highest coverage among those that ended at the exit
    (``end_reason == "exit"``) with no no-fly violation; a field without one is left out."""
    good = frame[(frame["end_reason"] == "exit") & (frame["no_fly_violation_m"] <= 0.0)]
    return {
        field: rows.loc[rows["coverage_pct"].idxmax()] for field, rows in good.groupby("region")
    }


def _draw_field(ax, row: pd.Series, run: dict | None, summary: pd.Series) -> None:
    """One field north up (east right, ``common.to_map``, whatever the region's source): the
    field, its no-fly zones and, given a run, the flown path, its covered area, the entry
    and the exit."""
    area = shapely.from_wkt(summary["region_wkt"])
    zones = shapely.from_wkt(summary["no_fly_wkt"]) if summary.get("no_fly_wkt") else None
    area, zones = common.geometry_to_map(area), common.geometry_to_map(zones)
    add_geometry(ax, area, facecolor="0.92", edgecolor="black", lw=0.8)
    if run is not None:
        x, y = np.asarray(run["x_m"], float), np.asarray(run["y_m"], float)
        x, y = common.to_map(x, y)
        exit_xy = common.to_map(float(row["exit_x_m"]), float(row["exit_y_m"]))
        seen = sweep(x, y, float(row["camera_radius_m"])).intersection(area)
        add_geometry(ax, seen, facecolor=COLOURS.get(row["planner"], "tab:gray"), alpha=0.4, lw=0)
        ax.plot(x, y, color="navy", lw=0.4)
        ax.plot(x[0], y[0], "g^", ms=5)
        ax.plot(*exit_xy, "ks", ms=5)
    if zones is not None:
        add_geometry(ax, zones, facecolor="tab:red", alpha=0.8, edgecolor="darkred", lw=0.6)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_aspect("equal")
    ax.autoscale_view()


def make(results: Path, out: Path) -> common.FigureOutput:
    frame = with_bounds(common.load_results(results, EXPERIMENT))
    paths = json.loads((results / f"{EXPERIMENT}_paths.json").read_text())["runs"]
    fields = sorted(set(frame["region"]))
    planners = [p for p in PLANNERS if p in set(frame["planner"])]
    planners += sorted(set(frame["planner"]) - set(planners))
    best = best_runs(frame)
    rows_of_maps = max(1, math.ceil(len(fields) / COLUMNS))
    fig = Figure(figsize=(15.0, 3.1 * rows_of_maps + 5.0), layout="constrained")
    grid = fig.add_gridspec(rows_of_maps + 1, COLUMNS, height_ratios=[1] * rows_of_maps + [1.5])
    for k, field in enumerate(fields):
        ax = fig.add_subplot(grid[k // COLUMNS, k % COLUMNS])
        pick = best.get(field)
        if pick is None:
            row = frame[frame["region"] == field].iloc[0]
            _draw_field(ax, row, None, pd.Series(paths[str(row["run_key"])]))
            ax.set_title(f"{field}\nno run at the exit without violation", fontsize=9)
            continue
        run = paths[str(pick["run_key"])]
        _draw_field(ax, pick, run, pd.Series(run))
        ax.set_title(
            f"{field}\nbest: {pick['planner']}, {pick['coverage_pct']:.1f} % "
            f"(bound {pick['bound_pct']:.0f} %)",
            fontsize=9,
        )
    ax = fig.add_subplot(grid[rows_of_maps, :])
    pivot = frame.pivot_table(index="region", columns="planner", values="coverage_pct")
    xs = planner_bars(ax, pivot, fields, planners)
    # the same for every planner of a field: same battery, camera and area to cover
    bounds = frame.groupby("region")["bound_pct"].max().reindex(fields)
    ax.hlines(
        bounds.to_numpy(float),
        xs - 0.45,
        xs + 0.45,
        colors="black",
        lw=2.0,
        label="upper bound: 100 (2 r D + π r²) / A, at most 100 %",
    )
    ax.set_xticks(xs, fields, rotation=25, ha="right", fontsize=9)
    ax.set_xlim(-0.6, len(fields) - 0.4)
    ax.set_ylim(0, 118)  # room for the legend above 100 %
    ax.set_yticks(np.arange(0, 101, 20))
    ax.set_ylabel("area covered [% of the field]")
    ax.set_title("coverage per field and planner")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=9, loc="upper center", ncols=len(planners) + 1, frameon=False)
    fig.suptitle(
        f"Survey planners on {len(fields)} real fields under the paper's battery: energy "
        f"constraint, maneuver power, ±0.3142 rad/s; {common.sims_text(frame)}\nmaps north up: "
        "the best planner's path "
        "(ended at the exit, no no-fly violation) and covered area; no-fly zones red; "
        "entry ▲, exit ■; D = level-flight distance of the battery",
        fontsize=12,
    )
    data = frame[
        [
            "region",
            "planner",
            "coverage_pct",
            "bound_pct",
            "gap_pts",
            "exit_distance_m",
            "end_reason",
            "no_fly_violation_m",
        ]
    ]
    chosen = {b.name for b in best.values()}
    data = data.assign(best=[i in chosen for i in data.index])
    return common.FigureOutput(common.save(fig, out, NAME), data)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
