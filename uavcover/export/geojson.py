"""mission.geojson: an RFC 7946 FeatureCollection in WGS84 lon/lat.

RFC 7946 sec. 3.1.6 and 11.2: outer rings counter-clockwise and holes clockwise, valid
polygons, and no more precision than needed: 7 decimals (about 1 cm); sec. 3.1.9: a
geometry across the antimeridian is cut in two there. Every feature
carries the mission's ``planner``, ``sim``, ``altitude_m``, ``speed_m_s``,
``coverage_pct`` and ``duration_s``, and its own ``role``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import mapping
from shapely.geometry.base import BaseGeometry

from ..regions import LocalFrame
from .mavlink import DECIMALS

GRID_DEG = 10.0**-DECIMALS
MISSION_KEYS = ("planner", "sim", "altitude_m", "speed_m_s", "coverage_pct", "duration_s")


def polygonal(geom: BaseGeometry) -> BaseGeometry:
    """The polygons of ``geom`` (a repair may leave lines and points beside them)."""
    parts = [p for p in shapely.get_parts(geom) if p.geom_type in ("Polygon", "MultiPolygon")]
    return shapely.union_all(parts) if parts else shapely.Polygon()


def rfc7946(geom: BaseGeometry) -> BaseGeometry:
    """A lon/lat geometry made valid, snapped to the 1e-7 deg grid (which keeps it valid)
    and wound as RFC 7946 asks."""
    if geom.geom_type in ("Polygon", "MultiPolygon"):
        if not geom.is_valid:
            geom = polygonal(shapely.make_valid(geom))
        geom = polygonal(shapely.set_precision(geom, GRID_DEG))
        return shapely.orient_polygons(geom, exterior_cw=False)
    return shapely.set_precision(geom, GRID_DEG)


def cut_at_antimeridian(geom: BaseGeometry) -> BaseGeometry:
    """A lon/lat geometry that crosses the antimeridian cut in two there, each part on its
    own side (RFC 7946 sec. 3.1.9): a field's local frame spans a few km, so longitudes
    more than 180 deg apart are one geometry wrapped at +-180 (179.997 and -179.997), which
    GeoJSON readers draw the long way round the globe. Others are returned as they are."""
    lon = shapely.get_coordinates(geom)[:, 0]
    if lon.size == 0 or float(lon.max() - lon.min()) <= 180.0:
        return geom

    def unwrap(c):  # onto 0..360, continuous across the antimeridian
        return np.column_stack([np.where(c[:, 0] < 0.0, c[:, 0] + 360.0, c[:, 0]), c[:, 1]])

    whole = shapely.transform(geom, unwrap)
    west = shapely.intersection(whole, shapely.box(0.0, -90.0, 180.0, 90.0))
    east = shapely.intersection(whole, shapely.box(180.0, -90.0, 360.0, 90.0))
    east = shapely.transform(east, lambda c: np.column_stack([c[:, 0] - 360.0, c[:, 1]]))
    kind = "Polygon" if geom.geom_type in ("Polygon", "MultiPolygon") else "LineString"
    parts = [
        g
        for piece in (west, east)
        for g in shapely.get_parts(piece)
        if g.geom_type == kind and not g.is_empty
    ]
    return shapely.MultiPolygon(parts) if kind == "Polygon" else shapely.MultiLineString(parts)


def _rounded(coords):
    if isinstance(coords, (list, tuple)) and coords and isinstance(coords[0], (int, float)):
        return [round(float(c), DECIMALS) for c in coords]
    return [_rounded(c) for c in coords]


def geometry(frame: LocalFrame, geom: BaseGeometry) -> dict:
    """A local geometry [m] as an RFC 7946 GeoJSON geometry object."""
    g = mapping(rfc7946(cut_at_antimeridian(frame.to_lonlat(geom))))
    return {"type": g["type"], "coordinates": _rounded(g["coordinates"])}


def mission_properties(summary: dict, altitude_m: float) -> dict:
    """The properties every feature carries (units in the names)."""
    return {
        "planner": summary.get("planner"),
        "sim": summary.get("sim"),
        "altitude_m": altitude_m,
        "speed_m_s": summary.get("speed_m_s"),
        "coverage_pct": summary.get("coverage_pct"),
        "duration_s": summary.get("duration_s"),
    }


def geojson_document(
    frame: LocalFrame,
    region: BaseGeometry,
    no_fly: BaseGeometry,
    flown_xy: np.ndarray,
    covered: BaseGeometry,
    planned_xy: np.ndarray | None,
    summary: dict,
    altitude_m: float,
) -> dict:
    """A FeatureCollection: region, no-fly zones, flown (and planned) path, covered area."""
    common = mission_properties(summary, altitude_m)

    def feature(geom: BaseGeometry, role: str, **props) -> dict:
        return {
            "type": "Feature",
            "geometry": geometry(frame, geom),
            "properties": {"role": role, **common, **props},
        }

    features = [feature(region, "region", area_m2=summary.get("region_area_m2"))]
    if not no_fly.is_empty:
        features.append(feature(no_fly, "no_fly", no_fly=True))
    features.append(
        feature(
            shapely.LineString(flown_xy),
            "flown_path",
            no_fly_violation_m=summary.get("no_fly_violation_m"),
        )
    )
    if planned_xy is not None and len(planned_xy) > 1:
        features.append(feature(shapely.LineString(planned_xy), "planned_path"))
    if not covered.is_empty:
        features.append(feature(covered, "covered", area_m2=summary.get("covered_area_m2")))
    return {"type": "FeatureCollection", "features": features}


def write_geojson(doc: dict, path: Path) -> None:
    """Compact JSON (no indentation: the coordinates are most of the file)."""
    path.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
