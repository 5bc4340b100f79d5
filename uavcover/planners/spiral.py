"""The inward spiral survey, ``planner=spiral``.

Rings of the area's boundary shrunk by r, 3 r, 5 r, ..., corners rounded to the turn
radius, joined into one path under the budget and followed with L1 guidance
(:mod:`.survey`, :mod:`.follower`).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .base import PlannerSpec
from .follower import SurveyPlanner
from .survey import SAMPLE_M, PatternBuilder, SurveySettings


def spiral_legs(area: BaseGeometry, radius_m: float, turn_radius_m: float):
    """Inward rings: the area's boundary shrunk by r, 3 r, 5 r, ..., corners rounded to the
    turn radius; each ring is one leg, flown once round."""
    legs = []
    k = 0
    while True:
        d = radius_m + 2 * radius_m * k
        ring_area = area.buffer(-(d + turn_radius_m)).buffer(turn_radius_m)
        if ring_area.is_empty or ring_area.area < 1.0:
            break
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
        k += 1
    return legs


class SpiralPlanner(SurveyPlanner):
    """Inward rings, the outermost first, each flown once round."""

    def legs(self, area: BaseGeometry, builder: PatternBuilder) -> list:
        return spiral_legs(area, self.scenario.sensor.radius_m, builder.radius_m)


PLANNER = PlannerSpec("spiral", SpiralPlanner, SurveySettings)

__all__ = ["SpiralPlanner", "spiral_legs"]
