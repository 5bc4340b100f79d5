"""Survey regions: WKT in local metres, or a region file (GeoJSON in WGS84 lon/lat, RFC 7946;
KML, Shapefile or GeoPackage through :mod:`.region_files`) projected with pyproj.

Every file's features go through one path, :func:`area_from_features`. A file's region is
projected to local metres about its own centroid (an azimuthal equidistant projection,
whose distances are true from the origin: under 1 mm of error at 1 km) and outputs are
projected back. In the file:

- Polygon / MultiPolygon features are the area to cover; their interior rings are areas
  that need no coverage (a lake) but may be overflown;
- a feature with the property ``"no_fly": true`` is a no-fly zone: it is taken out of the
  area to cover, and no planner may enter it;
- optional Point features with ``"role": "entry"`` (and ``"heading_deg"``, clockwise from
  north) or ``"role": "exit"`` give the mission's entry and exit; a Point without a role is
  left out, one with any other role is refused.

Those three property names are read in any case and with ``-`` or a space for ``_``
(``NO_FLY``, ``no-fly``, ``Heading deg``; ``nofly`` too), as GIS tools spell them; the exact
name wins where a feature has both.

A legacy GeoJSON ``"crs"`` member (``{"type": "name", "properties": {"name": "EPSG:32633"}}``)
is honoured for projected files; projected coordinates without one are refused. The other
formats carry their CRS (KML: WGS84; a Shapefile's ``.prj``; a GeoPackage's SRS); a file
without one is refused.
"""

from __future__ import annotations

import functools
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import shapely
from shapely.geometry import shape
from shapely.geometry.base import BaseGeometry

from .coverage import check_region, check_region_size, parse_region, short_repr
from .params import ParameterError

GEOJSON_SUFFIXES = (".geojson", ".json")
EXAMPLES_DIR = Path(__file__).resolve().parent.parent / "examples" / "regions"
"""Shipped example regions, reachable by name: ``region=l_shape``."""
FIELDS_DIR = EXAMPLES_DIR.parent / "fields"
"""Shipped real field boundaries (examples/fields/README.md), reachable by name too:
``region=de_rye_strip``."""


@functools.lru_cache(maxsize=16)
def _frame_transformers(lon0: float, lat0: float, crs: str):
    """The (source CRS -> local, local -> WGS84) transformers of a ``LocalFrame``: building
    one costs pyproj ~5 ms, and an export converts a dozen geometries in the same frame."""
    from pyproj import CRS, Transformer

    local = CRS.from_proj4(f"+proj=aeqd +lat_0={lat0} +lon_0={lon0} +datum=WGS84 +units=m +no_defs")
    fwd = Transformer.from_crs(CRS.from_user_input(crs), local, always_xy=True)
    inv = Transformer.from_crs(local, CRS.from_user_input("EPSG:4326"), always_xy=True)
    return fwd, inv


@dataclass(frozen=True)
class LocalFrame:
    """Local metres about (lon0, lat0): x = north, y = east, as the planner's eq. (1) uses."""

    lon0: float
    lat0: float
    crs: str = "EPSG:4326"

    def _transformers(self):
        return _frame_transformers(self.lon0, self.lat0, self.crs)

    def to_local(self, geom: BaseGeometry) -> BaseGeometry:
        """Geometry in the source CRS to local (x north, y east) metres."""
        fwd, _ = self._transformers()

        def f(coords):
            east, north = fwd.transform(coords[:, 0], coords[:, 1])
            return _stack(north, east)

        return shapely.transform(geom, f)

    def to_lonlat(self, geom: BaseGeometry) -> BaseGeometry:
        """Local (x north, y east) metres to WGS84 lon/lat."""
        _, inv = self._transformers()

        def f(coords):
            lon, lat = inv.transform(coords[:, 1], coords[:, 0])
            return _stack(lon, lat)

        return shapely.transform(geom, f)


def _stack(a, b):
    import numpy as np

    return np.column_stack([np.asarray(a, dtype=float), np.asarray(b, dtype=float)])


@dataclass(frozen=True)
class Area:
    """A region to cover in local metres, with its no-fly zones and any entry/exit it names."""

    region: BaseGeometry
    no_fly: BaseGeometry
    frame: LocalFrame | None = None
    entry: tuple[float, float, float | None] | None = None  # x, y [m], heading [rad] or None
    exit: tuple[float, float] | None = None


def is_geojson_path(text: str) -> bool:
    return str(text).strip().lower().endswith(GEOJSON_SUFFIXES)


def is_region_file(text: str) -> bool:
    """True for a path ``region=`` reads as a file: GeoJSON, or a format GDAL reads."""
    from .region_files import is_ogr_path

    return is_geojson_path(text) or is_ogr_path(text)


def named_regions() -> list[str]:
    """Names ``region=`` accepts besides paths and WKT: ``paper_square``, the shipped
    examples, then the shipped fields."""
    return [
        "paper_square",
        *(p.stem for d in (EXAMPLES_DIR, FIELDS_DIR) for p in sorted(d.glob("*.geojson"))),
    ]


def resolve(text: str) -> str:
    """A region name (``paper_square``, a shipped example or field) as WKT or a file path;
    an example wins over a field of the same name."""
    from .params import paper_square_wkt

    text = str(text).strip()
    if text == "paper_square":
        return paper_square_wkt()
    if text.isidentifier():
        for folder in (EXAMPLES_DIR, FIELDS_DIR):
            if (folder / f"{text}.geojson").is_file():
                return str(folder / f"{text}.geojson")
    return text


def region_label(text: str) -> str:
    """A short name for a region value: the name, the file's stem, or 'wkt'."""
    text = str(text).strip()
    if text in named_regions():
        return text
    return Path(text).stem if is_region_file(text) else "wkt"


def load_area(text: str, no_fly_wkt: str = "", field: str = "region") -> Area:
    """The area for the ``region`` key: a name, a region file (GeoJSON, KML, KMZ,
    Shapefile, zipped Shapefile, GeoPackage), or WKT in local metres."""
    from .region_files import FORMATS, is_ogr_path

    given, text = text, resolve(text)
    if (is_geojson_path(text) or is_ogr_path(text)) and no_fly_wkt.strip():
        raise ParameterError(
            f"no_fly={short_repr(no_fly_wkt)}: no-fly zones in WKT go with a WKT region; "
            f"{field}={given!r} is a region file, which carries its own (a feature marked "
            '"no_fly": true); allowed: no_fly unset with a region file'
        )
    if os.path.isdir(text):
        raise ParameterError(
            f"{field}={given!r}: is a folder; allowed: a region file in it (GeoJSON, "
            f"{FORMATS}), a name, or a WKT polygon in metres"
        )
    if is_geojson_path(text):
        return load_geojson(Path(text), field)
    if is_ogr_path(text):
        return load_region_file(Path(text), field)
    if text.isidentifier():
        raise ParameterError(
            f"{field}={text!r}: unknown region; allowed: a WKT polygon in metres, a .geojson "
            f"path, {FORMATS}, or one of {', '.join(named_regions())}"
        )
    if _looks_like_path(text):
        raise ParameterError(
            f"{field}={text!r}: not a region file this reads; allowed: GeoJSON (.geojson, "
            f".json), {FORMATS}, a name, or a WKT polygon in metres"
        )
    region = parse_region(text, field)
    no_fly = parse_region(no_fly_wkt, "no_fly") if no_fly_wkt else shapely.MultiPolygon()
    if not no_fly.is_empty:
        region = _outside_zones(region, no_fly, field)
    return Area(check_region_size(region, field), no_fly)


def _outside_zones(region: BaseGeometry, no_fly: BaseGeometry, field: str) -> BaseGeometry:
    """The part of ``region`` outside the no-fly zones, checked; ``ParameterError`` naming
    ``field`` when the zones cover all of it."""
    rest = _polygonal(region.difference(no_fly))
    if rest.is_empty or rest.area <= 0:
        raise ParameterError(
            f"{field}: the no-fly zones cover all of it; allowed: zones that leave part of "
            "the region to cover"
        )
    return check_region(rest, field)


def load_geojson(path: Path, field: str = "region") -> Area:
    """Read a GeoJSON region file; ``ParameterError`` naming ``field`` on any problem."""
    if not path.is_file():
        raise ParameterError(f"{field}={str(path)!r}: no such file")
    try:
        doc = json.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, ValueError) as ex:
        raise ParameterError(f"{field}={str(path)!r}: not valid JSON ({ex})") from None
    features = []
    for i, feat in enumerate(_features(doc, path, field)):
        try:
            geom = shape(feat["geometry"])
        except Exception:
            raise ParameterError(
                f"{field}={str(path)!r}: feature {i} has no valid geometry"
            ) from None
        features.append((f"feature {i}", geom, feat.get("properties") or {}))
    polygons = [g for _, g, _ in features if g.geom_type in ("Polygon", "MultiPolygon")]
    return area_from_features(features, lambda: _crs(doc, polygons, path, field), path, field)


def load_region_file(path: Path, field: str = "region") -> Area:
    """Read a KML, KMZ, Shapefile (or zipped one) or GeoPackage region through GDAL
    (:mod:`.region_files`), then project it as a GeoJSON file is."""
    from .region_files import read_features

    features, crs = read_features(path, field)
    return area_from_features(features, lambda: crs, path, field)


def area_from_features(features, crs, path: Path, field: str = "region") -> Area:
    """The ``Area`` of a region file's features, whatever the format: the one projection path.

    Parameters
    ----------
    features : (label, shapely geometry in the file's CRS, properties) per feature; labels
        name the feature in messages (``"feature 3"``).
    crs : a function returning the file's CRS (``"EPSG:4326"`` for lon/lat degrees, else
        anything pyproj reads), called once the polygons are known to exist.
    path, field : the file and the config key it came from, for messages.

    Returns
    -------
    The region to cover in local metres (x = north, y = east, about the centroid of its
    polygons), no-fly zones taken out, and the entry (x, y [m], heading [rad] or None) and
    exit (x, y [m]) the file's Points give. ``ParameterError`` naming ``field`` on a feature
    that is neither a polygon nor an entry/exit Point, a file with nothing to cover, or an
    invalid polygon.
    """
    from .region_files import canonical_properties

    areas, zones, points = [], [], {}
    for label, geom, attributes in features:
        props = canonical_properties(attributes)
        if geom.geom_type == "Point":
            role = str(props.get("role", "")).strip().lower()
            if role not in ("", "entry", "exit"):
                raise ParameterError(
                    f"{field}={str(path)!r}: {label} is a Point with role {props['role']!r}; "
                    "allowed: role entry or exit (or none: the Point is left out)"
                )
            if role:
                if role in points:
                    raise ParameterError(
                        f"{field}={str(path)!r}: {label} is a second Point with role {role}; "
                        "allowed: one entry and one exit Point"
                    )
                heading = _number(props, "heading_deg", f"{field}={str(path)!r}: {label}")
                points[role] = (geom, heading)
            continue
        if geom.geom_type not in ("Polygon", "MultiPolygon"):
            raise ParameterError(
                f"{field}={str(path)!r}: {label} is a {geom.geom_type}; "
                "allowed: Polygon, MultiPolygon (and entry/exit Points)"
            )
        no_fly = _yes_no(props.get("no_fly"), f"{field}={str(path)!r}: {label}: no_fly")
        (zones if no_fly else areas).append(geom)
    if not areas:
        raise ParameterError(f"{field}={str(path)!r}: no Polygon or MultiPolygon to cover")
    crs = crs()
    if crs == "EPSG:4326":  # one side of the antimeridian, so the centroid is the field's
        shift = _longitude_shift(areas + zones + [p for p, _ in points.values()], path, field)
        areas, zones = [shift(g) for g in areas], [shift(g) for g in zones]
        points = {role: (shift(p), h) for role, (p, h) in points.items()}
    for g in areas + zones:
        check_region(g, f"{field}={str(path)!r}")
    union = shapely.union_all(areas)
    c = union.centroid
    if crs == "EPSG:4326":
        frame = LocalFrame((c.x + 180.0) % 360.0 - 180.0, c.y)
    else:
        from pyproj import Transformer

        lon, lat = Transformer.from_crs(crs, "EPSG:4326", always_xy=True).transform(c.x, c.y)
        frame = LocalFrame(lon, lat, crs)
    region = frame.to_local(union)
    no_fly = frame.to_local(shapely.union_all(zones)) if zones else shapely.MultiPolygon()
    if not no_fly.is_empty:
        region = _outside_zones(region, no_fly, f"{field}={str(path)!r}")
    label = f"{field}={str(path)!r}"
    region = check_region_size(check_region(region, label), label, wkt=False)
    entry = exit_ = None
    if "entry" in points:
        p, heading = points["entry"]
        q = snap_onto(region, frame.to_local(p), FILE_POINT_SNAP_M)
        entry = (q.x, q.y, None if heading is None else math.radians(heading))
    if "exit" in points:
        q = frame.to_local(points["exit"][0])
        exit_ = (q.x, q.y)
    return Area(region, no_fly, frame, entry, exit_)


BOUNDARY_TOLERANCE_REL = 1e-6
"""An entry this far outside the region, relative to its bounding-box diagonal, counts as on
its boundary (floating-point points on an edge are a rounding off it)."""
BOUNDARY_TOLERANCE_MIN_M = 1e-3
"""... and never less than 1 mm."""


FILE_POINT_SNAP_M = 0.5
"""A region file's entry Point this far outside the region at most is moved onto its boundary
[m]. A gate digitised on the field's edge in a GIS lands off that edge once projected to local
metres: an edge straight in degrees is not quite straight in metres (2-16 mm on fields of a
kilometre), and GeoJSON's recommended 6 decimals of a degree round a point by up to ~0.1 m.
Half a metre is below anything a flight could notice and well above both."""


def snap_onto(region: BaseGeometry, point: shapely.Point, reach_m: float) -> shapely.Point:
    """``point`` moved to the nearest point of ``region`` if it lies outside by at most
    ``reach_m`` [m]; otherwise (inside, or farther out) as it is."""
    if shapely.intersects(region, point):
        return point
    if float(shapely.distance(region, point)) > reach_m:
        return point
    return shapely.Point(shapely.get_coordinates(shapely.shortest_line(region, point))[0])


def boundary_tolerance_m(region: BaseGeometry) -> float:
    """How far outside ``region`` an entry may lie and still count as on its boundary [m]:
    1e-6 of the bounding box's diagonal, at least 1 mm (1.1 mm on the paper's square)."""
    minx, miny, maxx, maxy = region.bounds
    return max(
        BOUNDARY_TOLERANCE_MIN_M, BOUNDARY_TOLERANCE_REL * math.hypot(maxx - minx, maxy - miny)
    )


def check_entry_exit(
    region: BaseGeometry,
    no_fly: BaseGeometry,
    entry_xy: tuple[float, float],
    exit_xy: tuple[float, float],
    entry_src: tuple[str, str] = ("mission.entry", ""),
    exit_src: tuple[str, str] = ("mission.exit", ""),
    entry_tolerance_m: float | None = None,
    margin_m: float = 0.0,
) -> None:
    """The entry must lie in the region (within ``entry_tolerance_m`` of it, by default
    ``boundary_tolerance_m``; a region file's entry was moved onto the boundary from up to
    ``FILE_POINT_SNAP_M`` out), neither entry nor exit in a no-fly zone, the zones must not
    enclose either (``check_joined``), and the entry must keep ``margin_m`` (the margin every
    planned path keeps off the zones) from them, since the path starts there (the exit need
    not: the mission ends anywhere within the capture radius); ``ParameterError`` naming where
    the point came from (``src`` = (label, hint): the config key, the file's Point, or the
    default corner rule)."""
    for (label, hint), (x, y) in ((entry_src, entry_xy), (exit_src, exit_xy)):
        if not no_fly.is_empty and shapely.intersects_xy(no_fly, x, y):
            zone = _part_at(no_fly, x, y)
            raise ParameterError(
                f"{label}=({x:g}, {y:g}): lies on or inside a no-fly zone (bounds "
                f"{_rounded(zone.bounds)}); it must be outside every no-fly zone{hint}"
            )
    if not no_fly.is_empty:
        check_joined(no_fly, entry_xy, exit_xy, entry_src, exit_src)
    x, y = entry_xy
    label, hint = entry_src
    if margin_m > 0.0 and not no_fly.is_empty:
        near = float(shapely.distance(no_fly, shapely.Point(x, y)))
        if near < margin_m:
            raise ParameterError(
                f"{label}=({x:g}, {y:g}): {near:.1f} m from a no-fly zone, inside "
                f"mission.no_fly_margin_m={margin_m:g} m, which every path keeps off the zones; "
                f"allowed: an entry at least {margin_m:g} m from them{hint}, or a smaller "
                "mission.no_fly_margin_m"
            )
    if shapely.intersects_xy(region, x, y):
        return
    gap = float(shapely.distance(region, shapely.Point(x, y)))
    tol = boundary_tolerance_m(region) if entry_tolerance_m is None else entry_tolerance_m
    if gap > tol:
        raise ParameterError(
            f"{label}=({x:g}, {y:g}): must lie inside the region or within {tol:.2g} m of its "
            f"boundary; it is {gap:.3g} m outside (region bounds {_rounded(region.bounds)}){hint}"
        )


def check_joined(
    no_fly: BaseGeometry,
    entry_xy: tuple[float, float],
    exit_xy: tuple[float, float],
    entry_src: tuple[str, str] = ("mission.entry", ""),
    exit_src: tuple[str, str] = ("mission.exit", ""),
) -> None:
    """``ParameterError`` if no path joins the entry and the exit outside the no-fly zones
    (both outside every zone): the zones close a ring round one of them, which is named (the
    entry if both are shut in, each on its own). The plane outside the zones is cut to a box a
    metre beyond the zones and both points, so its one outer piece runs all round."""
    points = shapely.multipoints([entry_xy, exit_xy])
    minx, miny, maxx, maxy = shapely.union(no_fly.envelope, points.envelope).bounds
    frame = shapely.box(minx - 1.0, miny - 1.0, maxx + 1.0, maxy + 1.0)
    pieces = shapely.get_parts(shapely.difference(frame, no_fly))

    def piece(xy) -> int:
        hits = shapely.intersects_xy(pieces, *xy)
        return int(hits.argmax()) if hits.any() else -1

    i, j = piece(entry_xy), piece(exit_xy)
    if i == j:
        return
    outer = int(shapely.intersects(pieces, frame.exterior).argmax())
    (label, hint), (x, y) = (entry_src, entry_xy) if i != outer else (exit_src, exit_xy)
    raise ParameterError(
        f"{label}=({x:g}, {y:g}): no-fly zones enclose it, so no path joins the entry and the "
        f"exit without crossing one; allowed: an entry and exit with a way between them round "
        f"the zones{hint}"
    )


def _part_at(geom: BaseGeometry, x: float, y: float) -> BaseGeometry:
    for part in getattr(geom, "geoms", [geom]):
        if shapely.intersects_xy(part, x, y):
            return part
    return geom


def _rounded(bounds) -> tuple[float, ...]:
    return tuple(round(float(b), 2) for b in bounds)


def _features(doc, path: Path, field: str) -> list[dict]:
    kind = doc.get("type") if isinstance(doc, dict) else None
    if kind == "FeatureCollection":
        return list(doc.get("features") or [])
    if kind == "Feature":
        return [doc]
    if kind in (
        "Polygon",
        "MultiPolygon",
        "Point",
        "LineString",
        "MultiLineString",
        "MultiPoint",
        "GeometryCollection",
    ):
        return [{"type": "Feature", "geometry": doc, "properties": {}}]
    raise ParameterError(
        f"{field}={str(path)!r}: not GeoJSON (type {kind!r}); allowed: FeatureCollection, "
        "Feature, Polygon, MultiPolygon"
    )


def _crs(doc: dict, geoms: list[BaseGeometry], path: Path, field: str) -> str:
    named = ((doc.get("crs") or {}).get("properties") or {}).get("name")
    if named:
        try:
            from pyproj import CRS

            return CRS.from_user_input(str(named)).to_string()
        except Exception:
            raise ParameterError(f"{field}={str(path)!r}: unknown crs {named!r}") from None
    minx, miny, maxx, maxy = shapely.union_all(geoms).bounds
    if min(minx, miny) < -180 or maxx > 180 or maxy > 90 or miny < -90:
        raise ParameterError(
            f"{field}={str(path)!r}: coordinates ({minx:.0f}..{maxx:.0f}, {miny:.0f}..{maxy:.0f}) "
            "are not lon/lat and the file names no crs; GeoJSON must be WGS84 lon/lat (RFC 7946)"
        )
    return "EPSG:4326"


def _number(props: dict, key: str, where: str) -> float | None:
    """A numeric property (None when absent); ``ParameterError`` naming the file, the feature
    and the property when it is not a finite number."""
    value = props.get(key)
    if value is None:
        return None
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not ok or not math.isfinite(value):
        raise ParameterError(
            f"{where}: property {key!r} is {value!r}; allowed: a finite number (degrees "
            "clockwise from north, e.g. 90 for east)"
        )
    return float(value)


def _longitude_shift(geoms: list[BaseGeometry], path: Path, field: str):
    """A function moving longitudes onto one side of the antimeridian when the geometries
    straddle it (179.9 and -179.9 are 0.2 deg apart, not 359.8), so their centroid is the
    field's; refuses a set of geometries wider than 180 deg of longitude (a polygon that
    encloses a pole, or a continent), which no local frame holds."""
    import numpy as np

    lons = np.concatenate([shapely.get_coordinates(g)[:, 0] for g in geoms])
    lons = np.sort(np.mod(lons, 360.0))
    gaps = np.diff(np.concatenate([lons, [lons[0] + 360.0]]))
    span = 360.0 - float(gaps.max())
    if span > 180.0:
        raise ParameterError(
            f"{field}={str(path)!r}: the features span {span:.0f} deg of longitude (a polygon "
            "around a pole, or wider than half the globe); allowed: a field within 180 deg of "
            "longitude that does not enclose a pole (split it, or give it in a projected crs)"
        )
    raw = np.concatenate([shapely.get_coordinates(g)[:, 0] for g in geoms])
    if float(raw.max() - raw.min()) <= 180.0:
        return lambda g: g  # already on one side: leave the file's numbers as they are

    def shift(g: BaseGeometry) -> BaseGeometry:
        def f(coords):
            out = coords.copy()
            out[:, 0] = np.where(out[:, 0] < 0.0, out[:, 0] + 360.0, out[:, 0])
            return out

        return shapely.transform(g, f)

    return shift


def _looks_like_path(text: str) -> bool:
    """A value with a file ending and no WKT brackets (``field.dxf``), not WKT."""
    return "(" not in text and bool(Path(text).suffix) and Path(text).suffix[1:].isalnum()


YES = ("true", "1", "yes", "y", "on")
"""A feature attribute's spellings of true (any case), YAML 1.1's among them."""
NO = ("false", "0", "no", "n", "off", "")
"""... and of false; a missing or null attribute is false too."""


def _yes_no(value, where: str) -> bool:
    """A yes/no feature attribute (``no_fly``): true for ``YES``, false for ``NO`` or none;
    anything else is a ``ParameterError`` naming ``where``: a zone marked in a way this
    does not read must not silently become area to fly over."""
    if value is None or isinstance(value, bool):
        return bool(value)
    if isinstance(value, (int, float)) and value in (0, 1):
        return bool(value)
    text = str(value).strip().lower()
    if text in YES or text in NO:
        return text in YES
    raise ParameterError(
        f"{where}={value!r}: not a yes/no value; allowed: true or false (also yes/no, 1/0, on/off)"
    )


def _polygonal(geom: BaseGeometry) -> BaseGeometry:
    """Keep the polygons of a geometry (set operations can leave stray lines or points)."""
    if geom.geom_type in ("Polygon", "MultiPolygon"):
        return geom
    parts = [g for g in getattr(geom, "geoms", []) if g.geom_type in ("Polygon", "MultiPolygon")]
    return shapely.union_all(parts) if parts else shapely.Polygon()
