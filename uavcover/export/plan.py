"""mission.plan: QGroundControl's JSON plan (mission, geofence, rally points).

The mission is the route's MAVLink items (:mod:`.mavlink`) as ``SimpleItem``s; home is
``plannedHomePosition``; the geofence is the grown inclusion fence (:mod:`.fence`) and one
exclusion polygon per no-fly zone. A top-level ``uavcover`` object, which QGroundControl
and MAVSDK ignore, says how the mission ended, where it lands and what the fence holds.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from shapely.geometry.base import BaseGeometry

from ..regions import LocalFrame
from .mavlink import (
    DECIMALS,
    MAV_AUTOPILOT_PX4,
    MAV_CMD_NAV_WAYPOINT,
    MAV_TYPE_FIXED_WING,
    MavItem,
    lonlat,
    lonlat_many,
)


def simple_item(item: MavItem, jump_id: int) -> dict:
    """One ``SimpleItem`` of a .plan (NaN params as null)."""
    params = [None if isinstance(p, float) and math.isnan(p) else p for p in item.params]
    return {
        "AMSLAltAboveTerrain": None,
        "Altitude": item.params[6],
        "AltitudeMode": 1,
        "autoContinue": True,
        "command": item.command,
        "doJumpId": jump_id,
        "frame": item.frame,
        "params": params,
        "type": "SimpleItem",
    }


def latlon_rings(frame: LocalFrame, geom: BaseGeometry) -> list[list[list[float]]]:
    """The outer ring of each polygon of ``geom`` as open [lat, lon] lists [deg]."""
    polys = [geom] if geom.geom_type == "Polygon" else list(getattr(geom, "geoms", []))
    rings = []
    for poly in polys:
        pts = lonlat_many(frame, np.asarray(poly.exterior.coords)[:-1])
        rings.append([[lat, lon] for lon, lat in pts])
    return rings


def plan_document(
    frame: LocalFrame,
    home_xy: tuple[float, float],
    items: list[MavItem],
    speed_m_s: float,
    fence: BaseGeometry,
    no_fly: BaseGeometry,
    meta: dict,
) -> dict:
    """A QGroundControl .plan dict: ``items`` after home ``home_xy`` [m], cruising at
    ``speed_m_s`` [m/s], the inclusion ``fence`` and exclusion ``no_fly`` [m], ``meta``."""
    polygons = [{"inclusion": True, "polygon": r, "version": 1} for r in latlon_rings(frame, fence)]
    if not no_fly.is_empty:
        polygons += [
            {"inclusion": False, "polygon": r, "version": 1} for r in latlon_rings(frame, no_fly)
        ]
    home_lon, home_lat = lonlat(frame, home_xy)
    return {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": polygons, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": speed_m_s,
            "firmwareType": MAV_AUTOPILOT_PX4,
            "globalPlanAltitudeMode": 1,
            "hoverSpeed": 5,
            "items": [simple_item(it, k + 1) for k, it in enumerate(items)],
            "plannedHomePosition": [home_lat, home_lon, 0],
            "vehicleType": MAV_TYPE_FIXED_WING,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "uavcover": meta,
        "version": 1,
    }


def read_plan_waypoints(path: Path) -> np.ndarray:
    """The (lat, lon) [deg] of a .plan's NAV_WAYPOINT items, in order."""
    doc = json.loads(Path(path).read_text())
    items = [i for i in doc["mission"]["items"] if i.get("command") == MAV_CMD_NAV_WAYPOINT]
    return np.array([[i["params"][4], i["params"][5]] for i in items])


__all__ = ["DECIMALS", "plan_document", "read_plan_waypoints", "simple_item"]
