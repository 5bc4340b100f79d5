"""Missions exported for the export tests: each planner on a shipped field, flown on the
kinematic model, written with ``write_outputs`` as the command writes them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import shapely
from conftest import compose_config
from filelock import FileLock

from uavcover import export as ex
from uavcover.cli import export_settings, run_mission_from_config, write_outputs
from uavcover.config import build_scenario
from uavcover.regions import FIELDS_DIR

FIELD = "de_wheat_pylons"  # a real field with power-line no-fly zones
PLANNERS = ("rhc", "boustrophedon", "spiral")
CASES = {  # name: overrides
    **{f"{FIELD}-{p}": [f"region={FIELD}", f"planner={p}", "sim=kinematic"] for p in PLANNERS},
    f"{FIELD}-boustrophedon-rtl": [
        f"region={FIELD}",
        "planner=boustrophedon",
        "sim=kinematic",
        "export.end=rtl",
    ],
    "field_no_fly-spiral": ["region=field_no_fly", "planner=spiral", "sim=kinematic"],
    f"{FIELD}-boustrophedon-camera": [
        f"region={FIELD}",
        "planner=boustrophedon",
        "sim=kinematic",
        "sensor=camera",
    ],
}
CAMERA_TRIGGER = 206  # MAV_CMD_DO_SET_CAM_TRIGG_DIST
SHIPPED_FIELDS = sorted(p.stem for p in FIELDS_DIR.glob("*.geojson"))
EVERY_FIELD = {  # each planner on each shipped field (the slow tests)
    f"{field}-{p}": [f"region={field}", f"planner={p}", "sim=kinematic"]
    for field in SHIPPED_FIELDS
    for p in PLANNERS
}


def export_case(overrides: list[str], out_dir: Path) -> dict:
    """Fly and export one case into ``out_dir`` (unless a worker did already): its
    settings, frame, summary and warnings."""
    cfg = compose_config(overrides)
    export = export_settings(cfg)
    sc = build_scenario(cfg)
    frame = ex.frame_for(sc.origin_lonlat, export["home_lat_deg"], export["home_lon_deg"])
    done = out_dir / "notes.json"
    if not done.exists():
        result = run_mission_from_config(cfg, progress=False)
        notes: list[str] = []
        write_outputs(result, out_dir, plot=False, export=export, warnings=notes)
        done.write_text(json.dumps(notes))
    summary = json.loads((out_dir / "summary.json").read_text())
    notes = json.loads(done.read_text())
    return {"dir": out_dir, "export": export, "frame": frame, "summary": summary, "notes": notes}


def export_all(tmp_path_factory, cases: dict = CASES) -> dict:
    """Every case exported once per test session, shared by the xdist workers (under a lock
    in their common temporary folder)."""
    root = tmp_path_factory.getbasetemp().parent / "uavcover-exports"
    root.mkdir(exist_ok=True)
    with FileLock(str(root / ".lock")):
        return {name: export_case(ov, root / name) for name, ov in cases.items()}


def plan(run: dict) -> dict:
    return json.loads((run["dir"] / "mission.plan").read_text())


def fences_local(run: dict) -> tuple[shapely.Geometry, shapely.Geometry]:
    """The plan's inclusion and exclusion polygons, back in local metres."""
    inc, exc = [], []
    for f in plan(run)["geoFence"]["polygons"]:
        ring = shapely.Polygon([(lon, lat) for lat, lon in f["polygon"]])
        (inc if f["inclusion"] else exc).append(run["frame"].to_local(ring))
    return shapely.union_all(inc), shapely.union_all(exc) if exc else shapely.Polygon()


def item_points_local(run: dict) -> np.ndarray:
    """Home and every plan item with a position, in local metres."""
    doc = plan(run)
    lat, lon, _ = doc["mission"]["plannedHomePosition"]
    ll = [(lon, lat)] + [
        (i["params"][5], i["params"][4])
        for i in doc["mission"]["items"]
        if i["params"][4] not in (None, 0) and i["params"][5] not in (None, 0)
    ]
    return shapely.get_coordinates(run["frame"].to_local(shapely.MultiPoint(ll)))


def flown_local(run: dict) -> np.ndarray:
    frame = pd.read_csv(run["dir"] / "trajectory.csv")
    return frame[["x_m", "y_m"]].to_numpy()
