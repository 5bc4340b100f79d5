"""Figs. 12-15 over many scenarios per tau: median line, 10-90 % band, the paper's scenario.

The synthetic sweeps copy the committed results' column layout and settings (one row per
series and tau of ``results/<experiment>.csv``, the paper's scenario where it has several)
and replicate every row over ``N_SCENARIOS`` scenarios with perturbed metrics. The tests
check what is drawn (line ydata, ``fill_between`` vertices, legend texts), not pixels.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from figures import common, fig12, fig13, fig14, fig15  # noqa: E402

N_SCENARIOS = 30
SEED = 7
METRICS = ("coverage_pct", "exit_distance_m", "duration_s")
SCRIPTS = (fig12, fig13, fig14, fig15)
PAPER_SUFFIX = " (paper's scenario)"


def template(experiment: str) -> pd.DataFrame:
    """One ok row per settings and tau of the committed ``results/<experiment>.csv`` (its
    paper scenario if it has several), without the scenario columns."""
    frame = pd.read_csv(REPO / "results" / f"{experiment}.csv")
    frame = frame[frame["status"].astype(str).eq("ok")]
    if common.SCENARIO_COLUMN in frame:
        frame = frame[frame[common.SCENARIO_COLUMN].fillna(0).eq(common.PAPER_SCENARIO)]
    frame = frame.drop(columns=[common.SCENARIO_COLUMN, common.SEED_COLUMN], errors="ignore")
    settings = ["turn_rates", "omega_bound_rad_s", "cost", "constraint", "power", "tau_s"]
    return frame.drop_duplicates(subset=settings).reset_index(drop=True)


def perturbed(rows: pd.DataFrame, index: int, rng: np.random.Generator) -> pd.DataFrame:
    """``rows`` as scenario ``index``: the template's values for 0, perturbed ones after."""
    out = rows.assign(**{common.SCENARIO_COLUMN: index, common.SEED_COLUMN: SEED})
    if index == common.PAPER_SCENARIO:
        return out
    size = len(out)
    out["coverage_pct"] = np.clip(out["coverage_pct"] + rng.normal(0.0, 6.0, size), 0.0, 100.0)
    out["exit_distance_m"] = out["exit_distance_m"] + np.abs(rng.normal(0.0, 60.0, size))
    out["duration_s"] = out["duration_s"] - np.abs(rng.normal(0.0, 15.0, size))
    out["run_key"] = out["run_key"].astype(str) + f"-s{index}"
    return out


def write_sweep(root: Path, experiment: str, scenarios: int) -> pd.DataFrame:
    """``<root>/<experiment>.csv`` with ``scenarios`` scenarios per row of the template."""
    rows = template(experiment)
    rng = np.random.default_rng(2017)
    frame = pd.concat([perturbed(rows, k, rng) for k in range(scenarios)], ignore_index=True)
    root.mkdir(parents=True, exist_ok=True)
    frame.to_csv(root / f"{experiment}.csv", index=False)
    return frame


def experiment_of(script) -> str:
    return getattr(script, "EXPERIMENT", script.NAME)


def panels_of(script, output: common.FigureOutput) -> list[tuple[object, str]]:
    """(Axes, plotted column) of each panel of a script's figure."""
    columns = (
        [fig15.DURATION.column]
        if script is fig15
        else [p.column for p in (common.COVERAGE, common.EXIT_DISTANCE)]
    )
    return list(zip(output.figure.axes, columns, strict=True))


def series_rows(frame: pd.DataFrame, script, s: common.Series) -> pd.DataFrame:
    return frame[common.matches(frame, {**script.FIXED, **s.where})]


def line(ax, label: str):
    found = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert len(found) == 1, [ln.get_label() for ln in ax.get_lines()]
    return found[0]


def band_limits(ax, label: str) -> dict[float, tuple[float, float]]:
    """Per tau, the lowest and highest vertex of the series' ``fill_between`` band."""
    bands = [c for c in ax.collections if c.get_gid() == f"band: {label}"]
    assert len(bands) == 1
    vertices = np.concatenate([p.vertices for p in bands[0].get_paths()])
    return {
        float(x): (vertices[vertices[:, 0] == x, 1].min(), vertices[vertices[:, 0] == x, 1].max())
        for x in np.unique(vertices[:, 0])
    }


def legend_of(output: common.FigureOutput):
    """The figure's legend (below the panels), else the one in its first panel."""
    fig = output.figure
    return fig.legends[0] if fig.legends else fig.axes[0].get_legend()


@pytest.fixture(scope="module")
def many(tmp_path_factory) -> tuple[Path, dict[str, pd.DataFrame]]:
    """The three sweeps, ``N_SCENARIOS`` scenarios per settings and tau."""
    root = tmp_path_factory.mktemp("many")
    names = {experiment_of(s) for s in SCRIPTS}
    return root, {e: write_sweep(root, e, N_SCENARIOS) for e in sorted(names)}


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda m: m.NAME)
def test_median_band_and_paper_line_are_those_of_the_rows(script, many, tmp_path):
    root, frames = many
    frame = frames[experiment_of(script)]
    output = script.make(root, tmp_path)
    assert {f.name for f in output.files} == {f"{script.NAME}.png", f"{script.NAME}.pdf"}
    for ax, column in panels_of(script, output):
        for s in script.SERIES:
            rows = series_rows(frame, script, s)
            assert len(rows), s.label
            median = line(ax, s.label)
            paper = line(ax, s.label + PAPER_SUFFIX)
            band = band_limits(ax, s.label)
            assert paper.get_linestyle() == "--"
            assert paper.get_color() == median.get_color()
            assert paper.get_linewidth() < median.get_linewidth()
            assert paper.get_zorder() > median.get_zorder()
            taus = np.asarray(median.get_xdata(), float)
            for tau, drawn, drawn_paper in zip(
                taus, median.get_ydata(), paper.get_ydata(), strict=True
            ):
                at = rows[rows["tau_s"] == tau]
                values = at[column].to_numpy(float)
                assert len(values) == N_SCENARIOS
                assert drawn == pytest.approx(np.median(values))
                low, high = np.percentile(values, common.BAND_PERCENTILES)
                assert band[tau] == pytest.approx((low, high))
                scenario_0 = at.loc[at[common.SCENARIO_COLUMN] == 0, column]
                assert drawn_paper == pytest.approx(scenario_0.item())


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda m: m.NAME)
def test_points_give_median_band_and_paper_value(script, many, tmp_path):
    root, frames = many
    frame = frames[experiment_of(script)]
    output = script.make(root, tmp_path)
    points = output.data
    assert (points["scenarios"] == N_SCENARIOS).all()
    assert (points["runs"] == N_SCENARIOS).all()
    assert len(points) == sum(
        series_rows(frame, script, s)["tau_s"].nunique() for s in script.SERIES
    )
    for _, column in panels_of(script, output):
        low, high = common.band_columns(column)
        for _, point in points.iterrows():
            s = next(s for s in script.SERIES if s.label == point["series"])
            rows = series_rows(frame, script, s)
            at = rows[rows["tau_s"] == point["tau_s"]]
            values = at[column].to_numpy(float)
            assert point[column] == pytest.approx(np.median(values))
            assert (point[low], point[high]) == pytest.approx(
                tuple(np.percentile(values, common.BAND_PERCENTILES))
            )
            paper = at.loc[at[common.SCENARIO_COLUMN] == 0, column].item()
            assert point[common.paper_column(column)] == pytest.approx(paper)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda m: m.NAME)
def test_legend_names_the_band_and_the_paper_scenario(script, many, tmp_path):
    root, _ = many
    legend = legend_of(script.make(root, tmp_path))
    title = legend.get_title().get_text()
    assert f"10-90 % of {N_SCENARIOS} scenarios" in title
    assert "median" in title
    labels = [t.get_text() for t in legend.get_texts()]
    for s in script.SERIES:
        assert s.label in labels
        assert s.label + PAPER_SUFFIX in labels


@pytest.mark.parametrize("with_column", [True, False], ids=["scenario 0 only", "no column"])
@pytest.mark.parametrize("script", SCRIPTS, ids=lambda m: m.NAME)
def test_one_scenario_draws_one_line_per_series_and_no_band(script, with_column, tmp_path, caplog):
    root = tmp_path / "one"
    frame = write_sweep(root, experiment_of(script), 1)
    if not with_column:
        frame = frame.drop(columns=[common.SCENARIO_COLUMN, common.SEED_COLUMN])
        frame.to_csv(root / f"{experiment_of(script)}.csv", index=False)
    with caplog.at_level(logging.WARNING, logger="figures"):
        output = script.make(root, tmp_path / "out")
    assert "several runs" not in caplog.text
    assert (output.data["scenarios"] == 1).all()
    assert (output.data["runs"] == 1).all()
    legend = legend_of(output)
    assert legend.get_title().get_text() == ""
    for ax, column in panels_of(script, output):
        assert not ax.collections  # no band
        labels = [ln.get_label() for ln in ax.get_lines()]
        assert not [label for label in labels if PAPER_SUFFIX in label]
        for s in script.SERIES:
            drawn = line(ax, s.label)
            assert drawn.get_linestyle() == "-"
            rows = series_rows(frame, script, s).sort_values("tau_s")
            assert np.asarray(drawn.get_xdata(), float) == pytest.approx(rows["tau_s"].to_numpy())
            assert np.asarray(drawn.get_ydata(), float) == pytest.approx(rows[column].to_numpy())


def test_a_failed_scenario_leaves_the_band_and_a_failed_paper_run_breaks_its_line(tmp_path):
    frame = write_sweep(tmp_path / "res", "fig13", N_SCENARIOS)
    s = fig13.SERIES[1]
    rows = series_rows(frame, fig13, s)
    tau_gone, tau_fail = sorted(rows["tau_s"].unique())[:2]
    failed = rows.index[
        (rows["tau_s"] == tau_gone) & (rows[common.SCENARIO_COLUMN] == 0)
        | (rows["tau_s"] == tau_fail) & (rows[common.SCENARIO_COLUMN] == 5)
    ]
    frame.loc[failed, "status"] = "failed"
    frame.loc[failed, "coverage_pct"] = 999.0
    frame.to_csv(tmp_path / "res" / "fig13.csv", index=False)
    output = fig13.make(tmp_path / "res", tmp_path / "out")
    points = output.data.set_index(["series", "tau_s"])
    assert points.loc[(s.label, tau_fail), "scenarios"] == N_SCENARIOS - 1
    assert points.loc[(s.label, tau_gone), "scenarios"] == N_SCENARIOS - 1
    assert np.isnan(points.loc[(s.label, tau_gone), "coverage_pct_paper"])
    ok = rows[(rows["tau_s"] == tau_fail) & (rows[common.SCENARIO_COLUMN] != 5)]
    assert points.loc[(s.label, tau_fail), "coverage_pct"] == pytest.approx(
        np.median(ok["coverage_pct"])
    )
    ax = output.figure.axes[0]
    paper = line(ax, f"{s.label}{PAPER_SUFFIX} (failed or missing at τ = {tau_gone:g} s)")
    taus = list(paper.get_xdata())
    assert np.isnan(paper.get_ydata()[taus.index(tau_gone)])
    title = output.figure.legends[0].get_title().get_text()
    assert f"10-90 % of {N_SCENARIOS - 1}-{N_SCENARIOS} scenarios" in title


def test_runs_of_one_scenario_are_averaged_and_scenarios_are_never(caplog):
    def run(scenario: int, seed: int, value: float) -> dict:
        return {
            "tau_s": 2.0,
            "cost": "decision",
            common.SCENARIO_COLUMN: scenario,
            common.SEED_COLUMN: seed,
            "coverage_pct": value,
        }

    frame = pd.DataFrame(
        [
            run(0, SEED, 50.0),
            run(0, SEED + 1, 54.0),  # scenario 0 is the paper's whatever the seed
            run(1, SEED, 10.0),
            run(1, SEED + 1, 90.0),  # another seed's scenario 1: another scenario
            run(2, SEED, 30.0),
        ]
    )
    series = [common.Series("with decision term", {"cost": "decision"})]
    with caplog.at_level(logging.WARNING, logger="figures"):
        points = common.series_points(frame, series, ["coverage_pct"], "test")
    point = points.iloc[0]
    assert point["scenarios"] == 4 and point["runs"] == 5
    assert point["coverage_pct_paper"] == pytest.approx(52.0)
    values = [52.0, 10.0, 90.0, 30.0]
    assert point["coverage_pct"] == pytest.approx(np.median(values))
    assert point["coverage_pct_p10"] == pytest.approx(np.percentile(values, 10))
    assert point["coverage_pct_p90"] == pytest.approx(np.percentile(values, 90))
    assert "several runs of one scenario at tau_s = 2" in caplog.text
    assert "pooling the scenarios of seeds [7, 8]" in caplog.text
