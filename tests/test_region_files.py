"""Issue 12, item 3: KML, Shapefile and GeoPackage regions, read through GDAL (pyogrio).

A shipped field written in each format flies with the GeoJSON's area, no-fly zone, entry
and exit; bad files end with one line naming the key, exit status 2 and no files.
"""

import json
import zipfile

import numpy as np
import pyogrio.raw
import pytest
import shapely
from conftest import REPO, compose_scenario, run_in_process
from pyproj import Geod, Transformer
from shapely.geometry import shape

from uavcover.params import ParameterError
from uavcover.regions import load_area

FIELD = REPO / "examples" / "fields" / "de_wheat_pylons.geojson"  # a no-fly zone, entry, exit
FLY = ["sim=kinematic", "mission.max_steps=3", "plot=false", "hydra.run.dir=run"]


def field_features(path=FIELD):
    """(geometry, no_fly, role, heading_deg) per feature of a GeoJSON field."""
    feats = json.loads(path.read_text())["features"]
    return [
        (
            shape(f["geometry"]),
            "yes" if f["properties"].get("no_fly") else "",
            f["properties"].get("role", ""),
            f["properties"].get("heading_deg", np.nan),
        )
        for f in feats
    ]


def write_layer(path, feats, driver, crs="EPSG:4326", geometry_type="Unknown", **kw):
    """Write (geometry, no_fly, role, heading_deg) features with pyogrio."""
    pyogrio.raw.write(
        str(path),
        np.array([shapely.to_wkb(g) for g, *_ in feats], dtype=object),
        [
            np.array([f[1] for f in feats], dtype=object),
            np.array([f[2] for f in feats], dtype=object),
            np.array([f[3] for f in feats], dtype=float),
        ],
        ["no_fly", "role", "heading_deg"],
        driver=driver,
        crs=crs,
        geometry_type=geometry_type,
        **kw,
    )
    return path


def write_kml(folder, feats=None):
    return write_layer(folder / "field.kml", feats or field_features(), "KML")


def write_gpkg(folder, feats=None, crs="EPSG:4326"):
    return write_layer(folder / "field.gpkg", feats or field_features(), "GPKG", crs=crs)


def write_shapefile_zip(folder):
    """The polygons and the points as two shapefiles (one geometry type each), zipped."""
    feats = field_features()
    polygons = [f for f in feats if f[0].geom_type != "Point"]
    points = [f for f in feats if f[0].geom_type == "Point"]
    shp = folder / "shp"
    shp.mkdir()
    with pytest.warns(RuntimeWarning, match="heading_de"):  # 10-character field names
        write_layer(shp / "field.shp", polygons, "ESRI Shapefile", geometry_type="Polygon")
    with pytest.warns(RuntimeWarning, match="heading_de"):
        write_layer(shp / "points.shp", points, "ESRI Shapefile", geometry_type="Point")
    with zipfile.ZipFile(folder / "field.zip", "w") as z:
        for part in sorted(shp.iterdir()):
            z.write(part, part.name)
    return folder / "field.zip"


WRITERS = {"kml": write_kml, "shapefile": write_shapefile_zip, "gpkg": write_gpkg}


@pytest.mark.parametrize("fmt", list(WRITERS))
def test_a_field_in_each_format_flies_with_the_geojson_area_and_entry(tmp_path, fmt):
    src = tmp_path / "in"
    src.mkdir()
    path = WRITERS[fmt](src)
    work = tmp_path / "work"
    work.mkdir()
    proc = run_in_process([f"region={path}", *FLY], work)
    assert proc.returncode == 3, proc.stderr  # stopped by max_steps, files written
    got = json.loads((work / "run" / "summary.json").read_text())
    want = compose_scenario([f"region={FIELD}", *FLY[:2]])
    region = shapely.from_wkt(want.region_wkt)
    assert got["region_area_m2"] == pytest.approx(region.area, rel=1e-6)
    assert got["entry_x_m"] == pytest.approx(want.entry.x_m, rel=1e-6)
    assert got["entry_y_m"] == pytest.approx(want.entry.y_m, rel=1e-6)
    assert got["entry_heading_deg"] == pytest.approx(35.3)
    assert (got["exit_x_m"], got["exit_y_m"]) == pytest.approx(want.exit_xy, rel=1e-6)
    assert got["region"] == "field"


def test_the_no_fly_zone_and_frame_match_the_geojson(tmp_path):
    want = load_area(str(FIELD))
    for path in (write_kml(tmp_path), write_gpkg(tmp_path)):
        got = load_area(str(path))
        assert got.no_fly.area == pytest.approx(want.no_fly.area, rel=1e-6)
        assert (got.frame.lon0, got.frame.lat0) == pytest.approx((want.frame.lon0, want.frame.lat0))
        assert got.region.symmetric_difference(want.region).area < 1e-6 * want.region.area


def test_a_projected_geopackage_uses_its_crs(tmp_path):
    """A GeoPackage in UTM 33N flies the same field as its lon/lat GeoJSON (its frame's
    origin is the centroid in UTM, a centimetre off the lon/lat one, so the entry is
    compared on the globe)."""
    utm = Transformer.from_crs("EPSG:4326", "EPSG:32633", always_xy=True)
    feats = [
        (shapely.transform(g, lambda c: np.column_stack(utm.transform(c[:, 0], c[:, 1]))), *rest)
        for g, *rest in field_features()
    ]
    got = load_area(str(write_gpkg(tmp_path, feats, crs="EPSG:32633")))
    want = load_area(str(FIELD))
    assert got.region.area == pytest.approx(want.region.area, rel=1e-6)
    here, there = (a.frame.to_lonlat(shapely.Point(a.entry[:2])) for a in (got, want))
    assert (here.x, here.y) == pytest.approx((there.x, there.y), abs=1e-8)  # ~1 mm
    assert got.entry[2] == pytest.approx(want.entry[2])


KML_BY_NAME = """<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><name>farm</name>
<Folder><name>areas</name>
<Placemark><name>field</name><Polygon><outerBoundaryIs><LinearRing><coordinates>
8.0,47.0,0 8.01,47.0,0 8.01,47.01,0 8.0,47.01,0 8.0,47.0,0</coordinates></LinearRing>
</outerBoundaryIs></Polygon></Placemark>
<Placemark><name>No-fly: barn</name><Polygon><outerBoundaryIs><LinearRing><coordinates>
8.004,47.004 8.005,47.004 8.005,47.005 8.004,47.005 8.004,47.004</coordinates></LinearRing>
</outerBoundaryIs></Polygon></Placemark>
<Placemark><name>pond</name><ExtendedData><Data name="no_fly"><value>yes</value></Data>
</ExtendedData><Polygon><outerBoundaryIs><LinearRing><coordinates>
8.006,47.006 8.007,47.006 8.007,47.007 8.006,47.007 8.006,47.006</coordinates></LinearRing>
</outerBoundaryIs></Polygon></Placemark>
</Folder>
<Folder><name>points</name>
<Placemark><name>entry</name><ExtendedData><Data name="heading_deg"><value>45</value></Data>
</ExtendedData><Point><coordinates>8.0001,47.0001</coordinates></Point></Placemark>
</Folder></Document></kml>
"""


def test_kml_marks_no_fly_by_placemark_name_or_extended_data(tmp_path):
    """As Google Earth writes it: folders, a 'No-fly: ...' name, an ExtendedData no_fly."""
    path = tmp_path / "farm.kml"
    path.write_text(KML_BY_NAME)
    area = load_area(str(path))
    assert len(shapely.get_parts(area.no_fly)) == 2
    assert area.entry is not None and area.entry[2] == pytest.approx(np.radians(45.0))
    assert area.region.intersection(area.no_fly).area < 1e-6  # both zones taken out
    square = [(8.0, 47.0), (8.01, 47.0), (8.01, 47.01), (8.0, 47.01), (8.0, 47.0)]
    lon, lat = zip(*square, strict=True)
    geodesic = abs(Geod(ellps="WGS84").polygon_area_perimeter(lon, lat)[0])
    assert area.region.area + area.no_fly.area == pytest.approx(geodesic, rel=1e-4)


def no_crs_shapefile(folder):
    with pytest.warns(RuntimeWarning, match="heading_de"):
        path = write_layer(
            folder / "field.shp", field_features()[:1], "ESRI Shapefile", geometry_type="Polygon"
        )
    path.with_suffix(".prj").unlink()
    return path


def line_gpkg(folder):
    line = shapely.LineString([(8.0, 47.0), (8.01, 47.0)])
    return write_layer(folder / "line.gpkg", [(line, "", "", np.nan)], "GPKG")


def only_zones_gpkg(folder):
    feats = [(g, "yes", r, h) for g, _, r, h in field_features() if g.geom_type != "Point"]
    return write_layer(folder / "zones.gpkg", feats, "GPKG")


def points_kml(folder):
    return write_kml(folder, [f for f in field_features() if f[0].geom_type == "Point"])


def broken_kml(folder):
    (folder / "broken.kml").write_text("<kml><Document><Placemark>")
    return folder / "broken.kml"


def not_a_gpkg(folder):
    (folder / "text.gpkg").write_text("not a database")
    return folder / "text.gpkg"


BAD_FILES = {
    "missing": (lambda folder: folder / "missing.kml", ["no such file", "KML"]),
    "broken KML": (broken_kml, ["cannot be read", "allowed: KML"]),
    "not a GeoPackage": (not_a_gpkg, ["cannot be read", "GeoPackage"]),
    "no .prj": (no_crs_shapefile, ["no coordinate reference system", ".prj"]),
    "a line": (line_gpkg, ["LineString", "allowed: Polygon"]),
    "no polygon to cover": (only_zones_gpkg, ["no Polygon or MultiPolygon to cover"]),
    "points only": (points_kml, ["no Polygon or MultiPolygon to cover"]),
    "unknown format": (lambda folder: folder / "field.dxf", ["not a region file", "KML"]),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_region_files_get_one_line_exit_2_and_no_files(tmp_path, name):
    make, words = BAD_FILES[name]
    src = tmp_path / "in"
    src.mkdir()
    path = make(src)
    work = tmp_path / "work"
    work.mkdir()
    proc = run_in_process([f"region={path}", "sim=kinematic", "hydra.run.dir=run"], work)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith(f"uavcover: error: region={str(path)!r}: "), lines[0]
    for w in words:
        assert w in lines[0], lines[0]
    assert list(work.iterdir()) == []


def test_a_bad_heading_in_a_kml_names_the_feature(tmp_path):
    path = tmp_path / "farm.kml"
    path.write_text(KML_BY_NAME.replace("<value>45</value>", "<value>north</value>"))
    with pytest.raises(ParameterError, match=r"layer 'points' feature 0: property 'heading_deg'"):
        load_area(str(path))
