"""RFC 7946 GeoJSON: the shipped examples and the exports are wound, valid and rounded."""

import json
import re

import pytest
from shapely.geometry import shape
from shapely.validation import explain_validity

from uavcover.regions import EXAMPLES_DIR

SHIPPED = sorted(EXAMPLES_DIR.glob("*.geojson")) + sorted(
    (EXAMPLES_DIR.parent / "fields").glob("*.geojson")
)


def polygons(geom):
    """The polygons of a (multi)polygon or a collection holding some."""
    if geom.geom_type == "Polygon":
        return [geom]
    return [p for g in getattr(geom, "geoms", []) for p in polygons(g)]


def winding_errors(doc: dict) -> list[str]:
    """Each ring wound against RFC 7946 (sec. 3.1.6: exterior CCW, holes CW), by feature."""
    errors = []
    for k, feature in enumerate(doc["features"]):
        for poly in polygons(shape(feature["geometry"])):
            if not poly.exterior.is_ccw:
                errors.append(f"feature {k}: outer ring clockwise")
            errors += [f"feature {k}: hole counter-clockwise" for r in poly.interiors if r.is_ccw]
    return errors


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_geojson_is_rfc7946_wound(path):
    assert len(SHIPPED) >= 16
    assert winding_errors(json.loads(path.read_text())) == []


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    from export_runs import CASES, export_all

    default = {"default": []}  # the paper's mission on the 6-DOF, as plain `uavcover` flies it
    return export_all(tmp_path_factory, {**CASES, **default})


DECIMALS = re.compile(r"-?\d+\.(\d+)")


def test_exported_geojson_is_wound_valid_rounded_and_labelled(exports):
    planners = {check_geojson(name, run) for name, run in exports.items()}
    assert planners == {"rhc", "boustrophedon", "spiral"}


@pytest.mark.slow
def test_every_planner_on_every_shipped_field_exports_rfc7946(tmp_path_factory):
    from export_runs import EVERY_FIELD, export_all

    runs = export_all(tmp_path_factory, EVERY_FIELD)
    planners = {check_geojson(name, run) for name, run in runs.items()}
    assert len(runs) == 39 and planners == {"rhc", "boustrophedon", "spiral"}


def check_geojson(name: str, run: dict) -> str:
    """The run's mission.geojson is wound, valid, rounded to 7 decimals and labelled; its
    planner."""
    from uavcover.export.geojson import MISSION_KEYS

    text = (run["dir"] / "mission.geojson").read_text()
    doc = json.loads(text)
    assert winding_errors(doc) == [], name
    for feature in doc["features"]:
        geom = shape(feature["geometry"])
        assert geom.is_valid, (name, feature["properties"]["role"], explain_validity(geom))
        assert not geom.is_empty
        props = feature["properties"]
        assert set(MISSION_KEYS) <= set(props), name
        assert props["altitude_m"] == 121.92 and props["speed_m_s"] > 0, name
    coords = text.split('"coordinates":')[1:]
    digits = [len(m) for c in coords for m in DECIMALS.findall(c.split("}")[0])]
    assert digits and max(digits) <= 7, name  # 1e-7 deg: about 1 cm
    return doc["features"][0]["properties"]["planner"]


def test_the_default_missions_geojson_is_a_third_of_its_old_size(exports):
    # 771 255 bytes with 15-17 digits and one number a line; 269 515 with 7 decimals, compact
    assert (exports["default"]["dir"] / "mission.geojson").stat().st_size < 300_000


def test_a_mission_across_the_antimeridian_is_cut_there(tmp_path):
    """RFC 7946 sec. 3.1.9: the field, its path and its coverage each cut in two at +-180,
    no part crossing it; before, a ring with vertices at 179.997 and -179.997 was drawn
    round the globe. The parts keep the field's area."""
    from conftest import run_in_process
    from pyproj import Geod

    ring = [[179.995, -16.0], [-179.995, -16.0], [-179.995, -15.99], [179.995, -15.99]]
    field = {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}
    doc = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": {}, "geometry": field}],
    }
    (tmp_path / "fiji.geojson").write_text(json.dumps(doc))
    args = ["region=fiji.geojson", "planner=boustrophedon", "sim=kinematic", "hydra.run.dir=out"]
    run = run_in_process(args, tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads((tmp_path / "out" / "mission.geojson").read_text())
    assert winding_errors(out) == []
    geod = Geod(ellps="WGS84")
    roles = {}
    for feature in out["features"]:
        geom = shape(feature["geometry"])
        assert geom.is_valid, explain_validity(geom)
        roles[feature["properties"]["role"]] = geom
        for part in getattr(geom, "geoms", [geom]):
            lon = (
                [x for x, _ in part.exterior.coords] if part.geom_type == "Polygon" else part.xy[0]
            )
            assert max(lon) - min(lon) < 1.0  # each part on its own side
    region = roles["region"]
    assert region.geom_type == "MultiPolygon" and len(region.geoms) == 2
    assert {round(p.bounds[0]) for p in region.geoms} == {180, -180}
    shifted = [[x % 360.0, y] for x, y in ring]
    whole = abs(geod.polygon_area_perimeter(*zip(*shifted, strict=True))[0])
    parts = sum(abs(geod.geometry_area_perimeter(p)[0]) for p in region.geoms)
    assert parts == pytest.approx(whole, rel=1e-4)
    assert roles["flown_path"].geom_type == "MultiLineString"  # the lanes cross it
