"""rhc's way home with the heading-aware reserve (``exit_reserve=dubins``): once S turns 0 it
flies the path the reserve priced (turn, straight, the route round the field's corners) with
the survey follower, and gets home on it; in calm air, once a step would leave less than
``END_GAME_STEPS`` steps beyond the reserve, the rest of the budget is planned at once (the
surveys' remnant visits, then home) and flown; the paper's straight reserve is left as it
was."""

import numpy as np
import pytest
import shapely
from conftest import compose_config

import uavcover.mission as mission
from uavcover.cli import run_mission_from_config
from uavcover.planners.rhc import RecedingHorizonPlanner
from uavcover.planners.survey import IN_FLIGHT_RESERVE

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


LONGER = "battery.capacity_mah=1400"  # rhc flies its own steps for a while before its end game


@pytest.fixture(scope="module")
def comb_home():
    return fly_capturing([*HOME, "exit_reserve=dubins", LONGER])


@pytest.fixture(scope="module")
def comb_laid_out():
    """The comb flown home on the path the reserve priced alone: nothing spent on the way."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(RecedingHorizonPlanner, "spend_spare", lambda self, *args: args[-1])
        return fly_capturing([*HOME, "exit_reserve=dubins", LONGER])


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


def test_the_flown_way_home_keeps_to_the_path_laid_out(comb_laid_out):
    result, planner = comb_laid_out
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


def test_the_reserve_priced_at_the_turn_home_pays_for_the_flight_home(comb_laid_out):
    result, planner = comb_laid_out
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


def test_the_end_game_flies_what_it_planned_and_pays_for_it(comb_home):
    # once a step would leave less than END_GAME_STEPS beyond the reserve, the rest of the
    # budget is planned as remnant visits and the leg home, and flown as planned
    result, planner = comb_home
    path = planner.path_home
    assert path.exit_start > 0  # visits before the leg home
    i, homing = homing_split(result)
    tr = result.trajectory
    line = shapely.LineString(np.column_stack([path.x, path.y]))
    # the last second aside: the leg home ends at the capture circle, where the follower
    # turns straight for the exit
    body = homing & (tr["t_s"] <= tr["t_s"][-1] - 1.0)
    flown = shapely.points(tr["x_m"][body], tr["y_m"][body])
    assert float(shapely.distance(line, flown).max()) <= 3.0
    assert (path.x[0], path.y[0]) == pytest.approx((tr["x_m"][i], tr["y_m"][i]))
    # what the plan priced is what the flight drew (kinematic: the same power model), to
    # within 1 % of the budget, and it left the plan's reserve at the exit
    budget = planner._visits.budget
    left = tr["energy_left_j"]
    planned = budget.cost(path.x, path.y, path.omega)
    drawn = float(left[i] - left[-1])
    assert drawn == pytest.approx(planned, abs=0.01 * budget.total)
    assert left[-1] > 0.0
    reserve = budget.margin * IN_FLIGHT_RESERVE * budget.total  # the last re-plan's least
    assert drawn <= float(left[i]) - reserve + 0.01 * budget.total


def test_a_covered_field_is_left_for_home_at_once():
    # a field the first steps cover: home on the laid-out path, not circling it until the
    # budget says so (the paper's straight reserve circles, and runs dry short of the exit)
    field = "region='POLYGON((0 0, 120 0, 120 120, 0 120, 0 0))'"
    result, planner = fly_capturing(["sim=kinematic", field, "exit_reserve=dubins"])
    s = result.summary()
    assert s["coverage_pct"] == pytest.approx(100.0, abs=0.2)
    assert s["end_reason"] == "exit" and planner.path_home is not None
    assert s["energy_left_j"] > 0.8 * s["energy_budget_j"]  # most of the battery kept
    circled, _ = fly_capturing(["sim=kinematic", field, "exit_reserve=straight"])
    assert circled.summary()["energy_left_j"] < 0.05 * s["energy_budget_j"]


def test_the_end_game_stays_out_of_a_wind():
    # in a wind the way home is flown as laid out: no remnant visits on it
    result, planner = fly_capturing(
        [*HOME, "exit_reserve=dubins", "wind=steady", "wind.speed_m_s=2", "wind.from_deg=90"]
    )
    assert planner._visits is None
    assert planner.path_home is None or planner.path_home.exit_start == 0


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
