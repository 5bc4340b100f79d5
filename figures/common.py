"""Shared helpers of the figure scripts: result loading, series, labels and tau plots.

Every script reads only ``results/`` (the sweep CSVs and the tau = 6 s trajectory of
Figs. 10-11); rows whose ``status`` is not ``ok`` are skipped with a logged warning.
Figures are drawn on ``matplotlib.figure.Figure`` directly, so no pyplot state is kept.
Maps are north up (``to_map``, ``geometry_to_map``: local x = north, y = east).

A sweep may fly several scenarios per job (column ``scenario_index``: 0 is the paper's Sec. 5
mission, 1..N-1 drew their entry point and heading at random; a CSV without the column is
all scenario 0). A tau plot then sums up each series at each tau over its scenarios: the
median as a line with markers, the 10th-90th percentile as a shaded band, and the paper's
scenario as a thin dashed line on top (``series_points``, ``plot_vs_tau``). With one
scenario per tau it is one line per series, as before scenarios existed.
"""

from __future__ import annotations

import argparse
import json
import logging
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from uavcover.params import (
    PAPER_DISCRETE_SET_RAD_S,
    PAPER_RANGE_BOUND_RAD_S,
    PAPER_SQUARE_SIDE_M,
    PlannerSettings,
    Vehicle,
)

# Every map of figures/ is north up through mission.png's helpers, re-exported here: local
# (x north, y east) metres are drawn east to the right, north up (to_map for coordinates,
# geometry_to_map for shapely geometries, style_map for aspect and labels): one convention.
from uavcover.plots import (  # noqa: F401
    MAP_XLABEL,
    MAP_YLABEL,
    geometry_to_map,
    style_map,
    to_map,
)

log = logging.getLogger("figures")

REPO = Path(__file__).resolve().parents[1]
DEFAULT_RESULTS = REPO / "results"
DEFAULT_OUT = REPO / "figures"

DPI = 150
TWO_PANELS_IN = (11.0, 4.8)
ONE_PANEL_IN = (7.5, 4.5)

PAPER_BOUND_RAD_S = PAPER_RANGE_BOUND_RAD_S
"""The paper's range bound, +-0.3142 rad/s (Sec. 5.3.1)."""
EQ3_BOUND_RAD_S = Vehicle().omega_max_rad_s
"""The eq. (3) bound at v = 14.24 m/s, n_max = 1.5: +-0.770 rad/s."""
BOUND_ATOL_RAD_S = 5e-3
"""How close ``omega_bound_rad_s`` must be to a series' bound (the two differ by 0.46)."""
NOMINAL_DURATION_S = PlannerSettings().duration_s
"""T_f of the time constraint, 420 s (Sec. 5.3.3); not a column of the CSVs."""
PAPER_TRACKING_ERROR_PCT = 0.35
"""The paper's worst tracking error at tau = 6 s (Sec. 5.2, Fig. 11) [%]."""
PAPER_EXIT_XY_M = (10.0, 10.0 + PAPER_SQUARE_SIDE_M)
"""The paper's exit (Sec. 5), used when a summary has no ``exit_x_m`` / ``exit_y_m``."""

SCENARIO_COLUMN = "scenario_index"
"""Which scenario of a job a row flew: 0 is the paper's Sec. 5 mission, 1..N-1 drew their
entry point and heading at random (``uavcover/scenarios.py``). A CSV written before the
column existed (or a row without a value) is scenario 0."""
SEED_COLUMN = "scenario_seed"
"""The seed the drawn scenarios came from; scenario k of two seeds are two scenarios."""
PAPER_SCENARIO = 0
"""``scenario_index`` of the paper's own scenario (Sec. 5: entry (10, 10) m, heading 45 deg)."""
BAND_PERCENTILES = (10.0, 90.0)
"""The shaded band of a tau plot: these percentiles over the scenarios at one tau [%]."""

LegendEntry = tuple[object, str]
"""A legend handle (an artist, or a tuple of artists drawn on top of each other) and label."""

BAND_ALPHA = 0.18
"""Opacity of a scenario band: visible, and the lines of the other series show through."""

SIM_NAMES = {"sixdof": "6-DOF", "kinematic": "3-DOF kinematic"}
MARKERS = ("o", "s", "^", "D", "v", "P")


# --- labels -----------------------------------------------------------------------------


def discrete_label(rates_rad_s: Sequence[float] = PAPER_DISCRETE_SET_RAD_S) -> str:
    """'discrete set {0, ±0.1571, ±0.3142} rad/s' for a set symmetric about 0."""
    magnitudes = sorted({abs(float(w)) for w in rates_rad_s})
    parts = ["0" if m == 0 else f"±{m:.4f}" for m in magnitudes]
    return "discrete set {" + ", ".join(parts) + "} rad/s"


def range_label(bound_rad_s: float) -> str:
    """'range ±0.3142 rad/s', or 'range ±0.770 rad/s (eq. 3)' for the eq. (3) bound."""
    if abs(bound_rad_s - EQ3_BOUND_RAD_S) < BOUND_ATOL_RAD_S:
        return f"range ±{bound_rad_s:.3f} rad/s (eq. 3)"
    return f"range ±{bound_rad_s:.4f} rad/s"


def sims_text(frame: pd.DataFrame) -> str:
    """The simulators behind a frame's rows, in words ('3-DOF kinematic', '6-DOF')."""
    if "sim" not in frame or frame.empty:
        return "simulator not recorded"
    names = [SIM_NAMES.get(s, s) for s in sorted(frame["sim"].astype(str).unique())]
    return "simulator: " + ", ".join(names)


# --- output -----------------------------------------------------------------------------


@dataclass
class FigureOutput:
    """What a script wrote, the numbers it plotted (one row per plotted point) and, for the
    figures that hand it back, the ``Figure`` itself (to inspect what was drawn)."""

    files: list[Path]
    data: pd.DataFrame = field(default_factory=pd.DataFrame)
    figure: Figure | None = field(default=None, repr=False)


def save(fig: Figure, out: Path, name: str) -> list[Path]:
    """Write ``<out>/<name>.png`` (150 dpi) and ``.pdf``; return both paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    png, pdf = out / f"{name}.png", out / f"{name}.pdf"
    fig.savefig(png, dpi=DPI)
    fig.savefig(pdf, metadata={"CreationDate": None})  # reproducible bytes
    return [png, pdf]


def build_parser(doc: str | None) -> argparse.ArgumentParser:
    """The shared command line: ``--results DIR`` and ``--out DIR``."""
    parser = argparse.ArgumentParser(
        description=(doc or "").strip().splitlines()[0] if doc else None,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument(
        "--results", type=Path, default=DEFAULT_RESULTS, help="folder of the result CSVs"
    )
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="folder to write into")
    return parser


def configure_logging() -> None:
    """Warnings (skipped runs, mismatches) to stderr; a no-op if logging is set up."""
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")


def run_cli(
    make: Callable[[Path, Path], FigureOutput], doc: str | None, argv: Sequence[str] | None
) -> FigureOutput:
    """Parse ``--results``/``--out``, call ``make(results, out)``, print the files written."""
    args = build_parser(doc).parse_args(argv)
    configure_logging()
    output = make(args.results, args.out)
    for path in output.files:
        print(path)
    return output


# --- inputs -----------------------------------------------------------------------------


def read_runs(results: Path, experiment: str) -> pd.DataFrame:
    """Every row of ``<results>/<experiment>.csv``, failed ones included."""
    path = Path(results) / f"{experiment}.csv"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: no results for experiment {experiment!r} "
            f"(run the sweep `uavcover -m experiment={experiment}` first)"
        )
    frame = pd.read_csv(path)
    missing = {"status", "tau_s"} - set(frame.columns)
    if missing:
        raise ValueError(f"{path}: missing column(s) {sorted(missing)}")
    frame.attrs["source"] = str(path)
    return frame


def ok_runs(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows whose ``status`` is ``ok``; the others are counted in a logged warning."""
    ok = frame["status"].astype(str).str.strip().eq("ok")
    if not ok.all():
        bad = frame.loc[~ok]
        errors = bad["error"].dropna().astype(str).unique() if "error" in bad else []
        log.warning(
            "%s: skipping %d of %d run(s) not 'ok' (tau_s = %s)%s",
            frame.attrs.get("source", "results"),
            len(bad),
            len(frame),
            ", ".join(f"{t:g}" for t in pd.to_numeric(bad["tau_s"], errors="coerce")),
            f"; error(s): {'; '.join(e[:120] for e in errors[:3])}" if len(errors) else "",
        )
    return frame.loc[ok].reset_index(drop=True)


def load_results(results: Path, experiment: str) -> pd.DataFrame:
    """The ``ok`` rows of ``<results>/<experiment>.csv``; other rows are logged and dropped."""
    return ok_runs(read_runs(results, experiment))


def load_sweep(
    results: Path, experiment: str, fixed: Mapping[str, object], what: str
) -> tuple[pd.DataFrame, list[float]]:
    """The ok rows with a figure's held-fixed settings, and every tau the sweep tried
    (failed runs included), so a series' missing points can be shown as such."""
    runs = read_runs(results, experiment)
    taus = sorted(pd.to_numeric(runs["tau_s"], errors="coerce").dropna().unique().tolist())
    return hold_fixed(ok_runs(runs), fixed, what), taus


def matches(frame: pd.DataFrame, where: Mapping[str, object]) -> pd.Series:
    """Rows equal to every ``column: value``; floats within ``BOUND_ATOL_RAD_S``."""
    mask = pd.Series(True, index=frame.index)
    for column, value in where.items():
        if column not in frame:
            raise ValueError(f"results have no column {column!r} (needed to select {where})")
        if isinstance(value, float):
            col = pd.to_numeric(frame[column], errors="coerce")
            mask &= np.isclose(col, value, rtol=0.0, atol=BOUND_ATOL_RAD_S)
        else:
            mask &= frame[column].astype(str).eq(str(value))
    return mask


def hold_fixed(frame: pd.DataFrame, fixed: Mapping[str, object], what: str) -> pd.DataFrame:
    """The rows with the held-fixed settings of a figure; others are logged and dropped."""
    keep = matches(frame, fixed)
    if not keep.all():
        log.warning(
            "%s: ignoring %d ok run(s) whose settings differ from the figure's %s",
            what,
            int((~keep).sum()),
            dict(fixed),
        )
    return frame.loc[keep].reset_index(drop=True)


@dataclass(frozen=True)
class Series:
    """One line of a figure: its legend label and the settings that select its rows."""

    label: str
    where: Mapping[str, object]


def band_columns(column: str) -> tuple[str, str]:
    """The points' columns of ``column``'s band: ``('<column>_p10', '<column>_p90')``."""
    low, high = BAND_PERCENTILES
    return f"{column}_p{low:g}", f"{column}_p{high:g}"


def paper_column(column: str) -> str:
    """The points' column of ``column`` in the paper's scenario: ``'<column>_paper'``."""
    return f"{column}_paper"


def point_columns(columns: Sequence[str]) -> list[str]:
    """The columns of ``series_points``: series, tau, medians, bands, paper values, counts."""
    bands = [c for column in columns for c in band_columns(column)]
    return ["series", "tau_s", *columns, *bands, *map(paper_column, columns), "scenarios", "runs"]


def _whole_numbers(frame: pd.DataFrame, column: str) -> pd.Series:
    """``column`` as integers, 0 where the column or a value is missing."""
    if column not in frame:
        return pd.Series(0, index=frame.index, dtype="int64")
    return pd.to_numeric(frame[column], errors="coerce").fillna(0).astype("int64")


def scenario_keys(frame: pd.DataFrame) -> pd.Series:
    """Each row's scenario, as a key that tells scenarios apart: ``'0'`` for the paper's
    (whatever the seed), ``'<seed>:<index>'`` for a drawn one."""
    index = _whole_numbers(frame, SCENARIO_COLUMN)
    seed = _whole_numbers(frame, SEED_COLUMN)
    drawn = seed.astype(str) + ":" + index.astype(str)
    return drawn.where(index != PAPER_SCENARIO, str(PAPER_SCENARIO)).rename("scenario")


def per_scenario(rows: pd.DataFrame, columns: Sequence[str], what: str, label: str) -> pd.DataFrame:
    """One row per (tau, scenario) of one series: the mean of ``columns`` and the run count.

    ``rows`` has ``tau_s``, ``scenario`` (``scenario_keys``) and ``columns``. Several runs of
    one scenario at one tau (settings the figure does not tell apart, e.g. two optimizers)
    are averaged, with a warning; runs of different scenarios never are.
    """
    grouped = rows.groupby(["tau_s", "scenario"], sort=True)
    means = grouped[list(columns)].mean()
    means["runs"] = grouped.size()
    repeated = sorted(set(means.index[means["runs"] > 1].get_level_values("tau_s")))
    if repeated:
        log.warning(
            "%s: series %r has several runs of one scenario at tau_s = %s; plotting their mean",
            what,
            label,
            ", ".join(f"{t:g}" for t in repeated),
        )
    return means.reset_index()


def scenario_spread(scenarios: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """Per tau, over the scenarios of ``per_scenario``: the median of each of ``columns``, its
    ``BAND_PERCENTILES`` (linear interpolation, as ``numpy.percentile``), the paper scenario's
    value (NaN where it was not flown or failed) and the scenario and run counts."""
    grouped = scenarios.groupby("tau_s", sort=True)
    points = grouped[list(columns)].median()
    for column in columns:
        for q, name in zip(BAND_PERCENTILES, band_columns(column), strict=True):
            points[name] = grouped[column].quantile(q / 100.0)
    paper = scenarios[scenarios["scenario"] == str(PAPER_SCENARIO)].set_index("tau_s")
    for column in columns:
        points[paper_column(column)] = paper[column].reindex(points.index)
    points["scenarios"] = grouped.size()
    points["runs"] = grouped["runs"].sum()
    return points.reset_index()


def series_points(
    frame: pd.DataFrame, series: Sequence[Series], columns: Sequence[str], what: str
) -> pd.DataFrame:
    """One row per (series, tau) that sums up the scenarios flown there (``point_columns``).

    ``<column>`` is the median over the scenarios, ``<column>_p10`` / ``_p90`` the band
    (``BAND_PERCENTILES``) and ``<column>_paper`` the paper's scenario (``scenario_index`` 0,
    also every row of a CSV without the column); ``scenarios`` and ``runs`` count what is
    behind the point. With one scenario per tau all three equal that run's value. Rows that
    fit no series are logged and dropped; runs of one scenario at one tau are averaged, with
    a warning (``per_scenario``).
    """
    for column in columns:
        if column not in frame:
            raise ValueError(f"{what}: results have no column {column!r}")
    masks = [matches(frame, s.where) for s in series]
    claimed = sum(m.astype(int) for m in masks) if masks else pd.Series(0, index=frame.index)
    if (claimed > 1).any():
        raise ValueError(f"{what}: the series {[s.label for s in series]} overlap")
    if (claimed == 0).any():
        log.warning("%s: %d ok run(s) fit no series; not plotted", what, int((claimed == 0).sum()))
    warn_if_several_seeds(frame.loc[claimed > 0], what)
    numbers = frame[["tau_s", *columns]].apply(pd.to_numeric, errors="coerce")
    numbers["scenario"] = scenario_keys(frame)
    parts = []
    for s, mask in zip(series, masks, strict=True):
        rows = numbers.loc[mask]
        if rows.empty:
            log.warning("%s: no ok runs for series %r", what, s.label)
            continue
        spread = scenario_spread(per_scenario(rows, columns, what, s.label), columns)
        parts.append(spread.assign(series=s.label))
    if not parts:
        return pd.DataFrame(columns=point_columns(columns))
    return pd.concat(parts, ignore_index=True)[point_columns(columns)]


def warn_if_several_seeds(frame: pd.DataFrame, what: str) -> None:
    """Log when the drawn scenarios of ``frame`` come from more than one seed (pooled)."""
    if SEED_COLUMN not in frame:
        return
    drawn = _whole_numbers(frame, SCENARIO_COLUMN) != PAPER_SCENARIO
    seeds = sorted(_whole_numbers(frame, SEED_COLUMN)[drawn].unique().tolist())
    if len(seeds) > 1:
        log.warning("%s: pooling the scenarios of seeds %s into one band", what, seeds)


def load_mission(
    results: Path, experiment: str = "fig10_11", tau_s: float = 6.0
) -> tuple[pd.DataFrame, dict]:
    """The trajectory and summary of one mission: ``<experiment>_tau<tau>_{trajectory.csv,
    summary.json}`` (Figs. 10-11 use the tau = 6 s run of the paper's scenario; another
    scenario's is drawn with a logged warning)."""
    stem = Path(results) / f"{experiment}_tau{tau_s:g}"
    traj, summ = Path(f"{stem}_trajectory.csv"), Path(f"{stem}_summary.json")
    for path in (traj, summ):
        if not path.is_file():
            raise FileNotFoundError(f"{path}: missing (written by the {experiment} sweep)")
    frame = pd.read_csv(traj)
    need = {"t_s", "x_m", "y_m", "x_plan_m", "y_plan_m", "step"}
    if need - set(frame.columns):
        raise ValueError(f"{traj}: missing column(s) {sorted(need - set(frame.columns))}")
    frame = frame.sort_values("t_s", kind="stable").reset_index(drop=True)
    summary = json.loads(summ.read_text())
    index = summary.get(SCENARIO_COLUMN) or PAPER_SCENARIO
    if int(index) != PAPER_SCENARIO:
        log.warning("%s: scenario %s's mission, not the paper's (%d)", summ, index, PAPER_SCENARIO)
    return frame, summary


def exit_xy(summary: Mapping[str, object]) -> tuple[float, float]:
    """The exit from ``exit_x_m``/``exit_y_m``, else the paper's (10, 783.36) m."""
    if "exit_x_m" in summary and "exit_y_m" in summary:
        return float(summary["exit_x_m"]), float(summary["exit_y_m"])
    log.info("summary has no exit_x_m/exit_y_m; using the paper's exit %s m", PAPER_EXIT_XY_M)
    return PAPER_EXIT_XY_M


# --- plots against tau -----------------------------------------------------------------


@dataclass(frozen=True)
class Panel:
    """One panel of a tau plot: the column on y, its axis label and the panel title."""

    column: str
    ylabel: str
    title: str
    y_from_zero: bool = False


COVERAGE = Panel("coverage_pct", "area covered [% of the region]", "(a) coverage of the region")
EXIT_DISTANCE = Panel(
    "exit_distance_m",
    "distance from the exit [m]",
    "(b) distance from the exit at mission end",
    True,
)


def style_tau_axis(ax: Axes, taus: Sequence[float]) -> None:
    """Integer tau ticks, a half-step margin, a light grid."""
    ax.set_xlabel("turn duration τ [s]")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    if len(taus):
        ax.set_xlim(min(taus) - 0.5, max(taus) + 0.5)
    ax.grid(True, alpha=0.3)


def gaps_text(values: pd.Series, known_gaps: pd.Series | None = None) -> str:
    """' (failed or missing at τ = 2, 5 s)' for the tau (index) without a value, else ''.

    A tau where ``known_gaps`` (same index) has no value either is left out: said already.
    """
    missing = values.isna() if known_gaps is None else values.isna() & known_gaps.notna()
    gaps = values.index[missing]
    if not len(gaps):
        return ""
    return f" (failed or missing at τ = {', '.join(f'{t:g}' for t in gaps)} s)"


def has_spread(points: pd.DataFrame) -> bool:
    """True if some tau of ``points`` sums up more than one scenario (a band is drawn)."""
    return "scenarios" in points and bool((points["scenarios"] > 1).any())


def plot_series(
    ax: Axes, rows: pd.DataFrame, label: str, column: str, style: Mapping[str, object]
) -> list[LegendEntry]:
    """Draw one series' points (``rows``: one row per plotted tau, tau as the index).

    The median is a line with markers; if some tau has several scenarios, the band of
    ``BAND_PERCENTILES`` is shaded beneath it and the paper's scenario drawn on top as a thin
    dashed line with small markers. A tau without a value breaks a line, and its legend
    entry names it (the paper's line only where the median has a value). Returns the legend
    entries: (band and median, label), then the paper's.
    """
    taus = rows.index.to_numpy(float)
    median = rows[column]
    line = ax.plot(
        taus, median.to_numpy(float), lw=1.5, ms=6, label=label + gaps_text(median), **style
    )[0]
    if not has_spread(rows):
        return [(line, line.get_label())]
    low, high = (rows[c].to_numpy(float) for c in band_columns(column))
    band = ax.fill_between(
        taus, low, high, color=style["color"], alpha=BAND_ALPHA, lw=0, zorder=1.5
    )
    band.set_gid(f"band: {label}")
    paper = rows[paper_column(column)]
    paper_line = ax.plot(
        taus,
        paper.to_numpy(float),
        ls="--",
        lw=0.9,
        ms=3.5,
        zorder=2.5,
        label=f"{label} (paper's scenario)" + gaps_text(paper, median),
        **style,
    )[0]
    return [((band, line), line.get_label()), (paper_line, paper_line.get_label())]


def plot_vs_tau(
    ax: Axes,
    points: pd.DataFrame,
    series: Sequence[Series],
    panel: Panel,
    taus: Sequence[float] | None = None,
) -> list[list[LegendEntry]]:
    """Each series against tau (``plot_series``), in the order (and colours) of ``series``.

    With one scenario per tau that is one line with markers per series; with several, the
    median line, the 10-90 % band and the paper's scenario. A tau in ``taus`` (default:
    every plotted tau) without a point breaks the line, and the series' legend entry names
    it, so a failed run never looks like a measured one. Returns each series' legend
    entries (``legend_table`` lays them out).
    """
    taus = sorted(set(points["tau_s"]) | set(taus or ()))
    entries = []
    for i, s in enumerate(series):
        rows = points[points["series"] == s.label].set_index("tau_s").reindex(taus)
        style = {"color": f"C{i}", "marker": MARKERS[i % len(MARKERS)]}
        entries.append(plot_series(ax, rows, s.label, panel.column, style))
    style_tau_axis(ax, taus)
    ax.set_ylabel(panel.ylabel)
    ax.set_title(panel.title)
    if panel.y_from_zero:
        ax.set_ylim(bottom=0)
    return entries


def legend_table(
    per_series: Sequence[Sequence[LegendEntry]],
) -> tuple[list[object], list[str], int]:
    """Handles, labels and column count of a legend with one column per series, or, where a
    series has a paper's-scenario entry, one row per series (medians left, paper's right;
    a series without one gets a blank cell)."""
    if all(len(entries) <= 1 for entries in per_series):
        flat = [entry for entries in per_series for entry in entries]
        return [h for h, _ in flat], [t for _, t in flat], max(len(per_series), 1)
    blank = (Line2D([], [], linestyle="none"), "")
    cells = [entries[0] for entries in per_series]
    cells += [entries[1] if len(entries) > 1 else blank for entries in per_series]
    return [h for h, _ in cells], [t for _, t in cells], 2


def spread_caption(points: pd.DataFrame) -> str:
    """What a band means, for a legend title ('' when no tau has several scenarios)."""
    if not has_spread(points):
        return ""
    counts = points["scenarios"]
    n = f"{counts.max()}" if counts.min() == counts.max() else f"{counts.min()}-{counts.max()}"
    low, high = BAND_PERCENTILES
    return (
        f"line: median, band: {low:g}-{high:g} % of {n} scenarios per τ "
        "(the paper's, and others with a random entry point and heading); "
        "dashed: the paper's scenario (Sec. 5)"
    )


def tau_comparison(
    results: Path,
    out: Path,
    *,
    name: str,
    experiment: str,
    fixed: Mapping[str, object],
    series: Sequence[Series],
    title: str,
    held: str,
    panels: Sequence[Panel] = (COVERAGE, EXIT_DISTANCE),
) -> FigureOutput:
    """Figs. 12-14: load, keep the held-fixed rows, and plot each panel against tau."""
    what = f"{name} ({experiment}.csv)"
    frame, taus = load_sweep(results, experiment, fixed, what)
    points = series_points(frame, series, [p.column for p in panels], what)
    fig = Figure(figsize=TWO_PANELS_IN, layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(panels)))
    entries = [
        plot_vs_tau(ax, points, series, panel, taus) for ax, panel in zip(axes, panels, strict=True)
    ]
    fig.suptitle(f"{title}\n{held}; {sims_text(frame)}", fontsize=11)
    caption = spread_caption(points)
    # two columns of long labels under a caption: smaller type
    legend_below(fig, entries[0], caption or None, 9 if caption else None)
    return FigureOutput(save(fig, out, name), points, fig)


def legend_below(fig: Figure, entries, title: str | None, fontsize: float | None) -> None:
    """The figure's legend under its panels, laid out by ``legend_table`` (median and
    paper's-scenario entries side by side), with ``title`` (the spread's caption) over it."""
    handles, labels, ncols = legend_table(entries)
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncols=ncols,
        frameon=False,
        fontsize=fontsize,
        title=title,
        title_fontsize=fontsize or 9,
    )
