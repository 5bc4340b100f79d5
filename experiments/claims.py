"""The paper's claims as paired statistics over scenarios (used by ``report.py``).

Each claim compares two formulations flown on the same scenarios (uavcover/scenarios.py):
scenario k of formulation A and scenario k of formulation B share the entry, so their
difference d_k = (A - B) in the claimed direction is a paired observation. For one tau the
claim is judged on the N differences of that tau; pooled over tau, on each scenario's mean
difference over the tau values (the scenario is the unit: its runs at different tau share
an entry and are not independent).

For a set of differences the report gives their mean, a bootstrap 95 % confidence interval
of the mean (``scipy.stats.bootstrap``, BCa, ``RESAMPLES`` resamples, seeded) and a
two-sided Wilcoxon signed-rank test (``scipy.stats.wilcoxon``). Verdicts:

- a *better* claim ("A covers more than B"): **holds** when the interval lies above 0,
  **contradicted** when it lies below 0, **no detectable effect** otherwise;
- a *similar* claim ("A and B cover about the same"): **holds** when the interval lies
  within +-margin, **contradicted** when it lies wholly outside it, **inconclusive**
  otherwise.

A *bound* claim ("x stays below about b", Fig. 11's tracking error) compares no two
formulations: its observations are the values themselves (one per scenario, per tau; pooled,
each scenario's mean over tau), summed up by their median, their mean and the same bootstrap
interval of the mean. It **holds** when the interval's upper end is at or under b, holds
**partly** when that end is at or under a looser bound, and **does not hold** otherwise.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

CONFIDENCE = 0.95
RESAMPLES = 9999
SEED = 20170101
"""The bootstrap's seed: the same table gives the same interval on every run."""

HOLDS, CONTRADICTED, NULL, INCONCLUSIVE = (
    "holds",
    "contradicted",
    "no detectable effect",
    "inconclusive",
)
PARTLY, DOES_NOT_HOLD = "partly", "does not hold"
"""The other two verdicts of a *bound* claim (``below``)."""


@dataclass(frozen=True)
class Paired:
    """The statistics of one set of paired differences (claimed direction positive)."""

    n: int
    mean: float
    low: float
    high: float
    p_value: float
    verdict: str

    def text(self, unit: str, spec: str = "{:+.1f}") -> str:
        """``+2.3 points [+0.4, +4.1], Wilcoxon p = 0.02, N = 30`` (the interval: 95 %)."""
        if self.n == 0:
            return "no paired runs"
        ci = f"[{spec.format(self.low)}, {spec.format(self.high)}]"
        p = format_p(self.p_value)
        p = p if p.startswith("<") else f"= {p}"
        return f"{spec.format(self.mean)} {unit} {ci}, Wilcoxon p {p}, N = {self.n}"


def format_p(p: float) -> str:
    """A p-value as a reader wants it: 2 significant digits, ``< 0.001`` below that."""
    if not math.isfinite(p):
        return "n/a"
    return "< 0.001" if p < 0.001 else f"{p:.2g}"


def interval(d: np.ndarray) -> tuple[float, float]:
    """Bootstrap 95 % confidence interval of the mean of ``d`` (BCa; percentile where BCa
    is undefined). A set with no spread has the degenerate interval (mean, mean)."""
    if len(d) == 0:
        return math.nan, math.nan
    if len(d) == 1 or np.ptp(d) == 0.0:
        return float(d[0]), float(d[0])
    rng = np.random.default_rng(SEED)
    for method in ("BCa", "percentile"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = stats.bootstrap(
                (d,),
                np.mean,
                confidence_level=CONFIDENCE,
                n_resamples=RESAMPLES,
                method=method,
                random_state=rng,
            )
        low, high = res.confidence_interval
        if math.isfinite(low) and math.isfinite(high):
            return float(low), float(high)
    return math.nan, math.nan


def signed_rank_p(d: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p-value of ``d`` (zeros dropped); 1 when every
    difference is 0 (nothing to rank), nan with fewer than one nonzero difference pair."""
    nonzero = d[d != 0.0]
    if len(nonzero) == 0:
        return 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return float(stats.wilcoxon(nonzero).pvalue)


def better(d: np.ndarray) -> Paired:
    """Statistics of a *better* claim on differences ``d`` (positive: the claim's way)."""
    d = np.asarray(d, dtype=float)
    d = d[np.isfinite(d)]
    low, high = interval(d)
    if len(d) < 2:
        verdict = NULL
    elif low > 0.0:
        verdict = HOLDS
    elif high < 0.0:
        verdict = CONTRADICTED
    else:
        verdict = NULL
    mean = float(d.mean()) if len(d) else math.nan
    return Paired(len(d), mean, low, high, signed_rank_p(d), verdict)


def similar(d: np.ndarray, margin: float) -> Paired:
    """Statistics of a *similar* claim: the mean difference within +-``margin``."""
    d = np.asarray(d, dtype=float)
    d = d[np.isfinite(d)]
    low, high = interval(d)
    if len(d) < 2:
        verdict = INCONCLUSIVE
    elif -margin <= low and high <= margin:
        verdict = HOLDS
    elif low > margin or high < -margin:
        verdict = CONTRADICTED
    else:
        verdict = INCONCLUSIVE
    mean = float(d.mean()) if len(d) else math.nan
    return Paired(len(d), mean, low, high, signed_rank_p(d), verdict)


@dataclass(frozen=True)
class Bounded:
    """The statistics of a *bound* claim's values: ``bound`` is the claimed one."""

    n: int
    mean: float
    low: float
    high: float
    median: float
    worst: float
    over: int
    """How many values exceed ``bound``."""
    bound: float
    verdict: str

    def text(self, unit: str, spec: str = "{:.4f}") -> str:
        """``mean 0.0061 % [0.0058, 0.0064], median 0.0060 %, max 0.0120 %, 0/30 above
        0.35 %, N = 30`` (the interval: 95 %, of the mean)."""
        if self.n == 0:
            return "no runs"
        f = spec.format
        return (
            f"mean {f(self.mean)} {unit} [{f(self.low)}, {f(self.high)}], median "
            f"{f(self.median)} {unit}, max {f(self.worst)} {unit}, {self.over}/{self.n} above "
            f"{self.bound:g} {unit}, N = {self.n}"
        )


def below(values: np.ndarray, bound: float, loose: float) -> Bounded:
    """Statistics of a *bound* claim on ``values`` (lower is the claim's way): holds when
    the upper end of the mean's interval is at or under ``bound``, partly when at or under
    ``loose``, else does not hold; inconclusive on fewer than 2 values."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    low, high = interval(v)
    if len(v) < 2:
        verdict = INCONCLUSIVE
    elif high <= bound:
        verdict = HOLDS
    elif high <= loose:
        verdict = PARTLY
    else:
        verdict = DOES_NOT_HOLD
    if len(v) == 0:
        return Bounded(0, math.nan, low, high, math.nan, math.nan, 0, bound, verdict)
    return Bounded(
        len(v),
        float(v.mean()),
        low,
        high,
        float(np.median(v)),
        float(v.max()),
        int((v > bound).sum()),
        bound,
        verdict,
    )


def paired_differences(a: pd.DataFrame, b: pd.DataFrame, value: str, higher: bool) -> pd.DataFrame:
    """Per (tau, scenario) present in both, d = a - b (``higher``) or b - a: the claimed
    winner's advantage. Columns tau_s, scenario_index, d."""
    key = ["tau_s", "scenario_index"]
    left = with_scenarios(a).drop_duplicates(key).set_index(key)[value]
    right = with_scenarios(b).drop_duplicates(key).set_index(key)[value]
    left, right = left.align(right, join="inner")
    d = (left - right) if higher else (right - left)
    return d.rename("d").reset_index().sort_values(key, kind="stable")


def with_scenarios(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with a ``scenario_index`` column (0 throughout for results written before
    scenarios existed)."""
    if "scenario_index" in frame:
        return frame
    return frame.assign(scenario_index=0)


@dataclass(frozen=True)
class ClaimStats:
    """A claim judged per tau and pooled over tau."""

    per_tau: dict[float, Paired | Bounded]
    pooled: Paired | Bounded

    @property
    def tau_holding(self) -> int:
        return sum(p.verdict == HOLDS for p in self.per_tau.values())


def judge(diffs: pd.DataFrame, kind: str = "better", margin: float = 0.0) -> ClaimStats:
    """Judge paired differences (``paired_differences``'s table, or any with tau_s,
    scenario_index and d) per tau and pooled over tau (each scenario's mean over tau)."""
    return _judged(diffs, better if kind == "better" else (lambda d: similar(d, margin)))


def judge_below(values: pd.DataFrame, bound: float, loose: float) -> ClaimStats:
    """Judge a *bound* claim (``below``) on a table with tau_s, scenario_index and d (the
    values themselves, one per scenario and tau) per tau and pooled over tau (each
    scenario's mean over tau)."""
    return _judged(values, lambda d: below(d, bound, loose))


def _judged(table: pd.DataFrame, test) -> ClaimStats:
    per_tau = {
        float(tau): test(group["d"].to_numpy()) for tau, group in table.groupby("tau_s", sort=True)
    }
    pooled = test(table.groupby("scenario_index")["d"].mean().to_numpy())
    return ClaimStats(per_tau, pooled)


__all__ = [
    "Bounded",
    "ClaimStats",
    "Paired",
    "below",
    "better",
    "judge",
    "judge_below",
    "paired_differences",
    "similar",
    "with_scenarios",
]
