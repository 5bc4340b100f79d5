"""A real client reads the exports: MAVSDK imports every exported mission.plan (and the
Mission Planner mission.waypoints) and sees the items, the fence, the takeoff and landing.

MAVSDK's ``mission_raw`` plugin needs a system, so a second MAVSDK instance plays the
vehicle (an autopilot component) over loopback UDP. Skipped without the ``mavsdk`` extra
(``pip install -e '.[mavsdk]'``; ``make test`` installs it).
"""

import socket
import time

import pytest
from conftest import compose_config
from export_runs import CAMERA_TRIGGER, CASES, FIELD, PLANNERS, export_all, plan

from uavcover.airspace import build_no_fly
from uavcover.config import build_scenario

mavsdk = pytest.importorskip("mavsdk")
from mavsdk.plugins.mission_raw import MissionRaw  # noqa: E402

FENCE_INCLUSION_VERTEX = 5001  # MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
FENCE_EXCLUSION_VERTEX = 5002
NAMES = [f"{FIELD}-{p}" for p in PLANNERS] + [
    f"{FIELD}-boustrophedon-{e}" for e in ("rtl", "camera")
]
CLIENT_CASES = {n: CASES[n] for n in NAMES}  # each planner, an RTL end, a camera
CONNECT_TIMEOUT_S = 5.0


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def mission_raw():
    """MissionRaw on a system provided by a second MAVSDK instance (the vehicle side)."""
    from mavsdk import ComponentType, Configuration, ConnectionResult, Mavsdk

    for _attempt in range(3):  # another process may take the port between probe and bind
        port = free_udp_port()
        gcs = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
        vehicle = Mavsdk(Configuration.create_with_component_type(ComponentType.AUTOPILOT))
        ok = gcs.add_any_connection(f"udpin://127.0.0.1:{port}") == ConnectionResult.SUCCESS
        ok = ok and vehicle.add_any_connection(f"udpout://127.0.0.1:{port}") == (
            ConnectionResult.SUCCESS
        )
        system = gcs.first_autopilot(CONNECT_TIMEOUT_S) if ok else None
        if system is not None:
            break
        gcs.destroy()
        vehicle.destroy()
    else:
        pytest.fail(f"no MAVSDK system over loopback UDP within {CONNECT_TIMEOUT_S} s")
    yield MissionRaw(system)
    gcs.destroy()
    vehicle.destroy()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return export_all(tmp_path_factory, CLIENT_CASES)


def test_mavsdk_imports_every_export_with_its_items_fence_takeoff_and_landing(mission_raw, runs):
    start = time.monotonic()
    for name, run in runs.items():
        check_import(mission_raw, name, run)
    assert time.monotonic() - start < 5.0  # the imports themselves; the flights come before


@pytest.mark.slow
def test_mavsdk_imports_every_planners_plan_on_every_shipped_field(mission_raw, tmp_path_factory):
    from export_runs import EVERY_FIELD

    runs = export_all(tmp_path_factory, EVERY_FIELD)
    assert len(runs) == 39
    for name, run in runs.items():
        scenario = build_scenario(compose_config(EVERY_FIELD[name]))
        check_import(mission_raw, name, run, zoned=not build_no_fly(scenario).is_empty)


def check_import(mission_raw, name: str, run: dict, zoned: bool = True) -> None:
    """MAVSDK reads the plan and the .waypoints: the item count, the takeoff first, the
    camera triggers, the landing or RTL last, the fence vertices (an exclusion fence where
    the field has no-fly zones)."""
    doc = plan(run)
    data = mission_raw.import_qgroundcontrol_mission(str(run["dir"] / "mission.plan"))
    items = data.mission_items
    assert len(items) == len(doc["mission"]["items"]), name
    commands = [i.command for i in items]
    assert commands[0] == 22 and items[0].z == pytest.approx(121.92, abs=1e-3), name
    triggers = [i.param1 for i in items if i.command == CAMERA_TRIGGER]
    if name.endswith("-camera"):  # on at the survey's start, off at its end
        d = run["summary"]["trigger_distance_m"]
        assert triggers == [pytest.approx(d, rel=1e-6), 0.0] and commands[1] == 206, name
    else:
        assert triggers == [], name
    if name.endswith("-rtl"):
        assert commands[-1] == 20, name
    else:
        assert commands[-3:] == [189, 31, 21] and items[-1].z == 0, name
    polygons = doc["geoFence"]["polygons"]
    fence = [g.command for g in data.geofence_items]
    want_in = sum(len(p["polygon"]) for p in polygons if p["inclusion"])
    want_out = sum(len(p["polygon"]) for p in polygons if not p["inclusion"])
    assert fence.count(FENCE_INCLUSION_VERTEX) == want_in > 0, name
    assert fence.count(FENCE_EXCLUSION_VERTEX) == want_out, name
    assert want_out > 0 or not zoned, name  # the power line
    # the takeoff's position is the plan's, to 1e-7 deg
    lat, lon = doc["mission"]["items"][0]["params"][4:6]
    assert (items[0].x, items[0].y) == (round(lat * 1e7), round(lon * 1e7)), name
    # and the Mission Planner file of the same mission
    data = mission_raw.import_mission_planner_mission(str(run["dir"] / "mission.waypoints"))
    commands = [i.command for i in data.mission_items]
    plan_commands = [i["command"] for i in plan(run)["mission"]["items"]]
    assert commands[-len(plan_commands) :] == plan_commands, name
