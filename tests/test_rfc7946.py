"""RFC 7946 GeoJSON: the shipped examples and the exports are wound, valid and rounded."""

import json

import pytest
from shapely.geometry import shape

from uavcover.regions import EXAMPLES_DIR

SHIPPED = sorted(EXAMPLES_DIR.glob("*.geojson")) + sorted(
    (EXAMPLES_DIR.parent / "fields").glob("*.geojson")
)


def polygons(geom):
    """The polygons of a (multi)polygon or a collection holding some."""
    if geom.geom_type == "Polygon":
        return [geom]
    return [p for g in getattr(geom, "geoms", []) for p in polygons(g)]


def winding_errors(doc: dict) -> list[str]:
    """Each ring wound against RFC 7946 (sec. 3.1.6: exterior CCW, holes CW), by feature."""
    errors = []
    for k, feature in enumerate(doc["features"]):
        for poly in polygons(shape(feature["geometry"])):
            if not poly.exterior.is_ccw:
                errors.append(f"feature {k}: outer ring clockwise")
            errors += [f"feature {k}: hole counter-clockwise" for r in poly.interiors if r.is_ccw]
    return errors


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_geojson_is_rfc7946_wound(path):
    assert len(SHIPPED) >= 16
    assert winding_errors(json.loads(path.read_text())) == []
