"""The receding-horizon planner and no-fly zones: a hard constraint on every candidate's
swept path, with the margin, and a way home routed round the zones."""

import math

import numpy as np
import pytest
import shapely
from conftest import compose_config

from uavcover.airspace import Airspace
from uavcover.cli import run_mission_from_config
from uavcover.config import build_scenario
from uavcover.planners.homeward import WayHome, way_home
from uavcover.planners.rhc import MARGIN_WEIGHT, ZONE_WEIGHT

SQUARE = "region='POLYGON((0 0, 800 0, 800 800, 0 800, 0 0))'"
KINEMATIC = ["sim=kinematic", "turn_rates.bound_rad_s=0.3142"]


def fly(overrides: list[str]):
    return run_mission_from_config(compose_config([*KINEMATIC, "planner=rhc", *overrides]))


def kept_margin_m(result) -> float:
    """The least clearance a path that stays out of the keep-out has [m]: the keep-out is
    the zones buffered by the margin with shapely's 8 segments a quarter circle, whose
    chords round a corner come within margin cos(pi / 32) of it."""
    return result.scenario.no_fly_margin_m * math.cos(math.pi / 32) - 1e-6


def flown_clearance_m(result) -> float:
    """Closest approach of the flown path to the zones, from the trajectory itself [m]."""
    tr = result.trajectory
    path = shapely.LineString(np.column_stack([tr["x_m"], tr["y_m"]]))
    return float(path.distance(shapely.from_wkt(result.scenario.no_fly_wkt)))


@pytest.mark.parametrize("tau", [2, 6])
def test_a_zone_straight_ahead_of_the_entry_is_never_entered(tau):
    # the entry heads for the zone's middle: flying on would cross it within 20 s
    zone = "POLYGON((300 200, 420 200, 420 560, 300 560, 300 200))"
    result = fly(
        [
            SQUARE,
            f"no_fly='{zone}'",
            "mission.entry.x_m=20",
            "mission.entry.y_m=380",
            "mission.entry.heading_deg=0",  # along +x, at the zone
            f"tau={tau}",
        ]
    )
    s = result.summary()
    assert s["no_fly_violation_m"] == 0.0
    # on the model it plans on, the flown path keeps the margin
    assert flown_clearance_m(result) >= kept_margin_m(result)
    # the summary's clearance is the samples' (every dt), the path's between them is as close
    assert s["no_fly_clearance_m"] == pytest.approx(flown_clearance_m(result), abs=0.05)


@pytest.mark.parametrize("reserve", ["straight", "dubins"])
def test_a_corridor_that_splits_the_field_is_crossed_only_round_its_ends(reserve):
    corridor = "POLYGON((430 -50, 460 -50, 470 750, 440 750, 430 -50))"
    result = fly(
        [
            "region='POLYGON((0 0, 900 0, 900 700, 0 700, 0 0))'",
            f"no_fly='{corridor}'",
            "mission.entry.x_m=20",
            "mission.entry.y_m=20",
            "mission.exit.x_m=20",
            "mission.exit.y_m=680",
            f"exit_reserve={reserve}",
        ]
    )
    s = result.summary()
    assert s["no_fly_violation_m"] == 0.0
    assert flown_clearance_m(result) >= kept_margin_m(result)
    if reserve == "dubins":  # the reserve that prices the turn home (the paper's may fall short)
        assert s["end_reason"] == "exit"


def test_without_zones_the_mission_is_the_zone_free_one():
    # a zone far outside the region's reach changes no decision
    far = "POLYGON((5000 5000, 5100 5000, 5100 5100, 5000 5100, 5000 5000))"
    plain = fly([SQUARE, "mission.max_steps=15"])
    zoned = fly([SQUARE, f"no_fly='{far}'", "mission.max_steps=15"])
    for key in ("x_m", "y_m", "omega_cmd_rad_s"):
        np.testing.assert_array_equal(plain.trajectory[key], zoned.trajectory[key])


def test_the_way_home_round_a_zone_is_longer_than_the_straight_line_and_keeps_the_margin():
    zone = "POLYGON((300 100, 500 100, 500 700, 300 700, 300 100))"
    scenario = build_scenario(
        compose_config(
            [*KINEMATIC, SQUARE, f"no_fly='{zone}'", "mission.exit.x_m=780", "mission.exit.y_m=400"]
        )
    )
    region = shapely.from_wkt(scenario.region_wkt)
    space = Airspace.build(scenario)
    home = way_home(region, space, scenario)
    assert isinstance(home, WayHome)
    start = (100.0, 400.0)  # the zone stands between it and the exit
    first, rest = home.first_leg(start)
    straight = math.dist(start, scenario.exit_xy)
    routed = math.dist(start, first) + rest
    assert routed > straight
    # the first leg keeps the margin, and so does the rest of the route by construction
    assert space.clear(np.array([start[0], first[0]]), np.array([start[1], first[1]]))
    # the length agrees with the airspace's own shortest route
    assert routed == pytest.approx(float(space.distance_to(scenario.exit_xy, np.array([start]))[0]))
    # in sight of the exit the first leg is the exit itself
    assert home.first_leg((700.0, 400.0)) == (scenario.exit_xy, 0.0)


def test_route_nodes_round_a_finely_drawn_zone_are_few_and_change_no_route_much(monkeypatch):
    """A turbine drawn as a 64-gon: its grown outline, thinned to 1 m, keeps a subset of its
    vertices (each still exactly the gap off the zone), a node every ~11 deg, not every 3
    deg; routes round it are within 0.5 % of those through every vertex."""
    import uavcover.airspace as airspace

    zone = shapely.Point(0, 0).buffer(40.0, quad_segs=16)  # 64 vertices
    fine = Airspace(zone, margin_m=15.0, turn_radius_m=54.0)
    gap = 54.0 + airspace.ROUTE_NODE_GAP_M
    d = shapely.distance(zone, shapely.points(fine.nodes))
    assert np.allclose(d, gap, atol=1e-6)
    assert len(fine.nodes) <= 32
    monkeypatch.setattr(airspace, "ROUTE_NODE_TOLERANCE_M", 0.0)
    every = Airspace(zone, margin_m=15.0, turn_radius_m=54.0)
    assert len(every.nodes) >= 4 * len(fine.nodes)
    angles = np.radians(np.arange(0, 360, 15))
    starts = np.column_stack([300 * np.cos(angles), 300 * np.sin(angles)])
    for goal in ((-300.0, 0.0), (0.0, 250.0)):
        a, b = fine.distance_to(goal, starts), every.distance_to(goal, starts)
        assert np.all(np.isfinite(a)) and np.all(a >= b - 1e-6)
        assert np.all(a <= 1.005 * b)


def test_the_way_home_from_outside_a_non_convex_region_goes_round_the_zones():
    """A turn can take the vehicle outside the region, where the routes that also keep off
    the outside find no node in sight. The way home then rounds the zones alone (it may
    cross the region's edge, never a zone); before, it ran straight to the exit through the
    zone between."""
    from uavcover.airspace import build_region
    from uavcover.coverage import CoverageMap
    from uavcover.footprint import footprint_of
    from uavcover.params import Pose
    from uavcover.planners.rhc import RecedingHorizonPlanner

    ell = "POLYGON((0 0, 800 0, 800 300, 300 300, 300 800, 0 800, 0 0))"
    zone = "POLYGON((120 300, 180 300, 180 700, 120 700, 120 300))"  # across the west arm
    sc = build_scenario(
        compose_config(
            [
                *KINEMATIC,
                f"region='{ell}'",
                f"no_fly='{zone}'",
                "exit_reserve=dubins",
                "mission.exit.x_m=150",
                "mission.exit.y_m=150",
            ]
        )
    )
    planner = RecedingHorizonPlanner(sc, CoverageMap(build_region(sc), footprint_of(sc.sensor)))
    start = Pose(150.0, 860.0, -math.pi / 2)  # 60 m north of the arm, heading south at the zone
    assert planner.way_home.first_leg((start.x_m, start.y_m)) is None
    path = planner.lay_out_home(start)
    line = shapely.LineString(np.column_stack([path.x, path.y]))
    keep_out = Airspace.build(sc).keep_out
    assert shapely.intersection(line, keep_out).length < 1e-6
    assert math.dist((path.x[-1], path.y[-1]), sc.exit_xy) < 1e-6
    reach = planner.home((start.x_m, start.y_m), start.psi_rad, 0.0)[0]
    assert reach > math.dist((start.x_m, start.y_m), sc.exit_xy) + 5.0  # round, not across


def test_the_turn_onto_the_way_home_swings_away_from_a_zone_beside_the_vehicle():
    """The exit is in plain sight due south, the vehicle heads north 25 m east of a zone's
    keep-out: turning left onto the way home (as short as turning right) would swing
    through the zone, so it turns right, and the reserve prices that turn."""
    from uavcover.airspace import build_region
    from uavcover.coverage import CoverageMap
    from uavcover.footprint import footprint_of
    from uavcover.params import Pose
    from uavcover.planners.rhc import RecedingHorizonPlanner

    zone = "POLYGON((300 400, 400 400, 400 500, 300 500, 300 400))"
    sc = build_scenario(
        compose_config(
            [
                *KINEMATIC,
                SQUARE,
                f"no_fly='{zone}'",
                "exit_reserve=dubins",
                "mission.exit.x_m=440",
                "mission.exit.y_m=20",
            ]
        )
    )
    planner = RecedingHorizonPlanner(sc, CoverageMap(build_region(sc), footprint_of(sc.sensor)))
    start = Pose(440.0, 450.0, math.pi / 2)
    space = Airspace.build(sc)
    assert space.clear(np.array([440.0, 440.0]), np.array([450.0, 20.0]))  # in sight
    path = planner.lay_out_home(start)
    assert space.clear(path.x, path.y)
    assert path.x[1:40].max() > 440.0  # it turned east, to the right
    reach = planner.home((start.x_m, start.y_m), start.psi_rad, 0.0)[0]
    flown = float(np.sum(np.hypot(np.diff(path.x), np.diff(path.y))))
    assert reach == pytest.approx(flown, rel=0.01)


def test_in_a_steady_wind_the_turn_home_never_swings_into_a_zone():
    """In a 5 m/s wind the turn home at the rate bound has an 83 m ground radius, against the
    45 m the routes keep off the zones: on de_oilseed_strip every turn onto the way home from
    where rhc turned home (21 m from a pylon's keep-out, heading at it) ran into the zone, and
    rhc flew 48 m through it on the 3-DOF itself. Where no way home keeps out of the keep-out,
    rhc goes on with its own zone-checked candidates and lays the path out again next step."""
    result = fly(
        [
            "region=de_oilseed_strip",
            "exit_reserve=dubins",
            "constraint=energy",
            "power=maneuver",
            "wind=steady",
            "wind.speed_m_s=5",
            "wind.from_deg=250",
        ]
    )
    s = result.summary()
    assert s["no_fly_violation_m"] == 0.0
    assert flown_clearance_m(result) >= kept_margin_m(result) - 1.0  # the margin, to a step
    assert s["end_reason"] == "exit"


def test_where_every_candidate_breaks_the_keep_out_the_zone_itself_weighs_most():
    """Ranked by length in the keep-out alone, a step across a 30 m corridor (60 m in the
    keep-out with its 15 m margin) beat one that turned away inside the margin, and the
    wind sweep's rhc crossed the corridor. A metre flown in a zone now outweighs any
    length in the margin and any escape circle; a metre of the step in the margin outweighs
    the circle."""
    from uavcover.airspace import build_region
    from uavcover.coverage import CoverageMap
    from uavcover.footprint import footprint_of
    from uavcover.planners.rhc import RecedingHorizonPlanner

    corridor = "POLYGON((400 0, 430 0, 430 800, 400 800, 400 0))"
    s = build_scenario(compose_config([*KINEMATIC, SQUARE, f"no_fly='{corridor}'"]))
    planner = RecedingHorizonPlanner(s, CoverageMap(build_region(s), footprint_of(s.sensor)))
    assert s.no_fly_margin_m == 15.0
    across = planner.intrusion_m(np.array([370.0, 460.0]), np.array([300.0, 300.0]))
    assert across == pytest.approx(60.0 * MARGIN_WEIGHT + 30.0 * ZONE_WEIGHT, rel=1e-6)
    along = planner.intrusion_m(np.array([392.0, 392.0]), np.array([100.0, 700.0]))
    assert along == pytest.approx(600.0 * MARGIN_WEIGHT, rel=1e-6)
    circle = 2 * math.pi * planner.turn_m + planner.circle_reach_m(
        planner.bound
    )  # the most a circle adds
    assert along + circle < across
    assert circle < MARGIN_WEIGHT * 1.0  # a metre of the step in the margin outweighs it
    clear = planner.intrusion_m(np.array([100.0, 300.0]), np.array([300.0, 300.0]))
    assert clear == 0.0


def test_in_turbulence_rhc_keeps_a_steps_gust_displacement_off_the_zones():
    """rhc flies a step open-loop on its prediction in the mean wind; gusts carried it 20 m
    off one and into a corridor. Its keep-out grows by 2 sigma_v tau in Dryden turbulence
    (24 m in moderate at tau = 6 s), and only then."""
    from uavcover.airspace import build_region
    from uavcover.coverage import CoverageMap
    from uavcover.dryden import low_altitude_sigmas
    from uavcover.footprint import footprint_of
    from uavcover.planners.rhc import GUST_SIGMAS, RecedingHorizonPlanner, gust_allowance_m

    base = [*KINEMATIC, SQUARE, "no_fly='POLYGON((400 0, 430 0, 430 800, 400 800, 400 0))'"]

    def scenario(*extra):
        return build_scenario(compose_config([*base, *extra]))

    gusty = scenario("wind=dryden", "wind.intensity=moderate", "wind.speed_m_s=2")
    sigma_v = low_altitude_sigmas(gusty.wind.altitude_m, "moderate")[1]
    allowance = gust_allowance_m(gusty, 6.0)
    assert allowance == pytest.approx(GUST_SIGMAS * sigma_v * 6.0)
    assert 20.0 < allowance < 30.0
    assert gust_allowance_m(gusty, 2.0) == pytest.approx(allowance / 3.0)  # one step's worth
    for still in (
        scenario(),
        scenario("wind=steady"),
        scenario("wind=dryden", "planner.wind_aware=false"),
    ):
        assert gust_allowance_m(still, 6.0) == 0.0
    planner = RecedingHorizonPlanner(
        gusty, CoverageMap(build_region(gusty), footprint_of(gusty.sensor))
    )
    assert planner.airspace.margin_m == pytest.approx(gusty.no_fly_margin_m + allowance)
