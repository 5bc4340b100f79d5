"""Mission pictures (outside the pure core): Fig. 10's planned vs flown path and coverage.

Every map is drawn north up: the local frame is x = north, y = east, so a map plots y to the
right and x up (:func:`to_map`, :func:`geometry_to_map`); figures/ uses the same helpers.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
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


MAP_XLABEL = "y (east) [m]"
MAP_YLABEL = "x (north) [m]"
"""Axis labels of every map: the local frame is x = north, y = east (as the exports and
eq. (1)), drawn north up, so the horizontal axis is y and the vertical one x."""


def to_map(x, y):
    """Local (x north, y east) coordinates [m] as map (horizontal, vertical) = (east, north).

    The one coordinate convention of the pictures (mission.png and figures/): a swap, not a
    mirror, so headings read as on a compass (0 = north = up, 90 deg = east = right).

    Parameters
    ----------
    x, y : north and east [m], scalars or arrays.

    Returns
    -------
    (east, north) [m]: what to plot on the horizontal and vertical axes.
    """
    return y, x


def geometry_to_map(geom: BaseGeometry | None) -> BaseGeometry | None:
    """A shapely geometry in local (x north, y east) metres as map (east, north) metres;
    ``None`` stays ``None``. The geometry counterpart of :func:`to_map`."""
    if geom is None:
        return None
    import shapely

    return shapely.transform(geom, lambda c: c[:, ::-1])


def style_map(ax, labels: bool = True) -> None:
    """Equal aspect, and the east/north axis labels (``MAP_XLABEL``, ``MAP_YLABEL``)."""
    ax.set_aspect("equal")
    if labels:
        ax.set_xlabel(MAP_XLABEL)
        ax.set_ylabel(MAP_YLABEL)


def mission_figure(
    frame: pd.DataFrame,
    region: BaseGeometry,
    covered: BaseGeometry,
    uncovered: BaseGeometry,
    exit_xy: tuple[float, float],
    title: str,
    planned: bool = False,
    no_fly: BaseGeometry | None = None,
    reference: np.ndarray | None = None,
    wind_ne_m_s: tuple[float, float] = (0.0, 0.0),
) -> Figure:
    """mission.png's figure, north up: the path over the region (a), covered vs uncovered
    area (b).

    Every input is in local metres (x = north, y = east: ``frame``'s ``x_m``/``y_m`` and
    ``x_plan_m``/``y_plan_m`` columns, the geometries, ``exit_xy`` and the ``reference``
    path's columns); each is drawn through :func:`to_map`, east to the right, north up.
    """
    region, covered, uncovered, no_fly = map(geometry_to_map, (region, covered, uncovered, no_fly))
    east, north = to_map(frame["x_m"].to_numpy(float), frame["y_m"].to_numpy(float))
    fig = Figure(figsize=(12, 6), layout="constrained")
    ax_path, ax_cov = fig.subplots(1, 2)
    for ax in (ax_path, ax_cov):
        add_geometry(ax, region, facecolor="none", edgecolor="black", lw=1.2)
        ax.plot(east[0], north[0], "g^", ms=9, label="entry")
        ax.plot(*to_map(*exit_xy), "rs", ms=9, label="exit")
        style_map(ax)
    if planned and "x_plan_m" in frame:
        ax_path.plot(
            *to_map(frame["x_plan_m"].to_numpy(float), frame["y_plan_m"].to_numpy(float)),
            "--",
            color="tab:orange",
            lw=1.2,
            label="planned (3-DOF)",
        )
    if no_fly is not None and not no_fly.is_empty:
        for ax in (ax_path, ax_cov):
            add_geometry(ax, no_fly, facecolor="none", edgecolor="black", hatch="xx", lw=1.0)
        ax_path.plot([], [], "s", mfc="none", mec="black", label="no-fly zone")
    if reference is not None:
        ax_path.plot(
            *to_map(reference[:, 0], reference[:, 1]),
            ":",
            color="gray",
            lw=1.0,
            label="survey path",
        )
    ax_path.plot(
        east, north, color="tab:blue", lw=1.0, label="flown (6-DOF)" if planned else "flown"
    )
    if wind_ne_m_s != (0.0, 0.0):  # where the wind blows, in the path panel's corner
        e, n = wind_ne_m_s[1], wind_ne_m_s[0]
        size = float(np.hypot(e, n))
        de, dn, (ce, cn) = 0.06 * e / size, 0.06 * n / size, (0.1, 0.86)
        ax_path.annotate(
            "",
            xy=(ce + de, cn + dn),
            xytext=(ce - de, cn - dn),
            xycoords="axes fraction",
            arrowprops={"arrowstyle": "-|>", "color": "tab:green", "lw": 2.0},
        )
        ax_path.text(
            ce,
            0.96,
            f"wind {size:.1f} m/s",
            transform=ax_path.transAxes,
            fontsize=8,
            color="tab:green",
            ha="center",
            va="top",
        )
    ax_path.set_title("(a) path, north up")
    ax_path.legend(loc="upper right", fontsize=8)
    add_geometry(ax_cov, covered, facecolor="tab:blue", alpha=0.35, edgecolor="none")
    # slivers under 1 m^2 (where two swaths exactly touch) are invisible and only add noise
    visible = [p for p in _polygons(uncovered) if p.area >= 1.0]
    for poly in visible:
        add_geometry(ax_cov, poly, facecolor="tab:red", alpha=0.8, edgecolor="darkred", lw=0.5)
    ax_cov.plot(east, north, color="navy", lw=0.5)
    ax_cov.set_title("(b) covered (blue) and uncovered (red) area")
    for ax in (ax_path, ax_cov):
        ax.autoscale_view()
    fig.suptitle(title)
    return fig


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
    wind_ne_m_s: tuple[float, float] = (0.0, 0.0),
) -> None:
    """Write mission.png (:func:`mission_figure`, 110 dpi): north up for every region, WKT
    ones included, since the exports place every local frame with x = north; in a wind an
    arrow shows where it blows."""
    fig = mission_figure(
        frame, region, covered, uncovered, exit_xy, title, planned, no_fly, reference, wind_ne_m_s
    )
    fig.savefig(path, dpi=110)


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
