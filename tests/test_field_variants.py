"""The planners on fields they were not developed on: seeded variants of the shipped real
parcels (turned, scaled, with no-fly zones, entries and exits drawn at random), written as
GeoJSON in degrees the way a user's GIS writes them, flown by every planner on the 3-DOF.

What must hold on any field, not how much each covers: a mission either is refused with one
line and exit status 2 (no files), or flies, ends within the capture radius of its exit and
never enters a no-fly zone. The first try of this (51 variants, 153 runs) found entries
drawn on a field's edge refused for lying 2-16 mm outside it, a ring of zones round the
entry that rhc flew through, and plans whose landing glide crossed a zone.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from conftest import run_in_process
from shapely import affinity

FIELDS = Path(__file__).resolve().parent.parent / "examples" / "fields"
PARCELS = ("de_wheat_diamond", "za_wheat_comb", "za_lucerne_fork", "za_wheat_boomerang")
VARIANTS = 2  # per parcel
SEED = 20261222
LAT0, LON0 = 52.3, 13.4
COMMON = [
    "sim=kinematic",
    "exit_reserve=dubins",
    "constraint=energy",
    "power=maneuver",
    "turn_rates=range",
    "turn_rates.bound_rad_s=0.3142",
    "tau=6",
    "plot=false",
    "export.files=false",
    "hydra.run.dir=run",
]


def _parcel(name: str) -> shapely.Polygon:
    """The shipped field's polygon in metres about its centroid (x east, y north here)."""
    doc = json.loads((FIELDS / f"{name}.geojson").read_text())
    for feature in doc["features"]:
        props = feature["properties"]
        if feature["geometry"]["type"] in ("Polygon", "MultiPolygon") and not props.get("no_fly"):
            geom = shapely.geometry.shape(feature["geometry"])
            origin = np.array([geom.centroid.x, geom.centroid.y])
            k = np.array([111_320.0 * math.cos(math.radians(origin[1])), 110_540.0])
            return shapely.transform(geom, lambda c, o=origin, k=k: (c - o) * k)
    raise LookupError(name)


def _degrees(geom):
    k = (111_320.0 * math.cos(math.radians(LAT0)), 110_540.0)
    return shapely.transform(geom, lambda c: c / k + [LON0, LAT0])


def _on_edge(field, rng) -> shapely.Point:
    ring = max(shapely.get_parts(field), key=lambda g: g.area).exterior
    return ring.interpolate(rng.uniform(0.0, ring.length))


def _zones(field, rng) -> list:
    """None, one to three discs inside, a corridor across, or a block on the edge."""
    kind = int(rng.integers(0, 4))
    minx, miny, maxx, maxy = field.bounds
    if kind == 1:
        discs = []
        for _ in range(int(rng.integers(1, 4))):
            p = shapely.Point(rng.uniform(minx, maxx), rng.uniform(miny, maxy))
            if field.contains(p):
                discs.append(p.buffer(rng.uniform(10.0, 60.0), quad_segs=8))
        return discs
    if kind == 2:
        a, c = rng.uniform(0.0, math.pi), field.centroid
        off = rng.uniform(-0.3, 0.3) * min(maxx - minx, maxy - miny)
        cx, cy = c.x - off * math.sin(a), c.y + off * math.cos(a)
        d = (3000.0 * math.cos(a), 3000.0 * math.sin(a))
        line = shapely.LineString([(cx - d[0], cy - d[1]), (cx + d[0], cy + d[1])])
        band = line.buffer(rng.uniform(10.0, 25.0), cap_style="flat")
        return [band.intersection(field.envelope.buffer(100.0))]
    if kind == 3:
        p = _on_edge(field, rng)
        return [shapely.box(p.x - 40.0, p.y - 30.0, p.x + 40.0, p.y + 30.0)]
    return []


def _variants():
    rng = np.random.default_rng(SEED)
    out = []
    for name in PARCELS:
        parcel = _parcel(name)
        for k in range(VARIANTS):
            s = rng.uniform(0.35, 1.5)
            turned = affinity.rotate(parcel, rng.uniform(0.0, 360.0), origin="centroid")
            field = affinity.scale(turned, s, s, origin="centroid").buffer(0)
            zones = _zones(field, rng)
            entry, exit_ = _on_edge(field, rng), _on_edge(field, rng)
            c = field.centroid
            heading = math.degrees(math.atan2(c.x - entry.x, c.y - entry.y)) + rng.uniform(-60, 60)
            out.append((f"{name}_{k}", field, zones, entry, heading % 360.0, exit_))
    return out


VARIANT_FIELDS = _variants()


def _write(path: Path, field, zones, entry, heading_deg, exit_) -> Path:
    def feature(geom, props):
        return {
            "type": "Feature",
            "properties": props,
            "geometry": shapely.geometry.mapping(_degrees(geom)),
        }

    feats = [feature(field, {"name": path.stem})]
    feats += [feature(z, {"no_fly": True}) for z in zones]
    feats += [
        feature(entry, {"role": "entry", "heading_deg": round(heading_deg, 1)}),
        feature(exit_, {"role": "exit"}),
    ]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    return path


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["rhc", "boustrophedon", "spiral"])
@pytest.mark.parametrize("variant", VARIANT_FIELDS, ids=[v[0] for v in VARIANT_FIELDS])
def test_a_field_variant_is_refused_in_one_line_or_flown_to_its_exit_clear_of_zones(
    tmp_path, variant, planner
):
    name, *shape = variant
    region = _write(tmp_path / f"{name}.geojson", *shape)
    proc = run_in_process([f"region={region}", f"planner={planner}", *COMMON], tmp_path)
    assert "Traceback" not in proc.stderr, proc.stderr
    if proc.returncode == 2:  # refused: one line, naming what to change, and no files
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("uavcover: error: "), proc.stderr
        assert "must lie inside the region" not in lines[0]  # every entry is on the edge
        assert not (tmp_path / "run").exists()
        return
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["no_fly_violation_m"] == 0.0
    assert s["end_reason"] == "exit" and s["exit_distance_m"] <= 50.0 + 1e-6
    assert s["energy_left_j"] >= 0.0
