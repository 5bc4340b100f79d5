"""Write the shipped example regions (GeoJSON, WGS84 lon/lat) from their definitions in metres.

Run once; the files under examples/regions/ are committed. Each region has the paper's area
(598,100 m^2) to within a few per cent, so coverage figures compare across shapes:

- ``rectangle_2to1``: a 1093.7 m x 546.9 m rectangle;
- ``l_shape``: an L (non-convex), 898 m square less a 449 m square corner;
- ``field_no_fly``: a 800 m x 800 m field with a farmstead no-fly zone and a pond (a hole
  that needs no coverage).

The local frame is x = north, y = east about an origin near PX4's simulation home.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import shapely
from shapely.geometry import mapping

from uavcover.regions import LocalFrame

HERE = Path(__file__).resolve().parent / "regions"
ORIGIN = LocalFrame(lon0=8.5456, lat0=47.3977)


def feature(geom, **props) -> dict:
    """A GeoJSON Feature of a local-metre geometry, wound as RFC 7946 asks (outer rings
    counter-clockwise in lon/lat; the local frame, x north and y east, mirrors the winding)."""
    lonlat = shapely.orient_polygons(ORIGIN.to_lonlat(geom), exterior_cw=False)
    return {"type": "Feature", "geometry": mapping(lonlat), "properties": props}


def point(x: float, y: float, **props) -> dict:
    return feature(shapely.Point(x, y), **props)


def write(name: str, features: list[dict], description: str) -> None:
    doc = {
        "type": "FeatureCollection",
        "name": name,
        "description": description,
        "features": features,
    }
    (HERE / f"{name}.geojson").write_text(json.dumps(doc, indent=1) + "\n")


def main() -> None:
    HERE.mkdir(parents=True, exist_ok=True)
    w = math.sqrt(598_100 / 2)  # 546.9 m
    rect = shapely.box(0, 0, w, 2 * w)  # x north 546.9 m, y east 1093.7 m
    write(
        "rectangle_2to1",
        [
            feature(rect, name="rectangle 2:1"),
            point(0, 0, role="entry", heading_deg=45.0),
            point(w, 0, role="exit"),
        ],
        "A 2:1 rectangle of the paper's area; entry and exit at the two western corners.",
    )
    s = math.sqrt(598_100 / 0.75)  # 893 m
    l_shape = shapely.Polygon([(0, 0), (s, 0), (s, s / 2), (s / 2, s / 2), (s / 2, s), (0, s)])
    write(
        "l_shape",
        [
            feature(l_shape, name="L-shaped field"),
            point(0, 0, role="entry", heading_deg=45.0),
            point(s, 0, role="exit"),
        ],
        "A non-convex L of the paper's area; entry and exit at the two western corners.",
    )
    field = shapely.Polygon(
        [(0, 0), (800, 0), (800, 800), (0, 800)],
        holes=[[(150, 520), (250, 520), (270, 640), (170, 680), (130, 600)]],  # a pond
    )
    farm = shapely.box(420, 300, 560, 480)  # farmstead: never to be entered
    write(
        "field_no_fly",
        [
            feature(field, name="field with a pond"),
            feature(farm, name="farmstead", no_fly=True),
            point(0, 0, role="entry", heading_deg=45.0),
            point(800, 0, role="exit"),
        ],
        "An 800 m square field with a pond (no coverage needed) and a farmstead no-fly zone.",
    )
    for p in sorted(HERE.glob("*.geojson")):
        print(p)


if __name__ == "__main__":
    main()
