"""mission.waypoints: Mission Planner's "QGC WPL 110" text mission.

A header line, then one tab-separated line per item: index, current (1 for item 0),
frame, command, param1-4, latitude, longitude, altitude, autocontinue. Item 0 is home
(frame 0: absolute, at 0 m, the ground's height is not known here); the rest are the
route's MAVLink items (:mod:`.mavlink`), unset params written as 0. The geofence is not
part of this format (Mission Planner keeps fences in their own file).
"""

from __future__ import annotations

import math

from .mavlink import DECIMALS, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, MavItem

HEADER = "QGC WPL 110"


def _number(v: float, lat_lon: bool) -> str:
    v = 0.0 if math.isnan(v) else float(v)
    return f"{v:.{DECIMALS}f}" if lat_lon else f"{v:.6g}"


def wpl_line(index: int, item: MavItem, current: bool = False) -> str:
    """One item's line."""
    p = item.params
    cols = [str(index), str(int(current)), str(item.frame), str(item.command)]
    cols += [_number(v, False) for v in p[:4]]
    cols += [_number(p[4], True), _number(p[5], True), _number(p[6], False), "1"]
    return "\t".join(cols)


def wpl_text(home_lonlat: tuple[float, float], items: list[MavItem]) -> str:
    """The whole file: header, home as item 0, then ``items``."""
    lon, lat = home_lonlat
    home = MavItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, (0, 0, 0, 0, lat, lon, 0))
    lines = [HEADER, wpl_line(0, home, current=True)]
    lines += [wpl_line(k + 1, it) for k, it in enumerate(items)]
    return "\n".join(lines) + "\n"
