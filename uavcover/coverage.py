"""What of the region is covered, exactly, as the path grows: ``CoverageMap`` (Omega(k) of
eq. (8), kept in tiles) and ``Window`` (the uncovered area one step can reach), with the
region's validation (``parse_region``, ``check_region``).

What a path sees is its footprint's sweep (:mod:`.footprint`: the path buffered by r for
the paper's disc, docs/reproduction.md, reading 10); only the part inside the region counts.
For a disc the map also holds Omega(k) on rows (:mod:`.rowcover`), which a step's candidates
are scored on; the covered area the mission reports is the exact polygons'.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .footprint import QUAD_SEGS, Disk, Footprint, as_footprint, sweep  # noqa: F401 (re-exported)
from .params import ParameterError


def parse_region(text: str, field: str = "region") -> shapely.Polygon | shapely.MultiPolygon:
    """A valid, non-empty polygonal region from WKT; ``ParameterError`` naming ``field`` if not."""
    try:
        geom = shapely.from_wkt(text)
    except Exception:  # shapely raises GEOSException or ValueError on bad WKT
        raise ParameterError(
            f"{field}={short_repr(text)}: must be a WKT POLYGON or MULTIPOLYGON in metres"
        ) from None
    return check_region(geom, field)


def check_region(geom: BaseGeometry, field: str = "region"):
    """Check that ``geom`` is a valid, non-empty polygon or multipolygon of positive area."""
    if geom is None or geom.geom_type not in ("Polygon", "MultiPolygon"):
        kind = "nothing" if geom is None else geom.geom_type
        raise ParameterError(f"{field}: must be a Polygon or MultiPolygon, got {kind}")
    if geom.is_empty:
        raise ParameterError(f"{field}: must be a non-empty polygon, got an empty one")
    if geom.convex_hull.area <= 0:  # collinear: GEOS calls it a self-intersection too
        raise ParameterError(f"{field}: must be a polygon of positive area, got a flat one")
    if not geom.is_valid:
        why = shapely.is_valid_reason(geom)
        raise ParameterError(f"{field}: invalid polygon ({why}); rings must not self-intersect")
    return geom  # a valid polygon with a hull of positive area has positive area


MIN_REGION_AREA_M2 = 1.0
"""The smallest region a mission covers [m^2]: a sanity floor far below any field (a 50 m
camera footprint sees 7,854 m^2), which catches lon/lat degrees typed as WKT in metres (a
field of 0.009 x 0.004 degrees is 4e-5 m^2 read as metres)."""


def check_region_size(geom: BaseGeometry, field: str = "region", wkt: bool = True) -> BaseGeometry:
    """``geom`` if its area is at least ``MIN_REGION_AREA_M2``, else ``ParameterError``
    naming ``field`` (for WKT, with the hint that it is in metres; a region file's is its
    area once projected)."""
    if geom.area < MIN_REGION_AREA_M2:
        hint = (
            "WKT is in local metres (x north, y east) and lon/lat degrees come in a region "
            "file (.geojson, .kml)"
            if wkt
            else "that is its area projected to metres"
        )
        raise ParameterError(
            f"{field}: its area is {geom.area:.3g} m^2; {hint}; allowed: a region of at least "
            f"{MIN_REGION_AREA_M2:g} m^2"
        )
    return geom


def short_repr(text: str, n: int = 40) -> str:
    """``text`` quoted for a message, cut to ``n`` characters."""
    text = str(text)
    return repr(text if len(text) <= n else text[: n - 3] + "...")


TILE_M = 200.0
"""Side of the square tiles the uncovered region is kept in [m]: a sweep only touches the
tiles it overlaps, so an update costs what is local, not what the whole region holds."""


class Window:
    """The uncovered area within reach of one step: all a candidate of that step can see.

    With the map's rows (a disc's map) a disc's candidates are scored on them, and the
    polygon ``uncovered`` is cut out only if something asks for it."""

    def __init__(self, uncovered: BaseGeometry | None = None, *, cut=None, rows=None) -> None:
        self._uncovered = uncovered
        self._cut = cut  # builds ``uncovered`` on first use
        self.rows = rows

    @property
    def uncovered(self) -> BaseGeometry:
        if self._uncovered is None:
            self._uncovered = self._cut()
        return self._uncovered

    def new_area(
        self, x_m: np.ndarray, y_m: np.ndarray, footprint: Footprint | float, psi_rad=None
    ) -> float:
        """Area a path would newly cover, |sweep(path) n Omega(k-1)| [m^2], seen by
        ``footprint`` (a disc's radius [m] stands for its ``Disk``) along the poses: for a
        disc on the map's rows (``rowcover``), otherwise of the exact polygons."""
        footprint = as_footprint(footprint)
        if self.rows is not None and isinstance(footprint, Disk):
            return self.rows.new_area(x_m, y_m, footprint.radius_m)
        if self.uncovered.is_empty:
            return 0.0
        seen = footprint.sweep(x_m, y_m, psi_rad)
        return float(shapely.intersection(seen, self.uncovered).area)

    def new_areas(self, swept: np.ndarray) -> np.ndarray:
        """The exact area each swept polygon of an array would newly cover [m^2]."""
        if self.uncovered.is_empty:
            return np.zeros(len(swept))
        return shapely.area(shapely.intersection(swept, self.uncovered))


class CoverageMap:
    """The region, what of it is still uncovered (Omega(k)), and updates as the path grows.

    Omega(k) is held as the region cut into ``TILE_M`` tiles; the union of the tiles' pieces
    is exactly the uncovered area, and its centroid is the area-weighted mean of theirs.
    """

    def __init__(
        self, region: BaseGeometry, footprint: Footprint | float, tile_m: float = TILE_M
    ) -> None:
        self.region = region
        self.footprint = as_footprint(footprint)  # a disc's radius [m] stands for its Disk
        self.radius_m = self.footprint.half_width_m
        self.region_area_m2 = float(region.area)
        shapely.prepare(self.region)
        minx, miny, maxx, maxy = region.bounds
        nx = max(1, int(np.ceil((maxx - minx) / tile_m)))
        ny = max(1, int(np.ceil((maxy - miny) / tile_m)))
        xs, ys = np.meshgrid(minx + tile_m * np.arange(nx), miny + tile_m * np.arange(ny))
        boxes = shapely.box(xs.ravel(), ys.ravel(), xs.ravel() + tile_m, ys.ravel() + tile_m)
        pieces = shapely.intersection(region, boxes)
        keep = shapely.area(pieces) > 0
        self._boxes = boxes[keep]
        self._pieces = pieces[keep]
        self._areas = shapely.area(self._pieces)
        self._tree = shapely.STRtree(self._boxes)
        self._union: BaseGeometry | None = None
        self.rows = None  # a disc's Omega(k) on rows, which candidates are scored on
        if isinstance(self.footprint, Disk):
            from .rowcover import RowCover  # numba loads with the first map that needs it

            self.rows = RowCover(region)

    @property
    def uncovered(self) -> BaseGeometry:
        """Omega(k): the part of the region not seen yet."""
        if self._union is None:
            live = self._pieces[self._areas > 0]
            self._union = shapely.union_all(live) if len(live) else shapely.Polygon()
        return self._union

    @property
    def uncovered_area_m2(self) -> float:
        return float(self._areas.sum())

    @property
    def covered_area_m2(self) -> float:
        """Area of the region seen so far [m^2]."""
        return self.region_area_m2 - self.uncovered_area_m2

    @property
    def covered(self) -> BaseGeometry:
        """The covered part of the region."""
        return shapely.difference(self.region, self.uncovered)

    def uncovered_centroid(self) -> tuple[float, float] | None:
        """Centroid (x_bar, y_bar) of the uncovered area, eq. (8); None when all is covered."""
        total = self._areas.sum()
        if total <= 0:
            return None
        live = self._areas > 0
        c = shapely.get_coordinates(shapely.centroid(self._pieces[live]))
        w = self._areas[live]
        return (float(w @ c[:, 0] / total), float(w @ c[:, 1] / total))

    def window(self, x_m: float, y_m: float, reach_m: float) -> Window:
        """The uncovered area within ``reach_m`` (path length plus camera radius) of (x, y)."""
        return self.window_box(x_m - reach_m, y_m - reach_m, x_m + reach_m, y_m + reach_m)

    def window_box(self, minx: float, miny: float, maxx: float, maxy: float) -> Window:
        """The uncovered area inside an axis-aligned box (cut out when first used)."""
        return Window(cut=lambda: self._cut(minx, miny, maxx, maxy), rows=self.rows)

    def _cut(self, minx: float, miny: float, maxx: float, maxy: float) -> BaseGeometry:
        box = shapely.box(minx, miny, maxx, maxy)
        idx = self._tree.query(box)
        idx = idx[self._areas[idx] > 0]
        pieces = shapely.intersection(self._pieces[idx], box)
        local = shapely.union_all(pieces[shapely.area(pieces) > 0])
        shapely.prepare(local)
        return local

    def prefix_new_areas(
        self, x_m: np.ndarray, y_m: np.ndarray, psi_rad: np.ndarray, ends: np.ndarray
    ) -> np.ndarray:
        """What each prefix of a path (samples 0..e for e in ``ends``) would newly cover,
        before it is added [m^2]: a disc's on the rows, otherwise the exact polygons'."""
        ends = np.asarray(ends, dtype=int)
        if not len(ends):
            return np.zeros(0)
        if self.rows is not None:
            return self.rows.prefix_new_areas(x_m, y_m, self.footprint.radius_m, ends)
        r = self.footprint.reach_m
        window = self.window_box(x_m.min() - r, y_m.min() - r, x_m.max() + r, y_m.max() + r)
        if window.uncovered.is_empty:
            return np.zeros(len(ends))
        swept = [self.footprint.sweep(x_m[: i + 1], y_m[: i + 1], psi_rad[: i + 1]) for i in ends]
        return window.new_areas(np.array(swept, dtype=object))

    def add(self, x_m: np.ndarray, y_m: np.ndarray, psi_rad=None) -> float:
        """Cover the sweep of a flown path (headings ``psi_rad`` [rad] for a footprint that
        turns with them); returns the area newly covered [m^2]."""
        seen = self.footprint.sweep(x_m, y_m, psi_rad)
        if self.rows is not None:
            self.rows.add(x_m, y_m, self.footprint.radius_m)
        idx = self._tree.query(seen)
        idx = idx[self._areas[idx] > 0]
        if not len(idx):
            return 0.0
        before = self._areas[idx].sum()
        self._pieces[idx] = shapely.difference(self._pieces[idx], seen)
        self._areas[idx] = shapely.area(self._pieces[idx])
        self._union = None
        return float(before - self._areas[idx].sum())

    def contains(self, x_m: float, y_m: float) -> bool:
        """True if (x, y) is in the region or on its boundary."""
        return bool(shapely.intersects_xy(self.region, x_m, y_m))

    def distance_outside(self, x_m: float, y_m: float) -> float:
        """Distance from (x, y) to the region, 0 inside [m]."""
        return float(shapely.distance(self.region, shapely.Point(x_m, y_m)))
