"""The wind experiment: its figure reads only results/wind.csv, its medians and bands, and its
report section's verdicts and safety check on small synthetic tables."""

import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

sys.path.insert(0, str(REPO))

from experiments import report  # noqa: E402
from figures import make_all, wind  # noqa: E402

REGIONS = ("square", "field")
PLANNERS = ("rhc", "boustrophedon", "spiral")
INTENSITIES = ("light", "moderate")
SPEEDS = (0.0, 6.0)
DIRECTIONS = (0.0, 90.0, 180.0, 270.0)
SEEDS = (0, 1)
LOSS_PTS = 4.0
"""Every series covers this much less at 6 m/s than in calm air (before noise)."""


def wind_table(rhc_effect: float = 0.0, aware_exit: bool = True, seed: int = 11) -> pd.DataFrame:
    """wind.csv's columns the figure and report read: rhc covers ``rhc_effect`` points more
    than the surveys on the same condition; not wind-aware runs miss the exit at 6 m/s when
    ``aware_exit``; moderate turbulence stalls one direction of four at 6 m/s."""
    rng = np.random.default_rng(seed)
    rows = []
    for region in REGIONS:
        for intensity in INTENSITIES:
            for speed in SPEEDS:
                for direction in DIRECTIONS:
                    for s in SEEDS:
                        base = rng.uniform(50, 70) + (10.0 if region == "field" else 0.0)
                        for planner in PLANNERS:
                            for aware in (True, False):
                                stall = intensity == "moderate" and speed > 0 and direction == 0
                                home = not stall and (aware or speed == 0 or not aware_exit)
                                cov = base - LOSS_PTS * speed / 6.0 + rng.normal(0, 0.5)
                                cov += rhc_effect if planner == "rhc" else 0.0
                                rows.append(
                                    {
                                        "status": "ok",
                                        "tau_s": 6.0,
                                        "sim": "sixdof",
                                        "wind": "dryden",
                                        "region": region,
                                        "planner": planner,
                                        "wind_aware": aware,
                                        "wind_speed_m_s": speed,
                                        "wind_from_deg": direction,
                                        "wind_intensity": intensity,
                                        "wind_seed": s,
                                        "speed_m_s": 14.2405,
                                        "coverage_pct": cov,
                                        "exit_distance_m": 45.0 if home else 400.0 + direction,
                                        "reached_exit": home,
                                        "end_reason": "stall"
                                        if stall
                                        else "exit"
                                        if home
                                        else "energy",
                                        "energy_left_j": 2000.0,
                                        "energy_budget_j": 79120.8,
                                    }
                                )
    return pd.DataFrame(rows)


def safety_table(far_m: float | None = None) -> pd.DataFrame:
    """wind_safety.csv: every run home with energy left, but one ``far_m`` from the exit."""
    rows = [
        {
            "status": "ok",
            "error": "",
            "tau_s": 6.0,
            "wind": "steady",
            "region": "square",
            "planner": planner,
            "wind_aware": True,
            "wind_speed_m_s": 7.12,
            "wind_from_deg": direction,
            "speed_m_s": 14.2405,
            "exit_distance_m": 48.0,
            "end_reason": "exit",
            "reached_exit": True,
            "energy_left_j": 500.0 + direction,
        }
        for planner in PLANNERS
        for direction in DIRECTIONS
    ]
    if far_m is not None:
        rows[1].update(exit_distance_m=far_m, end_reason="energy", reached_exit=False)
    return pd.DataFrame(rows)


@pytest.fixture(autouse=True)
def quick_statistics(monkeypatch):
    """A tenth of the bootstrap's resamples, and no Wilcoxon p-value (small tied samples make
    scipy run a permutation test): the verdicts rest on the interval, and the synthetic
    effects are clear either way."""
    monkeypatch.setattr(report.claims, "RESAMPLES", 999)
    monkeypatch.setattr(report.claims, "signed_rank_p", lambda d: float("nan"))


def write(tmp_path, frame: pd.DataFrame):
    results = tmp_path / "results"
    results.mkdir(exist_ok=True)
    frame.to_csv(results / "wind.csv", index=False)
    return results


def test_spread_gives_the_quartiles_by_linear_interpolation():
    frame = pd.DataFrame({"g": ["a"] * 5 + ["b"] * 4, "v": [5, 1, 4, 2, 3, 0, 30, 10, 20]})
    got = wind.spread(frame, "v", ["g"]).set_index("g")
    assert got.loc["a", ["v_p25", "v", "v_p75", "runs"]].tolist() == [2.0, 3.0, 4.0, 5]
    assert got.loc["b", ["v_p25", "v", "v_p75", "runs"]].tolist() == [7.5, 15.0, 22.5, 4]


def test_coverage_change_is_from_the_groups_calm_median():
    frame = wind.tidy(wind_table())
    change = wind.coverage_change(frame)
    assert change.notna().all()
    calm = frame[frame["wind_speed_m_s"] == 0.0]
    key = ("square", "rhc", True, "light")
    rows = calm.set_index(wind.GROUP).loc[key]
    picked = (frame[wind.GROUP].apply(tuple, axis=1) == key) & (frame["wind_speed_m_s"] == 0)
    assert np.median(change[picked]) == pytest.approx(0.0, abs=1e-12)
    assert len(rows) == len(DIRECTIONS) * len(SEEDS)
    windy = frame["wind_speed_m_s"] == 6.0
    assert change[windy].median() == pytest.approx(-LOSS_PTS, abs=1.0)  # base noise cancels
    no_calm = frame[frame["wind_speed_m_s"] > 0]
    assert wind.coverage_change(no_calm).isna().all()


def test_the_figure_draws_from_wind_csv_alone(tmp_path):
    out = wind.make(write(tmp_path, wind_table()), tmp_path / "figs")
    assert [p.name for p in out.files] == ["wind.png", "wind.pdf"]
    assert all(p.stat().st_size > 10_000 for p in out.files)
    series = len(PLANNERS) * 2 * len(INTENSITIES)
    assert len(out.data) == series * len(SPEEDS)
    assert (out.data["runs"] == len(REGIONS) * len(DIRECTIONS) * len(SEEDS)).all()
    calm = out.data[out.data["wind_speed_m_s"] == 0.0]
    assert calm["coverage_change_pts"].abs().max() < 1.0  # medians of medians: near 0
    windy = out.data[out.data["wind_speed_m_s"] == 6.0].set_index(wind.SERIES)
    assert windy.loc[("rhc", True, "moderate"), "stalled_pct"] == 25.0
    assert windy.loc[("rhc", True, "light"), "stalled_pct"] == 0.0
    assert (windy["coverage_change_pts_p25"] <= windy["coverage_change_pts"]).all()
    assert (windy["coverage_change_pts"] <= windy["coverage_change_pts_p75"]).all()
    assert "coverage change from calm" in out.figure.axes[0].get_ylabel()


def test_without_calm_runs_the_figure_plots_absolute_coverage(tmp_path):
    frame = wind_table()
    out = wind.make(write(tmp_path, frame[frame["wind_speed_m_s"] > 0]), tmp_path / "figs")
    assert "coverage_pct" in out.data and "coverage_change_pts" not in out.data
    assert "% of the region" in out.figure.axes[0].get_ylabel()


def test_a_missing_table_raises_and_make_all_skips_it(tmp_path, caplog):
    with pytest.raises(FileNotFoundError, match="wind"):
        wind.make(tmp_path / "nowhere", tmp_path)
    assert wind in make_all.SCRIPTS


def cells(text: str, *first: str) -> list[str]:
    """The cells of the one table line that starts with the cells ``first``."""
    (line,) = [ln for ln in text.splitlines() if ln.startswith(f"| {' | '.join(first)} |")]
    return [c.strip() for c in line.strip("|").split("|")]


def section(frame: pd.DataFrame, safety: pd.DataFrame | None = None) -> str:
    safe = safety_table() if safety is None else safety
    return "\n".join(report.wind_section(frame, safe))


@pytest.mark.parametrize(
    ("effect", "verdict"),
    [(3.0, "holds"), (0.0, "no detectable effect"), (-3.0, "contradicted")],
)
def test_rhc_against_the_surveys_follows_the_effect(effect, verdict):
    text = section(wind_table(rhc_effect=effect))
    for survey in ("boustrophedon", "spiral"):
        for intensity in INTENSITIES:
            row = cells(text, f"rhc covers more than {survey}", intensity)
            assert row[3] == f"**{verdict}**", (survey, intensity, row)
            n = len(REGIONS) * len(SPEEDS) * len(DIRECTIONS) * len(SEEDS)
            assert row[2].endswith(f"N = {n}")


def test_the_section_states_the_setting_losses_and_awareness(tmp_path):
    frame = wind_table()
    text = section(frame)
    assert text.startswith("## Wind\n\n![Wind](../figures/wind.png)")
    assert f"{len(frame)} runs" in text and "on the 6-DOF" in text
    assert "Mean wind speeds 0, 6 m/s" in text and "from 4 directions" in text
    rows = wind.tidy(frame)
    pick = rows[(rows["planner"] == "spiral") & rows["wind_aware"]]
    pick = pick[pick["wind_intensity"] == "moderate"]
    calm = pick.loc[pick["wind_speed_m_s"] == 0, "coverage_pct"].median()
    top = pick.loc[pick["wind_speed_m_s"] == 6]
    row = cells(text, "spiral", "yes", "moderate")
    assert row[3:] == [
        str(len(pick)),
        f"{calm:.1f}",
        f"{top['coverage_pct'].median():.1f}",
        f"{calm - top['coverage_pct'].median():.1f}",
        "75.0 %",  # one direction of four stalls
        "25.0 %",
        "400",
    ]
    # not wind-aware runs miss the exit at 6 m/s: awareness gets home more often
    aware = cells(text, "rhc", "light")
    assert aware[3] == "100.0 %, 50.0 %" and aware[5] == "**holds**"
    assert cells(text, "rhc", "moderate")[3] == "87.5 %, 50.0 %"
    same = section(wind_table(aware_exit=False))
    assert cells(same, "rhc", "light")[3:] == ["100.0 %, 100.0 %", "+0.0 [+0.0, +0.0]"] + [
        "**no detectable effect**"
    ]


def test_safety_flags_a_run_that_ended_120_m_from_the_exit():
    safe = "\n".join(report.wind_safety_section(safety_table()))
    assert "Verdict: **safe**" in safe and "least 500 J" in safe
    bad = "\n".join(report.wind_safety_section(safety_table(far_m=120.0)))
    assert "Verdict: **not safe**: 1 of 12 runs" in bad
    assert "- rhc on square, wind from 90 deg at 7.12 m/s: ended by energy, 120 m" in bad
    assert cells(bad, "rhc")[1:] == ["4", "0", "3/4", "500", "120", "0.0"]


def test_missing_tables_are_said_so(tmp_path):
    text = section(pd.DataFrame(), pd.DataFrame())
    assert "(results/wind.csv missing)" in text and "(results/wind_safety.csv missing)" in text
    built, _ = report.build(tmp_path, tmp_path)
    assert "## Wind" in built and "(results/wind.csv missing)" in built
