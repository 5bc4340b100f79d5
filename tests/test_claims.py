"""The claims' statistics (experiments/claims.py) on synthetic tables whose answer is known."""

import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "experiments"))

import claims  # noqa: E402

N = 30
TAUS = (2.0, 4.0, 6.0)


def two_formulations(effect: float, spread: float = 1.0, seed: int = 1):
    """Formulation A and B on the same N scenarios per tau: B's coverage is a scenario's
    own level plus noise; A's is B's plus ``effect`` plus noise."""
    rng = np.random.default_rng(seed)
    rows_a, rows_b = [], []
    for tau in TAUS:
        level = rng.uniform(60.0, 80.0, N)  # scenarios differ a lot: pairing removes it
        for k in range(N):
            b = level[k] + rng.normal(0.0, spread)
            a = b + effect + rng.normal(0.0, spread)
            rows_a.append({"tau_s": tau, "scenario_index": k, "coverage_pct": a})
            rows_b.append({"tau_s": tau, "scenario_index": k, "coverage_pct": b})
    return pd.DataFrame(rows_a), pd.DataFrame(rows_b)


def test_a_clear_effect_holds_per_tau_and_pooled():
    a, b = two_formulations(effect=2.0)
    judged = claims.judge(claims.paired_differences(a, b, "coverage_pct", higher=True))
    assert judged.pooled.verdict == claims.HOLDS
    assert judged.pooled.low > 0 and judged.pooled.p_value < 0.001
    assert judged.pooled.low < 2.0 < judged.pooled.high
    assert judged.tau_holding == len(TAUS)


def test_a_null_effect_is_no_detectable_effect():
    a, b = two_formulations(effect=0.0)
    judged = claims.judge(claims.paired_differences(a, b, "coverage_pct", higher=True))
    assert judged.pooled.verdict == claims.NULL
    assert judged.pooled.low < 0 < judged.pooled.high
    assert judged.pooled.p_value > 0.05


def test_a_reversed_effect_is_contradicted():
    a, b = two_formulations(effect=-2.0)
    judged = claims.judge(claims.paired_differences(a, b, "coverage_pct", higher=True))
    assert judged.pooled.verdict == claims.CONTRADICTED and judged.pooled.high < 0
    assert judged.tau_holding == 0


def test_lower_is_better_flips_the_sign():
    # exit distance: the claimed winner ends nearer, so B - A is its advantage
    a, b = two_formulations(effect=-3.0)
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=False)
    assert claims.judge(diffs).pooled.verdict == claims.HOLDS
    assert claims.judge(diffs).pooled.mean == pytest.approx(3.0, abs=0.5)


def test_the_pairing_is_what_detects_the_effect():
    # the effect (1 point) is small beside the spread between scenarios (20 points):
    # unpaired intervals of the two means would overlap, the paired one excludes 0
    a, b = two_formulations(effect=1.0, spread=0.5)
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=True)
    assert claims.judge(diffs).pooled.verdict == claims.HOLDS
    assert a["coverage_pct"].std() > 10 * diffs["d"].std()


def test_identical_missions_give_a_zero_interval_and_p_1():
    a, _ = two_formulations(effect=0.0)
    judged = claims.judge(claims.paired_differences(a, a, "coverage_pct", higher=True))
    assert (judged.pooled.mean, judged.pooled.low, judged.pooled.high) == (0.0, 0.0, 0.0)
    assert judged.pooled.p_value == 1.0
    assert judged.pooled.verdict == claims.NULL
    similar = claims.judge(
        claims.paired_differences(a, a, "coverage_pct", higher=True), "similar", margin=2.0
    )
    assert similar.pooled.verdict == claims.HOLDS


@pytest.mark.parametrize(
    ("effect", "verdict"),
    [(0.0, claims.HOLDS), (8.0, claims.CONTRADICTED), (2.0, claims.INCONCLUSIVE)],
)
def test_a_similarity_claim_is_judged_against_its_margin(effect, verdict):
    a, b = two_formulations(effect=effect, spread=0.5)
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=True)
    assert claims.judge(diffs, "similar", margin=2.0).pooled.verdict == verdict


def test_pooling_takes_each_scenario_once():
    a, b = two_formulations(effect=1.0)
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=True)
    pooled = claims.judge(diffs).pooled
    assert pooled.n == N  # scenarios, not N x tau runs
    means = diffs.groupby("scenario_index")["d"].mean()
    assert pooled.mean == pytest.approx(means.mean())


def test_only_scenarios_flown_by_both_are_paired():
    a, b = two_formulations(effect=1.0)
    b = b[b["scenario_index"] != 3]  # a failed run
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=True)
    assert len(diffs) == len(TAUS) * (N - 1) and 3 not in set(diffs["scenario_index"])


def test_results_without_scenarios_are_scenario_0():
    a, b = two_formulations(effect=1.0)
    one_a = a[a["scenario_index"] == 0].drop(columns="scenario_index")
    one_b = b[b["scenario_index"] == 0].drop(columns="scenario_index")
    diffs = claims.paired_differences(one_a, one_b, "coverage_pct", higher=True)
    assert set(diffs["scenario_index"]) == {0} and len(diffs) == len(TAUS)
    assert claims.judge(diffs).pooled.verdict == claims.NULL  # one scenario decides nothing


def test_the_interval_is_reproducible():
    a, b = two_formulations(effect=1.0)
    diffs = claims.paired_differences(a, b, "coverage_pct", higher=True)
    assert claims.judge(diffs).pooled == claims.judge(diffs).pooled


def peaks(level: float, spread: float, seed: int = 2) -> pd.DataFrame:
    """A bound claim's table: each (tau, scenario)'s peak value, ``level`` times a scenario's
    own factor plus noise (tau_s, scenario_index, d)."""
    rng = np.random.default_rng(seed)
    factor = rng.uniform(0.8, 1.2, N)
    rows = [
        {"tau_s": tau, "scenario_index": k, "d": level * factor[k] + rng.normal(0.0, spread)}
        for tau in TAUS
        for k in range(N)
    ]
    return pd.DataFrame(rows)


@pytest.mark.parametrize(
    ("level", "verdict"),
    [
        (0.01, claims.HOLDS),  # far under 0.35 %
        (0.34, claims.PARTLY),  # the mean under 0.35 %, its interval's upper end above
        (0.6, claims.PARTLY),  # above 0.35 %, within 1 %
        (2.0, claims.DOES_NOT_HOLD),
    ],
)
def test_a_bound_claim_is_judged_on_the_upper_end_of_the_means_interval(level, verdict):
    judged = claims.judge_below(peaks(level, 0.05 * level + 0.01), bound=0.35, loose=1.0)
    assert judged.pooled.verdict == verdict
    assert judged.pooled.n == N and judged.pooled.low <= judged.pooled.mean <= judged.pooled.high
    if verdict == claims.PARTLY and level < 0.35:
        assert judged.pooled.mean < 0.35 < judged.pooled.high  # the borderline case


def test_a_bound_claim_counts_the_tau_where_it_holds():
    table = peaks(0.01, 0.002)
    table.loc[table["tau_s"] == TAUS[-1], "d"] += 1.5  # one tau well above the bound
    judged = claims.judge_below(table, bound=0.35, loose=1.0)
    assert judged.tau_holding == len(TAUS) - 1
    assert judged.per_tau[TAUS[-1]].verdict == claims.DOES_NOT_HOLD
    assert judged.per_tau[TAUS[-1]].over == N


def test_a_bound_claims_summary_is_its_values():
    values = np.array([0.1, 0.2, 0.3, 0.5])
    got = claims.below(values, bound=0.35, loose=1.0)
    assert (got.n, got.median, got.worst, got.over) == (4, 0.25, 0.5, 1)
    assert got.mean == pytest.approx(0.275)
    assert "1/4 above 0.35 %" in got.text("%") and "N = 4" in got.text("%")
    assert claims.below(values[:1], 0.35, 1.0).verdict == claims.INCONCLUSIVE  # one run
