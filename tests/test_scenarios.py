"""The scenario family (uavcover/scenarios.py): where drawn entries lie, how they head,
that a seed reproduces them, and that scenario 0 is the mission as configured."""

import math

import numpy as np
import pytest
import shapely
from conftest import compose_scenario, run_in_process

from uavcover.params import ParameterError, Scenario
from uavcover.scenarios import HEADING_SPREAD_DEG, draw_entry

SQUARE = shapely.box(10.0, 10.0, 783.36, 783.36)
EXIT = (10.0, 783.36)
NO_ZONES = shapely.MultiPolygon()


def draws(n: int, seed: int = 0, region=SQUARE, no_fly=NO_ZONES, keep_off=0.0):
    return [
        draw_entry(
            region, no_fly, EXIT, capture_radius_m=50.0, keep_off_m=keep_off, seed=seed, index=k
        )
        for k in range(1, n + 1)
    ]


def test_drawn_entries_lie_on_the_boundary_heading_within_the_spread_of_the_centroid():
    c = SQUARE.centroid
    for pose in draws(200):
        assert SQUARE.exterior.distance(shapely.Point(pose.x_m, pose.y_m)) < 1e-6
        to_centroid = math.atan2(c.y - pose.y_m, c.x - pose.x_m)
        off = abs(math.remainder(pose.psi_rad - to_centroid, 2 * math.pi))
        assert off <= math.radians(HEADING_SPREAD_DEG) + 1e-12
        assert math.dist((pose.x_m, pose.y_m), EXIT) > 100.0


def test_entries_spread_over_the_whole_boundary():
    # uniform by length: each side of the square gets about a quarter of the draws
    sides = np.zeros(4)
    for pose in draws(400):
        x, y = pose.x_m, pose.y_m
        side = [abs(y - 10.0), abs(x - 783.36), abs(y - 783.36), abs(x - 10.0)]
        sides[int(np.argmin(side))] += 1
    assert sides.min() > 60


def test_a_seed_reproduces_its_scenarios_and_another_seed_differs():
    assert draws(5, seed=7) == draws(5, seed=7)
    assert draws(5, seed=7) != draws(5, seed=8)
    # scenario k does not depend on how many others were drawn
    assert draws(3, seed=7)[2] == draws(9, seed=7)[2]


def test_drawn_entries_keep_off_the_no_fly_zones():
    zone = shapely.box(300.0, 0.0, 500.0, 200.0)  # sits on the south edge
    for pose in draws(100, no_fly=zone, keep_off=60.0):
        assert zone.distance(shapely.Point(pose.x_m, pose.y_m)) > 60.0


def test_a_region_with_no_room_for_an_entry_is_refused():
    tiny = shapely.box(0.0, 700.0, 60.0, 790.0)  # all of it within 100 m of the exit
    with pytest.raises(ParameterError, match="scenario.index=1"):
        draws(1, region=tiny)


def test_scenario_0_is_the_paper_mission():
    assert compose_scenario([]).entry == Scenario().entry
    assert compose_scenario(["scenario.seed=5"]).entry == Scenario().entry


def test_a_drawn_scenario_reaches_the_scenario_and_its_summary():
    s = compose_scenario(["scenario.index=4", "scenario.seed=2"])
    assert (s.scenario_index, s.scenario_seed) == (4, 2)
    region = shapely.from_wkt(s.region_wkt)
    assert s.entry == draws(4, seed=2, region=region)[3]


@pytest.mark.parametrize(
    ("override", "words"),
    [
        ("scenario.index=-1", "scenario.index=-1: must be an integer >= 0"),
        ("scenario.seed=-3", "scenario.seed=-3: must be an integer >= 0"),
        ("scenario.count=0", "scenario.count=0: must be an integer >= 1"),
    ],
)
def test_bad_scenario_keys_get_one_line_and_exit_2(tmp_path, override, words):
    proc = run_in_process([override, "sim=kinematic", "hydra.run.dir=run"], tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_drawn_entry_and_a_given_one_are_exclusive():
    with pytest.raises(ParameterError, match="mission.entry.x_m must stay unset"):
        compose_scenario(["scenario.index=2", "mission.entry.x_m=100"])
