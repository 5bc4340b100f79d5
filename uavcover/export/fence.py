"""The inclusion geofence: the region grown by what the flight needs, and its check.

The fence is the region (with its no-fly zones, which may lie on its edge) grown by the
farthest the mission goes outside it (turns at lane ends, the climb-out, the loiters, the
way home, the flown samples of the 6-DOF) plus ``export.fence_margin_m``. The check then
measures what the file will hold: every item's position, every expected line and every
flown sample lies inside the fence by at least the margin, and none inside a no-fly zone.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

SIMPLIFY_M = 0.5
"""Douglas-Peucker tolerance of the fence's outline [m]; the fence is grown by it first."""
SAMPLE_M = 1.0
"""Spacing of the points lines are measured at [m]."""
QUAD_SEGS = 8
"""Segments per quarter circle of the fence's rounded corners."""


class FenceError(AssertionError):
    """The fence does not hold the mission with its margin (a bug: it is built to)."""


def sample_points(geoms: Iterable[BaseGeometry]) -> np.ndarray:
    """Points every ``SAMPLE_M`` along lines (and the vertices of anything else), (n, 2) [m]."""
    parts = [shapely.segmentize(g, SAMPLE_M) for g in geoms if g is not None and not g.is_empty]
    if not parts:
        return np.empty((0, 2))
    return np.vstack([shapely.get_coordinates(g) for g in parts])


def excursion_m(base: BaseGeometry, points: np.ndarray) -> float:
    """The farthest any of ``points`` lies outside ``base`` [m] (0 if none does)."""
    if len(points) == 0:
        return 0.0
    return float(np.max(shapely.distance(base, shapely.points(points))))


def inclusion_fence(base: BaseGeometry, outside_m: float, margin_m: float) -> BaseGeometry:
    """``base`` grown by ``outside_m`` (the farthest the flight goes outside it,
    :func:`excursion_m`) plus ``margin_m`` [m] (at least: its rounded corners are polygons
    outside the true offset), holes dropped (an inclusion polygon has none), its outline
    thinned to within ``SIMPLIFY_M``."""
    need = outside_m + margin_m + SIMPLIFY_M
    # a buffer's corner chords lie inside the true offset by r (1 - cos(pi / (4 quad_segs)))
    # (0.6 m at 120 m): grow by enough that the chords, not the arcs, keep the distance
    grow = need / np.cos(np.pi / (4 * QUAD_SEGS))
    grown = base.buffer(grow, quad_segs=QUAD_SEGS).simplify(SIMPLIFY_M, preserve_topology=True)
    polys = [grown] if grown.geom_type == "Polygon" else list(grown.geoms)
    return shapely.MultiPolygon([shapely.Polygon(p.exterior) for p in polys])


def clearance_m(fence: BaseGeometry, points: np.ndarray) -> float:
    """The least distance from ``points`` to the fence's edge, negative outside [m]."""
    pts = shapely.points(points)
    d = shapely.distance(fence.boundary, pts)
    inside = shapely.contains(fence, pts)
    return float(np.min(np.where(inside, d, -d)))


def no_fly_depth_m(no_fly: BaseGeometry, points: np.ndarray) -> float:
    """How deep the deepest of ``points`` lies inside a no-fly zone [m] (0: none inside)."""
    if no_fly.is_empty or len(points) == 0:
        return 0.0
    pts = shapely.points(points)
    inside = shapely.contains(no_fly, pts)
    if not inside.any():
        return 0.0
    return float(np.max(shapely.distance(no_fly.boundary, pts[inside])))


def fence_report(
    fence: BaseGeometry,
    no_fly: BaseGeometry,
    legs: BaseGeometry,
    flight: np.ndarray,
    flown_xy: np.ndarray,
    margin_m: float,
) -> dict:
    """What the fence holds [m]: the least clearance of the items (``legs``' vertices) and
    of the whole ``flight`` (the legs and expected lines sampled by :func:`sample_points`,
    and the flown samples ``flown_xy``; negative: outside), the items outside it, and what
    of the mission lies in a no-fly zone."""
    positions = shapely.get_coordinates(legs)
    pts = shapely.points(positions)
    zones = not no_fly.is_empty
    return {
        "fence_margin_m": float(margin_m),
        "waypoint_clearance_m": clearance_m(fence, positions),
        "flight_clearance_m": clearance_m(fence, flight),
        "waypoints_outside_fence": int(np.sum(~shapely.contains(fence, pts))),
        "waypoints_in_no_fly": int(np.sum(shapely.contains(no_fly, pts))) if zones else 0,
        "legs_in_no_fly_m": float(legs.intersection(no_fly).length) if zones else 0.0,
        "flown_no_fly_depth_m": no_fly_depth_m(no_fly, flown_xy),
    }


def check_fence(report: dict) -> None:
    """``FenceError`` unless every item and the whole flight keep the margin inside the
    fence (the fence is built so: a failure is a bug)."""
    need = report["fence_margin_m"] - 1e-6
    if report["flight_clearance_m"] < need or report["waypoints_outside_fence"]:
        raise FenceError(f"the fence does not hold the flight with its margin: {report}")
