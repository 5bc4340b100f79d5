"""Survey patterns spend a spare budget on the remnants they leave (``planner.remnants``)."""

import pytest
from conftest import compose_config

from uavcover.cli import run_mission_from_config
from uavcover.config import build_scenario

TRIANGLE = "region='POLYGON((0 0, 900 0, 0 250, 0 0))'"
"""A field with an acute corner that inward rings cannot reach, and the paper's battery,
which pays for far more than its rings."""


def fly(*overrides: str):
    return run_mission_from_config(compose_config([*overrides, "sim=kinematic"]), progress=False)


@pytest.fixture(scope="module")
def triangle():
    return {
        flag: fly(TRIANGLE, "planner=spiral", f"planner.remnants={flag}")
        for flag in ("true", "false")
    }


def test_a_spare_budget_flies_over_the_corner_the_rings_leave(triangle):
    on, off = (triangle[k].summary() for k in ("true", "false"))
    assert off["coverage_pct"] < 98.0  # the corner is left without the visits
    assert on["coverage_pct"] > off["coverage_pct"] + 2.0
    assert on["distance_flown_m"] > off["distance_flown_m"]


def test_the_visits_keep_the_budget_and_end_at_the_exit(triangle):
    s = triangle["true"].summary()
    assert s["end_reason"] == "exit" and s["energy_left_j"] > 0
    assert s["no_fly_violation_m"] == 0.0


@pytest.mark.parametrize("planner", ["spiral", "boustrophedon"])
def test_visits_on_a_field_with_no_fly_zones_keep_the_margin_and_the_budget(planner):
    s = fly("region=de_wheat_pylons", f"planner={planner}", "exit_reserve=dubins").summary()
    assert s["end_reason"] == "exit" and s["energy_left_j"] > 0
    assert s["no_fly_violation_m"] == 0.0
    assert s["no_fly_clearance_m"] >= s["no_fly_margin_m"] - 10.0  # the follower's error


def test_without_spare_budget_little_changes():
    """The paper's square takes the whole battery: the visits can pay only for what the
    final re-plan's reserve of what is left frees of the plan's (``Budget.flown_to``), and
    cost no coverage."""
    on, off = (fly("planner=boustrophedon", f"planner.remnants={f}") for f in ("true", "false"))
    gain = on.summary()["coverage_pct"] - off.summary()["coverage_pct"]
    assert -0.2 <= gain <= 1.0


class Costlier:
    """The 3-DOF flying the plan exactly, but drawing the power of a load factor
    ``factor`` times higher (an executor whose flight costs more than the plan prices it,
    like the 6-DOF's roll-ins and corrections)."""

    def __init__(self, speed_m_s: float, factor: float) -> None:
        from uavcover.mission import KinematicExecutor

        self.inner = KinematicExecutor(speed_m_s)
        self.turn_model = self.inner.turn_model
        self.factor = factor

    def start(self, x_m, y_m, psi_rad):
        self.inner.start(x_m, y_m, psi_rad)

    def fly(self, omega_rad_s, tau_s, dt_s):
        flight = self.inner.fly(omega_rad_s, tau_s, dt_s)
        return {**flight, "load_factor": flight["load_factor"] * self.factor}


@pytest.mark.parametrize("planner", ["boustrophedon", "spiral"])
def test_a_flight_costlier_than_planned_still_gets_home(planner):
    """The plan keeps 2 % of the budget for tracking; a flight at a 4 % higher load factor
    (about 6 % more power) trims the rest of the pattern to the overhead it measures and
    still ends at the exit."""
    from uavcover.mission import run_mission

    scenario = build_scenario(compose_config([f"planner={planner}", "sim=kinematic"]))
    plain = run_mission(scenario, Costlier(scenario.vehicle.speed_m_s, 1.0)).summary()
    costly = run_mission(scenario, Costlier(scenario.vehicle.speed_m_s, 1.04)).summary()
    assert plain["end_reason"] == "exit"
    assert costly["end_reason"] == "exit" and costly["energy_left_j"] > 0
    assert costly["coverage_pct"] < plain["coverage_pct"]  # the rest was trimmed for it


BENCHMARK = (
    "turn_rates=range",
    "turn_rates.bound_rad_s=0.3142",
    "cost=decision",
    "constraint=energy",
    "power=maneuver",
)
"""The field benchmark's settings (conf/experiment/fields.yaml), on the 3-DOF."""


@pytest.mark.parametrize("region", ["l_shape", "field_no_fly"])
@pytest.mark.parametrize("planner", ["spiral", "boustrophedon"])
def test_a_survey_that_leaves_the_field_uncovered_spends_the_battery(region, planner):
    """The final re-plan spends what the plan's fit, its reserve and the executor leave:
    a survey ends with at most 5 % of the battery unless it covers the field (without the
    in-flight reserve of what is left and the last visit flown part of the way, the
    L-shape's spiral went home with 6 %)."""
    s = fly(f"region={region}", f"planner={planner}", *BENCHMARK).summary()
    assert s["end_reason"] == "exit" and s["no_fly_violation_m"] == 0.0
    left_pct = 100.0 * s["energy_left_j"] / s["energy_budget_j"]
    assert left_pct <= 5.0 or s["coverage_pct"] >= 99.0


def test_a_re_plan_in_flight_keeps_the_margin_of_what_is_left():
    """In flight the reserve is ``energy_margin`` of what is still to fly (the overhead is
    measured and priced in), never less than ``IN_FLIGHT_RESERVE`` of the plan's; outside
    the re-plan the plan's limit holds."""
    from uavcover.planners.survey import IN_FLIGHT_RESERVE, Budget

    scenario = build_scenario(compose_config([]))
    b = Budget(scenario, 0.02)
    total, plan_limit = b.total, b.limit
    assert plan_limit == pytest.approx(0.98 * total)
    with b.flown_to(0.0, 1.0):  # nothing flown yet: the plan's reserve
        assert b.limit == pytest.approx(plan_limit)
    with b.flown_to(0.9 * total, 1.03) as inside:  # 10 % left: a reserve of ...
        floor = 0.02 * IN_FLIGHT_RESERVE * total
        assert inside.limit == pytest.approx(total - max(0.02 * 0.1 * total, floor))
        assert inside.limit > plan_limit and inside.scale == 1.03
    assert b.limit == plan_limit and b.scale == 1.0


def test_in_a_wind_a_re_plan_in_flight_keeps_the_plans_reserve():
    """In a wind the overhead so far depends on the headings flown, so a re-plan in flight
    keeps the plan's reserve, however little is left to fly."""
    from uavcover.planners.survey import Budget

    scenario = build_scenario(compose_config(["wind=steady", "wind.speed_m_s=4"]))
    b = Budget(scenario, 0.02)
    plan_limit = b.limit
    with b.flown_to(0.9 * b.total, 1.03) as inside:
        assert inside.limit == pytest.approx(plan_limit) and inside.scale == 1.03
    assert b.limit == plan_limit
