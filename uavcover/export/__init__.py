"""Flyable exports: mission.geojson (RFC 7946), mission.plan (QGroundControl),
mission.waypoints (Mission Planner's QGC WPL 110) and mission.kml (KML 2.2).

All are in WGS84 lon/lat: about the region's own origin when it came in as GeoJSON, else
about the configured home origin (``export.home_lat_deg``, ``export.home_lon_deg``).
One module per concept: the route (:mod:`.route`), its fence (:mod:`.fence`), the run's
mission (:mod:`.mission`), MAVLink items (:mod:`.mavlink`), and one per file format.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..regions import LocalFrame
from .geojson import geojson_document, write_geojson
from .mission import Mission, build_mission, waypoints
from .plan import plan_document, read_plan_waypoints


def frame_for(origin_lonlat: tuple[float, float] | None, home_lat: float, home_lon: float):
    """The local frame of the outputs: the region's own, or one about the home origin."""
    if origin_lonlat is not None:
        return LocalFrame(*origin_lonlat)
    return LocalFrame(home_lon, home_lat)


def write_json(doc: dict, path: Path) -> None:
    path.write_text(json.dumps(doc, indent=1) + "\n")


__all__ = [
    "Mission",
    "build_mission",
    "frame_for",
    "geojson_document",
    "plan_document",
    "read_plan_waypoints",
    "waypoints",
    "write_geojson",
    "write_json",
]
