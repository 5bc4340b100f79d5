"""Fig. 10: one mission (tau = 6 s), (a) planned (3-DOF) vs flown (6-DOF) path and
(b) the area covered (shaded) and left uncovered (red) over the region.

Reads ``results/fig10_11_tau6_trajectory.csv`` and ``results/fig10_11_tau6_summary.json``.
The covered area is the flown path buffered by the camera radius, clipped to the region
(docs/reproduction.md, reading 10); the planned path is drawn step by step, each piece
starting from the flown state it was planned from. Drawn north up, as every map
(``common.to_map``: local x = north up, y = east right): on the paper's square the entry
(10, 10) is the south-west corner and the exit (10, 783.36) the south-east one, so the
picture is the paper's Fig. 10 transposed (the paper drew x to the right).
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fig10.py`

import numpy as np
import pandas as pd
import shapely
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, PathPatch
from matplotlib.path import Path as MplPath
from shapely.geometry import LineString
from shapely.geometry.base import BaseGeometry

from figures import common

log = logging.getLogger("figures")

NAME = "fig10"
TAU_S = 6.0
COVERED = {"facecolor": "tab:blue", "alpha": 0.3, "edgecolor": "none"}
UNCOVERED = {"facecolor": "tab:red", "alpha": 0.85, "edgecolor": "darkred", "lw": 0.4}
ENTRY = {"marker": "^", "color": "tab:green", "mec": "black", "ms": 10, "ls": "none"}
EXIT = {"marker": "s", "color": "gold", "mec": "black", "ms": 9, "ls": "none"}


def add_geometry(ax: Axes, geom: BaseGeometry, **style) -> None:
    """Draw the polygons of a shapely geometry (holes included) as patches."""
    for poly in shapely.get_parts(geom):
        if poly.geom_type != "Polygon" or poly.is_empty:
            continue
        verts, codes = [], []
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords)[:, :2]
            verts.append(xy)
            codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(xy) - 2) + [MplPath.CLOSEPOLY]
        ax.add_patch(PathPatch(MplPath(np.concatenate(verts), codes), **style))


def planned_path(frame: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """The 3-DOF predictions, one piece per step from the flown state at its start,
    pieces separated by NaN."""
    x, y = frame["x_m"].to_numpy(float), frame["y_m"].to_numpy(float)
    xp, yp = frame["x_plan_m"].to_numpy(float), frame["y_plan_m"].to_numpy(float)
    steps = frame["step"].to_numpy()
    xs, ys = [], []
    for k in pd.unique(steps):
        idx = np.flatnonzero(steps == k)
        idx = idx[np.isfinite(xp[idx]) & np.isfinite(yp[idx])]
        if idx.size == 0:
            continue
        start = idx[0] - 1
        head_x, head_y = ([x[start]], [y[start]]) if start >= 0 else ([], [])
        xs += [*head_x, *xp[idx], np.nan]
        ys += [*head_y, *yp[idx], np.nan]
    return np.asarray(xs), np.asarray(ys)


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write fig10.png/.pdf; return the files and the areas drawn."""
    frame, summary = common.load_mission(results, tau_s=TAU_S)
    region = shapely.from_wkt(summary["region_wkt"])
    radius = float(summary["camera_radius_m"])
    xy = frame[["x_m", "y_m"]].to_numpy(float)
    covered = LineString(xy).buffer(radius).intersection(region)
    uncovered = region.difference(covered)
    pct = 100.0 * covered.area / region.area
    reported = summary.get("covered_area_m2")
    if reported and abs(covered.area - float(reported)) > 0.01 * float(reported):
        log.warning(
            "%s: covered area %.0f m^2 from the trajectory, %.0f m^2 in the summary",
            NAME,
            covered.area,
            float(reported),
        )
    flown_name = common.SIM_NAMES.get(str(summary.get("sim", "sixdof")), "flown")
    exit_pt = common.exit_xy(summary)
    tau = float(summary.get("tau_s", TAU_S))

    fig = Figure(figsize=(11.0, 7.0), layout="constrained")
    ax_path, ax_cov = fig.subplots(1, 2)
    to_map, on_map = common.to_map, common.geometry_to_map  # north up: east right, north up
    east, north = to_map(xy[:, 0], xy[:, 1])
    px, py = planned_path(frame)
    ax_path.plot(
        *to_map(px, py), "--", color="tab:orange", lw=1.3, zorder=3, label="planned path (3-DOF)"
    )
    ax_path.plot(east, north, color="tab:blue", lw=1.0, label=f"flown path ({flown_name})")
    add_geometry(ax_cov, on_map(covered), **COVERED)
    add_geometry(ax_cov, on_map(uncovered), **UNCOVERED)
    ax_cov.plot(east, north, color="navy", lw=0.6)
    for ax in (ax_path, ax_cov):
        add_geometry(ax, on_map(region), facecolor="none", edgecolor="black", lw=1.2)
        ax.plot(east[0], north[0], **ENTRY, label="entry")
        ax.plot(*to_map(*exit_pt), **EXIT, label="exit")
        common.style_map(ax)
    ax_path.set_title("(a) planned vs flown path, north up")
    ax_cov.set_title(f"(b) area covered: {pct:.1f} % of the region")
    xmin, ymin, xmax, ymax = on_map(region.union(LineString(xy))).bounds
    pad = 0.04 * max(xmax - xmin, ymax - ymin)
    for ax in (ax_path, ax_cov):
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.set_ylim(ymin - pad, ymax + pad)

    handles, labels = ax_path.get_legend_handles_labels()
    handles += [Patch(**COVERED), Patch(**UNCOVERED), Line2D([], [], color="black", lw=1.2)]
    labels += [f"covered (camera radius {radius:g} m)", "uncovered", "region boundary"]
    fig.legend(handles, labels, loc="outside lower center", ncols=4, frameon=False)
    fig.suptitle(
        f"Fig. 10: planned (3-DOF) vs flown ({flown_name}) path and area covered, τ = {tau:g} s"
    )
    data = pd.DataFrame(
        {
            "covered_area_m2": [covered.area],
            "uncovered_area_m2": [uncovered.area],
            "region_area_m2": [region.area],
            "coverage_pct": [pct],
            "points": [len(frame)],
        }
    )
    return common.FigureOutput(common.save(fig, out, NAME), data)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
