"""Region files GDAL reads: KML / KMZ, Shapefile (``.shp`` or zipped) and GeoPackage.

Each file becomes the features and CRS that :func:`uavcover.regions.area_from_features`
turns into an :class:`~uavcover.regions.Area`, the one path GeoJSON takes too, so every
format is projected to local metres (x = north, y = east) the same way.

The files are read with pyogrio rather than fiona: it is maintained by the GeoPandas team,
reads a layer in one vectorised call (WKB and numpy columns, no per-feature Python objects),
and its wheels carry GDAL (with the KML, LIBKML, ESRI Shapefile and GPKG drivers), so a
plain ``pip install`` reads every format here without a system GDAL.

Conventions, as for GeoJSON (:mod:`uavcover.regions`):

- every layer of the file is read (a KML's folders, a GeoPackage's tables, the shapefiles
  of a zip), each in its own CRS; a file or layer without a CRS (a Shapefile without its
  ``.prj``) is refused, since its metres or degrees cannot be placed; KML is WGS84;
- Polygon / MultiPolygon features are the area to cover; a feature whose ``no_fly``
  attribute is true (``true``, ``1``, ``yes``) is a no-fly zone;
- Point features with ``role`` ``entry`` (and ``heading_deg``, degrees clockwise from north;
  ``heading_de`` in a Shapefile, whose field names stop at 10 characters) or ``exit`` give
  the mission's entry and exit. A Shapefile holds one geometry type, so its points go in a
  second shapefile zipped with the first;
- in KML, where attributes are ``<ExtendedData><Data name="no_fly"><value>yes</value>
  </Data></ExtendedData>``, a Placemark may instead be *named* for its part: a name with
  the word ``no-fly``, ``no fly``, ``no_fly`` or ``nofly`` (any case: ``No-fly: barn``,
  ``Barn (no fly)``) marks a no-fly zone, and a Point named ``entry`` or ``exit`` is that
  point. An explicit ``no_fly`` or ``role`` attribute (in any spelling ``regions`` reads)
  wins over the name.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import shapely
from shapely.geometry.base import BaseGeometry

from .params import ParameterError

KML_SUFFIXES = (".kml", ".kmz")
OGR_SUFFIXES = (*KML_SUFFIXES, ".shp", ".zip", ".gpkg")
"""The file endings read through GDAL (``.zip``: a zipped Shapefile)."""
FORMATS = "KML (.kml, .kmz), Shapefile (.shp, or zipped .zip), GeoPackage (.gpkg)"

NO_FLY_NAME = re.compile(r"\bno[-_ ]?fly\b", re.IGNORECASE)
"""A KML Placemark name marking a no-fly zone: ``no-fly``, ``no fly``, ``no_fly`` or
``nofly`` as a word anywhere in it, any case (``No-fly: barn``, ``Barn (no fly)``)."""
FILE_PROPERTIES = ("no_fly", "role", "heading_deg")
"""The properties a region file's features are read for (module docstring)."""


SHAPEFILE_ALIASES = {"heading_de": "heading_deg"}
"""Attribute names a Shapefile truncates to 10 characters, and what they stand for."""


def canonical_properties(props: dict) -> dict:
    """``props`` with ``FILE_PROPERTIES`` also under their own names when a file spells them
    in another case or with ``-`` or spaces (``NO_FLY``, ``no-fly``, ``nofly``); a name
    already spelt exactly keeps its value."""
    out = dict(props)
    for key, value in props.items():
        name = re.sub(r"[\s\-]+", "_", str(key).strip().lower())
        name = "no_fly" if name == "nofly" else SHAPEFILE_ALIASES.get(name, name)
        if name in FILE_PROPERTIES and name not in props:
            out.setdefault(name, value)
    return out


Feature = tuple[str, BaseGeometry, dict]
"""(label for messages, geometry in the file's CRS, attributes)."""


def is_ogr_path(text: str) -> bool:
    """True for a path ending in one of ``OGR_SUFFIXES`` (any case)."""
    return str(text).strip().lower().endswith(OGR_SUFFIXES)


def read_features(path: Path, field: str = "region") -> tuple[list[Feature], str]:
    """The features of every layer of ``path``, in one CRS, and that CRS.

    Layers in another CRS than the first are transformed into the first's, so the caller
    projects once. ``ParameterError`` naming ``field`` when the file is missing or
    unreadable, or a layer has no CRS or a feature no geometry.

    Parameters
    ----------
    path : a KML, KMZ, Shapefile, zipped Shapefile or GeoPackage.
    field : the config key the path came from, for messages.

    Returns
    -------
    features : (label, geometry, attributes) per feature, geometry 2-D in ``crs``.
    crs : the first layer's CRS, ``"EPSG:4326"`` for WGS84 lon/lat, else its WKT.
    """
    where = f"{field}={str(path)!r}"
    if not path.is_file():
        raise ParameterError(f"{where}: no such file; allowed: {FORMATS} or .geojson")
    import pyogrio
    from pyogrio.errors import DataLayerError, DataSourceError
    from pyogrio.raw import read as read_layer

    kml = path.suffix.lower() in KML_SUFFIXES
    features: list[Feature] = []
    crs = None
    try:
        with warnings.catch_warnings():  # GDAL's notes (laundered names...) are not errors
            warnings.simplefilter("ignore")
            layers = [str(name) for name in pyogrio.list_layers(str(path))[:, 0]]
            for layer in layers:
                meta, _, wkbs, columns = read_layer(str(path), layer=layer, force_2d=True)
                if len(wkbs) == 0:
                    continue  # an empty layer (a KML's empty folder)
                layer_crs = _layer_crs(meta.get("crs"), where, layer, len(layers), path.suffix)
                crs = crs or layer_crs
                names = [str(n) for n in meta["fields"]]
                to_first = _transformer(layer_crs, crs)
                for i, wkb in enumerate(wkbs):
                    label = f"layer {layer!r} feature {i}" if len(layers) > 1 else f"feature {i}"
                    if wkb is None:
                        raise ParameterError(f"{where}: {label} has no geometry")
                    props = _attributes(names, [col[i] for col in columns], kml)
                    features.append((label, to_first(shapely.from_wkb(wkb)), props))
    except (DataSourceError, DataLayerError) as ex:
        reason = str(ex).strip().splitlines()[0] if str(ex).strip() else type(ex).__name__
        raise ParameterError(
            f"{where}: cannot be read ({reason}); allowed: {FORMATS} or .geojson"
        ) from None
    if crs is None:
        raise ParameterError(f"{where}: no features; allowed: a file with a Polygon to cover")
    return features, crs


def _layer_crs(crs: str | None, where: str, layer: str, layers: int, suffix: str) -> str:
    """The layer's CRS as a string ``LocalFrame`` takes; ``ParameterError`` without one
    (``suffix``: the file's, to name a Shapefile's .prj)."""
    if not crs:
        of = f" (layer {layer!r})" if layers > 1 else ""
        shp = " (a Shapefile needs its .prj)" if suffix.lower() in (".shp", ".zip") else ""
        raise ParameterError(
            f"{where}: the file names no coordinate reference system{of}{shp}; allowed: a "
            "file with a CRS (KML is always WGS84 lon/lat)"
        )
    from pyproj import CRS

    parsed = CRS.from_user_input(crs)
    return "EPSG:4326" if parsed.to_epsg() == 4326 else parsed.to_wkt()


def _transformer(source: str, target: str):
    """A function moving a geometry from CRS ``source`` to ``target`` (lon/lat order)."""
    from pyproj import CRS, Transformer

    if CRS.from_user_input(source) == CRS.from_user_input(target):
        return lambda g: g
    t = Transformer.from_crs(source, target, always_xy=True)

    def move(g: BaseGeometry) -> BaseGeometry:
        def f(coords):
            import numpy as np

            x, y = t.transform(coords[:, 0], coords[:, 1])
            return np.column_stack([x, y])

        return shapely.transform(g, f)

    return move


def _attributes(names: list[str], values: list, kml: bool) -> dict:
    """A feature's attributes as GeoJSON properties: numpy scalars as Python ones, nulls and
    NaN dropped, Shapefile-truncated names restored, a KML Data string heading as a number,
    and in KML the Placemark-name convention applied (module docstring)."""
    props = {}
    for name, value in zip(names, values, strict=True):
        value = value.item() if hasattr(value, "item") else value
        if value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        props[SHAPEFILE_ALIASES.get(name, name)] = value
    heading = props.get("heading_deg")
    if isinstance(heading, str):
        try:
            props["heading_deg"] = float(heading)
        except ValueError:
            pass  # left as text: the reader names it as not a number
    if kml:
        label = str(props.get("Name") or props.get("name") or "").strip()
        props = canonical_properties(props)
        if "no_fly" not in props and NO_FLY_NAME.search(label):
            props["no_fly"] = True
        if "role" not in props and label.lower() in ("entry", "exit"):
            props["role"] = label.lower()
    return props
