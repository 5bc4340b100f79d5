"""The receding-horizon planner and the mission loop: invariants and analytic missions."""

import math

import numpy as np
import pytest
import shapely
from conftest import scenario_with

from uavcover.coverage import CoverageMap, sweep
from uavcover.energy import PowerModel
from uavcover.params import Pose, Scenario
from uavcover.planner import Planner, build_region, run_mission


@pytest.fixture(scope="module")
def paper_result():
    return run_mission(Scenario())


def mid_mission(scenario: Scenario, steps: int = 12):
    """A planner, coverage map and state after ``steps`` steps of the paper's mission."""
    flown = run_mission(Scenario(settings=scenario.settings, max_steps=steps))
    cmap = CoverageMap(build_region(scenario), scenario.sensor.radius_m)
    tr = flown.trajectory
    cmap.add(np.concatenate(([10.0], tr["x_m"])), np.concatenate(([10.0], tr["y_m"])))
    state = Pose(float(tr["x_m"][-1]), float(tr["y_m"][-1]), float(tr["psi_rad"][-1]))
    planner = Planner(scenario, cmap)
    reach = 1.2 * scenario.vehicle.speed_m_s * scenario.settings.rhc.tau_s + 50.0
    window = cmap.window(state.x_m, state.y_m, reach)
    args = (
        state,
        float(tr["energy_left_j"][-1]),
        float(tr["t_s"][-1]),
        window,
        cmap.uncovered_centroid(),
    )
    return planner, args


def test_covered_area_never_decreases_nor_exceeds_the_region(paper_result):
    covered = paper_result.trajectory["covered_area_m2"]
    assert np.all(np.diff(covered) >= -1e-6)
    assert covered.max() <= paper_result.region.area + 1e-6


def test_energy_never_negative(paper_result):
    energy = paper_result.trajectory["energy_left_j"]
    assert energy.min() >= 0.0
    assert np.all(np.diff(energy) <= 0.0)


def test_summary_coverage_agrees_with_the_flown_path(paper_result):
    s = paper_result.summary()
    frame = paper_result.to_frame()
    seen = sweep(frame["x_m"].to_numpy(), frame["y_m"].to_numpy(), 50.0)
    area = shapely.intersection(seen, paper_result.region).area
    assert s["covered_area_m2"] == pytest.approx(area, rel=2e-3)
    assert frame["covered_area_m2"].iloc[-1] == pytest.approx(s["covered_area_m2"], rel=1e-9)
    assert s["coverage_pct"] == pytest.approx(100 * area / paper_result.region.area, rel=2e-3)


def test_mission_ends_when_the_budget_is_spent_or_at_the_exit(paper_result):
    s = paper_result.summary()
    assert s["end_reason"] in ("energy", "exit")
    if s["end_reason"] == "exit":
        assert s["exit_distance_m"] <= paper_result.scenario.capture_radius_m + 1e-9
    else:
        sc = paper_result.scenario
        most = PowerModel.build(sc.vehicle, sc.battery, "maneuver", "simplified").power_w(1.5)
        assert paper_result.trajectory["energy_left_j"][-1] < most * sc.settings.dt_s


def test_straight_only_flight_lasts_420_s_on_the_battery():
    big = "POLYGON ((0 0, 20000 0, 20000 20000, 0 20000, 0 0))"
    scenario = Scenario(
        settings=scenario_with(turn_rates="discrete", discrete_set_rad_s=(0.0,)).settings,
        region_wkt=big,
        exit_xy=(10.0, 5000.0),  # in the battery's reach, off the diagonal flown
        entry=Pose(10.0, 10.0, math.radians(45)),
    )
    result = run_mission(scenario)
    assert result.summary()["duration_s"] == pytest.approx(420.0, abs=0.1)
    assert result.end_reason == "energy"


def test_discrete_choice_is_the_best_of_the_set():
    scenario = scenario_with(turn_rates="discrete")
    planner, args = mid_mission(scenario)
    decision = planner.decide_in(*args)
    costs = [planner.evaluate(w, *args)[0] for w in scenario.settings.rhc.discrete_set_rad_s]
    assert decision.cost == pytest.approx(min(costs))
    assert decision.omega_rad_s in scenario.settings.rhc.discrete_set_rad_s


@pytest.mark.parametrize("steps", [5, 12, 30])
def test_fminbnd_choice_is_a_local_minimum_within_tolerance(steps):
    scenario = scenario_with()
    planner, args = mid_mission(scenario, steps)
    d = planner.decide_in(*args)
    delta = 3 * scenario.settings.rhc.xatol_rad_s
    for w in (d.omega_rad_s - delta, d.omega_rad_s + delta):
        if abs(w) <= planner.bound:
            assert d.cost <= planner.evaluate(w, *args)[0] + 1e-9


@pytest.mark.parametrize("steps", [5, 12, 30])
def test_global_choice_is_no_worse_than_a_fine_grid(steps):
    scenario = scenario_with(optimizer="global")
    planner, args = mid_mission(scenario, steps)
    d = planner.decide_in(*args)
    grid = np.linspace(-planner.bound, planner.bound, 401)
    best = min(planner.evaluate(w, *args)[0] for w in grid)
    # grid spacing is 2 bound / 400; J varies by at most |dJ/dw| * spacing / 2 between points
    slack = 1e-3 * abs(best) + 1e-9
    assert d.cost <= best + slack


def test_time_constraint_mission_lasts_at_most_T_f():
    s = run_mission(scenario_with(constraint="time", power_mode="constant")).summary()
    assert s["duration_s"] <= 420.0 + 1e-9


def test_a_mission_without_coverage_samples_flies_the_same(paper_result):
    """The per-sample covered area (trajectory.csv's column, a sweep's run that writes no
    trajectory skips it) is measured beside the mission, never fed back into it."""
    lean = run_mission(Scenario(), coverage_samples=False)
    full = paper_result.trajectory
    assert "covered_area_m2" not in lean.trajectory and "covered_area_m2" in full
    assert set(lean.trajectory) == set(full) - {"covered_area_m2"}
    for name, values in lean.trajectory.items():
        assert np.array_equal(values, full[name], equal_nan=True), name
    assert lean.uncovered.equals_exact(paper_result.uncovered, 0.0)
    assert lean.end_reason == paper_result.end_reason
