"""The planner in closed loop with the 6-DOF (Sec. 4): the paper mission at tau = 6 s."""

import numpy as np
import pytest

from uavcover.energy import PowerModel
from uavcover.params import Scenario
from uavcover.planner import run_mission
from uavcover.sixdof import SixDofAircraft, trim_level
from uavcover.sixdof.airframe import NavionAirframe

ALTITUDE = 121.92


@pytest.fixture(scope="module")
def mission():
    scenario = Scenario()
    aircraft = SixDofAircraft(speed_m_s=scenario.vehicle.speed_m_s, tau_s=6.0)
    return run_mission(scenario, aircraft)


def test_altitude_and_airspeed_are_held_through_the_mission(mission):
    tr = mission.trajectory
    assert np.abs(tr["z_m"] - ALTITUDE).max() <= 3.0
    assert np.abs(tr["airspeed_m_s"] - mission.scenario.vehicle.speed_m_s).max() <= 0.5


def test_tracking_error_is_within_the_papers_worst_case(mission):
    # Fig. 11: the paper's reading (A) at most 0.35 % (Sec. 5.2); B never exceeds A
    summary = mission.summary()
    assert summary["tracking_error_pct"] <= 0.35
    assert summary["tracking_error_final_distance_pct"] <= summary["tracking_error_pct"]


def test_each_step_is_planned_from_the_flown_state(mission):
    tr = mission.trajectory
    first = np.flatnonzero(np.diff(tr["step"]) > 0) + 1  # first sample of each new step
    # the plan's first sample is one dt from the flown state at the step's start
    gap = np.hypot(
        tr["x_plan_m"][first] - tr["x_m"][first - 1], tr["y_plan_m"][first] - tr["y_m"][first - 1]
    )
    v, dt = mission.scenario.vehicle.speed_m_s, mission.scenario.settings.dt_s
    assert np.allclose(gap, v * dt, rtol=1e-6)


def test_battery_drains_at_the_aircraft_load_factor(mission):
    tr = mission.trajectory
    sc = mission.scenario
    power = PowerModel.build(sc.vehicle, sc.battery, "maneuver", "simplified")
    used = np.cumsum(power.power_w(tr["load_factor"]) * sc.settings.dt_s)
    assert np.allclose(sc.battery.usable_energy_j - used, tr["energy_left_j"])
    assert tr["energy_left_j"].min() >= 0.0


def test_straight_and_level_load_factor_is_one_to_within_thrust_lift():
    # L = W - T sin(alpha) in level trim: planner (n = 1) and aircraft agree to this much
    trim = trim_level(NavionAirframe(), 14.2405, ALTITUDE)
    aircraft = SixDofAircraft(speed_m_s=14.2405, tau_s=6.0)
    aircraft.start(0.0, 0.0, 0.0)
    n = aircraft.fly(0.0, 6.0, 0.1)["load_factor"]
    assert np.allclose(n, n[-1], atol=1e-6)
    assert 0.99 < n[-1] <= 1.0
    assert trim.alpha_rad > 0
