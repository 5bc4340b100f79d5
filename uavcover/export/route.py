"""The mission a pilot flies, in local metres: launch, climb-out, survey, and its end.

The survey is the path to fly (a pattern planner's survey path, the receding horizon's
flown path), thinned by Douglas-Peucker. Home is the path's first point (the entry, on
the region's boundary), on the ground. The takeoff item lies on the first survey leg, at
the climb-out distance ``altitude / tan(CLIMB_ANGLE_DEG)`` from home or at the leg's end,
whichever is nearer; the vehicle climbs along that leg. The end is either

- ``land``: a landing at the path's last point (the exit when the mission reached it):
  ``DO_LAND_START``, a loiter-to-altitude at the approach point ``APPROACH_ALT_M`` /
  tan(``GLIDE_SLOPE_DEG``) back along the path, descending there to ``APPROACH_ALT_M``,
  then ``NAV_LAND`` down the glide slope (where the path's own approach, its chord, would
  cross a no-fly zone, the approach point moves round the landing point to the nearest
  bearing whose glide, loiter and leg to it keep out of the zones: ``clear_approach``); or
- ``rtl``: the survey to its last point, then ``RETURN_TO_LAUNCH`` (straight home at the
  return altitude, loitering over home).

With a camera (``sensor=camera``) the survey is bracketed by camera items: distance
triggering at the trigger distance once the takeoff item is reached, and off (distance 0)
after the survey's last waypoint, before the landing or the return.

``expected_flight`` is everything the vehicle is expected to fly beyond the straight
lines between items: the climb-out to full altitude, the loiter circles, the glide, the
way home; the fence is grown to hold it (:mod:`.fence`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

CLIMB_ANGLE_DEG = 10.0
"""Climb-out gradient [deg]: about a small fixed wing's best climb (5 m/s at 25-30 m/s)."""
GLIDE_SLOPE_DEG = 5.0
"""Landing glide slope [deg]: PX4's ``FW_LND_ANG`` default, which its feasibility check holds."""
APPROACH_ALT_M = 30.0
"""Altitude of the landing approach point above home [m] (QGC's landing pattern uses 30-40)."""
TAKEOFF_MIN_PITCH_DEG = 15.0
"""NAV_TAKEOFF param 1 for fixed wings: the minimum pitch of the climb-out [deg]."""
ENDS = ("land", "rtl")


@dataclass(frozen=True)
class Item:
    """One mission item: ``kind`` is ``takeoff``, ``waypoint``, ``land_start``,
    ``loiter_to_alt``, ``land``, ``rtl`` or ``camera_trigger``; ``xy`` [m] (None for rtl
    and the camera), ``alt_m`` [m] above home, ``radius_m`` [m] for the loiter,
    ``distance_m`` [m] for the camera (0: stop triggering)."""

    kind: str
    xy: tuple[float, float] | None
    alt_m: float
    radius_m: float = 0.0
    distance_m: float = 0.0


@dataclass(frozen=True)
class Route:
    """Home [m] (on the ground), the items in order, and ``expected_flight``: lines the
    vehicle is expected to fly besides the legs between items [m]."""

    home: tuple[float, float]
    items: tuple[Item, ...]
    expected_flight: tuple[BaseGeometry, ...] = field(default=())

    def legs(self) -> shapely.LineString:
        """Home and every positioned item, in order, as one line [m]."""
        pts = [self.home] + [i.xy for i in self.items if i.xy is not None]
        return shapely.LineString(pts)

    def positions(self) -> np.ndarray:
        """Home and every positioned item, (n, 2) [m]."""
        return np.asarray(self.legs().coords)


def arc_lengths(xy: np.ndarray) -> np.ndarray:
    """Cumulative length along a polyline's vertices [m], 0 at the first."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])


def point_at(xy: np.ndarray, s: float) -> tuple[float, float]:
    """The point at arc length ``s`` [m] along a polyline."""
    p = shapely.LineString(xy).interpolate(s)
    return (float(p.x), float(p.y))


def circle(center: tuple[float, float], radius_m: float) -> BaseGeometry:
    """A circle's outline [m]."""
    return shapely.Point(center).buffer(radius_m, quad_segs=16).exterior


def climb_out_m(altitude_m: float) -> float:
    """The ground distance to climb to ``altitude_m`` at ``CLIMB_ANGLE_DEG`` [m]."""
    return altitude_m / math.tan(math.radians(CLIMB_ANGLE_DEG))


def approach_m() -> float:
    """The ground distance of the glide from ``APPROACH_ALT_M`` to touchdown [m]."""
    return APPROACH_ALT_M / math.tan(math.radians(GLIDE_SLOPE_DEG))


APPROACH_BEARINGS = 72
"""Bearings round the landing point tried for an approach clear of the no-fly zones (every
5 deg, nearest the path's own approach first; ``clear_approach``)."""


def clear_approach(
    app: tuple[float, float],
    land: tuple[float, float],
    before: tuple[float, float],
    radius_m: float,
    no_fly: BaseGeometry | None,
    margin_m: float = 0.0,
) -> tuple[float, float]:
    """The landing's approach point: ``app`` (on the path, the glide's length before its
    end) if the leg to it from ``before`` (the last survey waypoint), its loiter circle of
    ``radius_m`` and the straight glide from it to ``land`` keep ``margin_m`` off the no-fly
    zones; else the point ``approach_m`` from ``land`` on the nearest bearing (of
    ``APPROACH_BEARINGS``, either way from ``app``'s) where all three do; failing that, the
    same with the zones themselves kept out of (no margin); ``app`` if none does (the plan
    then warns of its legs in a zone). The glide is a straight line, so where the path's
    last few hundred metres bend round a zone the glide along their chord cut through it
    (26-43 m on fields with zones near the exit)."""
    if no_fly is None or no_fly.is_empty:
        return app
    a0 = math.atan2(app[1] - land[1], app[0] - land[0])
    d = approach_m()
    step = 2.0 * math.pi / APPROACH_BEARINGS
    bearings = [
        a0 + sign * k * step for k in range(1, APPROACH_BEARINGS // 2 + 1) for sign in (1, -1)
    ]
    candidates = [app] + [(land[0] + d * math.cos(a), land[1] + d * math.sin(a)) for a in bearings]
    for keep_out in ([no_fly.buffer(margin_m)] if margin_m > 0 else []) + [no_fly]:
        for p in candidates:
            parts = [
                shapely.LineString([before, p]),
                shapely.LineString([p, land]),
                circle(p, radius_m),
            ]
            if not shapely.intersects(keep_out, shapely.GeometryCollection(parts)):
                return p
    return app


def build_route(
    wps: np.ndarray,
    altitude_m: float,
    turn_radius_m: float,
    end: str,
    trigger_distance_m: float | None = None,
    no_fly: BaseGeometry | None = None,
    no_fly_margin_m: float = 0.0,
) -> Route:
    """The mission over the thinned survey path ``wps`` (n >= 2, [m]) at ``altitude_m``
    [m], loiters of ``turn_radius_m`` [m], ending by ``end`` (``land`` or ``rtl``); with
    ``trigger_distance_m`` [m] (a camera), the survey between camera trigger items; with
    ``no_fly``, a landing approach that keeps ``no_fly_margin_m`` off the zones (or out of
    them) where one does (``clear_approach``)."""
    wps = np.asarray(wps, dtype=float)
    s = arc_lengths(wps)
    total = s[-1]
    home = (float(wps[0, 0]), float(wps[0, 1]))
    u = (wps[1] - wps[0]) / max(s[1], 1e-9)
    climb = climb_out_m(altitude_m)
    s_takeoff = min(climb, s[1])
    takeoff = (home[0] + s_takeoff * u[0], home[1] + s_takeoff * u[1])
    ray = shapely.LineString([home, (home[0] + climb * u[0], home[1] + climb * u[1])])
    items = [Item("takeoff", takeoff, altitude_m)]
    flight: list[BaseGeometry] = [ray]
    if end == "land":
        # the approach point: the glide's length back along the path, kept past the takeoff
        s_app = max(total - approach_m(), min(s_takeoff, 0.5 * total))
        app = point_at(wps, s_app)
        keep = (s > s_takeoff) & (s < s_app)
        survey = [tuple(map(float, p)) for p in wps[keep]]
        land = (float(wps[-1, 0]), float(wps[-1, 1]))
        before = survey[-1] if survey else takeoff
        app = clear_approach(app, land, before, turn_radius_m, no_fly, no_fly_margin_m)
        items += _camera(trigger_distance_m, [Item("waypoint", p, altitude_m) for p in survey])
        items += [
            Item("land_start", app, 0.0),
            Item("loiter_to_alt", app, APPROACH_ALT_M, turn_radius_m),
            Item("land", land, 0.0),
        ]
        glide = shapely.LineString([app, land]).buffer(turn_radius_m, quad_segs=16).exterior
        flight += [circle(app, turn_radius_m), glide]
    elif end == "rtl":
        survey = [tuple(map(float, p)) for p in wps[s > s_takeoff]]
        items += _camera(trigger_distance_m, [Item("waypoint", p, altitude_m) for p in survey])
        items.append(Item("rtl", None, altitude_m))
        flight += [shapely.LineString([survey[-1] if survey else takeoff, home])]
        flight.append(circle(home, turn_radius_m))
    else:
        raise ValueError(f"end={end!r}: allowed: {', '.join(ENDS)}")
    return Route(home, tuple(items), tuple(flight))


def _camera(trigger_distance_m: float | None, survey: list[Item]) -> list[Item]:
    """The survey's items, between distance triggering on and off when there is a camera."""
    if trigger_distance_m is None:
        return survey
    on = Item("camera_trigger", None, 0.0, distance_m=float(trigger_distance_m))
    return [on, *survey, Item("camera_trigger", None, 0.0, distance_m=0.0)]
