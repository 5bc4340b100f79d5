"""``power.law=airframe`` on both simulators, its experiment and its report section."""

import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO, compose_config, compose_scenario

from uavcover.cli import run_mission_from_config
from uavcover.energy import PowerModel
from uavcover.params import Battery, Vehicle

sys.path.insert(0, str(REPO / "experiments"))
import report  # noqa: E402

SHORT = ["power.law=airframe", "mission.max_steps=3", "tau=2", "turn_rates.bound_rad_s=0.3142"]


def test_the_sixdof_ledger_integrates_the_simulated_thrust_power():
    result = run_mission_from_config(compose_config([*SHORT, "sim=sixdof"]))
    t = result.trajectory
    power = t["thrust_n"] * t["airspeed_m_s"] / Vehicle().propeller_efficiency
    expected = Battery().usable_energy_j - np.cumsum(power * 0.1)
    assert np.allclose(t["energy_left_j"], expected)
    level = float(PowerModel.build(Vehicle(), Battery(), "maneuver", "airframe").power_w(1.0))
    assert 0.7 * level < power.mean() < 2.0 * level  # turns and roll-in cost more than level


def test_the_kinematic_ledger_uses_the_polar_at_eq15s_load_factor():
    result = run_mission_from_config(compose_config([*SHORT, "sim=kinematic"]))
    t = result.trajectory
    model = PowerModel.build(Vehicle(), Battery(), "maneuver", "airframe")
    expected = Battery().usable_energy_j - np.cumsum(model.power_w(t["load_factor"]) * 0.1)
    assert np.allclose(t["energy_left_j"], expected)


def test_the_experiment_flies_figs_14_15_under_the_airframe_law():
    cfg = compose_config(["experiment=airframe_power"])
    scenario = compose_scenario(["experiment=airframe_power", "battery.capacity_mah=345.79"])
    s = scenario.settings
    assert s.power_law == "airframe" and s.power_mode == "maneuver" and s.rhc.decision
    assert s.range_bound_rad_s == 0.3142 and s.rhc.turn_rates == "range"
    assert cfg.sim.kind == "sixdof" and cfg.experiment_name == "airframe_power"
    text = (REPO / "conf" / "experiment" / "airframe_power.yaml").read_text()
    assert "battery.capacity_mah: 345.79,2200" in text and "constraint: time,energy" in text


def test_the_sized_battery_flies_level_for_the_papers_420_s():
    """345.79 mAh = 420 s x 29.609 W / (11.1 V x 3600 s/h x 0.9), as the yaml and docs say."""
    sized = Battery(capacity_mah=345.79)
    model = PowerModel.build(Vehicle(), sized, "maneuver", "airframe")
    assert model.level_endurance_s(sized) == pytest.approx(420.0, abs=0.5)
    assert model.level_endurance_s(Battery()) == pytest.approx(2672, abs=1)


def _frame() -> pd.DataFrame:
    rows = []
    for budget, durations in ((12_436.0, (410.0, 411.0)), (79_120.8, (420.0, 2500.0))):
        for tau in (2.0, 3.0):
            for constraint, duration, cov, ext in (
                ("time", durations[0], 70.0, 150.0),
                ("energy", durations[1], 71.0, 60.0),
            ):
                rows.append(
                    {
                        "status": "ok",
                        "tau_s": tau,
                        "constraint": constraint,
                        "energy_budget_j": budget,
                        "coverage_pct": cov,
                        "exit_distance_m": ext,
                        "duration_s": duration,
                    }
                )
    return pd.DataFrame(rows)


def test_the_report_section_has_a_table_per_battery_and_the_verdicts():
    text = "\n".join(report.airframe_section(_frame()))
    assert text.count("| tau [s] |") == 2
    assert "the sized battery (345.79 mAh" in text and "Table 1's battery (2200 mAh" in text
    assert "14a (similar coverage) **holds**" in text
    assert "14b (the energy constraint ends nearer the exit) **holds**" in text
    assert "**does not hold** (0/2 tau below 419 s" in text  # Table 1's battery: 420 s
    assert report.airframe_section(pd.DataFrame())[-2] == "(results/airframe_power.csv missing)"
