"""The sensor's footprint and what it sweeps along a path: a disc (the paper's) or a camera's
heading-aligned rectangle.

``Disk.sweep`` is ``sweep``, the path buffered by r: the Minkowski sum of the path and the
paper's disc (Table 1; docs/reproduction.md, reading 10), which replaces the paper's union of
sampled circles and ref. [9]'s grid. ``Rectangle.sweep`` is exact for a rectangle that moves
and turns with the heading psi
between samples: the union over consecutive samples of the convex hull of the footprints
at both ends. Between two samples the vehicle flies a chord and turns by at most w dt
(0.03 rad at the bound and dt = 0.1 s), so the hull of the two rectangles is the swept
area of that piece up to the turn's sliver; a test checks it against a fine raster.

Planners lay lanes and reach by two lengths of the footprint: ``half_width_m`` (the
"radius" of a lane: half the swath across the track) and ``reach_m`` (the farthest a
point of the footprint lies from the vehicle: what a window around a path must hold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from .params import Camera, Sensor

HULL_CHUNK = 512
"""Hulls of a long path are unioned in pieces of this many, then the pieces' union taken:
GEOS's cascaded union stays near linear that way."""


QUAD_SEGS = 16
"""Segments per quarter circle of the buffer: the disc's area is 0.16 % short of pi r^2."""


def sweep(x_m: np.ndarray, y_m: np.ndarray, radius_m: float) -> shapely.Polygon:
    """Area seen by a disc of ``radius_m`` moving along the polyline (x, y): its buffer [m^2]."""
    coords = np.column_stack([x_m, y_m])
    if len(coords) == 1:
        return shapely.Point(coords[0]).buffer(radius_m, quad_segs=QUAD_SEGS)
    if len(coords) > SWEEP_CHUNK:  # long paths: buffer pieces and union them (linear time)
        starts = range(0, len(coords) - 1, SWEEP_CHUNK)
        pieces = [shapely.LineString(coords[i : i + SWEEP_CHUNK + 1]) for i in starts]
        return shapely.union_all(shapely.buffer(pieces, radius_m, quad_segs=QUAD_SEGS))
    return shapely.LineString(coords).buffer(radius_m, quad_segs=QUAD_SEGS)


SWEEP_CHUNK = 128
"""A path of more samples than this is buffered in pieces of this many segments and their union
taken: the same area (to rounding), but GEOS's buffer of one long line that winds over itself
(a long tau at a tight turn) grows much faster than linearly."""


@dataclass(frozen=True)
class Disk:
    """The paper's circular footprint of radius ``radius_m`` [m] (Table 1)."""

    radius_m: float

    @property
    def half_width_m(self) -> float:
        """Half the swept width: r [m]."""
        return self.radius_m

    @property
    def reach_m(self) -> float:
        """The farthest a seen point lies from the vehicle: r [m]."""
        return self.radius_m

    def lane_spacing_m(self, side_overlap_pct: float) -> float:
        """Lanes 2 r (1 - side_overlap_pct / 100) apart [m] (``planner.side_overlap_pct``)."""
        return 2.0 * self.radius_m * (1.0 - side_overlap_pct / 100.0)

    def lane_inset_m(self, spacing_m: float) -> float:
        """How far short of the area's edge a lane may stop: where the disc still reaches the
        edge across the whole strip of width s, sqrt(r^2 - (s/2)^2) [m]."""
        return math.sqrt(max(self.radius_m**2 - (0.5 * spacing_m) ** 2, 0.0))

    def sweep(self, x_m: np.ndarray, y_m: np.ndarray, psi_rad=None) -> shapely.Polygon:
        """The area seen along the polyline (x, y) [m]: its buffer by r (heading unused)."""
        return sweep(x_m, y_m, self.radius_m)


@dataclass(frozen=True)
class Rectangle:
    """A nadir camera's footprint: ``across_m`` wide across the track, ``along_m`` long along
    it [m], centred under the vehicle and turning with its heading; lanes ``spacing_m`` [m]
    apart (the sidelap's)."""

    across_m: float
    along_m: float
    spacing_m: float

    @property
    def half_width_m(self) -> float:
        """Half the swath [m]: the "radius" lanes and reach are laid by."""
        return 0.5 * self.across_m

    @property
    def reach_m(self) -> float:
        """Half the footprint's diagonal [m]: the farthest a seen point lies from the vehicle."""
        return 0.5 * math.hypot(self.across_m, self.along_m)

    def lane_spacing_m(self, side_overlap_pct: float | None = None) -> float:
        """The sidelap's spacing, swath (1 - sidelap / 100) [m]; ``planner.side_overlap_pct``
        does not apply to a camera."""
        return self.spacing_m

    def lane_inset_m(self, spacing_m: float) -> float:
        """How far short of the area's edge a lane may stop: half the footprint's length,
        where its leading edge reaches the edge across the whole swath [m]."""
        return 0.5 * self.along_m

    def corners(self, x_m, y_m, psi_rad) -> np.ndarray:
        """The footprint's four corners at each pose, (n, 4, 2) [m]; x north, y east, psi
        clockwise from north, so the track runs along (cos psi, sin psi)."""
        x, y, psi = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x_m, y_m, psi_rad))
        c, s = np.cos(psi), np.sin(psi)
        a, w = 0.5 * self.along_m, 0.5 * self.across_m
        local = np.array([[a, w], [-a, w], [-a, -w], [a, -w]])  # (along, across)
        cx = x[:, None] + local[None, :, 0] * c[:, None] - local[None, :, 1] * s[:, None]
        cy = y[:, None] + local[None, :, 0] * s[:, None] + local[None, :, 1] * c[:, None]
        return np.stack([cx, cy], axis=-1)

    def pieces(self, x_m, y_m, psi_rad) -> np.ndarray:
        """The swept piece of each step between consecutive samples: the convex hull of the
        two footprints, (n - 1,) polygons; the footprint itself for a single sample."""
        corners = self.corners(x_m, y_m, psi_rad)
        if len(corners) == 1:
            return np.array([shapely.Polygon(corners[0])], dtype=object)
        pairs = np.concatenate([corners[:-1], corners[1:]], axis=1)  # (n - 1, 8, 2)
        points = shapely.multipoints(pairs)
        return shapely.convex_hull(points)

    def sweep(self, x_m: np.ndarray, y_m: np.ndarray, psi_rad) -> shapely.Polygon:
        """The area seen along the poses (x, y, psi) [m, m, rad]: the union of ``pieces``."""
        hulls = self.pieces(x_m, y_m, psi_rad)
        if len(hulls) == 1:
            return hulls[0]
        if len(hulls) > HULL_CHUNK:
            parts = [
                shapely.union_all(hulls[i : i + HULL_CHUNK])
                for i in range(0, len(hulls), HULL_CHUNK)
            ]
            return shapely.union_all(parts)
        return shapely.union_all(hulls)


Footprint = Disk | Rectangle


def as_footprint(value: Footprint | float) -> Footprint:
    """A footprint as given, or the ``Disk`` of a radius [m]."""
    if isinstance(value, (Disk, Rectangle)):
        return value
    return Disk(float(value))


def footprint_of(sensor: Sensor | Camera) -> Footprint:
    """The footprint of the scenario's sensor: the disc of ``sensor=disk``, the camera's
    rectangle at its altitude for ``sensor=camera``."""
    if isinstance(sensor, Camera):
        return Rectangle(sensor.swath_m, sensor.along_m, sensor.lane_spacing_m)
    return Disk(sensor.radius_m)


__all__ = ["Disk", "Footprint", "Rectangle", "as_footprint", "footprint_of", "sweep"]
