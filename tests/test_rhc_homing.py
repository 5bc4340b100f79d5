"""rhc's way home with the heading-aware reserve (``exit_reserve=dubins``): once S turns 0 it
flies the path the reserve priced (turn, straight, the route round the field's corners) with
the survey follower, and gets home on it; the paper's straight reserve is left as it was."""

import numpy as np
import pytest
import shapely
from conftest import compose_config

import uavcover.mission as mission
from uavcover.cli import run_mission_from_config

# a comb: a base along y = 0..120 and three fingers up to y = 700; entry up the right
# finger, exit at the foot of the left one, so the way home runs round two fingers' gaps
COMB = (
    "region='POLYGON((0 0, 700 0, 700 700, 560 700, 560 120, 420 120, 420 700, 280 700, "
    "280 120, 140 120, 140 700, 0 700, 0 0))'"
)
HOME = [
    "sim=kinematic",
    "planner=rhc",
    "turn_rates.bound_rad_s=0.3142",
    COMB,
    "mission.entry.x_m=630",
    "mission.entry.y_m=650",
    "mission.entry.heading_deg=-90",
    "mission.exit.x_m=70",
    "mission.exit.y_m=690",
    "battery.capacity_mah=900",
]


def fly_capturing(overrides):
    """Fly the mission and return it with the planner it was flown by."""
    seen = {}
    make = mission.make_planner

    def capture(*args, **kwargs):
        seen["planner"] = make(*args, **kwargs)
        return seen["planner"]

    mission.make_planner = capture
    try:
        result = run_mission_from_config(compose_config(overrides))
    finally:
        mission.make_planner = make
    return result, seen["planner"]


@pytest.fixture(scope="module")
def comb_home():
    return fly_capturing([*HOME, "exit_reserve=dubins"])


def homing_split(result):
    """Index of the last sample before the first homing decision, and the homing mask."""
    k0 = next(s.step for s in result.steps if s.priority == 0.0)
    homing = result.trajectory["step"] >= k0
    return int(np.flatnonzero(~homing)[-1]), homing


def test_a_comb_is_left_at_its_exit(comb_home):
    result, planner = comb_home
    s = result.summary()
    assert planner.path_home is not None  # it turned home on the path, not on an rhc arc
    assert s["end_reason"] == "exit"
    assert s["exit_distance_m"] <= result.scenario.capture_radius_m + 1e-9
    assert s["no_fly_violation_m"] == 0.0


def test_the_flown_way_home_keeps_to_the_path_laid_out(comb_home):
    result, planner = comb_home
    _, homing = homing_split(result)
    tr = result.trajectory
    path = shapely.LineString(np.column_stack([planner.path_home.x, planner.path_home.y]))
    flown = shapely.points(tr["x_m"][homing], tr["y_m"][homing])
    assert float(shapely.distance(path, flown).max()) <= 3.0
    # the path starts where the vehicle turned home and ends at the exit
    i, _ = homing_split(result)
    start = (planner.path_home.x[0], planner.path_home.y[0])
    assert start == pytest.approx((tr["x_m"][i], tr["y_m"][i]))
    end = (planner.path_home.x[-1], planner.path_home.y[-1])
    assert end == pytest.approx(result.scenario.exit_xy)


def test_the_reserve_priced_at_the_turn_home_pays_for_the_flight_home(comb_home):
    result, planner = comb_home
    i, _ = homing_split(result)
    tr = result.trajectory
    left = tr["energy_left_j"]
    used = float(left[i] - left[-1])
    d, t_exit, t_turn = planner.home(
        (tr["x_m"][i], tr["y_m"][i]), tr["psi_rad"][i], tr["omega_ref_rad_s"][i]
    )
    priced = planner.reserve_j(t_exit, t_turn)
    assert left[i] >= priced  # the step before left the reserve
    assert used <= priced - planner.turn_w * planner.slack_s  # even without the slack
    assert left[-1] > 0.0


def test_the_straight_reserve_flies_no_path_home():
    # the paper's reserve keeps its tau-long arcs home: no path laid out, steps of tau
    result, planner = fly_capturing([*HOME, "exit_reserve=straight"])
    assert planner.path_home is None
    assert planner.step_s == result.scenario.settings.rhc.tau_s
    t = result.trajectory["t_s"]
    steps = result.trajectory["step"]
    assert {round(float(np.ptp(t[steps == k])) + 0.1, 6) for k in np.unique(steps)[:-1]} == {
        result.scenario.settings.rhc.tau_s
    }
