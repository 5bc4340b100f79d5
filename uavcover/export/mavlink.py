"""A route's items as MAVLink mission items (command, frame, the seven params), in WGS84.

Shared by the QGroundControl .plan and the Mission Planner .waypoints: the same commands
with the same parameters, written two ways. Latitude and longitude carry 7 decimals
(about 1 cm); altitudes are relative to home (frame 3) except for items without one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..regions import LocalFrame
from .route import TAKEOFF_MIN_PITCH_DEG, Route

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_NAV_LOITER_TO_ALT = 31
MAV_CMD_DO_LAND_START = 189
MAV_CMD_DO_SET_CAM_TRIGG_DIST = 206
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_AUTOPILOT_PX4 = 12
MAV_TYPE_FIXED_WING = 1
DECIMALS = 7
"""Latitude and longitude decimals [deg]: 1e-7 deg is about 1 cm."""

NAN = float("nan")


@dataclass(frozen=True)
class MavItem:
    """One MAVLink mission item: ``params`` are param1..param4 (NaN: unset), then
    latitude and longitude [deg] and altitude [m above home]."""

    command: int
    frame: int
    params: tuple[float, float, float, float, float, float, float]


def lonlat(frame: LocalFrame, xy: tuple[float, float]) -> tuple[float, float]:
    """A local point [m] as (lon, lat) [deg], rounded to ``DECIMALS``."""
    return lonlat_many(frame, np.asarray([xy], dtype=float))[0]


def lonlat_many(frame: LocalFrame, xy: np.ndarray) -> list[tuple[float, float]]:
    """Local points (n, 2) [m] as (lon, lat) [deg], rounded to ``DECIMALS`` (one transform)."""
    if len(xy) == 0:
        return []
    ll = shapely.get_coordinates(frame.to_lonlat(shapely.MultiPoint(xy)))
    return [(round(float(lon), DECIMALS), round(float(lat), DECIMALS)) for lon, lat in ll]


def mav_items(route: Route, frame: LocalFrame) -> list[MavItem]:
    """The route's items as MAVLink items, in order."""
    placed = iter(lonlat_many(frame, np.asarray([i.xy for i in route.items if i.xy is not None])))
    out = []
    for item in route.items:
        lon, lat = next(placed) if item.xy is not None else (0.0, 0.0)
        rel = MAV_FRAME_GLOBAL_RELATIVE_ALT
        if item.kind == "takeoff":
            out.append(
                MavItem(
                    MAV_CMD_NAV_TAKEOFF,
                    rel,
                    (TAKEOFF_MIN_PITCH_DEG, 0, 0, NAN, lat, lon, item.alt_m),
                )
            )
        elif item.kind == "waypoint":
            out.append(MavItem(MAV_CMD_NAV_WAYPOINT, rel, (0, 0, 0, NAN, lat, lon, item.alt_m)))
        elif item.kind == "land_start":
            out.append(MavItem(MAV_CMD_DO_LAND_START, MAV_FRAME_MISSION, (0, 0, 0, 0, lat, lon, 0)))
        elif item.kind == "loiter_to_alt":
            # heading required, radius, -, exit on the tangent towards the next item
            params = (1, item.radius_m, 0, 1, lat, lon, item.alt_m)
            out.append(MavItem(MAV_CMD_NAV_LOITER_TO_ALT, rel, params))
        elif item.kind == "land":
            out.append(MavItem(MAV_CMD_NAV_LAND, rel, (0, 0, 0, NAN, lat, lon, 0)))
        elif item.kind == "camera_trigger":
            # distance [m] (0: stop), shutter time unset, one photo now when starting
            trigger = 1 if item.distance_m > 0 else 0
            params = (item.distance_m, 0, trigger, 0, 0, 0, 0)
            out.append(MavItem(MAV_CMD_DO_SET_CAM_TRIGG_DIST, MAV_FRAME_MISSION, params))
        elif item.kind == "rtl":
            out.append(MavItem(MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_FRAME_MISSION, (0,) * 7))
        else:
            raise ValueError(f"unknown route item {item.kind!r}")
    return out
