"""mission.kml: KML 2.2 (OGC 07-147r2) of the mission for Google Earth and GIS tools.

One Document with a Style per kind and one Placemark each, every one named: the mission
route (home, takeoff, survey, landing: a LineString at each item's altitude above the
ground), the flown path (at the mission altitude), and as Polygons on the ground the
region, each no-fly zone, the covered area and the inclusion fence. Coordinates are
lon,lat[,alt] with 7 decimals.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import shapely
from shapely.geometry.base import BaseGeometry

from ..regions import LocalFrame
from .geojson import rfc7946
from .mavlink import DECIMALS

KML_NS = "http://www.opengis.net/kml/2.2"
STYLES = {  # id: (line colour aabbggrr, width [px], fill colour or None)
    "route": ("ff00ffff", 3, None),
    "flown": ("ffff7f00", 2, None),
    "region": ("ff00aa00", 2, "3300aa00"),
    "no_fly": ("ff0000ff", 2, "660000ff"),
    "covered": ("ffff0000", 1, "40ff0000"),
    "fence": ("ff00a5ff", 2, None),
}


def _coords(pts, alt_m: list[float] | None = None) -> str:
    out = []
    for k, (lon, lat) in enumerate(pts):
        xy = f"{lon:.{DECIMALS}f},{lat:.{DECIMALS}f}"
        out.append(xy if alt_m is None else f"{xy},{alt_m[k]:.2f}")
    return " ".join(out)


def _style(doc: ET.Element, sid: str) -> None:
    line, width, fill = STYLES[sid]
    style = ET.SubElement(doc, "Style", id=sid)
    ls = ET.SubElement(style, "LineStyle")
    ET.SubElement(ls, "color").text = line
    ET.SubElement(ls, "width").text = str(width)
    ps = ET.SubElement(style, "PolyStyle")
    ET.SubElement(ps, "color").text = fill or "00000000"
    ET.SubElement(ps, "fill").text = "1" if fill else "0"


def _placemark(doc: ET.Element, name: str, sid: str) -> ET.Element:
    pm = ET.SubElement(doc, "Placemark")
    ET.SubElement(pm, "name").text = name
    ET.SubElement(pm, "styleUrl").text = f"#{sid}"
    return pm


def _ring(parent: ET.Element, tag: str, ring) -> None:
    b = ET.SubElement(parent, tag)
    lr = ET.SubElement(b, "LinearRing")
    ET.SubElement(lr, "coordinates").text = _coords(list(ring.coords))


def _polygons(pm: ET.Element, geom: BaseGeometry) -> None:
    polys = [p for p in shapely.get_parts(geom) if p.geom_type == "Polygon"]
    parent = ET.SubElement(pm, "MultiGeometry") if len(polys) > 1 else pm
    for poly in polys:
        el = ET.SubElement(parent, "Polygon")
        ET.SubElement(el, "altitudeMode").text = "clampToGround"
        _ring(el, "outerBoundaryIs", poly.exterior)
        for hole in poly.interiors:
            _ring(el, "innerBoundaryIs", hole)


def _line(pm: ET.Element, lonlat_pts, alt_m: list[float]) -> None:
    el = ET.SubElement(pm, "LineString")
    ET.SubElement(el, "altitudeMode").text = "relativeToGround"
    ET.SubElement(el, "coordinates").text = _coords(lonlat_pts, alt_m)


def kml_text(
    frame: LocalFrame,
    name: str,
    route_xy,
    route_alt_m: list[float],
    flown_xy,
    altitude_m: float,
    areas: list[tuple[str, str, BaseGeometry]],
) -> str:
    """The KML document: the route (points [m] with altitudes [m]), the flown path at
    ``altitude_m`` [m], and ``areas`` as (name, style id, local polygon [m])."""
    root = ET.Element("kml", xmlns=KML_NS)
    doc = ET.SubElement(root, "Document")
    ET.SubElement(doc, "name").text = name
    for sid in STYLES:
        _style(doc, sid)
    route_ll = list(frame.to_lonlat(shapely.LineString(route_xy)).coords)
    _line(_placemark(doc, "Mission route", "route"), route_ll, route_alt_m)
    flown_ll = list(rfc7946(frame.to_lonlat(shapely.LineString(flown_xy))).coords)
    _line(_placemark(doc, "Flown path", "flown"), flown_ll, [altitude_m] * len(flown_ll))
    for label, sid, geom in areas:
        if geom.is_empty:
            continue
        _polygons(_placemark(doc, label, sid), rfc7946(frame.to_lonlat(geom)))
    ET.indent(root, space=" ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
