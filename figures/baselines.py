"""Beyond the paper: the paper's planner (rhc) against boustrophedon and spiral surveys.

Top: the flown path and covered area of each planner (rows) on each region (columns).
Bottom: (a) coverage and (b) distance from the exit at mission end, per region and planner.
All under the same battery on the 6-DOF. Reads ``results/baselines.csv`` and, for the
paths and regions, ``results/baselines_paths.json`` (both committed: the figure needs no
run cache).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/baselines.py`

import numpy as np
import pandas as pd
import shapely
from matplotlib.figure import Figure

from figures import common
from uavcover.coverage import sweep
from uavcover.plots import add_geometry

NAME = "baselines"
EXPERIMENT = "baselines"
PLANNERS = {"rhc": "paper's planner (rhc)", "boustrophedon": "boustrophedon", "spiral": "spiral"}
REGIONS = {
    "paper_square": "paper's square",
    "rectangle_2to1": "2:1 rectangle",
    "l_shape": "L-shape",
    "field_no_fly": "field, pond, no-fly zone",
}
COLOURS = {"rhc": "tab:blue", "boustrophedon": "tab:orange", "spiral": "tab:green"}


def planner_bars(ax, pivot, rows: list[str], planners: list[str]) -> np.ndarray:
    """One group of bars per row of ``pivot`` (index: region; columns: planner), one bar per
    planner in its colour; a missing value leaves a gap. Returns the groups' x positions."""
    width = 0.8 / max(1, len(planners))
    xs = np.arange(len(rows))
    for m, planner in enumerate(planners):
        vals = [
            pivot.loc[r, planner] if r in pivot.index and planner in pivot else np.nan for r in rows
        ]
        ax.bar(
            xs + (m - (len(planners) - 1) / 2) * width,
            vals,
            width,
            color=COLOURS.get(planner, "tab:gray"),
            label=PLANNERS.get(planner, planner),
        )
    return xs


def _run_files(row: pd.Series, paths: dict):
    """The run's flown path and its region, from ``baselines_paths.json`` (committed)."""
    run = paths["runs"][str(row["run_key"])]
    traj = pd.DataFrame({"x_m": run["x_m"], "y_m": run["y_m"]})
    summary = {**row.to_dict(), **run}
    return traj, summary


def make(results: Path, out: Path) -> common.FigureOutput:
    frame = common.load_results(results, EXPERIMENT)
    paths = json.loads((results / f"{EXPERIMENT}_paths.json").read_text())
    regions = [r for r in REGIONS if r in set(frame["region"])]
    planners = [p for p in PLANNERS if p in set(frame["planner"])]
    fig = Figure(figsize=(13.0, 13.5), layout="constrained")
    grid = fig.add_gridspec(
        len(planners) + 1, len(regions), height_ratios=[1] * len(planners) + [1.1]
    )
    for i, planner in enumerate(planners):
        for j, region in enumerate(regions):
            ax = fig.add_subplot(grid[i, j])
            rows = frame[(frame["planner"] == planner) & (frame["region"] == region)]
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_aspect("equal")
            if i == 0:
                ax.set_title(REGIONS[region], fontsize=11)
            if j == 0:
                ax.set_ylabel(PLANNERS[planner], fontsize=11)
            if rows.empty:
                continue
            row = rows.iloc[0]
            traj, summary = _run_files(row, paths)
            area = shapely.from_wkt(summary["region_wkt"])
            x, y = traj["x_m"].to_numpy(), traj["y_m"].to_numpy()
            zones = shapely.from_wkt(summary["no_fly_wkt"]) if summary.get("no_fly_wkt") else None
            exit_xy = (summary["exit_x_m"], summary["exit_y_m"])
            # every region north up, the WKT ones too (local x = north, y = east)
            area, zones = common.geometry_to_map(area), common.geometry_to_map(zones)
            (x, y), exit_xy = common.to_map(x, y), common.to_map(*exit_xy)
            seen = sweep(x, y, float(summary["camera_radius_m"])).intersection(area)
            add_geometry(ax, area, facecolor="tab:red", alpha=0.55, edgecolor="black", lw=1.0)
            add_geometry(ax, seen, facecolor="white", alpha=1.0, edgecolor="none")
            add_geometry(ax, seen, facecolor=COLOURS[planner], alpha=0.35, edgecolor="none")
            if zones is not None:
                add_geometry(
                    ax,
                    zones,
                    facecolor="white",
                    edgecolor="black",
                    hatch="xx",
                    lw=1.0,
                )
            ax.plot(x, y, color="navy", lw=0.5)
            ax.plot(x[0], y[0], "g^", ms=6)
            ax.plot(*exit_xy, "rs", ms=6)
            ax.autoscale_view()
            ax.text(
                0.02,
                0.02,
                f"{row['coverage_pct']:.1f} %, exit {row['exit_distance_m']:.0f} m"
                f", no-fly {row['no_fly_violation_m']:.0f} m",
                transform=ax.transAxes,
                fontsize=8,
                bbox={"facecolor": "white", "alpha": 0.8, "lw": 0},
            )
    pivot_cov = frame.pivot_table(index="region", columns="planner", values="coverage_pct")
    pivot_exit = frame.pivot_table(index="region", columns="planner", values="exit_distance_m")
    bottom = grid[len(planners), :].subgridspec(1, 2)
    for k, (pivot, label, title) in enumerate(
        (
            (pivot_cov, "area covered [% of the region]", "(a) coverage"),
            (pivot_exit, "distance from the exit at the end [m]", "(b) distance from the exit"),
        )
    ):
        ax = fig.add_subplot(bottom[0, k])
        xs = planner_bars(ax, pivot, regions, planners)
        ax.set_xticks(xs, [REGIONS[r] for r in regions], fontsize=9)
        ax.set_ylabel(label)
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3)
        if k == 0:
            ax.legend(fontsize=9, loc="lower right")
    fig.suptitle(
        "Survey planners under the same battery: energy constraint, maneuver power, 6-DOF, "
        "±0.3142 rad/s\ncovered area shaded, uncovered red, no-fly zone hatched; all "
        "maps are north up (east right)",
        fontsize=12,
    )
    data = frame[
        [
            "region",
            "planner",
            "coverage_pct",
            "exit_distance_m",
            "duration_s",
            "energy_left_j",
            "no_fly_violation_m",
        ]
    ]
    return common.FigureOutput(common.save(fig, out, NAME), data)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
