"""Issue 9, item 4: input that passed validation but crashed, hung or was silently wrong.

Each case ends with one line naming the key and what is allowed, exit status 2 and no files
(or, for a mission that ends before its exit or budget, a warning and exit status 3).
"""

import dataclasses
import json
import math
import os
import time

import pytest
import shapely
from conftest import compose_scenario, run_cli, run_in_process
from pyproj import Geod

import uavcover.cli as cli
from uavcover.params import Battery, ParameterError, PlannerSettings, RhcSettings, Scenario
from uavcover.planner import build_region, run_mission
from uavcover.regions import boundary_tolerance_m, load_area

KINEMATIC = ["sim=kinematic", "hydra.run.dir=run"]


def one_line_exit_2(proc, *words):
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


# --- budgets shorter than one step, and tau longer than the budget -------------------------


@pytest.mark.parametrize(
    "args, words",
    [
        (["battery.capacity_mah=0.001"], ["battery.capacity_mah=0.001", ">= 31.4 [mAh]"]),
        (["constraint=time", "constraint.duration_s=0.05"], ["constraint.duration_s", ">= 6"]),
        (["tau=1e5"], ["tau=100000", "<= 420.0 [s]"]),
    ],
    ids=["battery", "T_f", "tau"],
)
def test_budget_shorter_than_a_step_is_bad_input(tmp_path, args, words):
    one_line_exit_2(run_in_process([*args, *KINEMATIC], tmp_path), *words)
    assert list(tmp_path.iterdir()) == []


def test_the_least_budget_that_flies_one_step_flies():
    least = 6.0 * Scenario().level_power_w / (11.1 * 0.9 * 3.6)  # one tau at level power [mAh]
    e = Scenario().entry
    # an exit one step could reach (a farther one is refused), 59 m off the diagonal flown
    near = (e.x_m, e.y_m + 84.0)
    with pytest.raises(ParameterError, match="battery.capacity_mah"):
        Scenario(battery=Battery(capacity_mah=least * 0.99), exit_xy=near)
    s = Scenario(battery=Battery(capacity_mah=least * 1.01), exit_xy=near)
    result = run_mission(s).summary()
    assert result["end_reason"] in ("energy", "exit") and result["steps"] >= 1


def test_tau_over_the_budget_names_tau_and_a_pattern_names_guidance():
    with pytest.raises(ParameterError, match=r"^tau=500: .*<= 420.0"):
        Scenario(settings=PlannerSettings(rhc=RhcSettings(tau_s=500.0), dt_s=0.1))
    with pytest.raises(
        ParameterError, match=r"^battery.capacity_mah=0.01: .*planner.guidance_s=0.5 s"
    ):
        compose_scenario(["planner=boustrophedon", "battery.capacity_mah=0.01"])
    with pytest.raises(ParameterError, match=r"^tau=30: .*T_f"):
        compose_scenario(["tau=30", "constraint=time", "constraint.duration_s=20"])


def test_long_tau_stays_fast():
    """tau = 100 s took 224 s for its 3 steps (every prefix of a 1000-sample step buffered)."""
    s = Scenario(
        settings=PlannerSettings(rhc=RhcSettings(tau_s=100.0)), battery=Battery(capacity_mah=1100.0)
    )
    t0 = time.perf_counter()
    result = run_mission(s)  # 210 s of endurance: two steps or so (was about 150 s)
    assert time.perf_counter() - t0 < 15.0
    assert len(result.steps) >= 2
    cov = result.trajectory["covered_area_m2"]
    assert (cov[1:] >= cov[:-1] - 1e-6).all()
    assert result.summary()["coverage_pct"] == pytest.approx(
        100 * cov[-1] / result.region.area, abs=0.05
    )


# --- unwritable or blocked run folders -------------------------------------------------------


def test_run_dir_under_a_file(tmp_path):
    (tmp_path / "afile").write_text("")
    proc = run_cli(["sim=kinematic", "hydra.run.dir=afile/run"], tmp_path)
    one_line_exit_2(proc, "hydra.run.dir", "Not a directory")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


@pytest.mark.parametrize("name", ["summary.json", "uavcover.log"])
def test_run_dir_with_a_folder_where_a_file_goes(tmp_path, name):
    (tmp_path / "run" / name).mkdir(parents=True)
    proc = run_cli([*KINEMATIC, "tau=3"], tmp_path)
    one_line_exit_2(proc, "hydra.run.dir", name)
    assert [p.name for p in (tmp_path / "run").iterdir()] == [name]  # nothing of the run


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_read_only_run_dir(tmp_path):
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro").chmod(0o555)
    try:
        proc = run_cli(["sim=kinematic", "hydra.run.dir=ro/run"], tmp_path)
        one_line_exit_2(proc, "hydra.run.dir")
        assert list((tmp_path / "ro").iterdir()) == []
    finally:
        (tmp_path / "ro").chmod(0o755)


def test_outputs_are_all_or_none(tmp_path, monkeypatch):
    """A move that fails half-way undoes the moves made and puts the old files back."""
    s = Scenario(max_steps=2)
    result = run_mission(s)
    out = tmp_path / "run"
    cli.write_outputs(result, out, plot=False)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    real, calls = os.replace, []

    def flaky(src, dst):
        calls.append(dst)
        if len(calls) == 5:  # the third file's move (each is: old aside, new in)
            raise OSError(28, "No space left on device", str(dst))
        return real(src, dst)

    monkeypatch.setattr(cli.os, "replace", flaky)
    other = run_mission(dataclasses.replace(s, max_steps=3))
    with pytest.raises(cli.RunDirError, match="hydra.run.dir.*No space left"):
        cli.write_outputs(other, out, plot=False)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


# --- GeoJSON properties ----------------------------------------------------------------------

SQUARE = [[8.0, 47.0], [8.01, 47.0], [8.01, 47.01], [8.0, 47.01], [8.0, 47.0]]


def geojson(tmp_path, rings, *points, name="field.geojson"):
    feats = [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [r]}}
        for r in rings
    ]
    for coords, props in points:
        feats.append(
            {
                "type": "Feature",
                "properties": props,
                "geometry": {"type": "Point", "coordinates": coords},
            }
        )
    path = tmp_path / name
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    return path


def test_non_numeric_heading_names_file_feature_and_property(tmp_path):
    src = tmp_path / "in"
    src.mkdir()
    path = geojson(src, [SQUARE], ([8.0, 47.0], {"role": "entry", "heading_deg": "north"}))
    work = tmp_path / "work"
    work.mkdir()
    line = one_line_exit_2(run_in_process([f"region={path}", *KINEMATIC], work), "field.geojson")
    assert "feature 1" in line and "'heading_deg'" in line and "'north'" in line
    assert list(work.iterdir()) == []


@pytest.mark.parametrize("bad", [True, None, [90], "NaN"])
def test_other_non_numbers_in_heading(tmp_path, bad):
    props = {"role": "entry", "heading_deg": bad}
    path = geojson(tmp_path, [SQUARE], ([8.0, 47.0], props))
    if bad is None:  # null: no heading given, the default applies
        assert load_area(str(path)).entry[2] is None
        return
    if bad == "NaN":
        path.write_text(path.read_text().replace('"NaN"', "NaN"))  # Python's json reads it
    with pytest.raises(ParameterError, match="feature 1: property 'heading_deg'"):
        load_area(str(path))


# --- antimeridian and poles ------------------------------------------------------------------


def geodesic_area(ring):
    lon, lat = zip(*ring, strict=True)
    return abs(Geod(ellps="WGS84").polygon_area_perimeter(lon, lat)[0])


def test_a_field_across_the_antimeridian_is_flown_where_it_is(tmp_path):
    """It was a 9.7 km^2 distortion 17,790 km from its origin."""
    ring = [[179.995, -16.0], [-179.995, -16.0], [-179.995, -15.99], [179.995, -15.99]]
    path = geojson(tmp_path, [[*ring, ring[0]]], ([179.996, -15.999], {"role": "entry"}))
    area = load_area(str(path))
    shifted = [[x % 360.0, y] for x, y in ring]
    assert area.region.area == pytest.approx(geodesic_area(shifted), rel=1e-4)
    assert abs(area.frame.lon0) == pytest.approx(180.0) and area.frame.lat0 == pytest.approx(
        -15.995
    )
    assert max(abs(b) for b in area.region.bounds) < 600  # about its own centroid
    assert area.region.contains(shapely.Point(area.entry[:2]))


def test_a_field_near_the_pole_keeps_its_area_and_one_around_it_is_refused(tmp_path):
    ring = [[0, 89.95], [40, 89.95], [40, 89.96], [0, 89.96], [0, 89.95]]
    area = load_area(str(geojson(tmp_path, [ring], name="near_pole.geojson")))
    assert area.region.area == pytest.approx(geodesic_area(ring), rel=1e-4)
    around = [[-180, 89.9], [-90, 89.9], [0, 89.9], [90, 89.9], [180, 89.9], [-180, 89.9]]
    path = geojson(tmp_path, [around], name="around_pole.geojson")
    with pytest.raises(ParameterError, match="around_pole.geojson.*deg of longitude"):
        load_area(str(path))


# --- entries on the boundary, in a no-fly zone, and the default corner ----------------------


def test_boundary_entries_are_accepted_within_the_tolerance():
    """9 of 30 random points on the boundary were rejected (rounding puts them off it)."""
    wkt = "POLYGON ((0 0, 613.7 41.3, 700 512.9, 91.1 633.3, 0 0))"
    ring = shapely.from_wkt(wkt).exterior
    tol = boundary_tolerance_m(shapely.from_wkt(wkt))
    assert tol == pytest.approx(1e-3)
    c = shapely.from_wkt(wkt).centroid  # an exit over 50 m (the capture radius) from each
    for f in [i / 30 for i in range(30)]:
        p = ring.interpolate(f, normalized=True)
        s = compose_scenario(
            [
                f"region='{wkt}'",
                f"mission.entry.x_m={p.x!r}",
                f"mission.entry.y_m={p.y!r}",
                f"mission.exit.x_m={c.x!r}",
                f"mission.exit.y_m={c.y!r}",
            ]
        )
        build_region(s)
    with pytest.raises(ParameterError, match=r"mission.entry.*within 0.001 m.*outside"):
        compose_scenario([f"region='{wkt}'", "mission.entry.x_m=-0.01", "mission.entry.y_m=0"])


ZONE = "POLYGON ((100 100, 300 100, 300 300, 100 300, 100 100))"


def _square_file(path, entry_xy, zones=(), exit_xy=(500.0, 500.0)):
    """A 600 m square field as GeoJSON in degrees (near 52.3 N 13.4 E), local x = north and
    y = east metres turned to degrees with a flat scale: the entry and exit Points, and
    no-fly zones as local-metre polygons."""
    lat0, lon0 = 52.3, 13.4
    k_lat, k_lon = 1.0 / 111_200.0, 1.0 / (111_200.0 * math.cos(math.radians(lat0)))

    def deg(geom):
        return shapely.transform(geom, lambda c: c[:, ::-1] * [k_lon, k_lat] + [lon0, lat0])

    def feature(geom, props):
        geometry = shapely.geometry.mapping(deg(geom))
        return {"type": "Feature", "properties": props, "geometry": geometry}

    feats = [feature(shapely.box(0, 0, 600, 600), {})]
    feats += [feature(z, {"no_fly": True}) for z in zones]
    feats += [
        feature(shapely.Point(*entry_xy), {"role": "entry", "heading_deg": 45}),
        feature(shapely.Point(*exit_xy), {"role": "exit"}),
    ]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    return path


def test_a_file_entry_digitised_on_the_edge_is_moved_onto_it(tmp_path):
    """An entry Point a GIS put on the field's edge lands millimetres to decimetres off it once
    projected (2-16 mm on the stress fields, rounding to 6 decimals ~0.1 m): within
    ``FILE_POINT_SNAP_M`` it is moved onto the boundary; farther out it is refused, the
    message giving that reach. A typed ``mission.entry`` keeps the rounding tolerance."""
    from uavcover.regions import FILE_POINT_SNAP_M

    path = tmp_path / "edge.geojson"
    for off in (0.004, 0.05, 0.3):  # west of the edge y = 0 [m]
        area = load_area(str(_square_file(path, (300.0, -off))))
        x, y, _ = area.entry
        gap = float(shapely.distance(area.region, shapely.Point(x, y)))
        assert gap <= boundary_tolerance_m(area.region), off
        minx, miny, maxx, _ = area.region.bounds  # the frame is centred: the west edge is miny
        assert y == pytest.approx(miny, abs=0.05) and x == pytest.approx((minx + maxx) / 2, abs=1)
        build_region(compose_scenario([f"region={path}"]))
    _square_file(path, (300.0, -2.0 * FILE_POINT_SNAP_M))
    with pytest.raises(ParameterError, match=r"entry Point.*within 0.5 m.*outside"):
        compose_scenario([f"region={path}"])
    inside = load_area(str(_square_file(path, (300.0, 20.0))))
    assert inside.entry[1] == pytest.approx(inside.region.bounds[1] + 20.0, abs=0.1)  # left be


def _ring(x, y, r_in, r_out):
    return shapely.Point(x, y).buffer(r_out).difference(shapely.Point(x, y).buffer(r_in))


@pytest.mark.parametrize("planner", ["rhc", "boustrophedon", "spiral"])
def test_zones_that_enclose_the_entry_are_bad_input_for_every_planner(tmp_path, planner):
    """A ring of zones round the entry: rhc flew 51-53 m through it (exit status 0); now every
    planner refuses before flying, naming the entry."""
    path = _square_file(tmp_path / "ring.geojson", (100.0, 100.0), [_ring(100, 100, 60, 90)])
    proc = run_in_process([f"region={path}", f"planner={planner}", *KINEMATIC], tmp_path)
    one_line_exit_2(proc, "the region file's entry Point", "no-fly zones enclose it")


def test_enclosure_is_a_closed_ring_of_zones_and_names_the_point_inside():
    from uavcover.regions import check_joined

    halves = [  # two zones that together close a ring round (100, 100)
        _ring(100, 100, 60, 90).intersection(shapely.box(0, 0, 100, 600)),
        _ring(100, 100, 60, 90).intersection(shapely.box(100, 0, 600, 600)),
    ]
    closed = shapely.union_all(halves)
    with pytest.raises(ParameterError, match=r"^mission.entry=\(100, 100\): no-fly zones"):
        check_joined(closed, (100.0, 100.0), (500.0, 500.0))
    with pytest.raises(ParameterError, match=r"^mission.exit=\(100, 100\): no-fly zones"):
        check_joined(closed, (500.0, 500.0), (100.0, 100.0))
    check_joined(closed, (95.0, 110.0), (100.0, 100.0))  # both inside: joined
    gap = closed.difference(shapely.box(95, 0, 105, 100))  # a 10 m gap in the ring
    check_joined(gap, (100.0, 100.0), (500.0, 500.0))
    check_joined(closed, (500.0, 20.0), (500.0, 500.0))  # both outside


def test_an_entry_in_a_no_fly_zone_is_blamed_on_the_zone():
    with pytest.raises(ParameterError) as err:
        compose_scenario([f"no_fly='{ZONE}'", "mission.entry.x_m=200", "mission.entry.y_m=200"])
    msg = str(err.value)
    assert (
        msg.startswith("mission.entry=(200, 200): lies on or inside a no-fly zone")
        and "region" not in msg
    )


def test_a_default_entry_is_blamed_on_the_default_rule():
    zone = "POLYGON ((0 0, 60 0, 60 60, 0 60, 0 0))"  # over the paper's (10, 10) corner
    with pytest.raises(ParameterError) as err:
        compose_scenario([f"no_fly='{zone}'"])
    msg = str(err.value)
    assert msg.startswith("the default entry (the region's vertex nearest the south-west corner")
    assert "set mission.entry.x_m and mission.entry.y_m" in msg


# --- max_steps -------------------------------------------------------------------------------


def test_max_steps_is_derived_from_the_budget():
    paper = Scenario()
    assert paper.max_steps is None
    assert paper.step_limit == math.ceil(2 * 420.0 / 6.0) + 10
    big = compose_scenario(["planner=boustrophedon", "battery.capacity_mah=20000"])
    assert big.step_limit * big.step_s >= 2 * big.endurance_s  # 5000 s used to stop it
    assert compose_scenario(["mission.max_steps=7"]).step_limit == 7
    with pytest.raises(ParameterError, match="mission.max_steps"):
        compose_scenario(["mission.max_steps=0"])


GUSTY_PYLONS = [
    "experiment=wind",
    "region=de_wheat_pylons",
    "planner=rhc",
    "planner.wind_aware=false",
    "wind.speed_m_s=4",
    "wind.intensity=light",
    "wind.seed=0",
]
"""A wind run in which rhc, planning as in calm air in a 4 m/s wind with light turbulence,
crosses the pylons' corridor (from 45 deg: 31.6 m, results/wind.csv; wind-aware it no
longer does); ``wind.from_deg`` is added."""


def test_a_flight_into_a_no_fly_zone_warns_and_exits_3(tmp_path):
    """No-fly zones are a hard constraint, so a run whose flown path entered one warns in one
    line and exits 3 with its files written, as a mission that ended early does; it used to
    exit 0."""
    args = [*GUSTY_PYLONS, "wind.from_deg=45", "export.files=false", "hydra.run.dir=run"]
    proc = run_in_process(args, tmp_path)
    assert proc.returncode == 3, proc.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["no_fly_violation_m"] > 0.0
    lines = [line for line in proc.stderr.strip().splitlines() if "warning" in line]
    assert lines[-1].startswith("uavcover: warning: the flown path entered a no-fly zone for ")
    assert f"{summary['no_fly_violation_m']:.1f} m" in lines[-1]


@pytest.mark.slow
def test_a_sweep_names_its_runs_that_entered_a_no_fly_zone(tmp_path):
    """The sweep's form of the same: every run flies and gets its row, then one warning line
    names the runs that entered a zone (at most ``cli.SWEEP_NAMED``) and the exit status is 3."""
    args = ["-m", *GUSTY_PYLONS, "wind.from_deg=45,90", "hydra/launcher=basic"]
    proc = run_in_process([*args, "results_dir=res", "hydra.sweep.dir=multirun"], tmp_path)
    assert proc.returncode == 3, proc.stderr
    import pandas as pd

    rows = pd.read_csv(tmp_path / "res" / "wind.csv")
    assert (rows["status"] == "ok").all() and len(rows) == 2
    entered = rows[rows["no_fly_violation_m"] > 0]
    last = proc.stderr.strip().splitlines()[-1]
    head = f"uavcover: warning: {len(entered)} run(s) of wind entered a no-fly zone"
    assert last.startswith(head)
    degs = entered["overrides"].str.extract(r"from_deg=(\d+)")[0]
    assert all(f"wind.from_deg={d}" in last for d in degs)


def test_a_mission_stopped_by_max_steps_warns_and_exits_3(tmp_path):
    proc = run_in_process([*KINEMATIC, "mission.max_steps=2", "plot=false"], tmp_path)
    assert proc.returncode == 3, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("uavcover: warning: ")
    assert "mission.max_steps=2" in lines[0] and "% of the battery left" in lines[0]
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["end_reason"] == "max_steps"


# --- keys added with + or deleted with ~, and values that were silently dropped ------------


@pytest.mark.parametrize(
    "arg, words",
    [
        ("+foo=1", ["foo: unknown key", "+foo=", "allowed at the top level", "tau"]),
        ("+sensor.raduis_m=30", ["sensor.raduis_m: unknown key", "under sensor", "radius_m"]),
        ("+vehicle.foo=1", ["vehicle.foo: unknown key", "under vehicle", "speed_m_s"]),
        ("~tau", ["tau: a required key is missing", "~tau"]),
        ("~vehicle", ["vehicle: a required key is missing"]),
    ],
    ids=["top", "typo", "vehicle", "delete", "delete-node"],
)
def test_a_key_added_or_deleted_against_the_schema_is_bad_input(tmp_path, arg, words):
    """A ``+key`` the schema lacks (a typo would be ignored) or a ``~key`` it needs is one
    line naming the key and what is allowed, before anything is written."""
    one_line_exit_2(run_in_process([arg, *KINEMATIC], tmp_path), *words)
    assert list(tmp_path.iterdir()) == []


def test_a_sweep_with_an_unknown_key_is_refused_before_it_flies(tmp_path):
    proc = run_cli(["-m", "+foo=1,2", "sim=kinematic", "results_dir=res"], tmp_path)
    one_line_exit_2(proc, "foo: unknown key")
    assert list(tmp_path.iterdir()) == []


def test_a_wind_speed_in_calm_air_is_bad_input(tmp_path):
    line = one_line_exit_2(run_in_process(["wind.speed_m_s=5", *KINEMATIC], tmp_path), "wind=calm")
    assert "wind.speed_m_s=5" in line and "wind=steady" in line
    assert list(tmp_path.iterdir()) == []


def test_lon_lat_degrees_typed_as_wkt_are_refused_with_the_unit():
    wkt = "POLYGON ((13.40 52.50, 13.409 52.50, 13.409 52.504, 13.40 52.504, 13.40 52.50))"
    with pytest.raises(ParameterError, match=r"region: its area is .* m\^2; WKT is in local"):
        load_area(wkt)
    assert load_area("POLYGON ((0 0, 1 0, 1 1, 0 1, 0 0))").region.area == 1.0  # the floor


def test_a_region_file_under_a_square_metre_is_refused_naming_the_file(tmp_path):
    """Its message named only ``region`` and told of WKT's metres, which a file has none of."""
    d = 0.000005  # degrees: ~0.4 x 0.6 m at 47 N
    tiny = [[8.0, 47.0], [8.0 + d, 47.0], [8.0 + d, 47.0 + d], [8.0, 47.0 + d], [8.0, 47.0]]
    path = geojson(tmp_path, [tiny])
    with pytest.raises(ParameterError) as err:
        load_area(str(path))
    msg = str(err.value)
    assert msg.startswith(f"region={str(path)!r}: its area is ") and "WKT" not in msg
    assert "projected to metres" in msg and "at least 1 m^2" in msg


def test_zones_covering_the_whole_region_are_blamed_on_the_zones():
    with pytest.raises(ParameterError, match="no-fly zones cover all of it"):
        load_area(
            "POLYGON ((0 0, 100 0, 100 100, 0 100, 0 0))",
            "POLYGON ((-1 -1, 101 -1, 101 101, -1 101, -1 -1))",
        )
    with pytest.raises(ParameterError, match="positive area, got a flat one"):
        load_area("POLYGON ((0 0, 100 0, 200 0, 0 0))")


def test_wkt_zones_with_a_region_file_are_refused(tmp_path):
    path = geojson(tmp_path, [SQUARE])
    with pytest.raises(ParameterError, match="no_fly=.*go with a WKT region.*region file"):
        load_area(str(path), "POLYGON ((0 0, 50 0, 50 50, 0 50, 0 0))")


def _zone_file(tmp_path, value):
    zone = [[8.004, 47.004], [8.005, 47.004], [8.005, 47.005], [8.004, 47.005], [8.004, 47.004]]
    path = geojson(tmp_path, [SQUARE, zone])
    doc = json.loads(path.read_text())
    doc["features"][1]["properties"] = {"no_fly": value}
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("value", [True, 1, "1", "TRUE", "yes", "Y", "on"])
def test_a_zone_marked_yes_in_any_spelling_is_a_zone(tmp_path, value):
    area = load_area(str(_zone_file(tmp_path, value)))
    assert not area.no_fly.is_empty
    assert area.no_fly.area == pytest.approx(111_000 * 0.001 * 75_800 * 0.001, rel=0.05)


@pytest.mark.parametrize("value", [False, 0, "0", "no", "off", None])
def test_a_zone_marked_no_is_area_to_cover(tmp_path, value):
    assert load_area(str(_zone_file(tmp_path, value))).no_fly.is_empty


@pytest.mark.parametrize("value", ["maybe", "nofly", 2])
def test_a_zone_marked_in_a_way_not_read_is_bad_input(tmp_path, value):
    """Not silently area to fly over: a zone the file meant to keep out, misspelt."""
    with pytest.raises(ParameterError, match="feature 1: no_fly=.*not a yes/no value"):
        load_area(str(_zone_file(tmp_path, value)))


def test_two_entry_points_are_bad_input(tmp_path):
    path = geojson(
        tmp_path, [SQUARE], ([8.0, 47.0], {"role": "entry"}), ([8.01, 47.0], {"role": "entry"})
    )
    with pytest.raises(ParameterError, match="second Point with role entry"):
        load_area(str(path))


def test_an_entry_heading_into_a_zone_close_ahead_is_blamed_on_its_heading(tmp_path):
    """A survey that cannot leave the entry without entering the no-fly margin names the
    entry's heading (the exit is not the cause); heading away, it flies."""
    region = "region='POLYGON ((0 0, 600 0, 600 800, 0 800, 0 0))'"
    zone = "no_fly='POLYGON ((-20 20, 50 20, 50 80, -20 80, -20 20))'"  # 20 m ahead, east
    args = ["planner=boustrophedon", region, zone, *KINEMATIC]
    line = one_line_exit_2(run_in_process(args, tmp_path), "mission.entry=(0, 0) heading 53 deg")
    assert "mission.entry.heading_deg" in line
    assert list(tmp_path.iterdir()) == []
    away = run_in_process([*args, "mission.entry.heading_deg=0"], tmp_path)
    assert away.returncode == 0, away.stderr


# --- values past what is modelled, and spellings GIS tools use --------------------------------


@pytest.mark.parametrize(
    "args, words",
    [
        (["vehicle.speed_m_s=1e9"], ["vehicle.speed_m_s=1000000000.0", "(0, 100]"]),
        (["battery.capacity_mah=1e9"], ["battery.capacity_mah=1e+09", "24 h", "<= 4.526e+05"]),
        (
            ["constraint=time", "constraint.duration_s=1e6", "battery.capacity_mah=1e7"],
            ["constraint.duration_s=1e+06", "<= 86400 [s]"],
        ),
        (["mission.exit.x_m=5000", "mission.exit.y_m=5000"], ["mission.exit=(5000, 5000)"]),
        (["planner=boustrophedon", "planner.sweep_angle_deg=1e308"], ["[-360, 360]"]),
        (["planner=null"], ["planner=null", "allowed: boustrophedon, rhc, spiral"]),
        (
            ["planner=spiral", "planner.guidance_s=100"],
            ["planner.guidance_s=100", "look-ahead (28 m", "allowed: (0, 1.9] [s]"],
        ),
    ],
    ids=["speed", "battery", "T_f", "exit-out-of-reach", "sweep-angle", "null-group", "guidance"],
)
def test_values_past_the_model_are_bad_input(tmp_path, args, words):
    """Each of these crashed (a GEOS allocation, a math domain error, Hydra's bare
    ValueError), ran for hours, or flew a mission that could never reach its exit (a
    guidance step of 100 s flew 20 % and ended 1,345 m from it)."""
    one_line_exit_2(run_in_process([*args, *KINEMATIC], tmp_path), *words)
    assert list(tmp_path.iterdir()) == []


def test_the_farthest_exit_the_battery_reaches_is_accepted():
    """The refusal is the budget's straight-line reach, v x E_total / P_level: an exit just
    inside it is accepted (the mission may still end short), one just past it is not."""
    s = Scenario()
    reach = s.vehicle.speed_m_s * s.budget_s
    entry = s.entry
    for k, ok in ((0.999, True), (1.001, False)):
        exit_xy = (entry.x_m + k * reach, entry.y_m)
        if ok:
            dataclasses.replace(s, exit_xy=exit_xy)
        else:
            with pytest.raises(ParameterError, match=r"^mission.exit=.*within 5981 m"):
                dataclasses.replace(s, exit_xy=exit_xy)


@pytest.mark.parametrize("key", ["NO_FLY", "no-fly", "No Fly", "nofly"])
def test_a_no_fly_property_in_another_spelling_is_a_zone(tmp_path, key):
    """A GIS tool's upper-case or hyphenated ``no_fly`` marked nothing and the zone was
    covered as field; it is now a zone, and the exact spelling wins where both are given."""
    path = _square_file(tmp_path / "f.geojson", (0.0, 0.0), zones=[shapely.from_wkt(ZONE)])
    doc = json.loads(path.read_text())
    doc["features"][1]["properties"] = {key: True}
    path.write_text(json.dumps(doc))
    assert load_area(str(path)).no_fly.area == pytest.approx(200.0 * 200.0, rel=0.01)
    doc["features"][1]["properties"] = {key: True, "no_fly": False}
    path.write_text(json.dumps(doc))
    assert load_area(str(path)).no_fly.is_empty


def test_a_point_with_an_unknown_role_is_refused_and_one_without_is_left_out(tmp_path):
    path = _square_file(tmp_path / "f.geojson", (0.0, 0.0))
    doc = json.loads(path.read_text())
    doc["features"][1]["properties"] = {"role": "start"}
    path.write_text(json.dumps(doc))
    with pytest.raises(ParameterError, match=r"feature 1 is a Point with role 'start'"):
        load_area(str(path))
    doc["features"][1]["properties"] = {"name": "gate"}
    path.write_text(json.dumps(doc))
    assert load_area(str(path)).entry is None


def test_a_geojson_written_with_a_byte_order_mark_is_read(tmp_path):
    plain = _square_file(tmp_path / "plain.geojson", (0.0, 0.0))
    marked = tmp_path / "marked.geojson"
    marked.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    assert load_area(str(marked)).region.equals(load_area(str(plain)).region)


def test_a_folder_as_region_is_named_as_a_folder(tmp_path):
    with pytest.raises(ParameterError, match=r"is a folder; allowed: a region file in it"):
        load_area(str(tmp_path))


def test_an_exit_within_the_capture_radius_of_the_entry_is_refused():
    """A 0.1 s "mission" that covered the first footprint and reported reaching the exit."""
    s = Scenario()
    e = s.entry
    with pytest.raises(ParameterError, match=r"within mission.capture_radius_m=50 m"):
        dataclasses.replace(s, exit_xy=(e.x_m + 30.0, e.y_m + 30.0))
    assert dataclasses.replace(s, exit_xy=(e.x_m, e.y_m + 51.0)).exit_xy[1] == e.y_m + 51.0


def test_an_entry_inside_the_no_fly_margin_is_refused_for_every_planner(tmp_path):
    """rhc flew 1.5 % of a field from an entry 292 m from a zone with a 300 m margin, where
    the surveys refused; the entry's clearance is now checked before any planner runs."""
    path = _square_file(tmp_path / "f.geojson", (0.0, 0.0), zones=[shapely.from_wkt(ZONE)])
    for margin, ok in ((100.0, True), (150.0, False)):  # the zone's corner is 141 m away
        args = [f"region={path}", f"mission.no_fly_margin_m={margin}"]
        if ok:
            compose_scenario(args)
        else:
            with pytest.raises(ParameterError, match=r"141.\d m from a no-fly zone, inside"):
                compose_scenario(args)


@pytest.mark.parametrize(
    "planner, warned",
    [
        ("rhc", ["planner.sweep_angle_deg=30.0", "planner.min_lane_m=80.0"]),
        ("spiral", ["planner.sweep_angle_deg=30.0"]),
        ("boustrophedon", []),
    ],
)
def test_a_planner_key_the_planner_does_not_read_is_named(tmp_path, planner, warned):
    """rhc reads none of the ``planner`` group's survey keys and the spiral no lane
    direction: a key set for them changed nothing, without a word."""
    args = [f"planner={planner}", "planner.sweep_angle_deg=30", "planner.min_lane_m=80"]
    run = run_in_process([*args, *KINEMATIC], tmp_path)
    assert run.returncode == 0, run.stderr
    lines = [ln for ln in run.stderr.splitlines() if "has no effect" in ln]
    assert [ln.split()[2] for ln in lines] == warned
    assert all(ln.endswith(f"planner={planner} does not read it") for ln in lines)
