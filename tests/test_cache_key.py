"""The run cache's key: what decides a run's outcome changes it, what does not leaves it."""

from conftest import compose_config

from uavcover.cache import run_key
from uavcover.config import build_scenario

SIM = {"kind": "kinematic"}


def key(*overrides: str) -> str:
    return run_key(build_scenario(compose_config(list(overrides))), SIM)


def test_the_rate_bound_matters_to_a_survey_planner_even_with_discrete_rates():
    # the survey planners turn at the range's bound whatever turn_rates says
    a = key("planner=spiral", "turn_rates=discrete", "turn_rates.bound_rad_s=0.3142")
    b = key("planner=spiral", "turn_rates=discrete", "turn_rates.bound_rad_s=0.2")
    assert a != b


def test_the_rate_bound_does_not_matter_to_rhc_over_a_discrete_set():
    a = key("turn_rates=discrete", "turn_rates.bound_rad_s=0.3142")
    b = key("turn_rates=discrete", "turn_rates.bound_rad_s=0.2")
    assert a == b
    assert a != key("turn_rates=discrete", "tau=4")
