"""Mission pictures (outside the pure core): Fig. 10's planned vs flown path and coverage."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402
from shapely.geometry.base import BaseGeometry  # noqa: E402

from . import tracking  # noqa: E402


def _polygons(geom: BaseGeometry):
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon"] + [
        p for g in getattr(geom, "geoms", []) if g.geom_type == "MultiPolygon" for p in g.geoms
    ]


def add_geometry(ax, geom: BaseGeometry, **style) -> None:
    """Draw polygons (holes included) of a shapely geometry as patches."""
    for poly in _polygons(geom):
        verts, codes = [], []
        for ring in [poly.exterior, *poly.interiors]:
            xy = np.asarray(ring.coords)[:, :2]
            verts.append(xy)
            codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(xy) - 2) + [MplPath.CLOSEPOLY]
        ax.add_patch(PathPatch(MplPath(np.concatenate(verts), codes), **style))


def plot_mission(
    frame: pd.DataFrame,
    region: BaseGeometry,
    covered: BaseGeometry,
    uncovered: BaseGeometry,
    exit_xy: tuple[float, float],
    title: str,
    path: Path,
    planned: bool = False,
    no_fly: BaseGeometry | None = None,
    reference: np.ndarray | None = None,
    north_up: bool = False,
) -> None:
    """Write mission.png: the path over the region (a), covered vs uncovered area (b).

    ``north_up`` draws a geographic region as a map (east right, north up): the local frame
    is x = north, y = east, so its axes are swapped rather than mirrored.
    """
    xlabel, ylabel = "x [m]", "y [m]"
    if north_up:
        import shapely

        def flip(g):
            return None if g is None else shapely.transform(g, lambda c: c[:, ::-1])

        region, covered, uncovered, no_fly = (flip(g) for g in (region, covered, uncovered, no_fly))
        frame = frame.rename(
            columns={"x_m": "y_m", "y_m": "x_m", "x_plan_m": "y_plan_m", "y_plan_m": "x_plan_m"}
        )
        exit_xy = (exit_xy[1], exit_xy[0])
        reference = None if reference is None else reference[:, ::-1]
        xlabel, ylabel = "east [m]", "north [m]"
    fig, axes = plt.subplots(1, 2, figsize=(12, 6), constrained_layout=True)
    ax_path, ax_cov = axes
    for ax in axes:
        add_geometry(ax, region, facecolor="none", edgecolor="black", lw=1.2)
        ax.plot(frame["x_m"].iloc[0], frame["y_m"].iloc[0], "g^", ms=9, label="entry")
        ax.plot(*exit_xy, "rs", ms=9, label="exit")
        ax.set_aspect("equal")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    if planned and "x_plan_m" in frame:
        ax_path.plot(
            frame["x_plan_m"],
            frame["y_plan_m"],
            "--",
            color="tab:orange",
            lw=1.2,
            label="planned (3-DOF)",
        )
    if no_fly is not None and not no_fly.is_empty:
        for ax in axes:
            add_geometry(ax, no_fly, facecolor="none", edgecolor="black", hatch="xx", lw=1.0)
        ax_path.plot([], [], "s", mfc="none", mec="black", label="no-fly zone")
    if reference is not None:
        ax_path.plot(
            reference[:, 0], reference[:, 1], ":", color="gray", lw=1.0, label="survey path"
        )
    ax_path.plot(
        frame["x_m"],
        frame["y_m"],
        color="tab:blue",
        lw=1.0,
        label="flown (6-DOF)" if planned else "flown",
    )
    ax_path.set_title("(a) path")
    ax_path.legend(loc="upper right", fontsize=8)
    add_geometry(ax_cov, covered, facecolor="tab:blue", alpha=0.35, edgecolor="none")
    # slivers under 1 m^2 (where two swaths exactly touch) are invisible and only add noise
    visible = [p for p in _polygons(uncovered) if p.area >= 1.0]
    for poly in visible:
        add_geometry(ax_cov, poly, facecolor="tab:red", alpha=0.8, edgecolor="darkred", lw=0.5)
    ax_cov.plot(frame["x_m"], frame["y_m"], color="navy", lw=0.5)
    ax_cov.set_title("(b) covered (blue) and uncovered (red) area")
    for ax in axes:
        ax.autoscale_view()
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_tracking(frame: pd.DataFrame, summary: dict, path: Path) -> None:
    """Write tracking.png: Fig. 11's tracking error (reading A of ``tracking``) over time.

    The planned-vs-flown distance as % of the distance travelled so far, its maximum marked,
    the paper's 0.35 %, and the maxima of readings B and C from ``summary`` when present.
    """
    error = tracking.tracking_error(
        frame["x_m"].to_numpy(float),
        frame["y_m"].to_numpy(float),
        frame["x_plan_m"].to_numpy(float),
        frame["y_plan_m"].to_numpy(float),
    )
    t, pct = frame["t_s"].to_numpy(float), error.pct
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    ax.plot(t, pct, lw=1.0, label="6-DOF vs 3-DOF plan")
    if np.isfinite(pct).any():
        i = int(np.nanargmax(pct))
        ax.plot(t[i], pct[i], "ro", label=f"max {pct[i]:.3f} % at t = {t[i]:.1f} s")
    ax.axhline(0.35, ls="--", color="gray", lw=1.0, label="paper's worst, 0.35 %")
    others = []
    if tracking.KEY_FINAL_DISTANCE in summary:
        others.append(f"÷ final distance: {summary[tracking.KEY_FINAL_DISTANCE]:.3f} %")
    if tracking.KEY_OPEN_LOOP in summary:
        others.append(f"open-loop plan: {summary[tracking.KEY_OPEN_LOOP]:.3f} %")
    if others:
        ax.text(
            0.02,
            0.97,
            "other readings (max):\n" + "\n".join(others),
            transform=ax.transAxes,
            va="top",
            fontsize=8,
            bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.9},
        )
    top = max(float(np.nanmax(pct)) if np.isfinite(pct).any() else 0.0, 0.35)
    ax.set_ylim(0, 1.25 * top)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tracking error [% of distance travelled so far]")
    ax.set_title(f"Tracking error, tau = {summary['tau_s']:g} s (as the paper's Fig. 11)")
    ax.legend(loc="upper right", fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
