"""The ``uavcover`` command end to end: outputs, option groups, and answers to bad input."""

import itertools
import json

import numpy as np
import pandas as pd
import pytest
import shapely
from conftest import GROUPS, compose_config, compose_scenario, run_cli, run_in_process

from uavcover.cli import run_mission_from_config
from uavcover.coverage import sweep

REQUIRED_COLUMNS = {
    "t_s",
    "x_m",
    "y_m",
    "psi_rad",
    "omega_cmd_rad_s",
    "energy_left_j",
    "covered_area_m2",
    "step",
}
REQUIRED_SUMMARY = {
    "coverage_pct",
    "covered_area_m2",
    "region_area_m2",
    "region_wkt",
    "camera_radius_m",
    "exit_distance_m",
    "duration_s",
    "energy_used_j",
    "energy_budget_j",
    "steps",
    "tau_s",
    "speed_m_s",
    "omega_max_rad_s",
    "turn_rates",
    "cost",
    "constraint",
    "power",
    "sim",
}


def test_default_command_flies_the_paper_mission(tmp_path):
    proc = run_cli(["hydra.run.dir=run", "sim=kinematic"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    run = tmp_path / "run"
    frame = pd.read_csv(run / "trajectory.csv")
    summary = json.loads((run / "summary.json").read_text())
    assert (run / "mission.png").stat().st_size > 10_000
    assert REQUIRED_COLUMNS <= set(frame.columns)
    assert REQUIRED_SUMMARY <= set(summary)
    assert summary["tau_s"] == 6.0 and summary["turn_rates"] == "range"
    assert summary["cost"] == "decision" and summary["constraint"] == "energy"
    region = shapely.from_wkt(summary["region_wkt"])
    seen = shapely.intersection(
        sweep(frame["x_m"].to_numpy(), frame["y_m"].to_numpy(), 50.0), region
    ).area
    assert summary["covered_area_m2"] == pytest.approx(seen, rel=2e-3)
    assert summary["duration_s"] == pytest.approx(frame["t_s"].iloc[-1], abs=1e-6)
    assert np.all(np.diff(frame["t_s"]) > 0)
    assert not list(run.glob(".partial-*"))


@pytest.mark.slow  # test_sixdof_envelope flies every combination too, checking more
@pytest.mark.parametrize(
    "choice", list(itertools.product(*GROUPS.values())), ids=lambda c: "-".join(c)
)
def test_every_option_combination_runs(choice):
    overrides = [f"{g}={o}" for g, o in zip(GROUPS, choice, strict=True)]
    overrides += ["mission.max_steps=4", "tau=3"]
    result = run_mission_from_config(compose_config(overrides))
    s = result.summary()
    assert (s["turn_rates"], s["cost"], s["constraint"], s["power"], s["sim"]) == choice
    assert 0 < s["coverage_pct"] <= 100
    assert s["steps"] == 4


def test_keys_carry_units_and_are_shown_by_cfg_job(tmp_path):
    proc = run_cli(["--cfg", "job"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    for key in (
        "dt_s:",
        "speed_m_s:",
        "n_max:",
        "radius_m:",
        "capacity_mah:",
        "voltage_v:",
        "motor_efficiency:",
        "entry:",
        "exit:",
        "tau:",
    ):
        assert key in proc.stdout


def test_overrides_reach_the_scenario():
    s = compose_scenario(
        [
            "tau=4",
            "dt_s=0.05",
            "vehicle.speed_m_s=15",
            "sensor.radius_m=40",
            "battery.capacity_mah=3000",
            "mission.entry.x_m=20",
            "exit_reserve=dubins",
        ]
    )
    assert s.settings.rhc.tau_s == 4 and s.settings.dt_s == 0.05
    assert s.vehicle.speed_m_s == 15 and s.sensor.radius_m == 40
    assert s.battery.capacity_mah == 3000 and s.entry.x_m == 20
    assert s.settings.rhc.exit_reserve == "dubins"


BAD = [
    (["tau=0"], "tau"),
    (["tau=-1"], "tau"),
    (["dt_s=0"], "dt_s"),
    (["dt_s=7"], "dt_s"),
    (["vehicle.n_max=1"], "vehicle.n_max"),
    (["sensor.radius_m=0"], "sensor.radius_m"),
    (["vehicle.speed_m_s=-3"], "vehicle.speed_m_s"),
    (["battery.capacity_mah=0"], "battery.capacity_mah"),
    (["battery.voltage_v=0"], "battery.voltage_v"),
    (["battery.motor_efficiency=1.5"], "battery.motor_efficiency"),
    (["battery.motor_efficiency=0"], "battery.motor_efficiency"),
    (["region='POLYGON ((0 0, 100 100, 100 0, 0 100, 0 0))'"], "region"),
    (["region='POLYGON EMPTY'"], "region"),
    (["region=nonsense"], "region"),
    (["mission.entry.x_m=-100"], "mission.entry"),
    (["turn_rates=discrete", "turn_rates.set_rad_s=[]"], "turn_rates.set_rad_s"),
    (["turn_rates=discrete", "turn_rates.set_rad_s=[0.9]"], "turn_rates.set_rad_s"),
    (["turn_rates=spiral"], "turn_rates"),
    (["cost=maybe"], "cost"),
    (["constraint=fuel"], "constraint"),
    (["power=solar"], "power"),
    (["sim=flightgear"], "sim"),
    (["tau=abc"], "tau"),
    (["nonsense_key=1"], "nonsense_key"),
    (["exit_reserve=teleport"], "exit_reserve"),
    (["export.waypoint_tolerance_m=-1"], "export.waypoint_tolerance_m"),
    (["export.home_lat_deg=95"], "export.home_lat_deg"),
    (["planner=zigzag"], "planner"),
    (["region=no_such_field"], "region"),
    (["battery.capacity_mah=0.001"], "battery.capacity_mah"),
    (["constraint=time", "constraint.duration_s=0.05"], "constraint.duration_s"),
    (["tau=1e5"], "tau"),
    (["mission.max_steps=0"], "mission.max_steps"),
    (["mission.max_steps=2.5"], "mission.max_steps"),
]


@pytest.mark.parametrize("args, field", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_gets_one_line_exit_2_and_no_files(tmp_path, args, field):
    proc = run_in_process([*args, "hydra.run.dir=run"], tmp_path)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert field in lines[0] and "Traceback" not in proc.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args", [["tau=0"], ["region=nonsense"], ["+foo=1"]])
def test_a_refusal_in_this_process_is_the_commands_own(tmp_path, args):
    """run_in_process, which the bad-input tests use, gives what the command gives."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    there = run_cli([*args, "hydra.run.dir=run"], tmp_path / "a")
    here = run_in_process([*args, "hydra.run.dir=run"], tmp_path / "b")
    assert (here.returncode, here.stdout, here.stderr) == (
        there.returncode,
        there.stdout,
        there.stderr,
    )
    assert here.returncode == 2 and list((tmp_path / "b").iterdir()) == []


def test_trajectory_false_leaves_trajectory_csv_out_of_a_single_run(tmp_path):
    proc = run_in_process(
        ["sim=kinematic", "mission.max_steps=2", "trajectory=false", f"hydra.run.dir={tmp_path}"],
        tmp_path,
    )
    assert proc.returncode == 3, proc.stderr[-2000:]  # stopped at max_steps: files written
    assert not (tmp_path / "trajectory.csv").exists()
    assert json.loads((tmp_path / "summary.json").read_text())["steps"] == 2
    assert (tmp_path / "mission.png").exists() and (tmp_path / "mission.plan").exists()
