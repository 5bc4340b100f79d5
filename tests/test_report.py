"""The report's verdicts (experiments/report.py) on small synthetic tables: a clear effect
holds, a null effect shows none, a reversed effect is contradicted."""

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
