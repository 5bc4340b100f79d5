"""The report's verdicts (experiments/report.py) on small synthetic tables: a clear effect
holds, a null effect shows none, a reversed effect is contradicted."""

import json
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

sys.path.insert(0, str(REPO))

from experiments import report  # noqa: E402

SCENARIOS = 12
TAUS = (2.0, 3.0, 4.0)


def fig13_table(effect_pts: float, effect_m: float, seed: int = 3) -> pd.DataFrame:
    """fig13.csv's columns the report reads: the decision term's coverage is the other's
    plus ``effect_pts``, its exit distance the other's minus ``effect_m``, with noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for tau in TAUS:
        for k in range(SCENARIOS):
            base_cov, base_exit = rng.uniform(60, 80), rng.uniform(40, 300)
            for cost, dc, de in (("no_decision", 0.0, 0.0), ("decision", effect_pts, -effect_m)):
                rows.append(
                    {
                        "status": "ok",
                        "tau_s": tau,
                        "scenario_index": k,
                        "cost": cost,
                        "coverage_pct": base_cov + dc + rng.normal(0, 0.5),
                        "exit_distance_m": base_exit + de + rng.normal(0, 5.0),
                    }
                )
    return pd.DataFrame(rows)


def verdicts(tmp_path, frame: pd.DataFrame) -> dict[str, report.Claim]:
    results = tmp_path / "results"
    results.mkdir()
    frame.to_csv(results / "fig13.csv", index=False)
    text, found = report.build(results, tmp_path / "no_figures")
    assert "## The paper's claims against these runs" in text
    return {c.figure: c for c in found}


@pytest.mark.parametrize(
    ("effect", "verdict"),
    [(3.0, "holds"), (0.0, "no detectable effect"), (-3.0, "contradicted")],
)
def test_the_decision_terms_claims_follow_the_effect(tmp_path, effect, verdict):
    found = verdicts(tmp_path, fig13_table(effect, 20.0 * effect))
    assert found["13a"].verdict == verdict and found["13b"].verdict == verdict
    assert found["13a"].stats.pooled.n == SCENARIOS
    assert found["13a"].stats.pooled.mean == pytest.approx(effect, abs=0.5)


def test_the_claims_table_states_the_rule_and_the_counts(tmp_path):
    found = verdicts(tmp_path, fig13_table(3.0, 60.0))
    text = "\n".join(report.claims_section(list(found.values())))
    assert "excludes 0 in the claimed direction" in text
    assert f"| {len(TAUS)}/{len(TAUS)} |" in text
    for tau in TAUS:
        assert f"\n| {tau:g} | " in text


def test_the_paper_scenario_alone_is_judged_by_the_single_mission_rule(tmp_path):
    frame = fig13_table(3.0, 60.0)
    found = verdicts(tmp_path, frame)
    paper = frame[frame["scenario_index"] == 0].pivot(
        index="tau_s", columns="cost", values="coverage_pct"
    )
    wins = int((paper["decision"] > paper["no_decision"]).sum())
    expected = report.verdict_better(
        wins, len(TAUS), float((paper.decision - paper.no_decision).mean())
    )
    assert found["13a"].paper == expected


def test_a_similarity_claim_within_its_margin_holds_and_far_outside_is_contradicted(tmp_path):
    rng = np.random.default_rng(5)
    rows = []
    for tau in TAUS:
        for k in range(SCENARIOS):
            cov = rng.uniform(60, 80)
            for constraint, shift in (("time", 0.0), ("energy", 0.2)):
                rows.append(
                    {
                        "status": "ok",
                        "tau_s": tau,
                        "scenario_index": k,
                        "constraint": constraint,
                        "coverage_pct": cov + shift + rng.normal(0, 0.3),
                        "exit_distance_m": rng.uniform(40, 200),
                        "duration_s": 405.0 + rng.normal(0, 2),
                    }
                )
    frame = pd.DataFrame(rows)
    results = tmp_path / "results"
    results.mkdir()
    frame.to_csv(results / "fig14_15.csv", index=False)
    found = {c.figure: c for c in report.build(results, tmp_path)[1]}
    assert found["14a"].verdict == "holds"
    assert found["15"].verdict == "holds"  # 405 s < 420 s in every scenario
    far = frame.copy()
    far.loc[far["constraint"] == "energy", "coverage_pct"] += 8.0
    far.to_csv(results / "fig14_15.csv", index=False)
    found = {c.figure: c for c in report.build(results, tmp_path)[1]}
    assert found["14a"].verdict == "contradicted"


def fig10_11_results(tmp_path, level_pct: float, scenarios: int, seed: int = 7):
    """A results folder with fig10_11.csv (each run's peak A about ``level_pct`` %) and the
    exported tau = 6 s summary of the paper's scenario (its A: 0.2 %)."""
    from uavcover import tracking

    rng = np.random.default_rng(seed)
    rows = [
        {
            "status": "ok",
            "tau_s": tau,
            "scenario_index": k,
            "coverage_pct": rng.uniform(60, 80),
            "exit_distance_m": rng.uniform(40, 300),
            "duration_s": 400.0,
            tracking.KEY: level_pct * rng.uniform(0.8, 1.2),
            tracking.KEY_FINAL_DISTANCE: 0.01,
            tracking.KEY_OPEN_LOOP: 0.7,
        }
        for tau in TAUS
        for k in range(scenarios)
    ]
    results = tmp_path / "results"
    results.mkdir()
    frame = pd.DataFrame(rows)
    if scenarios == 1:  # as written before scenarios existed
        frame = frame.drop(columns="scenario_index")
    frame.to_csv(results / "fig10_11.csv", index=False)
    summary = {
        "coverage_pct": 70.0,
        "exit_distance_m": 100.0,
        "duration_s": 400.0,
        "end_reason": "energy",
        "scenario_index": 0,
        tracking.KEY: 0.2,
        tracking.KEY_FINAL_DISTANCE: 0.01,
        tracking.KEY_OPEN_LOOP: 0.7,
    }
    (results / "fig10_11_tau6_summary.json").write_text(json.dumps(summary))
    return results


@pytest.mark.parametrize(
    ("level", "verdict"),
    [(0.01, "holds"), (0.345, "partly"), (3.0, "does not hold")],
)
def test_fig11s_claim_is_judged_over_the_scenarios(tmp_path, level, verdict):
    text, found = report.build(fig10_11_results(tmp_path, level, SCENARIOS), tmp_path)
    (claim,) = [c for c in found if c.figure == "11"]
    assert claim.verdict == verdict and claim.stats.pooled.n == SCENARIOS
    assert claim.paper == "holds"  # the paper's tau = 6 s mission alone: A = 0.2 %
    assert claim.stats.tau_holding == (len(TAUS) if verdict == "holds" else 0)
    if verdict == "partly":  # the borderline: a mean under 0.35 %, its interval above
        assert claim.stats.pooled.mean < 0.35 < claim.stats.pooled.high
    assert f"| 11 | {claim.claim} | **{verdict}** |" in text
    assert f"| {claim.stats.tau_holding}/{len(TAUS)} | holds |" in text
    assert "upper end of the bootstrap 95 % confidence interval" in text  # the rule, stated
    assert f"A, median over {SCENARIOS} scenarios %" in text


def test_the_report_builds_from_a_fig10_11_table_of_one_scenario(tmp_path):
    text, found = report.build(fig10_11_results(tmp_path, 0.01, 1), tmp_path)
    (claim,) = [c for c in found if c.figure == "11"]
    assert claim.verdict == "inconclusive" and claim.paper == "holds"  # one decides nothing
    assert claim.stats.pooled.n == 1 and "median over" not in text


def test_the_wind_sweep_counts_the_runs_that_entered_a_zone():
    """The wind sweep's report says how many runs entered a no-fly zone, per planner,
    awareness and turbulence, with the longest stretch inside; with none, one line says so."""
    frame = pd.read_csv(REPO / "results" / "wind.csv")
    planners = list(dict.fromkeys(frame["planner"]))
    intensities = list(dict.fromkeys(frame["wind_intensity"]))
    frame["no_fly_violation_m"] = 0.0
    none = report._wind_no_fly(frame, planners, intensities)
    assert none == ["No run entered a no-fly zone.", ""]
    pick = (frame["planner"] == "spiral") & frame["wind_aware"]
    rows = frame.index[pick & (frame["wind_intensity"] == "light")][:3]
    frame.loc[rows, "no_fly_violation_m"] = [4.0, 12.3, 0.5]
    text = "\n".join(report._wind_no_fly(frame, planners, intensities))
    assert f"(3 of {len(frame)}, all on " in text
    runs = int(pick.sum() / 2)  # light and moderate alike
    assert f"| spiral | yes | light | {runs} | 3 | 12.3 |" in text
    assert f"| spiral | yes | moderate | {runs} | 0 | 0 |" in text
    assert f"| rhc | no | light | {runs} | 0 | 0 |" in text


def test_the_wind_safety_verdict_counts_a_run_that_enters_a_zone_as_unsafe():
    """A run that ends at the exit with energy left but entered the no-fly margin makes the
    safety check's verdict "not safe", and the run is named with how deep it went."""
    frame = pd.read_csv(REPO / "results" / "wind_safety.csv")
    frame["no_fly_violation_m"] = 0.0
    frame["no_fly_clearance_m"] = 30.0
    text = "\n".join(report.wind_safety_section(frame))
    assert "Verdict: **safe**" in text
    frame.loc[5, ["no_fly_violation_m", "no_fly_clearance_m"]] = [12.5, -2.0]
    text = "\n".join(report.wind_safety_section(frame))
    assert "Verdict: **not safe**: 1 of" in text
    r = frame.loc[5]
    assert f"{r['planner']} on {r['region']}" in text
    assert "12.5 m inside the margin, 2.0 m into a zone" in text


def test_the_field_table_gives_the_area_each_metre_flown_saw():
    """``seen per metre`` is the covered area over the distance flown, beside the strip 2 r
    the bound counts for every metre; a run with no distance flown shows '-'."""
    committed = pd.read_csv(REPO / "results" / "fields.csv")
    frame = committed.head(2).copy()
    frame["covered_area_m2"] = [450_000.0, 0.0]
    frame["distance_flown_m"] = [5_000.0, 0.0]
    text = "\n".join(report.fields_section(frame))
    assert "seen per metre [m^2/m]" in text and "strip's 100 m^2/m" in text
    column = 9  # the cells of a row: '', field, planner, coverage, ..., seen per metre

    def seen(i: int) -> str:
        start = f"| {frame.region.iloc[i]} | {frame.planner.iloc[i]} |"
        (row,) = [line for line in text.splitlines() if line.startswith(start)]
        return row.split("|")[column].strip()

    assert seen(0) == "90.0"  # 450,000 m^2 over 5,000 m
    assert seen(1) == "-"
