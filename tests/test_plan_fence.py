"""mission.plan's fence holds the mission, geometrically, and its settings' bad input."""

import json
import math

import numpy as np
import pytest
import shapely
from conftest import compose_config, run_in_process
from export_runs import (
    FIELD,
    PLANNERS,
    export_all,
    fences_local,
    flown_local,
    item_points_local,
    plan,
)

from uavcover.cli import export_settings
from uavcover.params import ParameterError

# the exit 400 m behind the entry and a battery that flies ~420 m: the straight line home
# fits, but any path that turns round at the bound (45 m) and reaches the exit's 50 m
# capture circle is ~490 m long, so the mission ends by energy, short of the exit
SHORT_BATTERY = [
    "battery.capacity_mah=190",
    "mission.entry.x_m=600",
    "mission.entry.y_m=400",
    "mission.entry.heading_deg=0",
    "mission.exit.x_m=200",
    "mission.exit.y_m=400",
]
SHORT = {"short-rhc-sixdof": ["turn_rates.bound_rad_s=0.3142", *SHORT_BATTERY]}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    from export_runs import CASES

    return export_all(tmp_path_factory, {**CASES, **SHORT})


def signed_clearance(fence, points: np.ndarray) -> np.ndarray:
    """Distance to the fence's edge, negative outside [m]."""
    pts = shapely.points(points)
    d = shapely.distance(fence.boundary, pts)
    return np.where(shapely.contains(fence, pts), d, -d)


def test_every_waypoint_and_flown_sample_is_inside_the_fence_by_its_margin(runs):
    for name, run in runs.items():
        check_fence(name, run)


@pytest.mark.slow
def test_every_planner_on_every_shipped_field_exports_a_plan_its_fence_holds(tmp_path_factory):
    from export_runs import EVERY_FIELD

    runs = export_all(tmp_path_factory, EVERY_FIELD)
    assert len(runs) == 39
    for name, run in runs.items():
        check_fence(name, run)
        check_items(name, run)


def check_fence(name: str, run: dict) -> None:
    """Every item and flown sample inside the inclusion fence by its margin, none in an
    exclusion fence, and the plan's own fence report agrees."""
    margin = run["export"]["fence_margin_m"]
    inclusion, exclusion = fences_local(run)
    items, flown = item_points_local(run), flown_local(run)
    assert len(items) > 5, name
    # 1 cm for the 7-decimal round trip
    assert signed_clearance(inclusion, items).min() >= margin - 0.01, name
    assert signed_clearance(inclusion, flown).min() >= margin - 0.01, name
    if not exclusion.is_empty:
        assert not shapely.contains(exclusion, shapely.points(items)).any(), name
        assert not shapely.contains(exclusion, shapely.points(flown)).any(), name
    fence = plan(run)["uavcover"]["fence"]
    assert fence["waypoints_outside_fence"] == 0 and fence["fence_margin_m"] == margin


def test_the_field_has_no_fly_zones_as_exclusion_fences(runs):
    for planner in PLANNERS:
        polygons = plan(runs[f"{FIELD}-{planner}"])["geoFence"]["polygons"]
        assert sum(f["inclusion"] for f in polygons) >= 1
        assert sum(not f["inclusion"] for f in polygons) >= 1


def test_a_plan_takes_off_surveys_and_lands_or_returns(runs):
    for name, run in runs.items():
        check_items(name, run)


def check_items(name: str, run: dict) -> None:
    """Takeoff, the survey at the mission altitude, then the landing or RTL."""
    commands = [i["command"] for i in plan(run)["mission"]["items"]]
    camera = name.endswith("-camera")  # the survey between trigger on and off (206)
    assert commands[0] == 22 and commands[1 + camera] == 16, name  # takeoff, the survey
    if name.endswith("-rtl"):
        assert commands[-1] == 20 and 21 not in commands, name
    else:
        assert commands[-3 - camera :] == [206] * camera + [189, 31, 21], name
    assert commands.count(206) == 2 * camera, name
    survey = [i for i in plan(run)["mission"]["items"] if i["command"] in (22, 16)]
    assert all(i["params"][6] == run["export"]["altitude_m"] for i in survey), name
    land = plan(run)["mission"]["items"][-1]
    if land["command"] == 21:
        assert land["params"][6] == 0


def test_a_mission_that_ends_short_of_its_exit_says_so(runs):
    run = runs["short-rhc-sixdof"]
    assert run["summary"]["end_reason"] == "energy"
    meta = plan(run)["uavcover"]
    assert meta["reached_exit"] is False and meta["end_reason"] == "energy"
    assert "not at it" in meta["note"] and run["notes"] == [meta["note"]]
    done = runs[f"{FIELD}-boustrophedon"]
    assert plan(done)["uavcover"]["reached_exit"] is True and done["notes"] == []


def test_the_waypoints_file_is_qgc_wpl_110_with_home_first(runs):
    run = runs[f"{FIELD}-spiral"]
    lines = (run["dir"] / "mission.waypoints").read_text().splitlines()
    assert lines[0] == "QGC WPL 110"
    rows = [ln.split("\t") for ln in lines[1:]]
    assert all(len(r) == 12 for r in rows)
    assert [int(r[0]) for r in rows] == list(range(len(rows)))
    assert rows[0][1] == "1" and rows[0][3] == "16"  # home, current
    commands = [int(r[3]) for r in rows[1:]]
    assert commands == [i["command"] for i in plan(run)["mission"]["items"]]


def test_the_kml_holds_the_path_and_the_areas(runs):
    import xml.etree.ElementTree as ET

    run = runs["field_no_fly-spiral"]
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(run["dir"] / "mission.kml").getroot()
    marks = {p.find("k:name", ns).text: p for p in root.iterfind(".//k:Placemark", ns)}
    assert {"Mission route", "Flown path", "Region", "No-fly zones", "Covered area"} <= set(marks)
    assert all(p.find("k:styleUrl", ns) is not None for p in marks.values())
    coords = marks["Mission route"].find(".//k:LineString/k:coordinates", ns).text.split()
    alts = [float(c.split(",")[2]) for c in coords]
    assert alts[0] == 0 and max(alts) == pytest.approx(121.92) and alts[-1] == 0
    assert marks["Region"].find(".//k:Polygon", ns) is not None


@pytest.mark.parametrize(
    "override, key",
    [("export.end=glide", "export.end"), ("export.fence_margin_m=-1", "export.fence_margin_m")],
)
def test_bad_export_settings_name_the_key(override, key):
    with pytest.raises(ParameterError, match=key):
        export_settings(compose_config([override]))


def test_a_bad_export_end_exits_2_with_one_line(tmp_path):
    proc = run_in_process(["export.end=glide", "sim=kinematic"], tmp_path)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "export.end=glide" in lines[0] and "land, rtl" in lines[0]


def test_an_energy_end_warns_in_one_line_and_exits_0(tmp_path):
    args = ["sim=kinematic", "plot=false", "hydra.run.dir=run", *SHORT_BATTERY]  # rhc: energy
    proc = run_in_process(args, tmp_path)
    assert proc.returncode == 0, proc.stderr
    warnings = [ln for ln in proc.stderr.splitlines() if "warning" in ln]
    assert len(warnings) == 1 and "energy" in warnings[0] and "from the exit" in warnings[0]
    meta = json.loads((tmp_path / "run" / "mission.plan").read_text())["uavcover"]
    assert meta["end_reason"] == "energy" and not meta["reached_exit"]


# --- the landing approach round no-fly zones --------------------------------------------


def _bent_path():
    """A survey path east 600 m, then north 250 m to the exit: the glide from 343 m back
    along it (on the east leg) to the exit runs along the chord, inside the bend."""
    east = np.column_stack([np.linspace(0, 600, 13), np.zeros(13)])
    north = np.column_stack([np.full(6, 600.0), np.linspace(0, 250, 6)])
    return np.vstack([east, north[1:]])


def test_a_glide_that_would_cross_a_zone_lands_from_a_clear_bearing():
    """The glide is straight from the approach point to the landing, so a path that bends
    round a zone near its end put the glide (its chord) through the zone: 26-43 m of plan legs
    in a zone on unseen fields. The approach moves round the landing point to the nearest
    bearing whose leg, loiter and glide keep the margin; a glide still approach_m long."""
    from uavcover.export.route import approach_m, build_route, clear_approach

    wps = _bent_path()
    zone = shapely.box(540, 60, 585, 150)  # inside the bend, 15 m off the path
    plain = build_route(wps, 120.0, 45.0, "land")
    assert shapely.intersects(plain.legs(), zone)  # the chord cuts it
    route = build_route(wps, 120.0, 45.0, "land", no_fly=zone, no_fly_margin_m=15.0)
    assert not shapely.intersects(route.legs(), zone.buffer(15.0))
    app = next(i.xy for i in route.items if i.kind == "loiter_to_alt")
    land = next(i.xy for i in route.items if i.kind == "land")
    assert math.hypot(app[0] - land[0], app[1] - land[1]) == pytest.approx(approach_m())
    assert not shapely.intersects(shapely.Point(app).buffer(45.0), zone.buffer(15.0))
    # the path's own approach is kept where it is clear, and so is one no bearing clears
    own = next(i.xy for i in plain.items if i.kind == "loiter_to_alt")
    far = shapely.box(-900, 900, -800, 1000)
    assert clear_approach(own, land, (600.0, 0.0), 45.0, far, 15.0) == own
    ring = shapely.Point(land).buffer(500).difference(shapely.Point(land).buffer(100))
    assert clear_approach(own, land, (600.0, 0.0), 45.0, ring, 15.0) == own
