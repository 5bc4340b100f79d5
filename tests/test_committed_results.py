"""The committed results are what the code produces: re-fly one committed run, compare its row.

If this fails, the code changed after `make reproduce` was last run: run it again and
commit the new results, figures and docs/results.md together with the change.
"""

import pandas as pd
import pytest
from conftest import REPO, compose_config

from uavcover.cli import run_mission_from_config
from uavcover.sweep import summary_row

FIGURES = [
    "coverage_pct",
    "covered_area_m2",
    "exit_distance_m",
    "duration_s",
    "energy_left_j",
    "distance_flown_m",
    "steps",
    "tracking_error_pct",
    "tracking_error_final_distance_pct",
    "tracking_error_open_loop_pct",
    "no_fly_violation_m",
]


@pytest.mark.parametrize(
    "experiment, overrides, where",
    [
        ("fig10_11", ["tau=6"], {"tau_s": 6.0, "scenario_index": 0}),
        (
            "fig14_15",
            ["tau=4", "constraint=time"],
            {"tau_s": 4.0, "constraint": "time", "scenario_index": 0},
        ),
        (  # a drawn scenario: its entry comes from the seed alone
            "fig13",
            ["tau=5", "cost=decision", "scenario.index=7"],
            {"tau_s": 5.0, "cost": "decision", "scenario_index": 7},
        ),
    ],
)
def test_a_committed_row_is_reproduced(experiment, overrides, where):
    frame = pd.read_csv(REPO / "results" / f"{experiment}.csv")
    rows = frame
    for key, value in where.items():
        rows = rows[rows[key] == value]
    assert len(rows) == 1
    committed = rows.iloc[0]
    cfg = compose_config([f"experiment={experiment}", *overrides])
    fresh = summary_row(run_mission_from_config(cfg).summary())
    for key in FIGURES:
        assert fresh[key] == pytest.approx(committed[key], rel=1e-5, abs=1e-6), key
    for key in ("turn_rates", "cost", "constraint", "power", "sim", "planner", "region"):
        assert fresh[key] == committed[key], key
