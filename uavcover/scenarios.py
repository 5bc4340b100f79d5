"""A seeded family of scenarios about one mission: where it enters the region and how.

Scenario 0 is the mission as configured (on the paper's square, the paper's Sec. 5 entry at
(10, 10) heading 45 deg). Scenario k >= 1 draws its entry from its own random stream: a
point uniformly distributed along the region's outer boundary (by length), and a heading
into the region within +-``HEADING_SPREAD_DEG`` of the direction from that point to the
region's centroid (uniform). The exit stays where it is. Stream k of seed s is numpy's
``default_rng([s, k])`` (a ``SeedSequence`` of the pair): the same (s, k) draws the same
entry on every machine, and the streams are independent of each other and of their order.

A draw is kept only if it leaves room: farther than ``EXIT_GAP_RADII`` capture radii from
the exit (a mission entered at its exit has nothing to compare), and farther than the
no-fly margin plus a turn radius from any zone (a planner can turn away from it).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .params import ParameterError, Pose

HEADING_SPREAD_DEG = 60.0
"""Half-width of the entry heading's spread about the direction to the centroid [deg]."""

EXIT_GAP_RADII = 2.0
"""A drawn entry lies farther than this many capture radii from the exit [-]."""

MAX_DRAWS = 1000
"""Draws tried before a scenario is refused as impossible on this region [-]."""


def outer_boundary(region: BaseGeometry) -> BaseGeometry:
    """The outer rings of a Polygon or MultiPolygon, holes left out, as one geometry."""
    polygons = getattr(region, "geoms", [region])
    return shapely.MultiLineString([shapely.get_coordinates(p.exterior) for p in polygons])


def draw_entry(
    region: BaseGeometry,
    no_fly: BaseGeometry,
    exit_xy: tuple[float, float],
    *,
    capture_radius_m: float,
    keep_off_m: float,
    seed: int,
    index: int,
) -> Pose:
    """The entry pose of scenario ``index`` >= 1 of ``seed`` (module docstring).

    ``keep_off_m`` is how far a drawn entry stays off the no-fly zones [m]. Raises
    ``ParameterError`` naming ``scenario.index`` if ``MAX_DRAWS`` draws leave no room.
    """
    if index < 1:
        raise ValueError("scenario 0 is the configured mission: nothing is drawn")
    rng = np.random.default_rng([int(seed), int(index)])
    edge = outer_boundary(region)
    length = float(edge.length)
    centroid = region.centroid
    zones = None if no_fly is None or no_fly.is_empty else no_fly
    spread = math.radians(HEADING_SPREAD_DEG)
    for _ in range(MAX_DRAWS):
        s, turn = rng.uniform(0.0, length), rng.uniform(-spread, spread)
        point = shapely.line_interpolate_point(edge, s)
        x, y = float(point.x), float(point.y)
        if math.hypot(x - exit_xy[0], y - exit_xy[1]) <= EXIT_GAP_RADII * capture_radius_m:
            continue
        if zones is not None and shapely.distance(zones, point) <= keep_off_m:
            continue
        heading = math.atan2(centroid.y - y, centroid.x - x) + turn
        return Pose(x, y, math.remainder(heading, 2.0 * math.pi))
    raise ParameterError(
        f"scenario.index={index}: no entry on the region's boundary lies farther than "
        f"{EXIT_GAP_RADII:g} capture radii from the exit and {keep_off_m:g} m from the no-fly "
        f"zones in {MAX_DRAWS} draws (scenario.seed={seed})"
    )


__all__ = ["draw_entry", "outer_boundary", "HEADING_SPREAD_DEG"]
