"""The inward spiral survey, ``planner=spiral``.

Rings of the area's boundary shrunk by r, r + s, r + 2 s, ... (s: the footprint width less
the side overlap), corners rounded to the turn radius, holes of the region flown over,
lanes over the core the rings leave, joined into one path under the budget and followed
by the tracking follower (:mod:`.survey`, :mod:`.follower`).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .base import PlannerSpec
from .boustrophedon import sweep_angle
from .follower import SurveyPlanner
from .lanes import lane_cells
from .survey import SAMPLE_M, PatternBuilder, SurveySettings


def spiral_legs(area: BaseGeometry, radius_m: float, turn_radius_m: float, spacing_m: float):
    """Inward rings: the area's boundary shrunk by r, r + s, r + 2 s, ... (s the spacing),
    corners rounded to the turn radius; each ring is one leg, flown once round. Where the
    next ring would vanish before the middle is covered, a last ring sits as far in as a
    ring still fits (found by bisection)."""

    def rings_at(d: float):
        ring_area = area.buffer(-(d + turn_radius_m)).buffer(turn_radius_m)
        return None if ring_area.is_empty or ring_area.area < 1.0 else ring_area

    legs = []
    k, d = 0, radius_m
    while True:
        ring_area = rings_at(d)
        if ring_area is None:
            lo, hi = d - spacing_m, d  # the innermost ring that still fits, if it adds
            if k == 0 or hi - lo <= 0:
                break
            for _ in range(12):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if rings_at(mid) is not None else (lo, mid)
            if lo - (d - spacing_m) < 0.25 * spacing_m:
                break
            ring_area = rings_at(lo)
        polys = getattr(ring_area, "geoms", [ring_area])
        for poly in polys:
            for ring in [poly.exterior, *poly.interiors]:
                line = shapely.LineString(ring.coords)
                n = max(8, int(math.ceil(line.length / SAMPLE_M)))
                pts = shapely.line_interpolate_point(line, np.linspace(0, line.length, n))
                xy = shapely.get_coordinates(pts)
                if shapely.LinearRing(xy).is_ccw is False:
                    xy = xy[::-1]
                legs.append((xy[:, 0], xy[:, 1], k))
        if rings_at(d) is None:
            break
        k += 1
        d += spacing_m
    return legs


def core_legs(
    area: BaseGeometry, rings: list, radius_m: float, spacing_m: float, min_lane_m: float
):
    """Lanes over what the rings leave uncovered in the middle (a core too narrow for one
    more ring, as in a strip), flown after the rings, back and forth in the direction with
    the fewest lanes."""
    if not rings:
        core = area
    else:
        lines = shapely.MultiLineString([np.column_stack([x, y]) for x, y, _ in rings])
        core = area.difference(shapely.buffer(lines, radius_m * (1 - 1e-3), quad_segs=8))
    core = shapely.union_all(
        [g for g in getattr(core, "geoms", [core]) if g.area >= spacing_m * min_lane_m]
    )
    if core.is_empty:
        return []
    after = 1 + max((k for _, _, k in rings), default=-1)
    legs = []
    for cell in lane_cells(core, sweep_angle(core), radius_m, spacing_m, min_lane_m):
        for leg in cell.legs:
            k = max(2, int(math.ceil(leg.length_m / SAMPLE_M)) + 1)
            legs.append((np.linspace(leg.x0, leg.x1, k), np.linspace(leg.y0, leg.y1, k), after))
            after += 1
    return legs


class SpiralPlanner(SurveyPlanner):
    """Inward rings, the outermost first, each flown once round; the region's holes (which
    need no coverage) are flown over, only no-fly zones are walls."""

    FILL_FRACTION = math.inf
    TURN_ROOM = False

    def legs(self, area: BaseGeometry, builder: PatternBuilder) -> list:
        footprint = self.coverage.footprint
        r = footprint.half_width_m  # a camera's rings are laid by half its swath
        spacing = self.settings.lane_spacing_m(footprint)
        rings = spiral_legs(area, r, builder.radius_m, spacing)
        return rings + core_legs(area, rings, r, spacing, self.settings.min_lane_m)


PLANNER = PlannerSpec("spiral", SpiralPlanner, SurveySettings, unread=("sweep_angle_deg",))

__all__ = ["SpiralPlanner", "spiral_legs"]
