"""Survey patterns, example regions, no-fly zones, exports and their bad input."""

import json
import math

import numpy as np
import pytest
import shapely
import shapely.ops
from conftest import compose_config, run_in_process

from uavcover.cli import run_mission_from_config
from uavcover.export import read_plan_waypoints
from uavcover.params import ParameterError
from uavcover.planners.lanes import (
    Estimate,
    Layout,
    Prices,
    Tour,
    covered_m2,
    fit,
    lane_cells,
    swept,
)
from uavcover.regions import EXAMPLES_DIR, LocalFrame, load_area

R = 50.0
EXAMPLES = sorted(p.stem for p in EXAMPLES_DIR.glob("*.geojson"))
PLANNERS = ["rhc", "boustrophedon", "spiral"]


def test_boustrophedon_lanes_on_a_rectangle_cover_it_in_one_cell():
    w, h = 900.0, 600.0  # h is a multiple of the swath 2 r: lanes exactly 2 r apart
    rect = shapely.box(0, 0, w, h)
    (cell,) = lane_cells(rect, 0.0, R, 2 * R, 0.0)
    assert len(cell.legs) == h / (2 * R)
    ys = [leg.y0 for leg in cell.legs]
    assert np.allclose(np.diff(ys), 2 * R) and ys[0] == pytest.approx(R)
    # spacing 2 r: the footprint reaches the edge across the whole strip only at the edge
    assert all(leg.x0 == pytest.approx(0.0) and leg.x1 == pytest.approx(w) for leg in cell.legs)
    assert covered_m2(list(cell.legs), R, rect) == pytest.approx(w * h, rel=1e-3)


def test_boustrophedon_cells_split_where_the_lanes_do():
    # a U: two arms joined at the bottom; lanes along x cut the arms apart above the base
    u = shapely.box(0, 0, 600, 600).difference(shapely.box(200, 200, 400, 700))
    cells = lane_cells(u, 0.0, R, 2 * R, 0.0)
    assert len(cells) == 3  # the base, and each arm
    for cell in cells:
        ys = [leg.y0 for leg in cell.legs]
        assert np.all(np.diff(ys) > 0)  # consecutive lanes
        for leg in cell.legs:
            assert u.buffer(1e-6).contains(shapely.LineString([(leg.x0, leg.y0), (leg.x1, leg.y1)]))
    # a band across the field splits it: two cells, neither crossing the band
    band = shapely.box(0, 280, 600, 320)
    split = shapely.box(0, 0, 600, 600).difference(band)
    cells = lane_cells(split, 0.0, R, 2 * R, 0.0)
    assert len(cells) == 2
    assert all(not band.intersects(shapely.Point(g.x0, g.y0)) for c in cells for g in c.legs)


@pytest.fixture(scope="module")
def example_runs():
    runs = {}
    for region in EXAMPLES + ["paper_square"]:
        for planner in PLANNERS:
            cfg = compose_config(
                [
                    f"region={region}",
                    f"planner={planner}",
                    "sim=sixdof",
                    "turn_rates.bound_rad_s=0.3142",
                ]
            )
            runs[region, planner] = run_mission_from_config(cfg)
    return runs


def test_no_planner_enters_a_no_fly_zone_on_any_example(example_runs):
    for (region, planner), result in example_runs.items():
        s = result.summary()
        assert s["no_fly_violation_m"] == 0.0, (region, planner)
        zones = result.scenario.no_fly_wkt
        if zones:
            path = shapely.LineString(
                np.column_stack([result.trajectory["x_m"], result.trajectory["y_m"]])
            )
            assert not path.intersects(shapely.from_wkt(zones)), (region, planner)


def test_energy_aware_patterns_end_at_the_exit_with_battery_left(example_runs):
    for (region, planner), result in example_runs.items():
        s = result.summary()
        assert s["energy_left_j"] >= 0.0
        assert result.trajectory["energy_left_j"].min() >= 0.0
        if planner != "rhc":
            assert s["reached_exit"], (region, planner)


def test_patterns_cover_non_convex_regions(example_runs):
    for region in EXAMPLES:
        for planner in ("boustrophedon", "spiral"):
            assert example_runs[region, planner].summary()["coverage_pct"] > 50.0


def test_geojson_round_trip_to_local_metres_and_back():
    path = EXAMPLES_DIR / "l_shape.geojson"
    doc = json.loads(path.read_text())
    original = shapely.geometry.shape(doc["features"][0]["geometry"])
    area = load_area(str(path))
    back = area.frame.to_lonlat(area.region)
    assert back.symmetric_difference(original).area < 1e-12 * original.area + 1e-14
    assert area.region.area == pytest.approx(598_100, rel=0.01)  # true metres, not degrees


def test_mission_files_load_back_and_the_plan_reproduces_the_path(tmp_path):
    proc = run_in_process(
        [
            "region=field_no_fly",
            "planner=boustrophedon",
            "sim=kinematic",
            "turn_rates.bound_rad_s=0.3142",
            "hydra.run.dir=run",
        ],
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    run = tmp_path / "run"
    geo = json.loads((run / "mission.geojson").read_text())
    roles = {f["properties"]["role"] for f in geo["features"]}
    assert {"region", "no_fly", "flown_path", "covered"} <= roles
    plan = json.loads((run / "mission.plan").read_text())
    assert plan["fileType"] == "Plan" and plan["mission"]["items"]
    survey = [i for i in plan["mission"]["items"] if i["command"] == 16]  # NAV_WAYPOINT
    assert survey and all(i["Altitude"] == 121.92 and i["frame"] == 3 for i in survey)
    assert any(not f["inclusion"] for f in plan["geoFence"]["polygons"])  # the no-fly zone
    # the waypoints, brought back to local metres, trace the survey path within tolerance
    area = load_area(str(EXAMPLES_DIR / "field_no_fly.geojson"))
    latlon = read_plan_waypoints(run / "mission.plan")
    wps = area.frame.to_local(shapely.LineString(latlon[:, ::-1]))
    same = compose_config(
        [
            "region=field_no_fly",
            "planner=boustrophedon",
            "sim=kinematic",
            "turn_rates.bound_rad_s=0.3142",
        ]
    )
    ref = run_mission_from_config(same).reference_xy  # the same run, in this process
    reference = shapely.LineString(ref)
    tolerance = 2.0  # export.waypoint_tolerance_m
    # the survey waypoints run from the takeoff's climb-out to the landing approach: between
    # their first and last they trace the survey path
    first, last = (reference.project(shapely.Point(p)) for p in (wps.coords[0], wps.coords[-1]))
    surveyed = shapely.ops.substring(reference, first, last)
    assert wps.hausdorff_distance(surveyed) <= tolerance + 0.01


def test_local_frame_is_north_east():
    frame = LocalFrame(8.0, 47.0)
    p = frame.to_local(shapely.Point(8.0, 47.01))  # 0.01 deg north: about 1112 m
    assert p.x == pytest.approx(1112, rel=0.01) and abs(p.y) < 1e-6


def write(tmp_path, name, doc):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


SQUARE = [[[8.0, 47.0], [8.01, 47.0], [8.01, 47.01], [8.0, 47.01], [8.0, 47.0]]]


def fc(*features):
    return {"type": "FeatureCollection", "features": list(features)}


def poly(coords, **props):
    return {
        "type": "Feature",
        "geometry": {"type": "Polygon", "coordinates": coords},
        "properties": props,
    }


BAD_FILES = {
    "missing.geojson": (None, "no such file"),
    "broken.geojson": ("{not json", "not valid JSON"),
    "line.geojson": (
        fc(
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "LineString", "coordinates": [[8, 47], [8.01, 47]]},
            }
        ),
        "LineString",
    ),
    "projected.geojson": (
        fc(poly([[[500000, 5200000], [501000, 5200000], [501000, 5201000], [500000, 5200000]]])),
        "not lon/lat",
    ),
    "bowtie.geojson": (
        fc(poly([[[8, 47], [8.01, 47.01], [8.01, 47], [8, 47.01], [8, 47]]])),
        "Self-intersection",
    ),
    "entry_in_zone.geojson": (
        fc(
            poly(SQUARE),
            poly(
                [[[8.0, 47.0], [8.002, 47.0], [8.002, 47.002], [8.0, 47.002], [8.0, 47.0]]],
                no_fly=True,
            ),
        ),
        "no-fly",
    ),
    "exit_in_zone.geojson": (
        fc(
            poly(SQUARE),
            poly(
                [[[8.0, 47.008], [8.002, 47.008], [8.002, 47.01], [8.0, 47.01], [8.0, 47.008]]],
                no_fly=True,
            ),
            {
                "type": "Feature",
                "properties": {"role": "exit"},
                "geometry": {"type": "Point", "coordinates": [8.001, 47.009]},
            },
        ),
        "no-fly",
    ),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_region_files_get_one_line_exit_2_and_no_files(tmp_path, name):
    doc, words = BAD_FILES[name]
    src = tmp_path / "in"
    src.mkdir()
    path = src / name if doc is None else write(src, name, doc)
    work = tmp_path / "work"
    work.mkdir()
    proc = run_in_process([f"region={path}", "sim=kinematic", "hydra.run.dir=run"], work)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in proc.stderr
    assert list(work.iterdir()) == []


def test_unknown_region_name_lists_the_shipped_ones():
    with pytest.raises(ParameterError, match="l_shape"):
        load_area("no_such_region")


FIELD_900_BY_700 = [
    "region='POLYGON((0 0, 900 0, 900 700, 0 700, 0 0))'",
    "mission.entry.x_m=20",
    "mission.entry.y_m=20",
    "mission.exit.x_m=20",
    "mission.exit.y_m=680",
    "sim=kinematic",
    "turn_rates.bound_rad_s=0.3142",
]
"""A 900 m x 700 m field entered and left on its west side, on the 3-DOF at the paper's bound."""
CORRIDOR_FIELD = [
    *FIELD_900_BY_700,
    "no_fly='POLYGON((430 -50, 460 -50, 470 750, 440 750, 430 -50))'",
]


@pytest.mark.parametrize("planner", ["boustrophedon", "spiral"])
def test_surveys_keep_out_of_a_corridor_that_splits_the_field(planner):
    # the corridor runs past both edges: the far half is reached round its ends, never across
    result = run_mission_from_config(compose_config([*CORRIDOR_FIELD, f"planner={planner}"]))
    s = result.summary()
    assert s["no_fly_violation_m"] == 0.0
    assert s["no_fly_clearance_m"] > 0.0
    assert s["end_reason"] == "exit"
    planned = shapely.LineString(result.reference_xy)
    zone = shapely.from_wkt(result.scenario.no_fly_wkt)
    assert planned.distance(zone) >= result.scenario.no_fly_margin_m - 1e-6


@pytest.mark.parametrize("deg", [0.0, 30.0, 45.0, 90.0, 137.0])
def test_a_square_swept_along_a_direction_gains_two_reaches_times_its_width(deg):
    a, reach = 10.0, 5.0
    t = np.radians(deg)
    width = a * (abs(np.cos(t)) + abs(np.sin(t)))  # the square's width across the sweep
    g = swept(shapely.box(0, 0, a, a), t, reach)
    assert g.area == pytest.approx(a * a + 2 * reach * width, rel=1e-9)


def test_a_swept_l_shape_is_every_point_its_translates_reach():
    ell = shapely.Polygon([(0, 0), (10, 0), (10, 2), (2, 2), (2, 10), (0, 10)])
    g = swept(ell, np.radians(20.0), 3.0)
    pts = np.random.default_rng(0).uniform(-5, 15, (20_000, 2))
    reached = np.zeros(len(pts), dtype=bool)
    for s in np.linspace(-3.0, 3.0, 1201):  # translates 5 mm apart
        dx, dy = s * np.cos(np.radians(20.0)), s * np.sin(np.radians(20.0))
        reached |= shapely.contains_xy(ell, pts[:, 0] - dx, pts[:, 1] - dy)
    inside = shapely.contains_xy(g, pts[:, 0], pts[:, 1])
    assert (reached & ~inside).sum() == 0  # the sweep holds every translate
    assert (inside & ~reached).sum() <= 3  # and little more (points within 5 mm of one)


def test_boustrophedon_lanes_pass_a_zone_at_the_margin_and_end_a_turn_radius_before_it():
    """Before: the zones were grown by margin + turn radius all round, so the lanes beside a
    small zone stopped short and left uncovered bands on both sides of it."""
    zone = "POLYGON((300 330, 600 330, 600 350, 300 350, 300 330))"
    cfg = compose_config(
        [
            *FIELD_900_BY_700,
            f"no_fly='{zone}'",
            "planner=boustrophedon",
            "planner.sweep_angle_deg=0",
            "battery.capacity_mah=20000",  # everything fits: the layout alone decides
            "planner.remnants=false",
        ]
    )
    result = run_mission_from_config(cfg)
    s = result.summary()
    assert s["no_fly_violation_m"] == 0.0 and s["end_reason"] == "exit"
    margin = result.scenario.no_fly_margin_m
    turn = result.scenario.vehicle.speed_m_s / result.scenario.omega_bound_rad_s
    zone = shapely.from_wkt(zone)
    path = shapely.LineString(result.reference_xy)
    assert path.distance(zone) >= margin - 1e-6
    assert path.distance(zone) < margin + 0.5 * turn  # a lane passes beside it
    uncovered_near = result.uncovered.intersection(zone.buffer(margin + R)).difference(zone)
    assert uncovered_near.area < 0.05 * zone.buffer(margin + R).difference(zone).area


def test_a_survey_with_no_room_to_leave_the_entry_is_refused():
    # the entry sits in a pocket walled in by zones closer than the margin allows
    walls = "MULTIPOLYGON(((0 40, 200 40, 200 60, 0 60, 0 40)), ((40 0, 60 0, 60 30, 40 30, 40 0)))"
    cfg = compose_config(
        [
            "region='POLYGON((0 0, 800 0, 800 800, 0 800, 0 0))'",
            f"no_fly='{walls}'",
            "mission.entry.x_m=20",
            "mission.entry.y_m=20",
            "planner=boustrophedon",
            "sim=kinematic",
        ]
    )
    with pytest.raises(ParameterError, match="no_fly_margin_m"):
        run_mission_from_config(cfg)


def test_boustrophedon_ranks_directions_by_what_the_whole_sampled_path_sees(monkeypatch):
    """A comb's lanes are short pieces: what the connections and turns between them see is a
    large share of the coverage, so the directions are ranked by the sampled path's footprint
    (lanes and connections), which holds at least what the lanes alone cover."""
    from uavcover.planners import boustrophedon as b

    fingers = [shapely.box(x, 0, x + 150, 700) for x in (0, 300, 600)]
    comb = shapely.union_all([shapely.box(0, 0, 900, 250), *fingers]).wkt
    scores = []
    seen = b.BoustrophedonPlanner._seen

    def recorded(self, layout, builder, entry):
        score = seen(self, layout, builder, entry)
        lanes = covered_m2(
            layout.legs(), self.coverage.footprint.half_width_m, self.coverage.region
        )
        scores.append((score, lanes, self.coverage.region.area))
        return score

    monkeypatch.setattr(b.BoustrophedonPlanner, "_seen", recorded)
    cfg = compose_config([*FIELD_900_BY_700, f"region='{comb}'", "planner=boustrophedon"])
    result = run_mission_from_config(cfg)
    assert len(scores) >= len(b.candidate_angles(shapely.from_wkt(comb)))
    for score, lanes, area in scores:
        assert lanes - 1.0 <= score <= area + 1e-6
    assert any(score > lanes * 1.05 for score, lanes, _ in scores)  # the connections count
    assert result.summary()["end_reason"] == "exit"


def _comb_layout():
    """A comb-shaped field with a zone beside it, its lanes along x in the tour's order, and
    the estimate of flying them from an entry to an exit (the 0.3142 rad/s turn radius)."""
    from uavcover.airspace import Airspace

    field = shapely.box(0, 0, 1200, 900).difference(
        shapely.union_all([shapely.box(200 + 300 * i, 300, 300 + 300 * i, 900) for i in range(3)])
    )
    zone = shapely.box(520, 100, 560, 140)
    airspace = Airspace(zone, 10.0, 45.3)
    area = field.difference(zone.buffer(60.0))
    entry, exit_xy = (10.0, 10.0, 0.5), (1190.0, 10.0)
    cells = lane_cells(area, 0.0, R, 2 * R * 0.98, 50.0)
    prices = Prices(1.0, 1.3, 45.3)
    order, options = Tour(cells, entry, exit_xy, prices, airspace).best()
    layout = Layout([cells[i] for i in order], options)
    return field, layout, Estimate(entry, exit_xy, prices, airspace)


def test_a_tour_cut_after_any_leg_is_priced_as_the_sum_of_its_steps_and_the_way_home():
    """The estimate splits a flight into one step per leg and the leg home, so the cost of
    the tour cut after leg k is the first k steps plus the way home from leg k's end."""
    from dataclasses import replace

    _, layout, estimate = _comb_layout()
    legs = layout.legs()
    assert len(legs) > 6
    steps, homes = estimate.steps(legs), estimate.homes(legs)
    assert np.all(steps > 0) and np.all(homes > 0)
    for k in range(1, len(legs) + 1):
        cut = estimate(replace(layout, cut=k))
        assert cut == pytest.approx(steps[:k].sum() + homes[k - 1], rel=1e-12)
    # each step costs at least its leg's straight metres and its turn at the straight price
    lengths = np.array([leg.length_m for leg in legs])
    assert np.all(steps >= lengths - 1e-9)


@pytest.mark.parametrize("share", [0.3, 0.6, 0.9])
def test_fit_spends_the_limit_without_passing_it(share):
    """What ``fit`` flies costs at most the limit, and the least shortening that fits is
    found: a metre less of it would not fit; what it chose covers at least what the other
    way of spending the budget covers."""
    from dataclasses import replace

    from uavcover.planners.lanes import SHORTEN_TOLERANCE_M, _cut, _shortening

    field, layout, estimate = _comb_layout()
    limit = share * estimate(layout)
    chosen = fit(layout, limit, estimate, field, R)
    assert estimate(chosen) <= limit
    d = _shortening(layout, limit, estimate)
    if d is not None:
        assert estimate(replace(layout, shortened_m=d)) <= limit
        assert estimate(replace(layout, shortened_m=max(d - SHORTEN_TOLERANCE_M, 0.0))) > limit
    cut = _cut(layout, limit, estimate)
    assert cut is not None and estimate(cut) <= limit
    others = [replace(layout, shortened_m=d)] if d is not None else []
    best_other = max(covered_m2(lay.legs(), R, field) for lay in [cut, *others])
    assert covered_m2(chosen.legs(), R, field) == pytest.approx(best_other)


def test_routes_pair_by_pair_match_every_pair_and_the_graph_route():
    """``route_lengths`` (one pair per row, hidden pairs routed together) gives the diagonal
    of ``pairwise`` (every pair), and both the length of the shortest polyline ``route``
    finds on the visibility graph: straight where the pair sees each other, round the zone
    where it does not."""
    from uavcover.airspace import Airspace

    zones = shapely.union_all([shapely.box(300, 300, 700, 340), shapely.box(480, 500, 520, 900)])
    airspace = Airspace(zones, 10.0, 45.3)
    rng = np.random.default_rng(7)
    pts = rng.uniform(0, 1000, size=(80, 2))
    pts = pts[~shapely.intersects_xy(airspace.keep_out, pts[:, 0], pts[:, 1])]
    a, b = pts[: len(pts) // 2], pts[len(pts) // 2 : 2 * (len(pts) // 2)]
    paired = airspace.route_lengths(a, b)
    every = airspace.pairwise(a, b)
    np.testing.assert_array_equal(paired, np.diag(every))
    hidden = 0
    for p, q, length in zip(a, b, paired, strict=True):
        poly = airspace.route(p, q)
        assert poly is not None
        assert length == pytest.approx(float(shapely.LineString(poly).length), rel=1e-9)
        hidden += len(poly) > 2
    assert hidden >= 5  # the zones hide enough pairs for the routed branch to count


def test_a_tour_of_many_cells_is_two_opt_optimal():
    """With more cells than are ordered exhaustively, the tour is nearest neighbour then
    2-opt: no reversal of a stretch of its order costs less."""
    from uavcover.airspace import Airspace
    from uavcover.planners.lanes import EXHAUSTIVE_CELLS

    teeth = shapely.union_all([shapely.box(150 * i, 300, 150 * i + 100, 900) for i in range(8)])
    field = shapely.union_all([shapely.box(0, 0, 1150, 300), teeth])
    cells = lane_cells(field, 0.0, R, 2 * R * 0.98, 50.0)
    assert len(cells) > EXHAUSTIVE_CELLS
    tour = Tour(cells, (10.0, 10.0, 0.5), (1140.0, 10.0), Prices(1.0, 1.3, 45.3), Airspace(None))
    order, options = tour.best()
    assert sorted(order) == list(range(len(cells)))
    cost, best_options = tour.cost(order)
    assert options == best_options
    n = len(order)
    for i in range(n - 1):
        for j in range(i + 1, n):
            cand = order[:i] + order[i : j + 1][::-1] + order[j + 1 :]
            assert tour.cost(cand)[0] >= cost - 1e-9


def _l_field():
    """An L of 100 m wide arms, 2.5 km each (x north, y east), the corner at the origin."""
    return shapely.union_all([shapely.box(0, 0, 100, 2500), shapely.box(0, 0, 2500, 100)])


def test_a_long_lane_beside_short_pieces_is_a_cell_of_its_own():
    """Lanes along y: the arm along y is one long lane, the arm along x is crossed by short
    pieces; they share a strip at the corner but are two cells, so the tour can fly one part
    of the way and the other whole."""
    from uavcover.planners.lanes import LINK_SHARE

    cells = lane_cells(_l_field(), math.pi / 2, R, 2 * R * 0.98, 50.0)
    lengths = sorted((len(c.legs), max(g.length_m for g in c.legs)) for c in cells)
    assert len(cells) >= 2
    long_cells = [c for c in cells if max(g.length_m for g in c.legs) > 1000]
    assert len(long_cells) == 1 and len(long_cells[0].legs) == 1, lengths
    for c in cells:  # neighbours within a cell run side by side for LINK_SHARE of the longer
        for a, b in zip(c.legs[:-1], c.legs[1:], strict=True):
            ya, yb = sorted((a.y0, a.y1)), sorted((b.y0, b.y1))
            shared = min(ya[1], yb[1]) - max(ya[0], yb[0])
            assert shared >= LINK_SHARE * max(a.length_m, b.length_m) - 1e-6


def test_an_l_field_spends_its_battery_on_both_arms():
    """The field flown with less battery than both arms need: the plan covers one arm and part
    of the other and ends at the exit with little of the battery left, not one arm alone."""
    wkt = _l_field().wkt
    cfg = compose_config(
        [
            f"region='{wkt}'",
            "planner=boustrophedon",
            "sim=kinematic",
            "turn_rates.bound_rad_s=0.3142",
        ]
    )
    s = run_mission_from_config(cfg, progress=False).summary()
    assert s["end_reason"] == "exit"
    assert s["energy_left_j"] < 0.1 * s["energy_budget_j"]
    assert s["coverage_pct"] > 60.0  # one arm alone is 51 %
