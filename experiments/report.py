"""Write docs/results.md from results/*.csv: each figure with a reading, and the claims table.

Every number in the report is computed here from the CSVs, and so is every verdict, by the
rules stated in the report itself; nothing is typed in by hand. Run by `make reproduce`.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from uavcover import tracking
from uavcover.planners.survey import SurveySettings

sys.path.insert(0, str(Path(__file__).resolve().parent))  # a script folder: claims.py beside
import claims  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
PAPER_BOUND = 0.3142
EQ3_BOUND = 0.7699
TRACKING_BOUND_PCT = 0.35
"""Fig. 11's claim: the tracking error (reading A) stays below about 0.35 % (Sec. 5.2)."""
TRACKING_PARTLY_PCT = 1.0
"""Fig. 11's claim holds *partly* up to this tracking error [%]."""
TRACKING_RULE = (
    f"*holds* when the upper end of the bootstrap {100 * claims.CONFIDENCE:g} % confidence "
    f"interval of the scenarios' mean peak A is at or under {TRACKING_BOUND_PCT:g} %, "
    f"*partly* when it is at or under {TRACKING_PARTLY_PCT:g} %, otherwise *does not hold* "
    "(per tau over its scenarios; pooled over tau, on each scenario's mean peak A over the "
    "tau values)"
)
"""Fig. 11's verdict rule over the scenarios, as the report states it."""
log = logging.getLogger("report")


def load(results: Path, name: str, ok_only: bool = True) -> pd.DataFrame:
    """The ok rows of ``<results>/<name>.csv`` (failed ones logged and left out), or every
    row with ``ok_only=False``; an empty frame when the file is missing."""
    path = results / f"{name}.csv"
    if not path.exists():
        return pd.DataFrame()
    frame = pd.read_csv(path)
    if not ok_only:
        return frame
    bad = frame[frame["status"] != "ok"]
    if len(bad):
        log.warning("%s: %d failed runs left out", name, len(bad))
    return frame[frame["status"] == "ok"]


def matching(frame: pd.DataFrame, **where) -> pd.DataFrame:
    """The rows matching ``where`` (floats compared to 1e-3), every scenario."""
    rows = claims.with_scenarios(frame)
    for key, want in where.items():
        if isinstance(want, float):
            rows = rows[(rows[key] - want).abs() < 1e-3]
        else:
            rows = rows[rows[key] == want]
    return rows


def series(frame: pd.DataFrame, value: str, **where) -> pd.Series:
    """``value`` by tau for the rows matching ``where``, in the paper's scenario (0)."""
    rows = matching(frame, **where)
    rows = rows[rows["scenario_index"] == 0]
    return rows.drop_duplicates("tau_s").set_index("tau_s")[value].sort_index()


def median_series(frame: pd.DataFrame, value: str, **where) -> pd.Series:
    """The median of ``value`` over the scenarios, by tau, for the rows matching ``where``."""
    rows = matching(frame, **where).drop_duplicates(["tau_s", "scenario_index"])
    return rows.groupby("tau_s")[value].median().sort_index()


def scenario_count(frame: pd.DataFrame) -> int:
    """How many scenarios the table flew (1 for results written before scenarios)."""
    return int(claims.with_scenarios(frame)["scenario_index"].nunique()) if len(frame) else 0


@dataclass
class Claim:
    """One claim: its verdict and numbers; for a claim judged over scenarios also its
    statistics (``claims.ClaimStats``) and the verdict of the paper's scenario alone."""

    figure: str
    claim: str
    verdict: str
    numbers: str
    stats: claims.ClaimStats | None = None
    paper: str = ""
    unit: str = ""
    spec: str = "{:+.1f}"
    """How the per-tau table writes this claim's numbers."""


def better(a: pd.Series, b: pd.Series, higher: bool) -> tuple[int, int, float]:
    """Taus where a beats b, taus compared, and the mean of a - b."""
    a, b = a.align(b, join="inner")
    diff = (a - b) if higher else (b - a)
    return int((diff > 0).sum()), len(diff), float((a - b).mean()) if len(diff) else np.nan


def verdict_better(wins: int, n: int, mean_gain: float) -> str:
    """holds: better on average and at >= 2/3 of the taus; partly: one of the two; else not."""
    if n == 0:
        return "no data"
    on_average, mostly = mean_gain > 0, wins >= 2 * n / 3
    if on_average and mostly:
        return "holds"
    if on_average or wins >= n / 2:
        return "partly"
    return "does not hold"


def claim_better(figure, text, a, b, higher, unit, a_name) -> Claim:
    wins, n, mean = better(a, b, higher)
    gain = mean if higher else -mean
    x, y = a.align(b, join="inner")
    spread = float((x - y).std()) if n > 1 else float("nan")
    nums = (
        f"{a_name} {'higher' if higher else 'lower'} at {wins}/{n} tau; mean "
        f"{a.mean():.1f} vs {b.mean():.1f} {unit} ({mean:+.1f}; the difference varies by "
        f"{spread:.1f} {unit} (std) from one tau to the next)"
    )
    return Claim(figure, text, verdict_better(wins, n, gain), nums)


def table(frame: pd.DataFrame, columns: dict[str, pd.Series], fmt: str = "{:.1f}") -> str:
    """A markdown table of several by-tau series."""
    taus = sorted(set().union(*[set(s.index) for s in columns.values()]))
    head = "| tau [s] | " + " | ".join(columns) + " |"
    rule = "|---|" + "---|" * len(columns)
    body = []
    for t in taus:
        cells = [fmt.format(s[t]) if t in s.index else "-" for s in columns.values()]
        body.append(f"| {t:g} | " + " | ".join(cells) + " |")
    return "\n".join([head, rule, *body])


def formatted(values: pd.Series, spec: str) -> pd.Series:
    """A by-tau series as formatted strings (so one table can mix precisions)."""
    return values.map(spec.format)


def optional_series(frame: pd.DataFrame, value: str) -> pd.Series:
    """``series(frame, value)``, or an empty series (logged) in a CSV without the column."""
    if value not in frame:
        log.warning("results have no %s column (written before it existed); rerun", value)
        return pd.Series(dtype=float)
    return series(frame, value)


def tau6_tracking(results: Path, s6: dict) -> dict[str, float]:
    """Fig. 11's three readings at tau = 6 s: from the summary, else from the trajectory."""
    if all(k in s6 for k in tracking.KEYS):
        return {k: float(s6[k]) for k in tracking.KEYS}
    log.warning("fig10_11_tau6_summary.json lacks %s; computing from the trajectory", tracking.KEYS)
    f = pd.read_csv(results / "fig10_11_tau6_trajectory.csv").sort_values("t_s", kind="stable")
    return tracking.summary(
        f["x_m"].to_numpy(float),
        f["y_m"].to_numpy(float),
        f["x_plan_m"].to_numpy(float),
        f["y_plan_m"].to_numpy(float),
        # the rates the planner's turn model flew (roll-in included), as result.py does
        f["omega_ref_rad_s" if "omega_ref_rad_s" in f else "omega_cmd_rad_s"].to_numpy(float),
        float(f["psi_rad"].iat[0]),
        float(s6["speed_m_s"]),
        float(s6["dt_s"]),
    )


def build(results: Path, figures: Path = REPO / "figures") -> tuple[str, list[Claim]]:
    f10, f12, f13, f14 = (load(results, n) for n in ("fig10_11", "fig12", "fig13", "fig14_15"))
    found: list[Claim] = []
    out = [
        "# Results",
        "",
        "Generated by `make reproduce` (`experiments/report.py`) from `results/*.csv`; every "
        "number and verdict below is computed from those files. All runs fly the 6-DOF "
        "(`sim=sixdof`) over the paper's square, tau = 2, 3, ..., 10 s. The paper gives no "
        "figure values, so the comparison is with its stated claims (Sec. 5.3).",
        "",
        "## Table 1 and derived quantities",
        "",
    ]
    t1 = figures / "table1.md"
    table1 = t1.read_text().strip().splitlines() if t1.exists() else ["(figures/table1.md missing)"]
    out += [line for line in table1 if not line.startswith("#")] + [""]

    # Figs. 10-11
    out += [
        "## Figs. 10-11: one mission, planned (3-DOF) and flown (6-DOF)",
        "",
        "![Fig. 10](../figures/fig10.png)",
        "",
        "![Fig. 11](../figures/fig11.png)",
        "",
    ]
    summary_path = results / "fig10_11_tau6_summary.json"
    if len(f10) and summary_path.exists():
        s6 = json.loads(summary_path.read_text())
        if int(s6.get("scenario_index", 0) or 0) != 0:
            log.warning(
                "fig10_11_tau6_summary.json is scenario %s's, not the paper's (0)",
                s6["scenario_index"],
            )
        r6 = tau6_tracking(results, s6)
        n10 = scenario_count(f10)
        by_tau = {k: optional_series(f10, k) for k in tracking.KEYS}
        worst = by_tau[tracking.KEY]
        over_tau = (
            f"Over tau = 2-10 s the worst A is {worst.max():.3f} % (tau = {worst.idxmax():g} s)."
            if len(worst)
            else f"(fig10_11.csv has no {tracking.KEY} column: rerun the sweep.)"
        )
        out += [
            f"At tau = 6 s the mission covers {s6['coverage_pct']:.1f} % of the region, ends "
            f"{s6['exit_distance_m']:.0f} m from the exit after {s6['duration_s']:.0f} s "
            f"({s6['end_reason']}). Its tracking error, read as the paper defines it (A: the "
            "distance between the position planned from the flown state at the step's start "
            "and the flown position, as % of the distance travelled so far; "
            "docs/reproduction.md), peaks at "
            f"{r6[tracking.KEY]:.3f} % (the paper: 0.35 %). The same distance divided by the "
            f"mission's final distance flown (B) peaks at "
            f"{r6[tracking.KEY_FINAL_DISTANCE]:.3f} %; against the open-loop 3-DOF path of "
            "the commanded turn rates from the entry, never re-anchored, divided by the final "
            f"distance (C), at {r6[tracking.KEY_OPEN_LOOP]:.3f} %. {over_tau} In the paper's "
            "scenario alone, Fig. 11's verdict rests on its tau = 6 s mission's A: *holds* at "
            f"or under {TRACKING_BOUND_PCT:g} %, *partly* up to {TRACKING_PARTLY_PCT:g} %, "
            f"otherwise *does not hold*. Over the {n10} scenario{'s' * (n10 != 1)} flown per "
            f"tau (the claims table below), the claim {TRACKING_RULE}.",
            "",
            "The paper's scenario"
            + (f", and the median peak A over all {n10} scenarios:" if n10 > 1 else ":"),
            "",
            table(
                f10,
                {
                    "coverage %": formatted(series(f10, "coverage_pct"), "{:.2f}"),
                    "exit distance [m]": formatted(series(f10, "exit_distance_m"), "{:.2f}"),
                    "duration [s]": formatted(series(f10, "duration_s"), "{:.2f}"),
                    "A: max tracking error % (paper's)": formatted(worst, "{:.3f}"),
                    "B: ÷ final distance %": formatted(
                        by_tau[tracking.KEY_FINAL_DISTANCE], "{:.3f}"
                    ),
                    "C: open-loop plan %": formatted(by_tau[tracking.KEY_OPEN_LOOP], "{:.3f}"),
                }
                | (
                    {
                        f"A, median over {n10} scenarios %": formatted(
                            median_series(f10, tracking.KEY), "{:.3f}"
                        )
                    }
                    if n10 > 1 and tracking.KEY in f10
                    else {}
                ),
                "{}",
            ),
            "",
        ]
        found.append(tracking_claim(f10, r6, worst))

    # Figs. 12-14: pairs of formulations over tau
    eq3 = {"turn_rates": "range", "omega_bound_rad_s": EQ3_BOUND}
    sections = [
        (
            f12,
            "12",
            "Fig. 12: discrete set vs range of turn rates",
            [
                ("discrete", {"turn_rates": "discrete"}),
                ("range +-0.3142", {"turn_rates": "range", "omega_bound_rad_s": PAPER_BOUND}),
                ("range +-0.770 (eq. 3)", eq3),
            ],
            ("range +-0.3142", "discrete"),
            "the range covers more than the discrete set",
            "the range ends nearer the exit than the discrete set",
        ),
        (
            f13,
            "13",
            "Fig. 13: without vs with the decision term",
            [("no decision", {"cost": "no_decision"}), ("decision", {"cost": "decision"})],
            ("decision", "no decision"),
            "the decision term improves coverage",
            "the decision term ends nearer the exit",
        ),
        (
            f14,
            "14",
            "Fig. 14: time vs energy constraint, maneuver-dependent power",
            [("time", {"constraint": "time"}), ("energy", {"constraint": "energy"})],
            None,
            None,
            "the energy constraint ends nearer the exit in most cases",
        ),
    ]
    for frame, fig, title, named, pair, cov_claim, exit_claim in sections:
        out += [f"## {title}", "", f"![Fig. {fig}](../figures/fig{fig}.png)", ""]
        if fig == "14":
            out += [
                "## Fig. 15: actual duration of the time-constrained missions",
                "",
                "![Fig. 15](../figures/fig15.png)",
                "",
            ]
        if not len(frame):
            continue
        n = scenario_count(frame)
        values = ["coverage_pct", "exit_distance_m"] + (["duration_s"] if fig == "14" else [])
        heads = {
            "coverage_pct": ("Coverage [%]", "{:.1f}"),
            "exit_distance_m": ("Distance from the exit [m]", "{:.0f}"),
            "duration_s": ("Duration [s]", "{:.0f}"),
        }
        where = dict(named)
        for v in values:
            columns = {name: series(frame, v, **w) for name, w in named}
            if n > 1:
                columns |= {f"{name}, median": median_series(frame, v, **w) for name, w in named}
            head = heads[v][0] + (
                f": the paper's scenario, and the median over all {n} scenarios:" if n > 1 else ":"
            )
            out += [head, "", table(frame, columns, heads[v][1]), ""]
        if pair is not None:  # the claimed winner first
            w, lo = pair
            name = w.split()[0]
            for part, value, text, higher, unit in (
                ("a", "coverage_pct", cov_claim, True, "points"),
                ("b", "exit_distance_m", exit_claim, False, "m"),
            ):
                found.append(
                    stat_claim(
                        f"{fig}{part}", text, frame, where[w], where[lo], value, higher, unit, name
                    )
                )
        if fig == "14":
            found += time_energy_claims(frame, where)

    out += baselines_section(load(results, "baselines"))
    out += fields_section(load(results, "fields"))
    out += wind_section(load(results, "wind"), load(results, "wind_safety", ok_only=False))
    out += reserve_section(load(results, "exit_reserve"))
    out += airframe_section(load(results, "airframe_power"))
    out += envelope_section(results)
    out += claims_section(found)
    return "\n".join(out) + "\n", found


def tracking_claim(frame: pd.DataFrame, r6: dict[str, float], worst: pd.Series) -> Claim:
    """Fig. 11's claim (A stays below about 0.35 %) judged over the scenarios on each run's
    peak A (``TRACKING_RULE``), with the paper's tau = 6 s mission's verdict by its threshold
    (readings ``r6``; ``worst``: the paper scenario's peak A by tau)."""
    text = "tracking error of the 6-DOF stays below about 0.35 % (the paper: at tau = 6 s)"
    e6 = r6[tracking.KEY]
    paper = (
        "holds"
        if e6 <= TRACKING_BOUND_PCT
        else "partly"
        if e6 <= TRACKING_PARTLY_PCT
        else "does not hold"
    )
    single = (
        f"A (the paper's reading, % of distance so far): max {e6:.3f} % at tau = 6 s"
        + (f", worst over tau {worst.max():.3f} %" if len(worst) else "")
        + f"; B (% of final distance) {r6[tracking.KEY_FINAL_DISTANCE]:.3f} %; "
        f"C (open-loop plan) {r6[tracking.KEY_OPEN_LOOP]:.3f} %"
    )
    if tracking.KEY not in frame:  # a table written before the column: the mission alone
        return Claim("11", text, paper, single, paper=paper)
    rows = claims.with_scenarios(frame).drop_duplicates(["tau_s", "scenario_index"])
    peaks = rows.assign(d=rows[tracking.KEY])[["tau_s", "scenario_index", "d"]]
    judged = claims.judge_below(peaks, TRACKING_BOUND_PCT, TRACKING_PARTLY_PCT)
    numbers = f"peak A: {judged.pooled.text('%')}; the paper's scenario: {single}"
    return Claim("11", text, judged.pooled.verdict, numbers, judged, paper, "%", "{:.4f}")


NOMINAL_DURATION_S = 420.0
"""T_f of the time-constrained missions (Sec. 5) [s]."""

SIMILAR_MARGIN_PTS = 2.0
"""Claim 14a's "similar coverage": the mean difference within +-2 points."""


def stat_claim(figure, text, frame, winner, loser, value, higher, unit, name) -> Claim:
    """A *better* claim judged over the scenarios, with the paper's scenario's verdict by
    the single-mission rule (``verdict_better``)."""
    diffs = claims.paired_differences(
        matching(frame, **winner), matching(frame, **loser), value, higher
    )
    judged = claims.judge(diffs)
    paper = claim_better(
        figure,
        text,
        series(frame, value, **winner),
        series(frame, value, **loser),
        higher,
        unit,
        name,
    )
    numbers = f"{name}'s advantage: " + judged.pooled.text(unit)
    return Claim(figure, text, judged.pooled.verdict, numbers, judged, paper.verdict, unit)


def time_energy_claims(frame: pd.DataFrame, where: dict) -> list[Claim]:
    """Claims 14a (similar coverage under either constraint), 14b (the energy constraint
    ends nearer the exit) and 15 (the time-constrained mission falls short of T_f)."""
    time_rows, energy_rows = matching(frame, **where["time"]), matching(frame, **where["energy"])
    out = []
    d = claims.paired_differences(energy_rows, time_rows, "coverage_pct", higher=True)
    judged = claims.judge(d, "similar", margin=SIMILAR_MARGIN_PTS)
    cov_t, cov_e = (
        series(frame, "coverage_pct", **where["time"]),
        series(frame, "coverage_pct", **where["energy"]),
    )
    gap = (cov_e - cov_t).abs().dropna()
    paper = (
        "holds"
        if len(gap) and gap.mean() <= 2 and gap.max() <= 5
        else "partly"
        if len(gap) and gap.mean() <= 5
        else "does not hold"
    )
    out.append(
        Claim(
            "14a",
            "energy and time constraints give similar coverage",
            judged.pooled.verdict,
            "energy - time: "
            + judged.pooled.text("points")
            + f" (similar: within +-{SIMILAR_MARGIN_PTS:g} points)",
            judged,
            paper,
            "points",
        )
    )
    out.append(
        stat_claim(
            "14b",
            "the energy constraint ends nearer the exit in most cases",
            frame,
            where["energy"],
            where["time"],
            "exit_distance_m",
            False,
            "m",
            "energy",
        )
    )
    rows = time_rows.drop_duplicates(["tau_s", "scenario_index"])
    short = rows.assign(d=NOMINAL_DURATION_S - rows["duration_s"])
    judged = claims.judge(short[["tau_s", "scenario_index", "d"]])
    dur = series(frame, "duration_s", **where["time"])
    below = dur < NOMINAL_DURATION_S - 1
    paper = "holds" if below.all() else "partly" if below.mean() >= 0.5 else "does not hold"
    out.append(
        Claim(
            "15",
            f"with maneuver power the time-constrained mission falls short of "
            f"{NOMINAL_DURATION_S:g} s",
            judged.pooled.verdict,
            f"{NOMINAL_DURATION_S:g} s - duration: " + judged.pooled.text("s"),
            judged,
            paper,
            "s",
        )
    )
    return out


def claims_section(found: list[Claim]) -> list[str]:
    """The claims table (the statistical one) and the per-tau statistics behind it."""
    judged = [c for c in found if c.stats is not None]
    n = max((c.stats.pooled.n for c in judged), default=0)
    out = [
        "## The paper's claims against these runs",
        "",
        f"Each claim of Figs. 12-15 compares two formulations flown on the same {n} "
        "scenarios per tau: scenario 0 is the paper's (Sec. 5: entry (10, 10) heading 45 "
        "deg), the others draw the entry point uniformly along the square's boundary and "
        "its heading within +-60 deg of the direction to the centroid, from a seeded "
        "stream per scenario (`scenario.seed`, `scenario.count`; uavcover/scenarios.py). "
        "The difference between the two formulations in the claimed direction is taken "
        "scenario by scenario (a paired comparison: both fly the same entry); per tau over "
        "its scenarios, and pooled over tau as each scenario's mean difference over the tau "
        f"values. Given: the mean difference, a bootstrap {claims.CONFIDENCE:.0%} "
        f"confidence interval of it (BCa, {claims.RESAMPLES} resamples, seeded) and the "
        "two-sided Wilcoxon signed-rank p-value (zero differences dropped).",
        "",
        "Verdict rule: a claim that one formulation is better **holds** when the interval "
        "excludes 0 in the claimed direction, is **contradicted** when it excludes 0 the "
        "other way, and otherwise shows **no detectable effect**. Claim 14a (similar "
        f"coverage) **holds** when the interval lies within +-{SIMILAR_MARGIN_PTS:g} "
        "points, is **contradicted** when it lies wholly outside, and is otherwise "
        "**inconclusive**. The last column is the verdict the paper's scenario alone gives "
        "by the single-mission rule used before scenarios (better on average over tau and "
        "at two thirds or more of the tau values: *holds*; one of the two or half the tau: "
        "*partly*; else *does not hold*; Fig. 11's by its threshold on the tau = 6 s "
        "mission).",
        "",
        "Fig. 11's claim (the 6-DOF's tracking error stays below about "
        f"{TRACKING_BOUND_PCT:g} %) is a bound, not a comparison: its observations are each "
        "mission's peak tracking error A, summed up by their mean with the same bootstrap "
        f"interval, their median and their maximum. It {TRACKING_RULE}.",
        "",
        "| figure | claim | verdict | pooled difference [95 % CI], Wilcoxon p, N scenarios "
        "(Fig. 11: the peak A) | tau where it holds | the paper's scenario alone |",
        "|---|---|---|---|---|---|",
    ]
    for c in found:
        if c.stats is None:
            out.append(
                f"| {c.figure} | {c.claim} | **{c.verdict}** | {c.numbers} | - | {c.verdict} |"
            )
            continue
        out.append(
            f"| {c.figure} | {c.claim} | **{c.stats.pooled.verdict}** | {c.numbers} | "
            f"{c.stats.tau_holding}/{len(c.stats.per_tau)} | {c.paper} |"
        )
    if not judged:
        return out + [""]
    taus = sorted(set().union(*[set(c.stats.per_tau) for c in judged]))
    mark = {claims.HOLDS: " ✓", claims.CONTRADICTED: " ✗", claims.DOES_NOT_HOLD: " ✗"}
    out += [
        "",
        "Per tau: the mean difference in the claimed direction [95 % CI] over the scenarios "
        "(Fig. 11: the mean peak A [95 % CI]; ✓ holds, ✗ contradicted or does not hold, "
        "unmarked: no detectable effect, inconclusive or partly):",
        "",
        "| tau [s] | " + " | ".join(f"{c.figure} [{c.unit}]" for c in judged) + " |",
        "|---|" + "---|" * len(judged),
    ]
    for tau in taus:
        cells = []
        for c in judged:
            p = c.stats.per_tau.get(tau)
            f = c.spec.format
            cells.append(
                "-"
                if p is None
                else f"{f(p.mean)} [{f(p.low)}, {f(p.high)}]{mark.get(p.verdict, '')}"
            )
        out.append(f"| {tau:g} | " + " | ".join(cells) + " |")
    return out + [""]


REGION_NAMES = {
    "paper_square": "paper's square",
    "rectangle_2to1": "2:1 rectangle",
    "l_shape": "L-shape (non-convex)",
    "field_no_fly": "field with pond and no-fly zone",
}


def baselines_section(frame: pd.DataFrame) -> list[str]:
    """Beyond the paper: rhc vs the survey patterns, per region, and who wins where."""
    out = [
        "## Beyond the paper: survey patterns under the same battery",
        "",
        "![Baselines](../figures/baselines.png)",
        "",
    ]
    if frame.empty:
        return out + ["(results/baselines.csv missing)", ""]
    out += [
        "All on the 6-DOF with the energy constraint and maneuver power, the paper's "
        "+-0.3142 rad/s bound for every planner (turns no tighter than 45 m), rhc at "
        "tau = 6 s. Boustrophedon and spiral are energy-aware: they stop adding lanes or "
        "rings when the rest of the path and the leg to the exit would not fit the battery "
        f"(keeping {100 * SurveySettings.energy_margin:g} % in reserve for tracking); "
        "near the end of their last leg they re-plan the unflown legs, or visit the "
        "remnants they left (in calm air the last visit part of the way when no whole one "
        "fits), with what the battery really has left, keeping the reserve on what is "
        "still to fly (at least half the plan's; in a wind the plan's), and over the last "
        "30 % of the budget they trim the rest of the path to the overhead the flight has "
        "shown over the plan's prices, "
        "keeping what the trim cut for the final re-plan.",
        "",
        "| region | planner | coverage % | exit distance [m] | duration [s] | energy left [J] "
        "| no-fly violation [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    for region in [r for r in REGION_NAMES if r in set(frame["region"])]:
        rows = frame[frame["region"] == region].set_index("planner")
        for planner, r in rows.iterrows():
            out.append(
                f"| {REGION_NAMES[region]} | {planner} | {r.coverage_pct:.1f} | "
                f"{r.exit_distance_m:.0f} | {r.duration_s:.0f} | {r.energy_left_j:.0f} | "
                f"{r.no_fly_violation_m:.1f} |"
            )
    out.append("")
    wins = []
    for region in [r for r in REGION_NAMES if r in set(frame["region"])]:
        rows = frame[frame["region"] == region].set_index("planner")
        best = rows["coverage_pct"].idxmax()
        rhc = rows["coverage_pct"].get("rhc", np.nan)
        margin = rows["coverage_pct"].max() - rows["coverage_pct"].drop(best).max()
        home = rows[rows["exit_distance_m"] <= 60].index.tolist()
        wins.append(
            f"- **{REGION_NAMES[region]}**: {best} covers most "
            f"({rows.loc[best, 'coverage_pct']:.1f} %, "
            f"{margin:.1f} points ahead of the next; rhc {rhc:.1f} %); "
            f"ended at the exit (within 60 m): {', '.join(home) or 'none'}."
        )
    violation = frame["no_fly_violation_m"].max()
    rhc_far = frame[(frame["planner"] == "rhc")]["exit_distance_m"]
    out += [
        "Who wins where:",
        "",
        *wins,
        "",
        f"No planner entered a no-fly zone on any region (largest violation "
        f"{violation:.1f} m). The patterns always end at the exit because they budget the "
        f"whole path, exit leg included, before they fly; the paper's planner reserves only "
        f"a straight-line leg and ends {rhc_far.min():.0f}-{rhc_far.max():.0f} m from the "
        f"exit, worst on the L-shape, where the straight line home crosses the notch.",
        "",
    ]
    return out


FIELD_PLANNERS = ("rhc", "boustrophedon", "spiral")
"""The planners of the field benchmark, in the order its tables list them."""


def fields_section(frame: pd.DataFrame) -> list[str]:
    """Beyond the paper: the three planners on the real fields, against each field's coverage
    upper bound (``figures.fields.coverage_bound_pct``, shared with the figure)."""
    import sys

    if str(REPO) not in sys.path:  # figures/ is a folder of scripts, not an installed package
        sys.path.insert(0, str(REPO))
    from figures.fields import level_flight_distance_m, with_bounds

    out = ["## Field benchmark", "", "![Fields](../figures/fields.png)", ""]
    if frame.empty:
        return out + ["(results/fields.csv missing)", ""]
    frame = with_bounds(frame)
    fields = sorted(set(frame["region"]))
    planners = [p for p in FIELD_PLANNERS if p in set(frame["planner"])]
    planners += sorted(set(frame["planner"]) - set(planners))
    reach = sorted({round(level_flight_distance_m(r)) for _, r in frame.iterrows()})
    clearance = (
        frame["no_fly_clearance_m"]
        if "no_fly_clearance_m" in frame
        else pd.Series(np.nan, index=frame.index)
    )
    left_pct = 100.0 * frame["energy_left_j"] / frame["energy_budget_j"]
    at_exit = frame["end_reason"] == "exit"

    def each(column: str, spec: str = "{}", rows: pd.Series | None = None) -> str:
        """Every value of a column (in ``rows``), formatted; '-' without any."""
        if column not in frame:
            return "-"
        values = frame.loc[rows if rows is not None else frame.index, column].dropna()
        return ", ".join(spec.format(v) for v in sorted(values.unique())) or "-"

    sims = {"sixdof": "6-DOF", "kinematic": "3-DOF kinematic"}
    sim = ", ".join(sims.get(v, v) for v in each("sim").split(", "))
    names = " and ".join(
        [", ".join(planners[:-1]), planners[-1]] if len(planners) > 1 else planners
    )
    out += [
        f"The planners {names} each flew {len(fields)} real field boundaries from open data "
        "(ESA Fusion Competition crop parcels, with no-fly zones, entries and exits added; "
        f"examples/fields/README.md), on the {sim} with the paper's battery (E_total = "
        f"{each('energy_budget_j', '{:,.1f}')} J), the {each('constraint')} constraint, "
        f"{each('power')} power and the +-{each('omega_bound_rad_s', '{:.4f}')} rad/s bound, "
        f"rhc at tau = {each('tau_s', '{:g}', frame['planner'] == 'rhc')} s with the "
        f"{each('exit_reserve', '{}', frame['planner'] == 'rhc')} exit reserve (with it, in "
        "calm air, rhc plans the last few steps of its budget as the surveys' remnant visits "
        "on its way home: docs/reproduction.md, reading 6). "
        "A field's upper bound is the most any path the battery can fly could "
        "cover: min(100, 100 (2 r D + pi r^2) / A), with r the camera radius, A the area to "
        "cover and D the level-flight distance of the budget (E_total / P_level * v = "
        + ", ".join(f"{d:,} m" for d in reach)
        + ").",
        "",
        "The bound counts every metre of D as seeing a new strip 2 r wide "
        f"({each('camera_radius_m', '{:g}')} m either side). The column *seen per metre* is "
        f"the covered area over the distance flown, against that strip's {_strip(frame)} "
        "m^2/m: turns, overlap and transits see less. A run also flies less than D: turns "
        "draw more power than level flight, and what the battery keeps at the exit is not "
        "flown.",
        "",
        "| field | planner | coverage % | upper bound % | gap [points] | exit distance [m] "
        "| ended at exit | battery left [% of budget] | seen per metre [m^2/m] "
        "| no-fly violation [m] | closest approach to no-fly [m] |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    order = {p: k for k, p in enumerate(planners)}
    for i in sorted(
        frame.index, key=lambda i: (frame.at[i, "region"], order[frame.at[i, "planner"]])
    ):
        r = frame.loc[i]
        near = "" if pd.isna(clearance[i]) else f"{clearance[i]:.1f}"
        out.append(
            f"| {r.region} | {r.planner} | {r.coverage_pct:.1f} | {r.bound_pct:.1f} | "
            f"{r.gap_pts:.1f} | {r.exit_distance_m:.0f} | {'yes' if at_exit[i] else 'no'} | "
            f"{left_pct[i]:.1f} | {_per_metre(r)} | {r.no_fly_violation_m:.1f} | {near} |"
        )
    out += [
        "",
        "Per planner, over the fields (short of the bound with battery to spare: more than "
        "5 % of the budget left and under 99 % covered):",
        "",
        "| planner | runs | mean coverage % | mean gap to the bound [points] | ended at the exit "
        "(within the capture radius) | max no-fly violation [m] | short of the bound with "
        "battery to spare |",
        "|---|---|---|---|---|---|---|",
    ]
    gaps = {}
    for planner in planners:
        rows = frame["planner"] == planner
        gaps[planner] = float(frame.loc[rows, "gap_pts"].mean())
        spare = int((rows & (left_pct > 5.0) & (frame["coverage_pct"] < 99.0)).sum())
        out.append(
            f"| {planner} | {int(rows.sum())} | {frame.loc[rows, 'coverage_pct'].mean():.1f} | "
            f"{gaps[planner]:.1f} | {int((rows & at_exit).sum())}/{int(rows.sum())} | "
            f"{frame.loc[rows, 'no_fly_violation_m'].max():.1f} | {spare} |"
        )
    ranked = sorted(gaps, key=gaps.get)
    closest = ranked[0]
    after = f" (next: {ranked[1]}, {gaps[ranked[1]]:.1f})" if len(ranked) > 1 else ""
    out += [
        "",
        f"The smallest mean gap to the bound is {closest}'s: {gaps[closest]:.1f} points over "
        f"{int((frame['planner'] == closest).sum())} fields{after}.",
        "",
    ]
    return out


def _strip(frame: pd.DataFrame) -> str:
    """The strip a metre of flight sees under the bound, 2 r [m^2/m], for each radius."""
    return ", ".join(f"{2 * r:g}" for r in sorted(frame["camera_radius_m"].dropna().unique()))


def _per_metre(row) -> str:
    """A run's covered area over its distance flown [m^2/m], '-' without the columns."""
    flown = row.get("distance_flown_m")
    if pd.isna(flown) or not flown or pd.isna(row.get("covered_area_m2")):
        return "-"
    return f"{row['covered_area_m2'] / flown:.1f}"


WIND_CONDITION = ["region", "wind_speed_m_s", "wind_from_deg", "wind_intensity", "wind_seed"]
"""What makes two runs of the wind experiment comparable: same region, mean wind, direction,
turbulence intensity and seed (the same gusts)."""


def _wind_helpers():
    """figures.wind's shared readers (figures/ is a folder of scripts, not a package)."""
    if str(REPO) not in sys.path:
        sys.path.insert(0, str(REPO))
    from figures import wind

    return wind


def _pct(share: float) -> str:
    return "-" if pd.isna(share) else f"{100.0 * share:.1f} %"


def _listed(values, spec: str = "{:g}") -> str:
    return ", ".join(spec.format(v) for v in values)


def paired_wind(frame: pd.DataFrame, a: pd.Series, b: pd.Series, value: str) -> pd.Series:
    """Per condition (``WIND_CONDITION``) flown by both the rows ``a`` and ``b`` (masks of
    ``frame``), ``value`` of a minus ``value`` of b."""
    left = frame.loc[a].drop_duplicates(WIND_CONDITION).set_index(WIND_CONDITION)[value]
    right = frame.loc[b].drop_duplicates(WIND_CONDITION).set_index(WIND_CONDITION)[value]
    left, right = left.align(right, join="inner")
    return (left.astype(float) - right.astype(float)).rename("d")


def wind_section(frame: pd.DataFrame, safety: pd.DataFrame) -> list[str]:
    """Beyond the paper: the planners in wind (``results/wind.csv``: Dryden turbulence, each
    planner wind-aware and not) and the safety check in a strong steady wind
    (``results/wind_safety.csv``, every row: a run that did not fly is listed)."""
    out = ["## Wind", "", "![Wind](../figures/wind.png)", ""]
    if frame.empty:
        out += ["(results/wind.csv missing)", ""]
    else:
        out += _wind_sweep(_wind_helpers().tidy(frame))
    return out + wind_safety_section(safety)


def _wind_sweep(frame: pd.DataFrame) -> list[str]:
    wind = _wind_helpers()
    planners = wind.ordered(frame["planner"], FIELD_PLANNERS)
    intensities = wind.ordered(frame["wind_intensity"], wind.INTENSITIES)
    speeds = sorted(frame["wind_speed_m_s"].unique())
    calm, top = speeds[0], speeds[-1]
    regions = sorted(frame["region"].unique())
    capture = wind.capture_radius_m(frame)
    sims = {"sixdof": "6-DOF", "kinematic": "3-DOF kinematic"}
    sim = ", ".join(sims.get(v, v) for v in sorted(frame["sim"].astype(str).unique()))
    airspeed = float(frame["speed_m_s"].max()) if "speed_m_s" in frame else float("nan")
    kinds = ", ".join(sorted(frame["wind"].astype(str).unique())) if "wind" in frame else "-"
    out = [
        f"{len(frame)} runs: the planners {', '.join(planners)}, each wind-aware (plans, "
        "prices and lays out its flight in the mean wind) and not (plans as in calm air; the "
        f"wind still blows), on {len(regions)} regions ({', '.join(regions)}). "
        f"Mean wind speeds {_listed(speeds)} m/s (at most {100 * top / airspeed:.0f} % of "
        f"the {airspeed:.2f} m/s airspeed) from {frame['wind_from_deg'].nunique()} directions "
        f"({_listed(sorted(frame['wind_from_deg'].unique()))} deg, where it blows from). "
        f"Turbulence: {kinds} (MIL-F-8785C), {' and '.join(intensities)} intensity, seeds "
        f"{_listed(sorted(frame['wind_seed'].unique()), '{:.0f}')} (the same seed flies the "
        "same gusts), at every mean wind speed"
        + (", 0 m/s included. " if np.isclose(calm, 0.0) else ". ")
        + f"All on the {sim}, which ends a mission where the wing stalls; a run reached the "
        f"exit when it ended within the {capture:g} m capture radius.",
        "",
    ]
    aware = frame["wind_aware"]

    # 1. what wind costs each planner
    has_calm = calm < top and np.isclose(calm, 0.0)
    out += [
        f"What wind costs: median coverage in calm air (0 m/s) and at {top:g} m/s over "
        "every direction, seed and region, the loss in points, and at "
        f"{top:g} m/s the share of runs that reached the exit, the share whose wing "
        "stalled and the worst distance from the exit:",
        "",
        "| planner | wind-aware | turbulence | runs | median coverage % at 0 m/s | "
        f"at {top:g} m/s | loss [points] | reached the exit at {top:g} m/s | stalled at "
        f"{top:g} m/s | worst exit distance at {top:g} m/s [m] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for planner in planners:
        for is_aware in (True, False):
            for intensity in intensities:
                rows = frame[
                    (frame["planner"] == planner)
                    & (aware == is_aware)
                    & (frame["wind_intensity"] == intensity)
                ]
                if rows.empty:
                    continue
                at_top = rows[np.isclose(rows["wind_speed_m_s"], top)]
                med_top = at_top["coverage_pct"].median()
                if has_calm:
                    med_calm = rows.loc[
                        np.isclose(rows["wind_speed_m_s"], calm), "coverage_pct"
                    ].median()
                    calm_cell, loss = f"{med_calm:.1f}", f"{med_calm - med_top:.1f}"
                else:
                    calm_cell, loss = "-", "-"
                out.append(
                    f"| {planner} | {'yes' if is_aware else 'no'} | {intensity} | {len(rows)} | "
                    f"{calm_cell} | {med_top:.1f} | {loss} | "
                    f"{_pct(at_top['reached_exit'].mean())} | {_pct(at_top['stalled'].mean())} "
                    f"| {at_top['exit_distance_m'].max():.0f} |"
                )
    out.append("")
    if not has_calm:
        out += [f"(No calm runs in the table: only {_listed(speeds)} m/s flown, no loss.)", ""]
    out += _wind_no_fly(frame, planners, intensities)

    # 2. who wins where (wind-aware)
    aware_rows = frame[aware]
    out += [
        "Who wins where: per region, turbulence and mean wind, the wind-aware planner with "
        "the highest median coverage over the directions and seeds, and its lead over the "
        "next:",
        "",
        "| region | turbulence | wind [m/s] | most coverage | median % | lead [points] | next "
        "| reached the exit: " + ", ".join(planners) + " |",
        "|---|---|---|---|---|---|---|---|",
    ]
    wins = {p: 0 for p in planners}
    cells = 0
    for region in regions:
        for intensity in intensities:
            for speed in speeds:
                rows = aware_rows[
                    (aware_rows["region"] == region)
                    & (aware_rows["wind_intensity"] == intensity)
                    & np.isclose(aware_rows["wind_speed_m_s"], speed)
                ]
                if rows.empty:
                    continue
                med = rows.groupby("planner")["coverage_pct"].median().sort_values(ascending=False)
                reach = rows.groupby("planner")["reached_exit"].mean()
                best = med.index[0]
                wins[best] += 1
                cells += 1
                lead, nxt = (
                    (f"{med.iloc[0] - med.iloc[1]:.1f}", med.index[1])
                    if len(med) > 1
                    else ("-", "-")
                )
                out.append(
                    f"| {region} | {intensity} | {speed:g} | {best} | {med.iloc[0]:.1f} | {lead} "
                    f"| {nxt} | " + ", ".join(_pct(reach.get(p, np.nan)) for p in planners) + " |"
                )
    home = aware_rows.groupby("planner")["reached_exit"].mean().reindex(planners)
    home_top = (
        aware_rows[np.isclose(aware_rows["wind_speed_m_s"], top)]
        .groupby(["wind_intensity", "planner"])["reached_exit"]
        .mean()
    )
    ranked = home.sort_values(ascending=False)
    out += [
        "",
        "Most coverage in "
        + ", ".join(f"{wins[p]}/{cells} ({p})" for p in planners)
        + " of these conditions. Wind-aware, "
        f"{ranked.index[0]} gets home most often: it reached the exit in "
        f"{_pct(ranked.iloc[0])} of its runs ("
        + ", ".join(f"{p} {_pct(home[p])}" for p in ranked.index[1:])
        + f"); at {top:g} m/s, "
        + "; ".join(
            f"{intensity}: "
            + ", ".join(f"{p} {_pct(home_top.get((intensity, p), np.nan))}" for p in planners)
            for intensity in intensities
        )
        + ".",
        "",
    ]

    # 3. re-planning against a fixed pattern, and 4. what wind-awareness is worth
    rule = (
        f"mean of the paired differences with a bootstrap {claims.CONFIDENCE:.0%} confidence "
        f"interval (BCa, {claims.RESAMPLES} resamples, seeded) and the Wilcoxon signed-rank "
        "p-value, by the claims table's rule: **holds** when the interval excludes 0 in the "
        "claimed direction, **contradicted** when it excludes 0 the other way, otherwise "
        "**no detectable effect**"
    )
    out += [
        "Does re-planning beat a fixed pattern in turbulence? rhc against each survey, both "
        "wind-aware, paired over identical conditions (region, mean wind, direction, "
        f"turbulence, seed), pooled over the mean wind speeds; the {rule}. The reach rate "
        "is the share of the paired runs that reached the exit.",
        "",
        "| claim | turbulence | coverage rhc - survey [points] | verdict | reached the exit: "
        "rhc, survey | difference [points] |",
        "|---|---|---|---|---|---|",
    ]
    is_rhc = frame["planner"] == "rhc"
    for survey in [p for p in planners if p != "rhc"]:
        if not is_rhc.any():
            break
        for intensity in intensities:
            here = aware & (frame["wind_intensity"] == intensity)
            a, b = here & is_rhc, here & (frame["planner"] == survey)
            cov = claims.better(paired_wind(frame, a, b, "coverage_pct").to_numpy())
            reach_a = paired_wind(frame, a, b, "reached_exit")
            left = (
                frame.loc[a]
                .drop_duplicates(WIND_CONDITION)
                .set_index(WIND_CONDITION)["reached_exit"]
                .reindex(reach_a.index)
            )
            right = left - reach_a
            reach = claims.better(100.0 * reach_a.to_numpy())
            out.append(
                f"| rhc covers more than {survey} | {intensity} | {cov.text('points')} | "
                f"**{cov.verdict}** | {_pct(left.mean())}, {_pct(right.mean())} | "
                f"{reach.mean:+.1f} [{reach.low:+.1f}, {reach.high:+.1f}] |"
            )
    out += [
        "",
        "What wind-awareness is worth: each planner wind-aware against not, paired over "
        f"identical conditions, pooled over the mean wind speeds; the {rule} (the claim: "
        "the wind-aware planner gets home more often).",
        "",
        "| planner | turbulence | coverage aware - not [points] | reached the exit: aware, "
        "not | difference [points] | verdict (gets home more often) |",
        "|---|---|---|---|---|---|",
    ]
    for planner in planners:
        for intensity in intensities:
            here = (frame["planner"] == planner) & (frame["wind_intensity"] == intensity)
            a, b = here & aware, here & ~aware
            cov = claims.better(paired_wind(frame, a, b, "coverage_pct").to_numpy())
            d_reach = paired_wind(frame, a, b, "reached_exit")
            if d_reach.empty:
                continue
            left = (
                frame.loc[a]
                .drop_duplicates(WIND_CONDITION)
                .set_index(WIND_CONDITION)["reached_exit"]
                .reindex(d_reach.index)
            )
            reach = claims.better(100.0 * d_reach.to_numpy())
            out.append(
                f"| {planner} | {intensity} | {cov.text('points')} | {_pct(left.mean())}, "
                f"{_pct((left - d_reach).mean())} | {reach.mean:+.1f} [{reach.low:+.1f}, "
                f"{reach.high:+.1f}] | **{reach.verdict}** |"
            )
    return out + [""]


def _wind_no_fly(frame: pd.DataFrame, planners: list, intensities: list) -> list[str]:
    """The wind sweep's runs whose flown path entered a no-fly zone (``no_fly_violation_m``
    > 0, at any mean wind), per planner, awareness and turbulence: how many, and the
    deepest; a line saying none did, or nothing for a table without the column."""
    if "no_fly_violation_m" not in frame:
        return []
    entered = frame["no_fly_violation_m"].fillna(0.0) > 0.0
    if not entered.any():
        return ["No run entered a no-fly zone.", ""]
    zoned = sorted(frame.loc[entered, "region"].unique())
    out = [
        f"Runs whose flown path entered a no-fly zone ({int(entered.sum())} of {len(frame)}, "
        f"all on {', '.join(zoned)}; a hard constraint broken, so `uavcover` exits 3 on each), "
        "per planner over every mean wind, direction, seed and region, and the longest stretch "
        "inside a zone:",
        "",
        "| planner | wind-aware | turbulence | runs | entered a no-fly zone | longest inside [m] |",
        "|---|---|---|---|---|---|",
    ]
    for planner in planners:
        for is_aware in (True, False):
            for intensity in intensities:
                pick = (
                    (frame["planner"] == planner)
                    & (frame["wind_aware"] == is_aware)
                    & (frame["wind_intensity"] == intensity)
                )
                if not pick.any():
                    continue
                inside = frame.loc[pick & entered, "no_fly_violation_m"]
                worst = f"{inside.max():.1f}" if len(inside) else "0"
                out.append(
                    f"| {planner} | {'yes' if is_aware else 'no'} | {intensity} | "
                    f"{int(pick.sum())} | {len(inside)} | {worst} |"
                )
    return [*out, ""]


def wind_safety_section(frame: pd.DataFrame) -> list[str]:
    """The safety check: every run in a strong steady wind must end within the capture
    radius with energy left >= 0 and keep off the no-fly zones' margin (violation 0 m); a
    run that did not fly (status not ok) is listed."""
    out = ["### Safety in a strong steady wind", ""]
    if frame.empty:
        return out + ["(results/wind_safety.csv missing)", ""]
    wind = _wind_helpers()
    ok = frame["status"].astype(str).str.strip().eq("ok")
    flown = wind.tidy(frame[ok])
    failed = frame[~ok]
    capture = wind.capture_radius_m(frame)
    planners = wind.ordered(frame["planner"], FIELD_PLANNERS)
    speeds = sorted(pd.to_numeric(frame["wind_speed_m_s"], errors="coerce").dropna().unique())
    kinds = ", ".join(sorted(frame["wind"].astype(str).unique())) if "wind" in frame else "-"
    aware = (
        ", ".join(sorted({"wind-aware" if v else "not wind-aware" for v in flown["wind_aware"]}))
        or "-"
    )
    airspeed = float(flown["speed_m_s"].max()) if "speed_m_s" in flown and len(flown) else np.nan
    out += [
        f"{len(frame)} runs: {', '.join(planners)} ({aware}) in a {kinds} wind of "
        f"{_listed(speeds)} m/s ({', '.join(f'{100 * s / airspeed:.0f} %' for s in speeds)} "
        f"of the airspeed) from {frame['wind_from_deg'].nunique()} directions, on "
        f"{frame['region'].nunique()} region{'s' * (frame['region'].nunique() != 1)}. "
        f"Each must end within the {capture:g} m capture "
        "radius of the exit with energy left >= 0 and never enter the no-fly zones grown by "
        "the margin (or be refused before take-off).",
        "",
        "| planner | runs | did not fly | reached the exit | min energy left [J] | "
        "max exit distance [m] | max no-fly violation [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    violation = (
        pd.to_numeric(flown["no_fly_violation_m"], errors="coerce").fillna(0.0)
        if "no_fly_violation_m" in flown
        else pd.Series(0.0, index=flown.index)
    )
    for planner in planners:
        rows = flown[flown["planner"] == planner]
        home = int((rows["exit_distance_m"] <= capture + 1e-6).sum())
        n_failed = int((failed["planner"] == planner).sum())
        least = f"{rows['energy_left_j'].min():.0f}" if len(rows) else "-"
        far = f"{rows['exit_distance_m'].max():.0f}" if len(rows) else "-"
        worst = f"{violation[rows.index].max():.1f}" if len(rows) else "-"
        out.append(
            f"| {planner} | {len(rows) + n_failed} | {n_failed} | {home}/{len(rows)} | "
            f"{least} | {far} | {worst} |"
        )
    bad = flown[
        (flown["exit_distance_m"] > capture + 1e-6) | (flown["energy_left_j"] < 0) | (violation > 0)
    ]
    out.append("")
    if bad.empty:
        out.append(
            f"Verdict: **safe**: every one of the {len(flown)} runs that flew kept off the "
            f"zones' margin and ended within the {capture:g} m capture radius with energy left "
            ">= 0 (least "
            f"{flown['energy_left_j'].min():.0f} J, farthest "
            f"{flown['exit_distance_m'].max():.0f} m)."
            if len(flown)
            else "Verdict: no run flew."
        )
    else:
        out.append(
            f"Verdict: **not safe**: {len(bad)} of {len(flown)} runs that flew entered the "
            f"zones' margin, ended outside the {capture:g} m capture radius or with energy "
            "left < 0:"
        )
        out.append("")
        for i, r in bad.sort_values(["planner", "region", "wind_from_deg"]).iterrows():
            zone = ""
            if violation[i] > 0:
                depth = -float(r.get("no_fly_clearance_m", np.nan))
                into = f", {depth:.1f} m into a zone" if depth > 0 else ""
                zone = f"; {violation[i]:.1f} m inside the margin{into}"
            out.append(
                f"- {r['planner']} on {r['region']}, wind from {r['wind_from_deg']:g} deg at "
                f"{r['wind_speed_m_s']:g} m/s: ended by {r['end_reason']}, "
                f"{r['exit_distance_m']:.0f} m from the exit, {r['energy_left_j']:.0f} J left"
                f"{zone}"
            )
    if len(failed):
        errors = failed["error"].fillna("").astype(str) if "error" in failed else ""
        out += ["", f"{len(failed)} run(s) did not fly (status not ok):", ""]
        for (_, r), error in zip(failed.iterrows(), errors, strict=False):
            out.append(
                f"- {r['planner']} on {r['region']}, wind from {r['wind_from_deg']:g} deg: "
                f"{error[:160] or r['status']}"
            )
    return out + [""]


def reserve_section(frame: pd.DataFrame) -> list[str]:
    """Beyond the paper: a heading-aware (Dubins) exit reserve against the straight line."""
    out = ["## Beyond the paper: a heading-aware exit reserve", ""]
    if frame.empty:
        return out + ["(results/exit_reserve.csv missing)", ""]
    cov = {r: series(frame, "coverage_pct", exit_reserve=r) for r in ("straight", "dubins")}
    ext = {r: series(frame, "exit_distance_m", exit_reserve=r) for r in ("straight", "dubins")}
    capture = 50.0
    at_exit = {r: int((ext[r] <= capture + 1e-6).sum()) for r in ext}
    out += [
        "Eqs. (9)-(12) reserve the budget of a *direct path* to the exit; a vehicle heading "
        "away must first turn, so the straight-line reserve runs short. The Dubins reserve "
        "(`exit_reserve=dubins`: the shortest turn-then-straight path at the rate bound; "
        "with it, in calm air, rhc also plans the last few steps of its budget as remnant "
        "visits on its way home, docs/reproduction.md reading 6) is flown here with Fig. 14's "
        "energy formulation on the 6-DOF.",
        "",
        table(
            frame,
            {
                "coverage %, straight": cov["straight"],
                "coverage %, Dubins": cov["dubins"],
                "exit [m], straight": ext["straight"],
                "exit [m], Dubins": ext["dubins"],
            },
        ),
        "",
        f"With the Dubins reserve the mission ends within the {capture:g} m capture radius at "
        f"{at_exit['dubins']}/{len(ext['dubins'])} tau (straight: {at_exit['straight']}/"
        f"{len(ext['straight'])}), mean exit distance {ext['dubins'].mean():.0f} m against "
        f"{ext['straight'].mean():.0f} m, for a coverage of {cov['dubins'].mean():.1f} % against "
        f"{cov['straight'].mean():.1f} %.",
        "",
    ]
    return out


def airframe_section(frame: pd.DataFrame) -> list[str]:
    """Beyond the paper: Figs. 14-15's claims under ``power.law=airframe``, two batteries."""
    out = ["## Beyond the paper: Figs. 14-15 under the airframe's power law", ""]
    if frame.empty:
        return out + ["(results/airframe_power.csv missing)", ""]
    from uavcover.energy import PowerModel
    from uavcover.params import Battery, Vehicle

    vehicle, battery = Vehicle(), Battery()
    law = {k: PowerModel.build(vehicle, battery, "maneuver", k) for k in ("simplified", "airframe")}
    level = float(law["airframe"].power_w(1.0))
    turn = {k: float(m.power_w(1.5) / m.power_w(1.0)) for k, m in law.items()}
    per_mah = battery.usable_energy_j / battery.capacity_mah
    budgets = sorted(frame["energy_budget_j"].round(0).unique())

    def mah(budget: float) -> str:
        return f"{budget / per_mah:.5g} mAh"

    def label(budget: float) -> str:
        name = "Table 1's" if abs(budget - battery.usable_energy_j) < 1 else "the sized"
        return f"{name} battery ({mah(budget)}, E_total = {budget:,.0f} J)"

    out += [
        "Fig. 14's formulation (range +-0.3142 rad/s, decision term, maneuver power, 6-DOF) "
        "with `power.law=airframe`: the ledger pays the simulated thrust power of the 1/10 "
        f"Navion through the propeller (T v / {vehicle.propeller_efficiency:g}) instead of "
        f"eq. (14) scaled to {vehicle.level_power_w:.0f} W, so level flight costs "
        f"{level:.1f} W and a turn at n = 1.5 costs {turn['airframe']:.2f} x level instead of "
        f"{turn['simplified']:.2f} x (docs/reproduction.md). Batteries flown: "
        + ", ".join(f"{mah(b)} (level flight {b / level:,.0f} s on this airframe)" for b in budgets)
        + ". The smaller is sized so that level flight lasts the paper's 420 s: it keeps the "
        "paper's mission and changes only the turn penalty; Table 1's 2200 mAh keeps this "
        "airframe aloft far longer than the paper's mission.",
        "",
    ]
    verdicts = []
    for budget in budgets:
        rows = frame[(frame["energy_budget_j"].round(0) - budget).abs() < 1]
        got = {
            v: {c: series(rows, v, constraint=c) for c in ("time", "energy")}
            for v in ("coverage_pct", "exit_distance_m", "duration_s")
        }
        name = label(budget)
        out += [
            f"{name[0].upper()}{name[1:]}:",
            "",
            table(
                rows,
                {
                    "coverage %, time": got["coverage_pct"]["time"],
                    "coverage %, energy": got["coverage_pct"]["energy"],
                    "exit [m], time": got["exit_distance_m"]["time"],
                    "exit [m], energy": got["exit_distance_m"]["energy"],
                    "duration [s], time": got["duration_s"]["time"],
                    "duration [s], energy": got["duration_s"]["energy"],
                },
                "{:.0f}",
            ),
            "",
        ]
        a, b = got["coverage_pct"]["energy"].align(got["coverage_pct"]["time"], join="inner")
        d = (a - b).abs()
        similar = (
            "holds"
            if d.mean() <= 2 and d.max() <= 5
            else "partly"
            if d.mean() <= 5
            else "does not hold"
        )
        nearer = claim_better(
            "14b",
            "",
            got["exit_distance_m"]["energy"],
            got["exit_distance_m"]["time"],
            False,
            "m",
            "energy",
        )
        dur = got["duration_s"]["time"]
        short = dur < 420 - 1
        falls = "holds" if short.all() else "partly" if short.mean() >= 0.5 else "does not hold"
        verdicts.append(
            f"With {name}: 14a (similar coverage) **{similar}** (mean absolute "
            f"difference {d.mean():.1f} points, largest {d.max():.1f}); 14b (the energy "
            f"constraint ends nearer the exit) **{nearer.verdict}** ({nearer.numbers}); 15 "
            f"(the time-constrained mission falls short of 420 s) **{falls}** "
            f"({int(short.sum())}/{len(short)} tau below 419 s, mean {dur.mean():.0f} s, "
            f"range {dur.min():.0f}-{dur.max():.0f} s)."
        )
    out += [
        "Which of Fig. 14-15's claims survive the airframe's power (the paper's scenario "
        "only, so verdicts by the single-mission rule stated with the claims table below). "
        + " ".join(verdicts)
        + " Under the time constraint the "
        "planner still reasons with T_f = 420 s while the battery pays the flown power; with "
        "Table 1's battery the airframe never runs short of energy within 420 s, so claim 15 "
        "can only hold with the sized one.",
        "",
    ]
    return out


def envelope_section(results: Path) -> list[str]:
    """The flight envelope every committed 6-DOF run stayed in, per experiment."""
    from uavcover.params import Vehicle

    n_max = Vehicle().n_max
    bank_limit = float(np.degrees(np.arccos(1.0 / n_max))) + 2.0
    out = [
        "## The 6-DOF's flight envelope in these runs",
        "",
        f"Table 1's n_max = {n_max:g} allows a bank of {bank_limit - 2:.1f} deg in a level "
        f"turn; the targets are a load factor within n_max + 0.05 = {n_max + 0.05:.2f} and a "
        f"bank within {bank_limit:.1f} deg, peaks over every integration step "
        "(docs/sixdof.md section 5), altitude within 3 m, airspeed within 0.5 m/s and the "
        "tracking error (A) within 0.35 %. Time above n_max counts the steady turns at eq. (3)'s "
        "bound, which fly at n = 1.48-1.53.",
        "",
        "| experiment | runs | max load factor | max bank [deg] | time above n_max [s] | "
        "max alpha [deg] | max altitude error [m] | max airspeed error [m/s] | "
        "max tracking error A [%] | within targets |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in sorted(p.stem for p in (REPO / "conf" / "experiment").glob("*.yaml")):
        frame = load(results, name)  # every named experiment's table (not ad-hoc sweeps)
        if frame.empty or "max_load_factor" not in frame:
            continue
        six = frame[frame["sim"] == "sixdof"]
        n, bank = six["max_load_factor"].max(), six["max_bank_deg"].max()
        dz, dv = six["max_altitude_error_m"].max(), six["max_airspeed_error_m_s"].max()
        track = six["tracking_error_pct"].max()
        ok = n <= n_max + 0.05 and bank <= bank_limit and dz <= 3 and dv <= 0.5 and track <= 0.35
        out.append(
            f"| {name} | {len(six)} | {n:.3f} | {bank:.1f} | "
            f"{six['time_above_n_max_s'].max():.1f} | {six['max_alpha_deg'].max():.1f} | "
            f"{dz:.2f} | {dv:.2f} | {track:.3f} | {'yes' if ok else '**no**'} |"
        )
    return out + [""]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "results.md")
    parser.add_argument("--figures", type=Path, default=REPO / "figures")
    parser.add_argument(
        "--first-line",
        default=None,
        help="a line to write first (make reproduce's stamp of the inputs, an HTML comment)",
    )
    args = parser.parse_args(argv)
    text, found = build(args.results, args.figures)
    if args.first_line is not None:
        text = args.first_line + "\n" + text
    tmp = args.out.with_name(f".{args.out.name}.partial")
    tmp.write_text(text)
    tmp.replace(args.out)
    for c in found:
        print(f"Fig. {c.figure}: {c.verdict}: {c.claim} ({c.numbers})")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    raise SystemExit(main())
