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


def test_without_spare_budget_nothing_changes():
    """The paper's square takes the whole battery: the visits find nothing they can pay for."""
    on, off = (fly("planner=boustrophedon", f"planner.remnants={f}") for f in ("true", "false"))
    assert on.summary()["coverage_pct"] == pytest.approx(off.summary()["coverage_pct"], abs=0.2)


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
