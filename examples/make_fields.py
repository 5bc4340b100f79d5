"""Write the benchmark of real field boundaries under examples/fields/ from their source polygons.

Every field is a real crop parcel from public open data: the ESA Fusion Competition crop labels
(CC BY 4.0) for Brandenburg, Germany (EPSG:25833) and the Western Cape, South Africa
(EPSG:32734), as copied into the test fixtures of the fiboa CLI (repository fiboa/cli,
tests/data-files/convert/de_fusion/ and .../za_fusion/). The source rings are kept, rounded to
1 cm, in examples/fields/raw/*.json, so each step from source to file can be seen here:

1. source polygon: the parcel's rings in the source's projected CRS (metres);
2. cleaning and simplification: spikes (a vertex where the ring turns back on itself, within
   SPIKE_DEG; one Brandenburg ring has a 58 m long spike 1 cm wide) are dropped, then a
   Douglas-Peucker pass of SIMPLIFY_M (the Brandenburg rings carry vertices a centimetre
   apart); the outer ring and every hole are kept;
3. no-fly zones added for the benchmark, drawn in the source CRS along a real feature where the
   source shows one (pylon footprints, non-field islands, a cut-out) and otherwise placed by hand
   (a wind turbine, a road);
4. entry and exit: a target point per field snapped onto the outer ring with shapely (or the
   exit placed a given distance along the ring from the entry), then moved NUDGE_M into the
   field so that rounding keeps them inside; the entry heading is the inward normal of the
   ring there, clockwise from north;
5. written as a GeoJSON FeatureCollection in WGS84 lon/lat (RFC 7946: outer rings
   counter-clockwise, holes clockwise, 7 decimals), in the form of examples/regions/.

Run from the repository root; the output is the same byte for byte on every run:

    .venv/bin/python examples/make_fields.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import shapely
from pyproj import Transformer
from shapely.geometry import mapping
from shapely.geometry.polygon import orient

from uavcover.regions import LocalFrame

HERE = Path(__file__).resolve().parent / "fields"
RAW = HERE / "raw"
SIMPLIFY_M = 0.2  # Douglas-Peucker tolerance [m]: drops the centimetre-spaced duplicates only
SPIKE_DEG = 1.0  # a vertex whose two edges meet at less than this angle is a spike
DECIMALS = 7  # lon/lat decimals, about 1 cm
NUDGE_M = 0.05  # entry and exit are moved this far into the field from the ring [m]
MIN_CLEARANCE_M = 60.0  # no no-fly zone nearer than this to the entry or the exit
LICENSE = "CC-BY-4.0"

DE = "de_fusion_train_2018"
ZA = "za_fusion_2017"

FIELDS = [
    {
        "name": "de_corn_turbine",
        "raw": DE,
        "fid": "41182",
        "title": "Brandenburg maize field with three ponds",
        "what": "near-convex maize field with three small ponds in Brandenburg, Germany",
        "no_fly": [
            {
                "kind": "circle",
                "name": "wind turbine (rotor and margin, r = 75 m)",
                "at": (433650.0, 5821950.0),
                "r": 75.0,
            }
        ],
        "entry": (432772.0, 5821180.0),  # south-west corner
        "exit": (434210.0, 5822305.0),  # north-east corner: opposite ends
    },
    {
        "name": "de_wheat_pylons",
        "raw": DE,
        "fid": "41174",
        "title": "Brandenburg wheat field crossed by a power line",
        "what": "irregular wheat field with seven small holes (ponds, tree groups and three "
        "pylon footprints) in Brandenburg, Germany",
        # the three 7 m square holes of the source are pylon footprints in a line: the corridor
        # follows them and crosses the whole field, twice over its bent north-west edge, so it
        # cuts the field into three pieces, each reachable from outside (the one such field)
        "no_fly": [
            {
                "kind": "corridor",
                "name": "power-line corridor, 30 m wide, along the three pylons of the source",
                "through": [
                    (432866.88, 5826074.21),
                    (433040.27, 5826224.25),
                    (433242.23, 5826403.89),
                ],
                "width": 30.0,
                "overrun": 40.0,
            }
        ],
        "max_pieces": 3,
        "entry": (432606.0, 5825437.0),  # south corner, a gate: exit 150 m along the ring
        "exit_along": 150.0,
    },
    {
        "name": "de_oilseed_strip",
        "raw": DE,
        "fid": "41301",
        "title": "Brandenburg oilseed strip with pylons",
        "what": "1.6 km long, 200 m wide oilseed strip in Brandenburg, Germany",
        # two pylon footprints are holes of the source, a third is a notch in its north edge
        "no_fly": [
            {
                "kind": "circle",
                "name": "pylon (west), r = 25 m",
                "at": (437353.22, 5829879.30),
                "r": 25.0,
            },
            {
                "kind": "circle",
                "name": "pylon (middle), r = 25 m",
                "at": (437638.14, 5829968.72),
                "r": 25.0,
            },
            {
                "kind": "circle",
                "name": "pylon (north edge), r = 25 m",
                "at": (437923.07, 5830055.70),
                "r": 25.0,
            },
        ],
        "entry": (438815.0, 5829945.0),  # east tip
        "exit": (437197.0, 5829860.0),  # west tip: opposite ends
    },
    {
        "name": "de_rye_strip",
        "raw": DE,
        "fid": "30901",
        "title": "Brandenburg rye strip with two ponds",
        "what": "1.1 km long, 200 m wide rye strip with two ponds in Brandenburg, Germany",
        "no_fly": [],
        "entry": (443520.0, 5818898.0),  # south-east end, exit 150 m along the ring
        "exit_along": -150.0,
    },
    {
        "name": "de_wheat_diamond",
        "raw": DE,
        "fid": "5356",
        "title": "Brandenburg wheat field (diamond)",
        "what": "convex diamond-shaped wheat field in Brandenburg, Germany",
        "no_fly": [],
        "entry": (454457.0, 5827826.0),  # west corner
        "exit": (455374.0, 5827558.0),  # east corner: opposite ends
    },
    {
        "name": "za_barley_farmstead",
        "raw": ZA,
        "fid": "81616",
        "title": "Western Cape barley field around a farmstead",
        "what": "large irregular barley field around two non-field islands in the Western "
        "Cape, South Africa",
        # the two holes of the source are non-field islands in the middle of the parcel: the
        # zones cover each with a 20 m margin, as a farmyard with buildings would be
        "no_fly": [
            {
                "kind": "around_hole",
                "name": "farmstead: yard and buildings (east island, 20 m margin)",
                "hole": 1,
                "margin": 20.0,
            },
            {
                "kind": "around_hole",
                "name": "farmstead: sheds (west island, 20 m margin)",
                "hole": 2,
                "margin": 20.0,
            },
        ],
        "entry": (470684.0, 6216264.0),  # north edge, a gate: exit 180 m along the ring
        "exit_along": 180.0,
    },
    {
        "name": "za_wheat_irregular",
        "raw": ZA,
        "fid": "81605",
        "title": "Western Cape wheat field (irregular)",
        "what": "elongated irregular wheat field in the Western Cape, South Africa",
        "no_fly": [],
        "entry": (469750.0, 6214580.0),  # south tip
        "exit": (469662.0, 6216155.0),  # north edge: opposite ends
    },
    {
        "name": "za_wheat_comb",
        "raw": ZA,
        "fid": "81606",
        "title": "Western Cape wheat field (comb)",
        "what": "strongly non-convex wheat field (a deep V cut from the south, fingers to the "
        "north) in the Western Cape, South Africa",
        "no_fly": [],
        "entry": (472014.0, 6215243.0),  # south-east corner
        "exit": (471182.0, 6216122.0),  # tip of the north-west finger: opposite ends
    },
    {
        "name": "za_wheat_keyhole",
        "raw": ZA,
        "fid": "81123",
        "title": "Western Cape wheat field with a farmyard cut-out",
        "what": "convex wheat field with a narrow cut-out from its north edge in the Western "
        "Cape, South Africa",
        # the source's 45 m wide, 150 m deep cut-out: the zone covers it with a 15 m margin
        "no_fly": [
            {
                "kind": "around_ring_part",
                "name": "farmyard in the north cut-out (15 m margin)",
                "first": 6,
                "last": 15,
                "margin": 15.0,
            }
        ],
        "entry": (466965.0, 6215212.0),  # south-west corner, exit 150 m along the ring
        "exit_along": 150.0,
    },
    {
        "name": "za_canola_road",
        "raw": ZA,
        "fid": "80610",
        "title": "Western Cape canola field along a road",
        "what": "convex canola field in the Western Cape, South Africa",
        "no_fly": [
            {
                "kind": "along_edge",
                "name": "road along the south boundary (24 m with verges)",
                "a": (462610.67, 6215510.21),
                "b": (463293.30, 6215686.82),
                "width": 24.0,
            }
        ],
        "entry": (462459.0, 6216299.0),  # north-west corner
        "exit": (462292.0, 6216203.0),  # west corner, 130 m away along the ring
    },
    {
        "name": "za_wheat_boomerang",
        "raw": ZA,
        "fid": "81062",
        "title": "Western Cape wheat field (curved band)",
        "what": "curved band (boomerang) of wheat, 1.3 km along its bend, in the Western Cape, "
        "South Africa",
        "no_fly": [],
        "entry": (464743.0, 6215171.0),  # south-east tip
        "exit": (464020.0, 6216081.0),  # north tip: opposite ends
    },
    {
        "name": "za_lucerne_fork",
        "raw": ZA,
        "fid": "79969",
        "title": "Western Cape lucerne field (fork)",
        "what": "strongly non-convex, fork-shaped lucerne field in the Western Cape, South Africa",
        "no_fly": [],
        "entry": (457160.0, 6226245.0),  # north tip
        "exit": (456400.0, 6224941.0),  # tip of the south-west arm: opposite ends
    },
    {
        "name": "za_lucerne_kite",
        "raw": ZA,
        "fid": "185495",
        "title": "Western Cape lucerne field (kite)",
        "what": "convex kite-shaped lucerne field in the Western Cape, South Africa",
        "no_fly": [],
        "entry": (480006.0, 6222118.0),  # west corner, exit 150 m along the ring
        "exit_along": -150.0,
    },
]


def load_raw(name: str) -> dict:
    """The raw source file ``raw/<name>.json``: its metadata and its fields' rings."""
    return json.loads((RAW / f"{name}.json").read_text())


def source_polygon(raw: dict, fid: str) -> shapely.Polygon:
    """The parcel ``fid`` as a shapely polygon in the source's projected CRS."""
    rings = raw["fields"][fid]["rings"]
    return shapely.Polygon(rings[0], rings[1:])


def drop_spikes(ring: list) -> list:
    """The closed ring without its spikes: vertices where it turns back by 180 - SPIKE_DEG
    degrees or more (degenerate slivers of zero width, not part of the field)."""
    pts = [np.asarray(p, dtype=float) for p in ring[:-1]]
    changed = True
    while changed and len(pts) > 3:
        changed = False
        for i in range(len(pts)):
            u, v = pts[i - 1] - pts[i], pts[(i + 1) % len(pts)] - pts[i]
            cos = float(u @ v) / (np.linalg.norm(u) * np.linalg.norm(v))
            if cos > math.cos(math.radians(SPIKE_DEG)):
                del pts[i]
                changed = True
                break
    return [tuple(p) for p in pts] + [tuple(pts[0])]


def simplify(poly: shapely.Polygon) -> shapely.Polygon:
    """The parcel without spikes and near-duplicate vertices (a SIMPLIFY_M Douglas-Peucker
    pass after drop_spikes)."""
    rings = [drop_spikes(list(r.coords)) for r in (poly.exterior, *poly.interiors)]
    out = shapely.simplify(shapely.Polygon(rings[0], rings[1:]), SIMPLIFY_M, preserve_topology=True)
    assert out.geom_type == "Polygon" and out.is_valid
    assert len(out.interiors) == len(poly.interiors), "a hole was lost"
    assert abs(out.area - poly.area) < 1e-4 * poly.area
    return out


def no_fly_zone(spec: dict, field: shapely.Polygon, source: shapely.Polygon) -> shapely.Polygon:
    """One no-fly polygon in the source CRS from its spec (see FIELDS)."""
    kind = spec["kind"]
    if kind == "circle":
        return shapely.Point(spec["at"]).buffer(spec["r"], quad_segs=16)
    if kind == "corridor":
        pts = np.asarray(spec["through"])
        u = (pts[-1] - pts[0]) / np.linalg.norm(pts[-1] - pts[0])
        line = shapely.LineString([pts[0] - 5000.0 * u, pts[-1] + 5000.0 * u])
        inside = line.intersection(field.exterior.convex_hull.buffer(spec["overrun"]))
        return inside.buffer(spec["width"] / 2.0, cap_style="flat")
    if kind == "around_hole":
        hole = shapely.Polygon(source.interiors[spec["hole"] - 1])
        return hole.buffer(spec["margin"], join_style="mitre")
    if kind == "around_ring_part":
        ring = list(source.exterior.coords)[spec["first"] : spec["last"] + 1]
        return shapely.Polygon(ring).buffer(spec["margin"], join_style="mitre")
    if kind == "along_edge":
        edge = shapely.LineString([spec["a"], spec["b"]])
        return edge.buffer(spec["width"] / 2.0, cap_style="flat")
    raise ValueError(f"unknown no-fly kind {kind!r}")


def snap(field: shapely.Polygon, xy: tuple[float, float]) -> shapely.Point:
    """The point of the field's outer ring nearest ``xy``."""
    ring = field.exterior
    return ring.interpolate(ring.project(shapely.Point(xy)))


def along(field: shapely.Polygon, p: shapely.Point, metres: float) -> shapely.Point:
    """The point ``metres`` along the outer ring from ``p`` (negative: the other way)."""
    ring = field.exterior
    return ring.interpolate((ring.project(p) + metres) % ring.length)


def inward_normal(field: shapely.Polygon, p: shapely.Point, step: float = 5.0) -> np.ndarray:
    """Unit vector at ``p`` on the outer ring pointing into the field: normal to the ring there,
    or, at a sharp tip where neither normal enters the field, along the tip's bisector."""
    here = np.asarray(p.coords[0])
    a, b = np.asarray(along(field, p, -step).coords[0]), np.asarray(along(field, p, step).coords[0])
    t = (b - a) / np.linalg.norm(b - a)
    for n in (np.array([-t[1], t[0]]), np.array([t[1], -t[0]])):
        if field.contains(shapely.Point(here + 2.0 * n)):
            return n
    bisector = (a + b) / 2.0 - here
    n = bisector / np.linalg.norm(bisector)
    assert field.contains(shapely.Point(here + 2.0 * n)), "no way into the field at the entry"
    return n


def round_coords(geom):
    """``geom`` with its coordinates rounded to DECIMALS."""
    return shapely.transform(geom, lambda c: np.round(c, DECIMALS))


def feature(geom, **props) -> dict:
    """A GeoJSON feature of a lon/lat geometry (already rounded)."""
    return {"type": "Feature", "geometry": mapping(geom), "properties": props}


def build(spec: dict, raws: dict) -> tuple[dict, dict]:
    """The GeoJSON document of one field, and a summary of it for the report."""
    raw = raws[spec["raw"]]
    source = source_polygon(raw, spec["fid"])
    field = simplify(source)
    zones = [(z["name"], no_fly_zone(z, field, source)) for z in spec["no_fly"]]
    entry = snap(field, spec["entry"])
    exit_ = (
        along(field, entry, spec["exit_along"])
        if "exit_along" in spec
        else snap(field, spec["exit"])
    )
    normal = inward_normal(field, entry)
    # 5 cm inside the ring, so that rounding to DECIMALS (about 1 cm) leaves them in the field
    entry = shapely.Point(np.asarray(entry.coords[0]) + NUDGE_M * normal)
    exit_ = shapely.Point(np.asarray(exit_.coords[0]) + NUDGE_M * inward_normal(field, exit_))

    to_lonlat = Transformer.from_crs(raw["crs"], "EPSG:4326", always_xy=True)

    def lonlat(geom):
        return round_coords(
            shapely.transform(
                geom, lambda c: np.column_stack(to_lonlat.transform(c[:, 0], c[:, 1]))
            )
        )

    field_ll = orient(lonlat(field), 1.0)
    assert field_ll.is_valid, shapely.is_valid_reason(field_ll)
    zones_ll = [(name, orient(lonlat(z), 1.0)) for name, z in zones]
    entry_ll, exit_ll = lonlat(entry), lonlat(exit_)
    c = field_ll.centroid
    frame = LocalFrame(c.x, c.y)
    local = frame.to_local(field_ll)  # x north, y east [m]
    ahead = frame.to_local(lonlat(shapely.Point(np.asarray(entry.coords[0]) + 10.0 * normal)))
    e_local = frame.to_local(entry_ll)
    heading = math.degrees(math.atan2(ahead.y - e_local.y, ahead.x - e_local.x)) % 360.0

    check(
        spec,
        local,
        [(n, frame.to_local(z)) for n, z in zones_ll],
        e_local,
        frame.to_local(exit_ll),
    )
    area_ha = local.area / 1e4
    fields_meta = raw["fields"][spec["fid"]]
    file = fields_meta.get("file", "")  # which of the dataset's source files holds the parcel
    path = raw["path"].replace("<file>", file)
    original = raw["originals"][file] if "originals" in raw else raw["original"]
    source_text = (
        f"{raw['dataset']}; parcel fid {spec['fid']} ({fields_meta['crop_name']}); "
        f"original {original}; copy in {raw['repository']} {path}"
    )
    features = [feature(field_ll, name=spec["title"], source=source_text, license=LICENSE)]
    features += [
        feature(z, no_fly=True, name=f"{n} (no-fly zone added for the benchmark)")
        for n, z in zones_ll
    ]
    features += [
        feature(entry_ll, role="entry", heading_deg=round(heading, 1)),
        feature(exit_ll, role="exit"),
    ]
    doc = {
        "type": "FeatureCollection",
        "name": spec["name"],
        "description": f"A {area_ha:.1f} ha {spec['what']}, from the ESA Fusion Competition "
        f"crop labels (CC BY 4.0, parcel {spec['fid']}).",
        "features": features,
    }
    summary = {
        "name": spec["name"],
        "area_ha": area_ha,
        "vertices": len(field.exterior.coords),
        "holes": len(field.interiors),
        "zones": len(zones),
        "heading": heading,
        "entry_exit_m": e_local.distance(frame.to_local(exit_ll)),
    }
    return doc, summary


def check(spec, field, zones, entry, exit_) -> None:
    """Refuse a field that breaks the benchmark's rules (all in local metres)."""
    name = spec["name"]
    assert 0.2e6 < field.area < 1.5e6, f"{name}: area {field.area / 1e6:.3f} km^2"
    for p in (entry, exit_):
        assert field.exterior.distance(p) < 1.0, f"{name}: entry/exit off the boundary"
        assert field.contains(p), f"{name}: entry/exit outside the field"
        for zname, z in zones:
            d = z.distance(p)
            assert d >= MIN_CLEARANCE_M, f"{name}: {zname} {d:.0f} m from an entry/exit"
    if zones:
        free = field.difference(shapely.union_all([z for _, z in zones]))
        parts = list(getattr(free, "geoms", [free]))
        assert free.area > 0.8 * field.area, f"{name}: zones cover too much"
        assert all(p.area > 5000.0 for p in parts), f"{name}: a zone leaves a sliver"
        assert len(parts) <= spec.get("max_pieces", 1), f"{name}: split in {len(parts)}"


def write(doc: dict) -> Path:
    """Write one field's file in the form make_regions.py writes."""
    path = HERE / f"{doc['name']}.geojson"
    path.write_text(json.dumps(doc, indent=1) + "\n")
    return path


def main() -> None:
    raws = {name: load_raw(name) for name in (DE, ZA)}
    for spec in FIELDS:
        doc, s = build(spec, raws)
        write(doc)
        print(
            f"{s['name']:22s} {s['area_ha']:7.1f} ha  {s['vertices']:4d} vertices "
            f"{s['holes']} holes  {s['zones']} no-fly  entry heading {s['heading']:5.1f} deg  "
            f"entry-exit {s['entry_exit_m']:6.0f} m"
        )


if __name__ == "__main__":
    main()
