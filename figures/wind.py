"""Beyond the paper: the three planners in wind, wind-aware and not, light and moderate turbulence.

One column per planner (rhc, boustrophedon, spiral). Top: the coverage each loses to wind,
as the change from the calm median (0 m/s mean wind, same region, planner, wind-awareness and
turbulence intensity) against the mean wind speed; absolute coverage when the table has no
calm runs to compare with (the axis label says which). Middle: the distance from the exit at
mission end, log scale, with the capture radius dashed. Bottom strip: the share of runs whose
wing stalled (the 6-DOF ends the mission there). Wind-aware solid, not wind-aware dashed,
coloured by Dryden intensity; lines: the median over every direction, seed and region at a
speed, bands: the 25th-75th percentiles. All on the 6-DOF. Reads ``results/wind.csv``.
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/wind.py`

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

from figures import common
from figures.baselines import PLANNERS
from uavcover.params import Scenario

log = logging.getLogger("figures")

NAME = "wind"
EXPERIMENT = "wind"
PLANNER_ORDER = ("rhc", "boustrophedon", "spiral")
INTENSITIES = ("light", "moderate", "severe")
INTENSITY_COLOURS = {"light": "tab:blue", "moderate": "tab:red", "severe": "tab:purple"}
AWARE_STYLES = {True: "-", False: "--"}
AWARE_MARKERS = {True: "o", False: "s"}
"""Wind-aware: filled circles; not: open squares (the line style says it too)."""
LOG_TICKS_M = (5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000)
QUANTILES = (0.25, 0.5, 0.75)
"""The band's lower end, the line and the band's upper end (linear interpolation)."""
GROUP = ["region", "planner", "wind_aware", "wind_intensity"]
"""A run's series before pooling: what the calm baseline of its coverage is taken over."""
SERIES = ["planner", "wind_aware", "wind_intensity"]
"""One line of a panel (pooled over regions, directions and seeds)."""


def capture_radius_m(frame: pd.DataFrame) -> float:
    """The mission's capture radius [m]: the ``capture_radius_m`` column when the table has
    one (its largest value), else ``mission.capture_radius_m``'s default (50 m)."""
    if "capture_radius_m" in frame and frame["capture_radius_m"].notna().any():
        return float(pd.to_numeric(frame["capture_radius_m"], errors="coerce").max())
    return float(Scenario.capture_radius_m)


def as_bool(values: pd.Series) -> pd.Series:
    """A True/False column read back from a CSV (bools, or the strings 'True'/'False')."""
    return values.astype(str).str.strip().str.lower().isin(("true", "1", "yes"))


def tidy(frame: pd.DataFrame) -> pd.DataFrame:
    """The columns the wind figure and report read, typed: ``wind_aware`` and
    ``reached_exit`` bools (``reached_exit`` from the capture radius when absent), ``stalled``
    (``end_reason == 'stall'``), wind speed, direction and seed numeric."""
    out = frame.copy()
    out["wind_aware"] = as_bool(out["wind_aware"])
    if "reached_exit" in out:
        out["reached_exit"] = as_bool(out["reached_exit"])
    else:
        out["reached_exit"] = out["exit_distance_m"] <= capture_radius_m(out) + 1e-6
    out["stalled"] = out["end_reason"].astype(str).eq("stall")
    if "wind_intensity" not in out:
        out["wind_intensity"] = "none"
    if "wind_seed" not in out:
        out["wind_seed"] = 0
    for column in ("wind_speed_m_s", "wind_from_deg", "wind_seed", "coverage_pct"):
        if column in out:
            out[column] = pd.to_numeric(out[column], errors="coerce")
    return out


def coverage_change(frame: pd.DataFrame) -> pd.Series:
    """Each run's coverage minus the median coverage of its (region, planner, wind_aware,
    intensity) at 0 m/s mean wind [percentage points]; NaN where that group flew no calm run.
    ``frame`` as ``tidy`` returns it."""
    calm = frame[np.isclose(frame["wind_speed_m_s"], 0.0)]
    base = calm.groupby(GROUP)["coverage_pct"].median().rename("calm_pct")
    joined = frame[GROUP].join(base, on=GROUP)
    return (frame["coverage_pct"] - joined["calm_pct"]).rename("coverage_change_pts")


def spread(frame: pd.DataFrame, value: str, by: Sequence[str]) -> pd.DataFrame:
    """Per group of ``by``: the 25th, 50th and 75th percentiles of ``value`` (linear
    interpolation, as ``numpy.percentile``) as ``<value>_p25``, ``<value>`` and
    ``<value>_p75``, and the run count ``runs``."""
    grouped = frame.groupby(list(by), sort=True)[value]
    out = pd.DataFrame({"runs": grouped.size()})
    for q in QUANTILES:
        name = value if q == 0.5 else f"{value}_p{100 * q:g}"
        out[name] = grouped.quantile(q)
    return out.reset_index()


def points(frame: pd.DataFrame, coverage: str) -> pd.DataFrame:
    """One row per (planner, wind_aware, intensity, wind speed): the spread of ``coverage``
    (``coverage_pct`` or ``coverage_change_pts``) and of ``exit_distance_m``, the share of
    runs that stalled and that reached the exit [%], and the run count."""
    by = [*SERIES, "wind_speed_m_s"]
    cov = spread(frame, coverage, by)
    ext = spread(frame, "exit_distance_m", by).drop(columns="runs")
    grouped = frame.groupby(by, sort=True)
    shares = pd.DataFrame(
        {
            "stalled_pct": 100.0 * grouped["stalled"].mean(),
            "reached_exit_pct": 100.0 * grouped["reached_exit"].mean(),
        }
    ).reset_index()
    return cov.merge(ext, on=by).merge(shares, on=by)


def ordered(values, first: Sequence[str]) -> list[str]:
    """``values``' distinct entries, those of ``first`` in its order, then the rest sorted."""
    present = set(values)
    return [v for v in first if v in present] + sorted(present - set(first))


def line_style(colour: str, aware: bool) -> dict[str, object]:
    """A series' line and markers: solid, filled circles wind-aware; dashed, open squares
    not."""
    return {
        "color": colour,
        "ls": AWARE_STYLES[aware],
        "marker": AWARE_MARKERS[aware],
        "ms": 4.5,
        "mfc": colour if aware else "white",
    }


def make(results: Path, out: Path) -> common.FigureOutput:
    frame = tidy(common.load_results(results, EXPERIMENT))
    if frame.empty:
        raise ValueError(f"{results / EXPERIMENT}.csv: no ok runs to plot")
    change = coverage_change(frame)
    relative = bool(change.notna().all())
    if relative:
        frame["coverage_change_pts"] = change
        coverage, cov_label = "coverage_change_pts", "coverage change from calm [points]"
    else:
        log.warning("%s: some series flew no 0 m/s runs; plotting absolute coverage", NAME)
        coverage, cov_label = "coverage_pct", "area covered [% of the region]"
    data = points(frame, coverage)
    planners = ordered(frame["planner"], PLANNER_ORDER)
    intensities = ordered(frame["wind_intensity"], INTENSITIES)
    speeds = sorted(frame["wind_speed_m_s"].unique())
    capture = capture_radius_m(frame)

    fig = Figure(figsize=(14.0, 9.6), layout="constrained")
    axes = fig.subplots(
        3,
        len(planners),
        sharex=True,
        sharey="row",
        squeeze=False,
        gridspec_kw={"height_ratios": [1.0, 1.0, 0.42]},
    )
    for col, planner in enumerate(planners):
        top, mid, low = axes[:, col]
        for intensity in intensities:
            colour = INTENSITY_COLOURS.get(intensity, "tab:gray")
            for aware in (True, False):
                rows = data[
                    (data["planner"] == planner)
                    & (data["wind_intensity"] == intensity)
                    & (data["wind_aware"] == aware)
                ]
                if rows.empty:
                    continue
                x = rows["wind_speed_m_s"].to_numpy(float)
                style = line_style(colour, aware)
                for ax, value in ((top, coverage), (mid, "exit_distance_m")):
                    ax.plot(x, rows[value].to_numpy(float), lw=1.6, **style)
                    low_q = rows[f"{value}_p25"].to_numpy(float)
                    high_q = rows[f"{value}_p75"].to_numpy(float)
                    if len(speeds) > 1:
                        ax.fill_between(
                            x, low_q, high_q, color=colour, alpha=0.11 if aware else 0.06, lw=0
                        )
                    else:  # one speed: a band has no width, so a whisker
                        med = rows[value].to_numpy(float)
                        ax.errorbar(
                            x,
                            med,
                            yerr=[med - low_q, high_q - med],
                            color=colour,
                            lw=1.0,
                            capsize=3,
                            ls="none",
                            alpha=0.6,
                        )
                low.plot(x, rows["stalled_pct"].to_numpy(float), lw=1.4, **style)
        if relative:
            top.axhline(0.0, color="0.4", lw=0.8)
        mid.axhline(capture, color="black", ls="-.", lw=1.1)
        mid.set_yscale("log")
        mid.yaxis.set_major_locator(FixedLocator(LOG_TICKS_M))
        mid.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        mid.yaxis.set_minor_formatter(NullFormatter())
        n_runs = int((frame["planner"] == planner).sum())
        top.set_title(f"{PLANNERS.get(planner, planner)}  ({n_runs} runs)")
        for ax in (top, mid, low):
            ax.grid(True, which="major", alpha=0.3)
        low.set_xlabel("mean wind speed [m/s]")
        low.set_xticks(speeds)
    if len(speeds) == 1:
        axes[0, 0].set_xlim(speeds[0] - 1.0, speeds[0] + 1.0)
    else:
        axes[0, 0].set_xlim(min(speeds) - 0.3, max(speeds) + 0.3)
    top_stall = float(np.nanmax(data["stalled_pct"])) if len(data) else 0.0
    axes[2, 0].set_ylim(-3, max(10.0, 1.2 * top_stall))
    axes[0, 0].set_ylabel(cov_label)
    axes[1, 0].set_ylabel("distance from the exit\nat mission end [m] (log)")
    axes[2, 0].set_ylabel("wing stalled\n[% of runs]")

    handles, labels = [], []
    for intensity in intensities:
        colour = INTENSITY_COLOURS.get(intensity, "tab:gray")
        for aware in (True, False):
            handles.append(Line2D([], [], **line_style(colour, aware)))
            labels.append(f"{intensity} turbulence, {'wind-aware' if aware else 'not wind-aware'}")
    handles += [
        Patch(color="0.5", alpha=0.25, lw=0),
        Line2D([], [], color="black", ls="-.", lw=1.1),
    ]
    labels += ["25th-75th percentile", f"capture radius {capture:g} m (reached the exit below)"]
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncols=3,
        frameon=False,
        fontsize=9,
    )
    regions, directions = frame["region"].nunique(), frame["wind_from_deg"].nunique()
    seeds = frame["wind_seed"].nunique()
    what = (
        "coverage change from the calm median (0 m/s) of the same region, planner, "
        "wind-awareness and intensity"
        if relative
        else "absolute coverage (no calm runs to compare with)"
    )
    names = " and ".join(intensities)
    fig.suptitle(
        f"The planners in wind with Dryden turbulence (MIL-F-8785C, {names}); "
        f"{common.sims_text(frame)}\ntop: {what}\nmiddle: distance from the exit at mission "
        "end; bottom: runs whose wing stalled (the mission ends there)\nline: median, band: "
        f"25th-75th percentile over {directions} directions x {seeds} "
        f"seed{'s' * (seeds != 1)} x {regions} region{'s' * (regions != 1)} per speed",
        fontsize=11,
    )
    return common.FigureOutput(common.save(fig, out, NAME), data, fig)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
