"""The figure scripts on tiny synthetic results: files written, failed runs never plotted."""

from __future__ import annotations

import json
import logging
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from figures import (  # noqa: E402
    common,
    fig10,
    fig11,
    fig12,
    fig13,
    fig14,
    fig15,
    make_all,
    table1,
)
from uavcover import tracking  # noqa: E402
from uavcover.params import (  # noqa: E402
    PAPER_SQUARE_SIDE_M,
    Battery,
    PlannerSettings,
    Sensor,
    Vehicle,
)

TAUS = (2.0, 3.0)
FAILED_VALUE = 999.0
"""Every metric of a failed row: a plotted failed row would show up as this number."""

BASE = {
    "turn_rates": "range",
    "cost": "decision",
    "constraint": "energy",
    "power": "maneuver",
    "sim": "kinematic",
    "optimizer": "fminbnd",
    "power_law": "simplified",
    "omega_bound_rad_s": 0.3142,
}
EXPERIMENTS = {
    "fig10_11": [{"sim": "sixdof"}],
    "fig12": [
        {
            "cost": "no_decision",
            "constraint": "time",
            "power": "constant",
            "turn_rates": t,
            "omega_bound_rad_s": b,
        }
        for t, b in (("discrete", 0.3142), ("range", 0.3142), ("range", 0.7699))
    ],
    "fig13": [
        {"constraint": "time", "power": "constant", "cost": c} for c in ("no_decision", "decision")
    ],
    "fig14_15": [{"constraint": c} for c in ("time", "energy")],
}
SERIES_COUNT = {"fig12": 3, "fig13": 2, "fig14": 2, "fig15": 2}
SIDE_M = 200.0


def run_row(experiment: str, settings: dict, tau: float, i: int, ok: bool) -> dict:
    row = {**BASE, **settings, "experiment": experiment, "run_key": f"k{i}", "tau_s": tau}
    metrics = {
        "coverage_pct": 40.0 + 5 * i + tau,
        "exit_distance_m": 100.0 + 10 * i + tau,
        "duration_s": 420.0 if settings.get("power") == "constant" else 380.0 - tau,
        "tracking_error_pct": 0.1 + 0.01 * tau,
        "tracking_error_final_distance_pct": 0.03 + 0.001 * tau,
        "tracking_error_open_loop_pct": 0.5 + 0.1 * tau,
    }
    if not ok:
        metrics = dict.fromkeys(metrics, FAILED_VALUE)
    row.update(
        metrics,
        status="ok" if ok else "failed",
        error="" if ok else "RuntimeError: synthetic failure",
        cached=False,
        covered_area_m2=metrics["coverage_pct"] * 5981.0,
        region_area_m2=598_100.0,
        reached_exit=False,
        end_reason="time",
        distance_flown_m=5000.0,
        energy_used_j=70_000.0,
        energy_left_j=0.0,
        energy_budget_j=79_120.8,
        steps=70,
        candidate_evaluations=1000,
        dt_s=0.1,
        speed_m_s=14.2405,
        omega_max_rad_s=0.7699,
        wall_time_s=1.0,
        run_dir=f"multirun/{experiment}/{i}",
    )
    return row


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    """Sweep CSVs (2 tau per series and one failed run each) and a tau = 6 s mission."""
    root = tmp_path_factory.mktemp("results")
    for experiment, settings_list in EXPERIMENTS.items():
        rows = [
            run_row(experiment, settings, tau, i, ok=True)
            for i, settings in enumerate(settings_list)
            for tau in TAUS
        ]
        # a failed run at a tau its series already has: plotted, it would change the mean
        rows.insert(1, run_row(experiment, settings_list[0], TAUS[0], 99, ok=False))
        pd.DataFrame(rows).to_csv(root / f"{experiment}.csv", index=False)
    # a straight pass across a 200 m square, planned 0.5 m to its left; 6 s steps
    t = np.arange(0.0, 19.0)
    x, y = 10.0 + 10.0 * t, np.full_like(t, 100.0)
    step = np.r_[0, 1 + (np.arange(1, t.size) - 1) // 6]
    traj = pd.DataFrame(
        {
            "t_s": t,
            "x_m": x,
            "y_m": y,
            "psi_rad": 0.0,
            "omega_cmd_rad_s": np.r_[np.nan, np.zeros(t.size - 1)],
            "energy_left_j": np.linspace(79_120.8, 70_000.0, t.size),
            "covered_area_m2": np.linspace(0.0, 20_000.0, t.size),
            "step": step,
            "load_factor": 1.0,
            "x_plan_m": x,
            "y_plan_m": np.r_[y[0], y[1:] + 0.5],
            "z_m": -121.92,
            "phi_rad": 0.0,
            "theta_rad": 0.0,
            "airspeed_m_s": 10.0,
        }
    )
    traj.to_csv(root / "fig10_11_tau6_trajectory.csv", index=False)
    summary = {
        "tau_s": 6.0,
        "sim": "sixdof",
        "region_wkt": f"POLYGON ((0 0, {SIDE_M:g} 0, {SIDE_M:g} {SIDE_M:g}, 0 {SIDE_M:g}, 0 0))",
        "camera_radius_m": 50.0,
        "exit_distance_m": 190.0,
        "exit_x_m": 10.0,
        "exit_y_m": 190.0,
        "speed_m_s": 10.0,
        "dt_s": 1.0,
        # the three readings of the straight pass below (see test_fig11_...)
        "tracking_error_pct": 100 * 0.5 / 10.0,
        "tracking_error_final_distance_pct": 100 * 0.5 / 180.0,
        "tracking_error_open_loop_pct": 0.0,
    }
    (root / "fig10_11_tau6_summary.json").write_text(json.dumps(summary))
    return root


def assert_written(files: list[Path]) -> None:
    assert {f.suffix for f in files} >= {".png", ".pdf"}
    for f in files:
        assert f.is_file() and f.stat().st_size > 5_000, f


@pytest.mark.parametrize("script", [fig12, fig13, fig14, fig15], ids=lambda m: m.NAME)
def test_tau_figures_skip_failed_runs(script, results, tmp_path, caplog):
    with caplog.at_level(logging.WARNING, logger="figures"):
        output = script.main(["--results", str(results), "--out", str(tmp_path)])
    assert_written(output.files)
    assert {f.name for f in output.files} == {f"{script.NAME}.png", f"{script.NAME}.pdf"}
    points = output.data
    assert points["series"].nunique() == SERIES_COUNT[script.NAME]
    assert len(points) == 2 * SERIES_COUNT[script.NAME]  # 2 tau per series, nothing more
    assert (points["runs"] == 1).all()  # the failed duplicate was not averaged in
    values = points.drop(columns=["series", "tau_s", "runs"]).to_numpy()
    assert (values != FAILED_VALUE).all()
    assert set(points["tau_s"]) == set(TAUS)
    assert "skipping 1 of" in caplog.text


def test_series_labels_name_formulations_in_words(results, tmp_path):
    labels = set(fig12.main(["--results", str(results), "--out", str(tmp_path)]).data["series"])
    assert labels == {
        "discrete set {0, ±0.1571, ±0.3142} rad/s",
        "range ±0.3142 rad/s",
        "range ±0.770 rad/s (eq. 3)",
    }
    assert set(fig14.make(results, tmp_path).data["series"]) == {
        "time constraint",
        "energy constraint",
    }


def test_fig10_covered_and_uncovered_partition_the_region(results, tmp_path):
    output = fig10.main(["--results", str(results), "--out", str(tmp_path)])
    assert_written(output.files)
    row = output.data.iloc[0]
    assert row["region_area_m2"] == pytest.approx(SIDE_M**2)
    assert row["covered_area_m2"] + row["uncovered_area_m2"] == pytest.approx(SIDE_M**2, rel=1e-9)
    # the swath of a 180 m pass, clipped to the square: between the rectangle and the buffer
    assert 180 * 100 < row["covered_area_m2"] <= 180 * 100 + math.pi * 50**2
    assert 0 < row["coverage_pct"] < 100


def test_fig10_planned_path_starts_each_step_from_the_flown_state(results):
    frame, _ = common.load_mission(results)
    px, py = fig10.planned_path(frame)
    pieces = np.split(np.c_[px, py], np.flatnonzero(np.isnan(px)) + 1)
    pieces = [p[~np.isnan(p[:, 0])] for p in pieces if np.isfinite(p).any()]
    assert len(pieces) == frame["step"].nunique()
    for piece in pieces[1:]:
        assert piece[0, 1] == 100.0  # flown state the step was planned from
        assert (piece[1:, 1] == 100.5).all()


def test_fig11_tracking_error_is_percent_of_distance_travelled_so_far(results, tmp_path):
    output = fig11.main(["--results", str(results), "--out", str(tmp_path)])
    assert_written(output.files)
    data = output.data
    assert data["distance_flown_m"].iat[0] == pytest.approx(180.0)
    # 10 m per sample, the plan 0.5 m to the left from sample 1 on
    assert np.allclose(data["distance_m"], 10.0 * np.arange(19))
    assert np.allclose(data["error_m"], np.r_[0.0, np.full(18, 0.5)])
    floor = tracking.MIN_DISTANCE_M
    travelled = np.maximum(10.0 * np.arange(1, 19), floor)
    assert np.allclose(data["error_pct"].iloc[1:], 100 * 0.5 / travelled)
    assert data["error_pct"].max() == pytest.approx(100 * 0.5 / floor)  # over the first 100 m
    assert data["error_pct"].iat[0] == 0.0  # the entry row


def test_fig11_warns_on_a_sweep_csv_without_the_tracking_column(results, tmp_path, caplog):
    old = tmp_path / "old"
    old.mkdir()
    for f in results.glob("fig10_11*"):
        (old / f.name).write_bytes(f.read_bytes())
    frame = pd.read_csv(old / "fig10_11.csv")
    frame.drop(columns=["tracking_error_pct"]).to_csv(old / "fig10_11.csv", index=False)
    with caplog.at_level(logging.WARNING, logger="figures"):
        output = fig11.make(old, tmp_path / "out")
    assert_written(output.files)
    assert "no tracking_error_pct column" in caplog.text


def test_table1_matches_params(tmp_path):
    output = table1.main(["--out", str(tmp_path)])
    assert {f.name for f in output.files} == {"table1.md", "table1.csv"}
    written = pd.read_csv(tmp_path / "table1.csv")
    assert list(written.columns) == ["quantity", "value", "unit", "source"]
    value = dict(zip(written["quantity"], written["value"], strict=True))
    vehicle, battery = Vehicle(), Battery()
    # Table 1 as printed in the paper
    assert value["Oswald efficiency e"] == 1
    assert value["motor efficiency"] == 0.9
    assert value["max load factor n_max"] == 1.5
    assert value["electric charge"] == 2200
    assert value["voltage"] == 11.1
    assert value["camera footprint radius r"] == Sensor().radius_m == 50
    # derived, as uavcover.params derives them
    assert value["max turn rate w_max"] == pytest.approx(vehicle.omega_max_rad_s)
    assert value["max turn rate w_max"] == pytest.approx(0.770, abs=5e-4)
    assert value["minimum turn radius"] == pytest.approx(vehicle.min_turn_radius_m)
    assert value["speed v"] == pytest.approx(vehicle.speed_m_s)
    assert value["usable energy E_total"] == pytest.approx(battery.usable_energy_j)
    assert value["usable energy E_total"] == pytest.approx(79_120.8)
    assert value["level-flight power P_level"] == pytest.approx(vehicle.level_power_w)
    assert value["level-flight power P_level"] == pytest.approx(battery.usable_energy_j / 420.0)
    assert value["region side"] == pytest.approx(PAPER_SQUARE_SIDE_M)
    assert value["nominal mission duration T_f"] == pytest.approx(PlannerSettings().duration_s)
    md = (tmp_path / "table1.md").read_text()
    assert md.count("\n| ") == len(written) + 1  # header and one line per quantity
    assert f"| {vehicle.omega_max_rad_s:.6g} | rad/s |" in md


def test_make_all_writes_every_figure(results, tmp_path, capsys):
    outputs = make_all.main(["--results", str(results), "--out", str(tmp_path)])
    assert set(outputs) == {"fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "table1"}
    printed = capsys.readouterr().out.split()
    for name in ("fig10", "fig11", "fig12", "fig13", "fig14", "fig15"):
        assert str(tmp_path / f"{name}.png") in printed
        assert str(tmp_path / f"{name}.pdf") in printed


def test_make_all_skips_a_figure_whose_results_are_missing(tmp_path, caplog):
    with caplog.at_level(logging.ERROR, logger="figures"):
        outputs = make_all.main(["--results", str(tmp_path / "none"), "--out", str(tmp_path)])
    assert set(outputs) == {"table1"}
    assert "fig12 skipped" in caplog.text


def test_a_script_runs_on_its_own(results, tmp_path):
    done = subprocess.run(
        [sys.executable, str(REPO / "figures" / "fig13.py"), "--results", str(results)]
        + ["--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(tmp_path / "fig13.png"), str(tmp_path / "fig13.pdf")]
    assert "skipping 1 of" in done.stderr
