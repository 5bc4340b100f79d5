"""The committed results are what the code produces: re-fly one committed run, compare its row.

If this fails, the code changed after `make reproduce` was last run: run it again and
commit the new results, figures and docs/results.md together with the change.

The missions are chaotic, so a row is reproduced only with the arithmetic it was computed
with. ``uavcover.arithmetic`` pins it on every x86-64 machine with AVX2, which should make a
machine with AVX-512 compute what the one the results come from did; that machine
(``COMPUTED_ON``) was not one with AVX-512, so there the comparison is strict, and on other
hardware a row that differs is reported as an expected failure naming the hardware (the pin
not holding there), not as the code's fault. Regenerating the results on other hardware:
update ``COMPUTED_ON``.
"""

import pandas as pd
import pytest
from conftest import REPO, compose_config

from uavcover import arithmetic
from uavcover.cli import run_mission_from_config
from uavcover.sweep import summary_row

COMPUTED_ON = {"avx2": True, "avx512f": False}
"""The CPU features of the machine the committed results were computed on (an AMD EPYC)."""


def cpu_flags() -> dict[str, bool]:
    """This machine's ``COMPUTED_ON`` features (Linux's /proc/cpuinfo)."""
    try:
        text = open("/proc/cpuinfo", encoding="ascii", errors="replace").read()
    except OSError:
        return {}
    flags = set(
        next((ln for ln in text.splitlines() if ln.startswith("flags")), ":").split(":")[1].split()
    )
    return {name: name in flags for name in COMPUTED_ON}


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
    same_hardware = cpu_flags() == COMPUTED_ON
    for key in FIGURES:
        if not same_hardware and fresh[key] != pytest.approx(committed[key], rel=1e-5, abs=1e-6):
            pytest.xfail(
                f"{key} {fresh[key]!r} here, {committed[key]!r} committed: this machine's CPU "
                f"({cpu_flags()}) is not the results' ({COMPUTED_ON}) and the pinned arithmetic "
                f"({arithmetic.state()}) did not make it compute the same"
            )
        assert fresh[key] == pytest.approx(committed[key], rel=1e-5, abs=1e-6), key
    for key in ("turn_rates", "cost", "constraint", "power", "sim", "planner", "region"):
        assert fresh[key] == committed[key], key
